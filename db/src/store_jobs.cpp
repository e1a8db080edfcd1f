// The Store's job records (db/migrations/004_jobs.sql).

#include <string>

#include "hem_db/store.hpp"
#include "hem_db/transaction.hpp"
#include "page_of_sample.hpp"
#include "store_detail.hpp"

namespace hem::db {
namespace {

constexpr std::string_view kJobColumns =
    "id, sample_id, kind, status, progress, stage, diagnosis_id, error_code, error_message, "
    "created_at_unix_ms, updated_at_unix_ms";

JobStatus job_status_from_string(std::string_view text) {
  for (const JobStatus status :
       {JobStatus::queued, JobStatus::running, JobStatus::done, JobStatus::failed}) {
    if (to_string(status) == text) return status;
  }
  detail::throw_invalid("job", "unknown status in the database");
}

JobRecord read_job(const Statement& row) {
  JobRecord job;
  int column = 0;
  job.id = row.column_int64(column++);
  job.sample_id = row.column_int64(column++);
  job.kind = row.column_text(column++);
  job.status = job_status_from_string(row.column_text(column++));
  job.progress = row.column_double(column++);
  job.stage = row.column_text(column++);
  job.diagnosis_id = row.column_optional_int64(column++);
  job.error_code = row.column_text(column++);
  job.error_message = row.column_text(column++);
  job.created_at = detail::from_unix_ms(row.column_int64(column++));
  job.updated_at = detail::from_unix_ms(row.column_int64(column++));
  return job;
}

}  // namespace

std::string_view to_string(JobStatus status) {
  switch (status) {
    case JobStatus::queued:
      return "queued";
    case JobStatus::running:
      return "running";
    case JobStatus::done:
      return "done";
    case JobStatus::failed:
      return "failed";
  }
  return "failed";
}

JobRecord Store::add_job(Id sample_id, std::string_view kind) {
  require_sample(sample_id);
  const auto now = detail::to_unix_ms(detail::now());
  auto statement = connection_.prepare(
      "INSERT INTO jobs (sample_id, kind, status, created_at_unix_ms, updated_at_unix_ms) "
      "VALUES (?, ?, 'queued', ?, ?)");
  statement.bind_int64(1, sample_id).bind_text(2, kind).bind_int64(3, now).bind_int64(4, now);
  statement.run();
  return job(connection_.last_insert_rowid());
}

JobRecord Store::job(Id id) {
  auto statement =
      connection_.prepare("SELECT " + std::string(kJobColumns) + " FROM jobs WHERE id = ?");
  statement.bind_int64(1, id);
  if (!statement.step()) detail::throw_not_found("job", id);
  return read_job(statement);
}

Page<JobRecord> Store::jobs_of_sample(Id sample_id, const PageRequest& page) {
  Transaction snapshot(connection_, TransactionMode::deferred);
  require_sample(sample_id);
  return detail::page_of_sample(connection_, "SELECT " + std::string(kJobColumns) + " FROM jobs ",
                                "jobs", sample_id, page, read_job);
}

bool Store::update_job(Id id, const JobUpdate& update) {
  auto statement = connection_.prepare(
      "UPDATE jobs SET status = ?, progress = ?, stage = ?, diagnosis_id = ?, error_code = ?, "
      "error_message = ?, updated_at_unix_ms = ? WHERE id = ?");
  statement.bind_text(1, to_string(update.status))
      .bind_double(2, update.progress)
      .bind_text(3, update.stage)
      .bind_optional_int64(4, update.diagnosis_id)
      .bind_text(5, update.error_code)
      .bind_text(6, update.error_message)
      .bind_int64(7, detail::to_unix_ms(detail::now()))
      .bind_int64(8, id);
  statement.run();
  return connection_.changes() > 0;
}

std::int64_t Store::fail_unfinished_jobs(std::string_view error_code,
                                         std::string_view error_message) {
  auto statement = connection_.prepare(
      "UPDATE jobs SET status = 'failed', error_code = ?, error_message = ?, "
      "updated_at_unix_ms = ? WHERE status IN ('queued', 'running')");
  statement.bind_text(1, error_code)
      .bind_text(2, error_message)
      .bind_int64(3, detail::to_unix_ms(detail::now()));
  statement.run();
  return connection_.changes();
}

void Store::prune_finished_jobs(std::int64_t kept) {
  auto statement = connection_.prepare(
      "DELETE FROM jobs WHERE status IN ('done', 'failed') AND id NOT IN "
      "(SELECT id FROM jobs WHERE status IN ('done', 'failed') ORDER BY id DESC LIMIT ?)");
  statement.bind_int64(1, kept);
  statement.run();
}

}  // namespace hem::db
