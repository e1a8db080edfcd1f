#pragma once
// Internal to the HTTP server: long work (a diagnosis takes seconds) as jobs the caller polls.
// One worker thread runs them in order, so a burst of requests queues instead of starving the
// request threads; the queue is bounded (503 with Retry-After when full). Each job reports its
// progress and stage, and can be cancelled (DELETE /api/jobs/{id}): a queued job is dropped, a
// running one stops at its next progress report.
//
// Every job is a record in the database (db/migrations/004_jobs.sql): its id ("j" and the
// record's id) is never given twice, not even after a restart, and a job the server did not
// finish (it stopped, or was killed) reads failed, code "interrupted", when it comes back. The
// progress of a running job lives here; the record changes with the job's status.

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

#include "hem_db/records.hpp"
#include "store_pool.hpp"

namespace hem::server::http {

// What a job's work hands back: its result document and the id it was stored under.
struct JobOutcome {
  nlohmann::json result;
  std::optional<long long> diagnosis_id;
};

// Progress of a running job; report() throws JobCancelled once the job is cancelled or the
// queue is shutting down.
using JobProgress = std::function<void(double fraction, const std::string& stage)>;
using JobWork = std::function<JobOutcome(const JobProgress&)>;

struct JobCancelled {
  bool by_request = false;  // DELETE /api/jobs/{id}; otherwise the server is stopping
};

class JobQueue {
 public:
  // Marks the jobs the database still has as queued or running (a server that stopped without
  // finishing them) failed, "interrupted", then starts the worker.
  explicit JobQueue(StorePool& stores, std::size_t max_pending = 8, std::size_t kept = 1000);
  ~JobQueue();  // cancels the running job at its next progress report; pending ones fail
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  // Queues work for a sample; returns the job's JSON (status "queued"). Throws HttpError 503
  // (with Retry-After) when max_pending jobs are waiting.
  nlohmann::json submit(long long sample_id, JobWork work);
  // The job's JSON: id, status (queued, running, done, failed), progress, stage, sample_id,
  // and diagnosis_id + result when done, error {code, message} when failed; nothing for an
  // unknown id.
  std::optional<nlohmann::json> find(const std::string& id);

  // A job as a list shows it (GET /api/samples/{id}/jobs): its state now, the live one while it
  // is queued or runs, with diagnosis_id or error, without the result document.
  nlohmann::json summary(const db::JobRecord& record);

  struct Cancellation {
    nlohmann::json job;    // as find() gives it after the cancellation
    bool stopped = false;  // true: the job was queued and is failed now; false: running, it
                           // stops at its next progress report (cancel_requested)
  };
  // Throws NotFound for an unknown id, HttpError 409 for a job that has finished.
  Cancellation cancel(const std::string& id);

 private:
  struct LiveJob {
    long long sample_id = 0;
    db::JobStatus status = db::JobStatus::queued;
    double progress = 0;
    std::string stage;
    bool cancel_requested = false;
    JobWork work;
  };
  static nlohmann::json to_json(db::Id id, const LiveJob& job);
  nlohmann::json to_json(const db::JobRecord& record);
  // Writes a job's change of status; a database failure leaves the record as it was (the
  // worker must go on: an exception ending its thread would end the server).
  void record(db::Id id, const db::JobUpdate& update) noexcept;
  void run();

  StorePool& stores_;
  std::size_t max_pending_, kept_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::map<db::Id, LiveJob> live_;  // queued and running
  std::deque<db::Id> pending_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace hem::server::http
