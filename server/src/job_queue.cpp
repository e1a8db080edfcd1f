#include "job_queue.hpp"

#include <charconv>

#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"
#include "http_common.hpp"

namespace hem::server::http {
namespace {

// A diagnosis takes 3-15 s: by then one of the waiting jobs has most likely started.
constexpr int kRetryAfterBusyS = 10;

std::string job_id_text(db::Id id) {
  std::string text = std::to_string(id);
  text.insert(0, 1, 'j');  // not "j" + ...: GCC 12 at -O3 warns falsely (-Wrestrict) there
  return text;
}

// What every answer about a job has, live or from its record.
nlohmann::json job_json(db::Id id, db::JobStatus status, double progress, const std::string& stage,
                        long long sample_id) {
  return {{"id", job_id_text(id)},
          {"status", to_string(status)},
          {"progress", progress},
          {"stage", stage},
          {"sample_id", sample_id}};
}

// "j12" -> 12; nothing for any other text.
std::optional<db::Id> job_row_id(const std::string& text) {
  if (text.size() < 2 || text.front() != 'j') return std::nullopt;
  db::Id id = 0;
  const auto [end, ec] = std::from_chars(text.data() + 1, text.data() + text.size(), id);
  if (ec != std::errc{} || end != text.data() + text.size() || id <= 0) return std::nullopt;
  return id;
}

db::JobUpdate status_update(db::JobStatus status, double progress, const std::string& stage) {
  db::JobUpdate update;
  update.status = status;
  update.progress = progress;
  update.stage = stage;
  return update;
}

db::JobUpdate failure(const std::string& code, const std::string& message, double progress,
                      const std::string& stage) {
  db::JobUpdate update = status_update(db::JobStatus::failed, progress, stage);
  update.error_code = code;
  update.error_message = message;
  return update;
}

db::JobUpdate success(std::optional<db::Id> diagnosis_id) {
  db::JobUpdate update = status_update(db::JobStatus::done, 1, "done");
  update.diagnosis_id = diagnosis_id;
  return update;
}

// A job's record as the API shows it, without its result: diagnosis_id when done, error when
// failed (to_json adds the result, summary() does not).
nlohmann::json record_json(const db::JobRecord& record) {
  nlohmann::json j =
      job_json(record.id, record.status, record.progress, record.stage, record.sample_id);
  if (record.status == db::JobStatus::done && record.diagnosis_id)
    j["diagnosis_id"] = *record.diagnosis_id;
  if (record.status == db::JobStatus::failed)
    j["error"] = {{"code", record.error_code}, {"message", record.error_message}};
  return j;
}

}  // namespace

JobQueue::JobQueue(StorePool& stores, std::size_t max_pending, std::size_t kept)
    : stores_(stores), max_pending_(max_pending), kept_(kept) {
  {
    auto store = stores_.lease();
    (void)store->fail_unfinished_jobs(
        "interrupted", "the server stopped before the job finished; start the job again");
  }
  worker_ = std::thread([this] { run(); });
}

JobQueue::~JobQueue() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
  for (const db::Id id : pending_) {
    const LiveJob& job = live_.at(id);
    record(id, failure("interrupted", "the server stopped before the job ran; start it again",
                       job.progress, job.stage));
  }
}

nlohmann::json JobQueue::to_json(db::Id id, const LiveJob& job) {
  nlohmann::json j = job_json(id, job.status, job.progress, job.stage, job.sample_id);
  if (job.cancel_requested) j["cancel_requested"] = true;
  return j;
}

nlohmann::json JobQueue::to_json(const db::JobRecord& record) {
  nlohmann::json j = record_json(record);
  if (record.status == db::JobStatus::done && record.diagnosis_id) {
    auto store = stores_.lease();
    j["result"] = nlohmann::json::parse(store->diagnosis(*record.diagnosis_id).result_json);
    j["result"]["diagnosis_id"] = *record.diagnosis_id;
  }
  return j;
}

void JobQueue::record(db::Id id, const db::JobUpdate& update) noexcept {
  try {
    auto store = stores_.lease();
    (void)store->update_job(id, update);
    if (update.status == db::JobStatus::done || update.status == db::JobStatus::failed)
      store->prune_finished_jobs(static_cast<std::int64_t>(kept_));
  } catch (...) {
  }
}

nlohmann::json JobQueue::submit(long long sample_id, JobWork work) {
  nlohmann::json snapshot;
  {
    const std::lock_guard lock(mutex_);
    if (pending_.size() >= max_pending_) {
      throw HttpError(503, "busy",
                      std::to_string(pending_.size()) +
                          " jobs are waiting already; try again when one has finished",
                      kRetryAfterBusyS);
    }
    // Under the lock, so that the queue's bound holds; the insert takes a millisecond.
    const db::Id id = stores_.lease()->add_job(sample_id, "diagnosis").id;
    LiveJob job;
    job.sample_id = sample_id;
    job.work = std::move(work);
    snapshot = to_json(id, job);
    pending_.push_back(id);
    live_.emplace(id, std::move(job));
  }
  wake_.notify_one();
  return snapshot;
}

nlohmann::json JobQueue::summary(const db::JobRecord& record) {
  {
    const std::lock_guard lock(mutex_);
    if (const auto it = live_.find(record.id); it != live_.end())
      return to_json(record.id, it->second);
  }
  return record_json(record);
}

std::optional<nlohmann::json> JobQueue::find(const std::string& text) {
  const auto id = job_row_id(text);
  if (!id) return std::nullopt;
  {
    const std::lock_guard lock(mutex_);
    if (const auto it = live_.find(*id); it != live_.end()) return to_json(*id, it->second);
  }
  // Finished, or of an earlier run of the server: the record. The worker writes it before it
  // forgets the live job, so a job is always found in one or the other.
  try {
    db::JobRecord found = stores_.lease()->job(*id);
    return to_json(found);
  } catch (const NotFound&) {
    return std::nullopt;
  }
}

JobQueue::Cancellation JobQueue::cancel(const std::string& text) {
  const auto id = job_row_id(text);
  if (!id) throw NotFound("no job " + text);
  Cancellation cancellation;
  {
    std::unique_lock lock(mutex_);
    if (const auto it = live_.find(*id); it != live_.end()) {
      LiveJob& job = it->second;
      if (job.status == db::JobStatus::running) {
        job.cancel_requested = true;
        cancellation.job = to_json(*id, job);
        return cancellation;
      }
      std::erase(pending_, *id);
      const db::JobUpdate update =
          failure("cancelled", "cancelled (DELETE /api/jobs/" + text + ") before it ran", 0, "");
      live_.erase(it);
      lock.unlock();
      record(*id, update);
      cancellation.stopped = true;
      if (auto after = find(text)) cancellation.job = std::move(*after);
      return cancellation;
    }
  }
  const auto finished = find(text);
  if (!finished) throw NotFound("no job " + text);
  throw HttpError(409, "job_finished",
                  "job " + text + " has finished (" + finished->at("status").get<std::string>() +
                      "): there is nothing to cancel");
}

void JobQueue::run() {
  // The job worker computes (a diagnosis, with the thread pool): below the request threads.
  lower_this_threads_priority(kComputeNice);
  for (;;) {
    db::Id id = 0;
    JobWork work;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
      if (stopping_) return;
      id = pending_.front();
      pending_.pop_front();
      LiveJob& job = live_.at(id);
      job.status = db::JobStatus::running;
      work = std::move(job.work);
    }
    record(id, status_update(db::JobStatus::running, 0, ""));
    const JobProgress progress = [this, id](double fraction, const std::string& stage) {
      const std::lock_guard lock(mutex_);
      LiveJob& job = live_.at(id);
      if (stopping_ || job.cancel_requested) throw JobCancelled{job.cancel_requested};
      job.progress = fraction;
      job.stage = stage;
    };
    JobOutcome outcome;
    nlohmann::json error;
    bool stopping = false;
    try {
      outcome = work(progress);
    } catch (const JobCancelled& e) {
      stopping = !e.by_request;
      error = e.by_request ? nlohmann::json{{"code", "cancelled"},
                                            {"message", "cancelled (DELETE /api/jobs/" +
                                                            job_id_text(id) + ") while it ran"}}
                           : nlohmann::json{{"code", "interrupted"},
                                            {"message",
                                             "the server stopped before the job finished; "
                                             "start the job again"}};
    } catch (const InvalidInput& e) {
      error = {{"code", "invalid_input"}, {"message", e.what()}};
    } catch (const NotFound& e) {
      error = {{"code", "not_found"}, {"message", e.what()}};
    } catch (const std::exception& e) {
      error = {{"code", "internal"}, {"message", e.what()}};
    }
    db::JobUpdate update;
    {
      const std::lock_guard lock(mutex_);
      const LiveJob& job = live_.at(id);
      update = error.is_null()
                   ? success(outcome.diagnosis_id)
                   : failure(error["code"].get<std::string>(), error["message"].get<std::string>(),
                             job.progress, job.stage);
    }
    record(id, update);  // before the live job goes: find() sees one or the other
    {
      const std::lock_guard lock(mutex_);
      live_.erase(id);
    }
    if (stopping) return;
  }
}

}  // namespace hem::server::http
