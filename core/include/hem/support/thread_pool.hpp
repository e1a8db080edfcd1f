#pragma once
// The cores of the machine for independent pieces of work: the dwells of a sweep or of a rig
// run, the held-out folds and the candidate effects of a diagnosis, the points of the
// describing-function correction. One pool per process, sized by
// std::thread::hardware_concurrency(), or by the environment variable HEM_THREADS, or by
// set_thread_count (the CLI's `--compute-threads N`).
//
// parallel_for(n, f) calls f(0) ... f(n - 1), each once, on the pool's threads and the calling
// one, and returns when all are done. f writes its result into a slot of its own, by index,
// prepared before the call: no sum or list is built in the order the threads happen to finish,
// so the results are bitwise the same for any number of threads. Nested calls (an f that calls
// parallel_for) are fine: the inner loop is run by its caller and by whichever threads are
// idle, never waits for a thread that waits itself, so it cannot deadlock. When calls throw,
// the exception of the lowest index is rethrown (the one a serial loop would have met first),
// and indices not yet started above it are skipped.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hem {

class ThreadPool {
 public:
  // `threads` counts the caller: a pool of 1 runs everything on the calling thread. The
  // workers run at `nice` (0: the process's priority; higher is lower, as nice(1)).
  explicit ThreadPool(unsigned threads, int nice = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned threads() const { return threads_; }

  void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f);

 private:
  struct Batch;
  void work();

  unsigned threads_;
  int nice_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

// The process's pool, made on first use with default_thread_count() threads.
ThreadPool& thread_pool();

// HEM_THREADS when set (a whole number from 1 to 1024; anything else throws InvalidInput naming
// the variable and its value), else std::thread::hardware_concurrency() (1 when it is unknown).
unsigned default_thread_count();

// Replaces the process's pool by one of `threads` threads (1 to 1024, else InvalidInput). Not
// while a parallel_for of the pool runs: call it at start-up (the CLI does) or between runs.
void set_thread_count(unsigned threads);

// Runs the pool's workers, from now on, at `nice` (a higher value is a lower priority), and
// the calling thread with lower_this_threads_priority: `hem serve` computes at nice 10, so
// that its request threads are served first when a diagnosis holds every core. Linux, where
// each thread has its own nice value; a value the process may not take is ignored.
void set_compute_nice(int nice);
void lower_this_threads_priority(int nice);

// thread_pool().parallel_for(n, f).
void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f);

}  // namespace hem
