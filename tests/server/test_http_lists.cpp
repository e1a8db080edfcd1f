// The stored lists over REST a page at a time, and `hem samples` on the same file: links that
// walk the whole list, filters and sorts, and the caller's mistakes in the query refused with
// what and where, not ignored.

#include <httplib.h>

#include "http_test_server.hpp"

namespace hem::server {
namespace {

using test::json_of;
using test::TestServer;

long long create(httplib::Client& c, const std::string& name, const std::string& kind) {
  const auto r = c.Post("/api/samples", nlohmann::json{{"name", name}, {"kind", kind}}.dump(),
                        "application/json");
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no response");
  return json_of(r)["id"].get<long long>();
}

void upload_frf(httplib::Client& c, long long sample, int index) {
  const std::string csv =
      "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n"
      "0.1,20," +
      std::to_string(1000 + index) + ",200\n";
  const auto r = c.Post("/api/samples/" + std::to_string(sample) + "/runs?file_name=run" +
                            std::to_string(index) + ".csv",
                        csv, "text/csv");
  EXPECT_TRUE(r && r->status == 201) << (r ? r->body : "no response");
}

std::vector<long long> ids_of(const nlohmann::json& page, const std::string& key) {
  std::vector<long long> ids;
  for (const auto& row : page[key])
    ids.push_back(row["id"].get<long long>());
  return ids;
}

// Follows `next` from `first` to the end: the ids in order, and every page's total.
std::vector<long long> walk(httplib::Client& c, std::string link, const std::string& key,
                            long long expected_total) {
  std::vector<long long> ids;
  for (int pages = 0; pages < 50 && !link.empty(); ++pages) {
    const auto page = json_of(c.Get(link));
    EXPECT_EQ(page["total"].get<long long>(), expected_total) << link;
    const auto page_ids = ids_of(page, key);
    ids.insert(ids.end(), page_ids.begin(), page_ids.end());
    link = page["next"].is_null() ? "" : page["next"].get<std::string>();
  }
  return ids;
}

void expect_400(httplib::Client& c, const std::string& path, const std::string& needle) {
  const auto r = c.Get(path);
  ASSERT_TRUE(r) << path;
  EXPECT_EQ(r->status, 400) << path << " " << r->body;
  EXPECT_NE(json_of(r)["error"]["message"].get<std::string>().find(needle), std::string::npos)
      << path << " " << r->body;
}

}  // namespace

TEST(HttpLists, SamplesPageFilterAndSort) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  std::vector<long long> all, rubber;
  for (int i = 0; i < 7; ++i) {
    const std::string kind = i % 3 == 0 ? "rubber" : "inertia_track";
    const long long id = create(c, "Mount " + std::string(1, static_cast<char>('G' - i)), kind);
    all.push_back(id);
    if (kind == "rubber") rubber.push_back(id);
  }
  const auto first = json_of(c.Get("/api/samples?limit=3"));
  EXPECT_EQ(first["limit"], 3);
  EXPECT_EQ(first["samples"].size(), 3u);
  EXPECT_EQ(first["samples"][0]["run_count"], 0);
  EXPECT_EQ(walk(c, "/api/samples?limit=3", "samples", 7), all);
  EXPECT_EQ(ids_of(json_of(c.Get("/api/samples?limit=3&offset=6")), "samples"),
            std::vector<long long>{all[6]});
  EXPECT_TRUE(json_of(c.Get("/api/samples?limit=3&offset=6"))["next"].is_null());

  // By name, descending: "Mount G" ... "Mount A" is id order; ascending reverses it.
  std::vector<long long> by_name(all.rbegin(), all.rend());
  EXPECT_EQ(walk(c, "/api/samples?limit=2&sort=name", "samples", 7), by_name);
  EXPECT_EQ(walk(c, "/api/samples?limit=2&sort=-name&kind=rubber", "samples", 3), rubber);
  EXPECT_EQ(walk(c, "/api/samples?name_contains=UNT%20c", "samples", 1),
            std::vector<long long>{all[4]});
  EXPECT_EQ(
      json_of(c.Get("/api/samples?changed_from=2000-01-01&changed_before=2000-01-02"))["total"], 0);
}

TEST(HttpLists, QueryMistakesAreRefusedNamingTheParameter) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  create(c, "a", "rubber");
  expect_400(c, "/api/samples?limti=3", "unknown query parameter 'limti'");
  expect_400(c, "/api/samples?limit=3&limit=4", "limit is given more than once");
  expect_400(c, "/api/samples?limit=0", "limit must be a whole number from 1 to 1000");
  expect_400(c, "/api/samples?limit=1001", "from 1 to 1000");
  expect_400(c, "/api/samples?offset=-1", "offset");
  expect_400(c, "/api/samples?offset=1&cursor=id~~1", "exclude each other");
  expect_400(c, "/api/samples?sort=colour", "sort must be id, name, created or changed");
  expect_400(c, "/api/samples?sort=name&cursor=id~~1", "belongs to another sort");
  expect_400(c, "/api/samples?cursor=garbage", "is not a cursor");
  expect_400(c, "/api/samples?kind=piano", "piano");
  expect_400(c, "/api/samples?created_from=2026-02-30", "ISO 8601");
  expect_400(c, "/api/samples/1/runs?sort=name", "sort must be id");
  // Every route refuses what it does not take, not only the lists.
  expect_400(c, "/api/health?verbose=1", "unknown query parameter 'verbose' for GET /api/health");
  expect_400(c, "/api/samples/1?signals=1", "unknown query parameter 'signals'");
}

TEST(HttpLists, ASamplesRunsAndTheirFirstPage) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const long long sample = create(c, "tracked", "inertia_track");
  for (int i = 0; i < 5; ++i)
    upload_frf(c, sample, i);
  const std::string runs = "/api/samples/" + std::to_string(sample) + "/runs";
  const auto forward = walk(c, runs + "?limit=2", "runs", 5);
  ASSERT_EQ(forward.size(), 5u);
  EXPECT_TRUE(std::is_sorted(forward.begin(), forward.end()));
  const auto backward = walk(c, runs + "?limit=2&sort=-id", "runs", 5);
  EXPECT_EQ(backward, std::vector<long long>(forward.rbegin(), forward.rend()));
  const auto one = json_of(c.Get("/api/samples/" + std::to_string(sample)));
  EXPECT_EQ(one["runs"].size(), 5u);
  EXPECT_EQ(one["runs_total"], 5);
  EXPECT_TRUE(one["runs_next"].is_null());
  const auto listed = json_of(c.Get("/api/samples"))["samples"][0];
  EXPECT_EQ(listed["run_count"], 5);
  EXPECT_EQ(listed["last_change_at"], one["runs"][4]["created_at"]);
}

// The command line and REST are two faces of one service: the same query, the same JSON.
TEST(HttpLists, HemSamplesAnswersAsTheApi) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  {
    TestServer server(test::options_at(database));
    auto c = server.client();
    for (int i = 0; i < 5; ++i)
      create(c, "lab sample " + std::to_string(i), i % 2 ? "orifice" : "rubber");
    const std::string query = "limit=2&sort=-created&name_contains=sample";
    const auto rest = json_of(c.Get("/api/samples?" + query));
    const auto cli = test::run_hem("samples --db " + database.string() +
                                   " --json --limit 2 --sort=-created --name-contains sample");
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    EXPECT_EQ(nlohmann::json::parse(cli.out), rest);
    const auto next = test::run_hem("samples --db " + database.string() +
                                    " --json --limit 2 --sort=-created --name-contains sample "
                                    "--cursor " +
                                    rest["next_cursor"].get<std::string>());
    EXPECT_EQ(nlohmann::json::parse(next.out), json_of(c.Get(rest["next"].get<std::string>())));
  }
  const auto table = test::run_hem("samples --db " + database.string() + " --kind orifice");
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("lab sample 3"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("1-2 of 2 samples"), std::string::npos) << table.out;
  const auto missing = test::run_hem("samples --db " + (test::test_dir() / "none.sqlite").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no hem database at"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(test::test_dir() / "none.sqlite"));
  const auto bad = test::run_hem("samples --db " + database.string() + " --limit 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("limit must be a whole number"), std::string::npos) << bad.err;
}

}  // namespace hem::server
