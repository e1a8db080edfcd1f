#include "hem/support/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "hem/support/error.hpp"

#include <sys/resource.h>

namespace hem {
namespace {

constexpr unsigned kMaxThreads = 1024;

std::mutex pool_mutex;
std::unique_ptr<ThreadPool> pool;
int pool_nice = 0;

void check_thread_count(unsigned threads, const std::string& what) {
  if (threads < 1 || threads > kMaxThreads) {
    throw InvalidInput(what + " must be a whole number from 1 to " + std::to_string(kMaxThreads) +
                       ", got " + std::to_string(threads));
  }
}

}  // namespace

// One parallel_for: the indices are handed out in increasing order from `next`, so every index
// below one that threw has been started, and the lowest failure is the one a serial loop meets.
struct ThreadPool::Batch {
  Batch(std::size_t count, const std::function<void(std::size_t)>& body)
      : n(count), f(body), errors(count) {}

  void run() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      if (i < failed_at.load()) {
        try {
          f(i);
        } catch (...) {
          errors[i] = std::current_exception();
          std::size_t seen = failed_at.load();
          while (i < seen && !failed_at.compare_exchange_weak(seen, i)) {
          }
        }
      }
      const std::lock_guard lock(mutex);
      if (++finished == n) done.notify_all();
    }
  }

  const std::size_t n;
  const std::function<void(std::size_t)>& f;  // read only for an index < n, while the caller waits
  std::vector<std::exception_ptr> errors;     // by index
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> failed_at{std::numeric_limits<std::size_t>::max()};
  std::mutex mutex;
  std::condition_variable done;
  std::size_t finished = 0;
};

ThreadPool::ThreadPool(unsigned threads, int nice) : threads_(threads), nice_(nice) {
  check_thread_count(threads, "the thread count");
  for (unsigned t = 1; t < threads; ++t)
    workers_.emplace_back([this] {
      if (nice_ != 0) lower_this_threads_priority(nice_);
      work();
    });
}

ThreadPool::~ThreadPool() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& worker : workers_)
    worker.join();
}

void ThreadPool::work() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping, nothing left
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();
  }
}

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t)>& f) {
  if (n == 0) return;
  if (threads_ == 1 || n == 1) {
    for (std::size_t i = 0; i < n; ++i)
      f(i);
    return;
  }
  // A helper that starts after the loop has finished finds no index left and only touches the
  // batch, which it keeps alive.
  const auto batch = std::make_shared<Batch>(n, f);
  const std::size_t helpers = std::min<std::size_t>(threads_ - 1, n - 1);
  {
    const std::lock_guard lock(mutex_);
    for (std::size_t h = 0; h < helpers; ++h)
      tasks_.emplace_back([batch] { batch->run(); });
  }
  if (helpers == 1) {
    wake_.notify_one();
  } else {
    wake_.notify_all();
  }
  // The caller works too, then waits only for indices other threads have started: a nested
  // loop never waits for a thread that is itself waiting, so there is no deadlock.
  batch->run();
  {
    std::unique_lock lock(batch->mutex);
    batch->done.wait(lock, [&] { return batch->finished == n; });
  }
  if (const std::size_t i = batch->failed_at.load(); i < n)
    std::rethrow_exception(batch->errors[i]);
}

unsigned default_thread_count() {
  if (const char* text = std::getenv("HEM_THREADS"); text != nullptr) {
    const std::string_view value(text);
    unsigned threads = 0;
    const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), threads);
    if (error != std::errc() || end != value.data() + value.size() || threads < 1 ||
        threads > kMaxThreads) {
      throw InvalidInput("HEM_THREADS must be a whole number from 1 to " +
                         std::to_string(kMaxThreads) + ", got '" + std::string(value) + "'");
    }
    return threads;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

ThreadPool& thread_pool() {
  const std::lock_guard lock(pool_mutex);
  if (!pool) pool = std::make_unique<ThreadPool>(default_thread_count(), pool_nice);
  return *pool;
}

void set_thread_count(unsigned threads) {
  check_thread_count(threads, "the thread count");
  const std::lock_guard lock(pool_mutex);
  if (pool && pool->threads() == threads) return;
  pool.reset();  // joins the old workers first
  pool = std::make_unique<ThreadPool>(threads, pool_nice);
}

void set_compute_nice(int nice) {
  const std::lock_guard lock(pool_mutex);
  if (nice == pool_nice) return;
  pool_nice = nice;
  if (!pool) return;
  const unsigned threads = pool->threads();
  pool.reset();
  pool = std::make_unique<ThreadPool>(threads, pool_nice);
}

void lower_this_threads_priority(int nice) {
  // On Linux PRIO_PROCESS with who = 0 is the calling thread; failure leaves it as it was.
  (void)::setpriority(PRIO_PROCESS, 0, nice);
}

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f) {
  thread_pool().parallel_for(n, f);
}

}  // namespace hem
