// Every query the API makes reads through an index: a real server on a real file, every read
// route of the OpenAPI document called on stored data (a sample with runs, an identification,
// a model, a job), the sample list with each sort and filter, and every statement the store
// ran on the way recorded and asked for its plan (tests/support/query_plans.hpp: what may read a
// table whole, and why).

#include <httplib.h>

#include "http_test_server.hpp"
#include "query_plans.hpp"

namespace hem::server {
namespace {

using test::json_of;

// `path` with each {name} replaced by `values[name]`.
std::string with_values(std::string path, const std::map<std::string, std::string>& values) {
  for (const auto& [name, value] : values) {
    const std::string placeholder = "{" + name + "}";
    for (auto at = path.find(placeholder); at != std::string::npos; at = path.find(placeholder))
      path.replace(at, placeholder.size(), value);
  }
  return path;
}

}  // namespace

TEST(QueryPlans, EveryRouteReadsThroughAnIndex) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  test::StatementRecorder recorder;
  test::TestServer server(test::options_at(database));
  auto c = server.client();
  recorder.start();

  // Stored data for the routes to read: a sample with a rig run, identified, its model adopted.
  const auto rig = json_of(c.Post(
      "/api/rig", R"({"preset": "sample1", "protocol": "case1", "seed": 2})", "application/json"));
  ASSERT_TRUE(rig.contains("sample")) << rig.dump();
  const std::string id = std::to_string(rig["sample"]["id"].get<long long>());
  const std::string run = std::to_string(rig["run"]["id"].get<long long>());
  const auto identified = c.Post("/api/samples/" + id + "/identify", "{}", "application/json");
  ASSERT_TRUE(identified && identified->status == 201) << (identified ? identified->body : "");
  const auto params = json_of(identified)["global_fit"]["params"];
  c.Post("/api/samples/" + id + "/models",
         nlohmann::json{{"params", params}, {"label", "adopted"}}.dump(), "application/json");

  // A diagnosis job, cancelled: its record written, changed, pruned, listed.
  const auto job = c.Post("/api/samples/" + id + "/diagnose", "{}", "application/json");
  ASSERT_TRUE(job && job->status == 202) << (job ? job->body : "");
  const std::string job_id = json_of(job)["job"]["id"];
  c.Delete("/api/jobs/" + job_id);
  for (int i = 0; i < 3000 && json_of(c.Get("/api/jobs/" + job_id))["status"] != "failed"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));

  const std::map<std::string, std::string> values{{"id", id}, {"property", "K"}, {"page", "api"}};
  const auto document = json_of(c.Get("/api/openapi.json"));
  int reads = 0;
  for (const auto& [path, item] : document["paths"].items()) {
    if (!item.contains("get") || path.find("/jobs/") != std::string::npos) continue;
    std::string url = with_values(path, values);
    if (path == "/api/runs/{id}") url = "/api/runs/" + run + "?signals=1";
    if (path == "/api/effects/{id}") url = "/api/effects/decoupler";
    const auto answer = c.Get(url);
    ASSERT_TRUE(answer) << url;
    EXPECT_LT(answer->status, 500) << url << ": " << answer->body;
    ++reads;
  }
  EXPECT_GE(reads, 20);
  for (const char* query :
       {"sort=name", "sort=-changed&limit=2", "sort=-created&kind=inertia_track",
        "name_contains=sample", "name_contains=s", "min_runs=1", "created_from=2020-01-01",
        "changed_before=2100-01-01&sort=name", "kind=rubber&min_runs=1&sort=-changed"}) {
    const auto page = json_of(c.Get(std::string("/api/samples?") + query));
    EXPECT_TRUE(page.contains("samples")) << query << ": " << page.dump();
    if (!page["next"].is_null()) c.Get(page["next"].get<std::string>());
  }
  for (const char* list : {"runs", "identifications", "models", "diagnoses", "jobs"})
    c.Get("/api/samples/" + id + "/" + list + "?sort=-id&limit=1");
  recorder.stop();

  db::Connection connection(database);
  const auto check = test::check_query_plans(connection, recorder.statements());
  EXPECT_GT(check.checked, 20);
  for (const auto& scan : check.scans)
    ADD_FAILURE() << "a full scan: " << scan;
}

}  // namespace hem::server
