#pragma once
// Internal to the HTTP server: long work (a diagnosis takes seconds) as jobs the caller polls.
// One worker thread runs them in order, so a burst of requests queues instead of starving the
// request threads; the queue is bounded (503 when full). Each job reports its progress and
// stage; finished jobs are kept (the newest `kept` of them) for their callers to read.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

namespace hem::server::http {

// What a job's work hands back: its result document and the id it was stored under.
struct JobOutcome {
  nlohmann::json result;
  std::optional<long long> diagnosis_id;
};

// Progress of a running job; report() throws JobCancelled once the queue is shutting down.
using JobProgress = std::function<void(double fraction, const std::string& stage)>;
using JobWork = std::function<JobOutcome(const JobProgress&)>;

struct JobCancelled {};

class JobQueue {
 public:
  explicit JobQueue(std::size_t max_pending = 8, std::size_t kept = 200);
  ~JobQueue();  // cancels the running job at its next progress report, drops pending ones
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // Queues work for a sample; returns the job's JSON (status "queued"). Throws HttpError 503
  // when max_pending jobs are waiting.
  nlohmann::json submit(long long sample_id, JobWork work);
  // The job's JSON: id, status (queued, running, done, failed), progress, stage, sample_id,
  // and diagnosis_id + result when done, error when failed.
  std::optional<nlohmann::json> find(const std::string& id) const;

 private:
  struct Job {
    std::string id;
    long long sample_id = 0;
    std::string status = "queued";
    double progress = 0;
    std::string stage;
    JobOutcome outcome;
    nlohmann::json error;
    JobWork work;
  };
  static nlohmann::json to_json(const Job& job);
  void run();

  std::size_t max_pending_, kept_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, Job> jobs_;
  std::deque<std::string> pending_, finished_;
  std::uint64_t next_id_ = 1;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace hem::server::http
