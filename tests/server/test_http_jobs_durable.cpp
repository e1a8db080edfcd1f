// Jobs as durable records (issue 29, item 5), on a real server on loopback and a real file:
// DELETE /api/jobs/{id} cancels a queued job at once and a running one at its next progress
// report; a full queue's 503 says when to come back (Retry-After); a `hem serve` killed with
// SIGKILL while a job ran leaves the job failed, "interrupted", for the next server to tell,
// and job ids are never given twice across restarts.

#include <chrono>
#include <string>
#include <thread>

#include "api_error_reply.hpp"
#include "http_test_server.hpp"
#include "serve_process.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::api_error;
using test::json_of;
using test::TestServer;

// A rig sample of sample 1 (the paper's Table 3 protocol), stored by the server; its id.
long long stored_rig_sample(httplib::Client& c) {
  const auto r =
      c.Post("/api/rig", R"({"preset": "sample1", "noise": 0.01, "seed": 5})", "application/json");
  if (!r || r->status != 201) throw std::runtime_error("POST /api/rig failed");
  return json_of(r)["sample"]["id"].get<long long>();
}

json start_diagnosis(httplib::Client& c, long long sample) {
  const auto r =
      c.Post("/api/samples/" + std::to_string(sample) + "/diagnose", "{}", "application/json");
  if (!r || r->status != 202) throw std::runtime_error("POST diagnose: " + (r ? r->body : ""));
  return json_of(r)["job"];
}

// Polls the job until `done` says so (or it has ended); the job as last read.
template <typename Predicate>
json poll_job(httplib::Client& c, const std::string& id, Predicate done) {
  for (int i = 0; i < 3000; ++i) {
    const json job = json_of(c.Get("/api/jobs/" + id));
    if (done(job) || job["status"] == "done" || job["status"] == "failed") return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw std::runtime_error("job " + id + " did not get there in 60 s");
}

bool is_running(const json& job) {
  return job["status"] == "running";
}

long long job_number(const json& job) {
  return std::stoll(job["id"].get<std::string>().substr(1));
}

TEST(HttpJobsDurable, DeleteCancelsQueuedAndRunningJobsAndAFullQueueSaysWhenToRetry) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const long long sample = stored_rig_sample(c);
  const json running = start_diagnosis(c, sample);
  const std::string running_id = running["id"];
  ASSERT_EQ(poll_job(c, running_id, is_running)["status"], "running");
  // Behind it, the queue fills: 8 wait, the 9th is refused with Retry-After.
  std::vector<std::string> queued;
  for (int i = 0; i < 8; ++i)
    queued.push_back(start_diagnosis(c, sample)["id"]);
  const auto full =
      c.Post("/api/samples/" + std::to_string(sample) + "/diagnose", "{}", "application/json");
  EXPECT_EQ(full->status, 503);
  EXPECT_EQ(api_error(full).code, "busy");
  EXPECT_EQ(full->get_header_value("Retry-After"), "10");
  // The sample's jobs a page at a time, each in its live state, none with a result.
  const std::string jobs = "/api/samples/" + std::to_string(sample) + "/jobs";
  const json oldest = json_of(c.Get(jobs + "?limit=2"));
  EXPECT_EQ(oldest["total"], 9);
  EXPECT_EQ(oldest["jobs"][0]["id"], running_id);
  EXPECT_EQ(oldest["jobs"][0]["status"], "running");
  EXPECT_EQ(oldest["jobs"][1]["status"], "queued");
  EXPECT_FALSE(oldest["jobs"][0].contains("result"));
  EXPECT_EQ(json_of(c.Get(jobs + "?sort=-id&limit=1"))["jobs"][0]["id"], queued.back());
  // A queued job is dropped at once and reads failed, cancelled.
  for (const auto& id : queued) {
    const auto r = c.Delete("/api/jobs/" + id);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(json_of(r)["status"], "failed");
    EXPECT_EQ(json_of(r)["error"]["code"], "cancelled");
    EXPECT_EQ(json_of(c.Get("/api/jobs/" + id))["error"]["code"], "cancelled");
  }
  // The running one stops at its next progress report.
  const auto r = c.Delete("/api/jobs/" + running_id);
  ASSERT_EQ(r->status, 202) << r->body;
  EXPECT_EQ(json_of(r)["cancel_requested"], true);
  const json stopped = poll_job(c, running_id, [](const json&) { return false; });
  EXPECT_EQ(stopped["status"], "failed");
  EXPECT_EQ(stopped["error"]["code"], "cancelled") << stopped.dump();
  EXPECT_TRUE(test::contains(stopped["error"]["message"], "while it ran"));
  // Nothing was stored; a finished job cannot be cancelled; unknown ids are 404.
  EXPECT_EQ(
      json_of(c.Get("/api/samples/" + std::to_string(sample) + "/diagnoses"))["diagnoses"].size(),
      0u);
  const auto again = api_error(c.Delete("/api/jobs/" + running_id));
  EXPECT_EQ(again.status, 409);
  EXPECT_EQ(again.code, "job_finished");
  EXPECT_EQ(c.Delete("/api/jobs/j999999")->status, 404);
  EXPECT_EQ(c.Delete("/api/jobs/nonsense")->status, 404);
  // Their records, listed: all nine failed, cancelled.
  const json listed = json_of(c.Get(jobs + "?limit=20"));
  ASSERT_EQ(listed["jobs"].size(), 9u);
  for (const auto& job : listed["jobs"])
    EXPECT_EQ(job["error"]["code"], "cancelled") << job.dump();
}

TEST(HttpJobsDurable, AJobRunningWhenTheServerIsKilledReadsInterruptedAfter) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  std::string job_id;
  long long sample = 0;
  {
    test::ServeProcess serve(database);
    auto c = serve.client();
    sample = stored_rig_sample(c);
    job_id = start_diagnosis(c, sample)["id"];
    ASSERT_EQ(poll_job(c, job_id, is_running)["status"], "running");
    serve.kill_hard();
  }
  TestServer server(test::options_at(database));
  auto c = server.client();
  const json job = json_of(c.Get("/api/jobs/" + job_id));
  EXPECT_EQ(job["status"], "failed") << job.dump();
  EXPECT_EQ(job["error"]["code"], "interrupted");
  EXPECT_EQ(job["sample_id"], sample);
  // The next job gets a new id: a client polling the old one never reads another's result.
  const json next = start_diagnosis(c, sample);
  EXPECT_GT(job_number(next), job_number(job));
  EXPECT_EQ(json_of(c.Get("/api/jobs/" + job_id))["error"]["code"], "interrupted");
  const auto cancel = c.Delete("/api/jobs/" + next["id"].get<std::string>());
  EXPECT_TRUE(cancel->status == 200 || cancel->status == 202) << cancel->body;
}

}  // namespace
}  // namespace hem::server
