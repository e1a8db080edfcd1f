#include "job_queue.hpp"

#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"
#include "http_common.hpp"

namespace hem::server::http {

JobQueue::JobQueue(std::size_t max_pending, std::size_t kept)
    : max_pending_(max_pending), kept_(kept), worker_([this] { run(); }) {}

JobQueue::~JobQueue() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

nlohmann::json JobQueue::to_json(const Job& job) {
  nlohmann::json j{{"id", job.id},
                   {"status", job.status},
                   {"progress", job.progress},
                   {"stage", job.stage},
                   {"sample_id", job.sample_id}};
  if (job.status == "done") {
    j["result"] = job.outcome.result;
    if (job.outcome.diagnosis_id) j["diagnosis_id"] = *job.outcome.diagnosis_id;
  }
  if (job.status == "failed") j["error"] = job.error;
  return j;
}

nlohmann::json JobQueue::submit(long long sample_id, JobWork work) {
  nlohmann::json snapshot;
  {
    const std::lock_guard lock(mutex_);
    if (pending_.size() >= max_pending_) {
      throw HttpError(503, "busy",
                      std::to_string(pending_.size()) +
                          " jobs are waiting already; try again when one has finished");
    }
    Job job;
    job.id = std::to_string(next_id_++);
    job.id.insert(0, 1, 'j');  // not "j" + ...: GCC 12 at -O3 warns falsely (-Wrestrict) there
    job.sample_id = sample_id;
    job.work = std::move(work);
    snapshot = to_json(job);
    pending_.push_back(job.id);
    jobs_.emplace(job.id, std::move(job));
  }
  wake_.notify_one();
  return snapshot;
}

std::optional<nlohmann::json> JobQueue::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return to_json(it->second);
}

void JobQueue::run() {
  // The job worker computes (a diagnosis, with the thread pool): below the request threads.
  lower_this_threads_priority(kComputeNice);
  for (;;) {
    std::string id;
    JobWork work;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
      if (stopping_) return;
      id = pending_.front();
      pending_.pop_front();
      Job& job = jobs_.at(id);
      job.status = "running";
      work = std::move(job.work);
    }
    const JobProgress progress = [this, &id](double fraction, const std::string& stage) {
      const std::lock_guard lock(mutex_);
      if (stopping_) throw JobCancelled{};
      Job& job = jobs_.at(id);
      job.progress = fraction;
      job.stage = stage;
    };
    JobOutcome outcome;
    nlohmann::json error;
    bool cancelled = false;
    try {
      outcome = work(progress);
    } catch (const JobCancelled&) {
      cancelled = true;
      error = {{"code", "cancelled"}, {"message", "the server stopped before the job finished"}};
    } catch (const InvalidInput& e) {
      error = {{"code", "invalid_input"}, {"message", e.what()}};
    } catch (const NotFound& e) {
      error = {{"code", "not_found"}, {"message", e.what()}};
    } catch (const std::exception& e) {
      error = {{"code", "internal"}, {"message", e.what()}};
    }
    const std::lock_guard lock(mutex_);
    Job& job = jobs_.at(id);
    if (error.is_null()) {
      job.status = "done";
      job.progress = 1;
      job.stage = "done";
      job.outcome = std::move(outcome);
    } else {
      job.status = "failed";
      job.error = std::move(error);
    }
    finished_.push_back(id);
    while (finished_.size() > kept_) {
      jobs_.erase(finished_.front());
      finished_.pop_front();
    }
    if (cancelled) return;
  }
}

}  // namespace hem::server::http
