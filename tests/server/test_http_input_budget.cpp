// Work linear in every input (issue 29, item 3), on a real server on loopback and a real file:
// a JSON body is counted before it is built and refused over its budget of values; a list of
// ids names each id once; fixed points and plots take at most 64 distinct amplitudes. The
// tests count, they do not time: the old parser's quadratic path would show as a test that
// does not end (200,000 empty objects: about 10 minutes), not as a failed comparison.

#include <string>

#include "api_error_reply.hpp"
#include "hem_server/json_text.hpp"
#include "http_test_server.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::api_error;
using test::TestServer;

std::string empty_objects(std::size_t count) {
  std::string text = "[";
  for (std::size_t i = 0; i < count; ++i)
    text.append(i == 0 ? "{}" : ",{}");
  return text + "]";
}

TEST(JsonBudget, ADocumentIsCountedBeforeItIsBuilt) {
  // 200,000 empty objects (200,001 values) are within the budget, and parse on the linear path.
  EXPECT_EQ(parse_json(empty_objects(200'000), "body").size(), 200'000u);
  // The budget exactly, and one value over it.
  const std::string at_budget = json(std::vector<int>(kMaxJsonValues - 1, 0)).dump();
  EXPECT_EQ(parse_json(at_budget, "body").size(), kMaxJsonValues - 1);
  const std::string over = json(std::vector<int>(kMaxJsonValues, 0)).dump();
  EXPECT_THROW(parse_json(over, "body"), JsonTooLarge);
  try {
    parse_json(empty_objects(300'000), "params");
    ADD_FAILURE() << "300,000 objects were parsed";
  } catch (const JsonTooLarge& e) {
    EXPECT_EQ(std::string(e.what()),
              "params holds more than 250000 values (numbers, strings, lists, objects...), the "
              "most hem reads");
  }
}

TEST(JsonBudget, AnOversizedBodyIs413AndStoresNothing) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const std::string body =
      R"({"name": "s", "notes": "", "effects": )" + empty_objects(300'000) + "}";
  ASSERT_LT(body.size(), 1u << 20);  // 879 KiB: far below the body limit
  for (const char* path : {"/api/samples", "/api/simulate", "/api/rig"}) {
    const auto e = api_error(c.Post(path, body, "application/json"));
    EXPECT_EQ(e.status, 413) << path;
    EXPECT_EQ(e.code, "too_many_values") << path;
    EXPECT_TRUE(test::contains(e.message, "more than 250000 values")) << e.message;
  }
  EXPECT_EQ(test::json_of(c.Get("/api/samples"))["samples"].size(), 0u);
}

TEST(JsonBudget, IdListsNameEachIdOnce) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const auto created = c.Post("/api/samples", R"({"name": "s"})", "application/json");
  ASSERT_EQ(created->status, 201);
  const std::string base =
      "/api/samples/" + std::to_string(test::json_of(created)["id"].get<int>());
  const struct {
    const char* path;
    const char* body;
    const char* message;
  } cases[] = {
      {"/diagnose", R"({"rubber_sample_ids": [3, 4, 3]})",
       "request body: rubber_sample_ids names 3 twice; give each once"},
      {"/diagnose", R"({"candidates": ["drive_point_mass", "drive_point_mass"]})",
       "request body: candidates names 'drive_point_mass' twice; give each once"},
      {"/diagnose", R"({"rubber_sample_ids": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]})",
       "request body: rubber_sample_ids holds 11 items, at most 10"},
      {"/identify", R"({"track_sample_ids": [7, 7]})",
       "request body: track_sample_ids names 7 twice; give each once"},
      {"/identify", R"({"track_sample_id": 7, "track_sample_ids": [8, 7]})",
       "request body: track_sample_ids names 7, the track_sample_id, again; give each once"},
  };
  for (const auto& each : cases) {
    const auto e = api_error(c.Post(base + each.path, each.body, "application/json"));
    EXPECT_EQ(e.status, 400) << each.body;
    EXPECT_EQ(e.message, each.message);
  }
  // 1000 repeats of one id are refused by their count, before any sample is read.
  std::string thousand = R"({"track_sample_ids": [)";
  for (int i = 0; i < 1000; ++i)
    thousand.append(i == 0 ? "1" : ",1");
  const auto e = api_error(c.Post(base + "/identify", thousand + "]}", "application/json"));
  EXPECT_EQ(e.status, 400);
  EXPECT_EQ(e.message, "request body: track_sample_ids holds 1000 items, at most 10");
}

// A hem-frf file of `amplitudes` amplitudes, each at the same three frequencies.
std::string frf_of_amplitudes(int amplitudes) {
  std::string csv = "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n";
  for (int a = 1; a <= amplitudes; ++a) {
    for (const int f : {10, 20, 30}) {
      csv.append(std::to_string(0.01 * a)).append(",").append(std::to_string(f)).append(",");
      csv.append(std::to_string(200 + a + f)).append(",").append(std::to_string(30 + f - a));
      csv.append("\n");
    }
  }
  return csv;
}

TEST(FixedPointBudget, MoreThan64AmplitudesAre422NamingTheLimit) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  for (const int amplitudes : {64, 65}) {
    const auto created = c.Post("/api/samples", R"({"name": "many"})", "application/json");
    const std::string base =
        "/api/samples/" + std::to_string(test::json_of(created)["id"].get<int>());
    const auto run =
        c.Post(base + "/runs?file_name=many.csv", frf_of_amplitudes(amplitudes), "text/csv");
    ASSERT_EQ(run->status, 201) << run->body;
    for (const char* path : {"/fixed-points", "/plots/K.svg", "/plots/k.json"}) {
      const auto r = c.Get(base + path);
      if (amplitudes == 64) {
        EXPECT_EQ(r->status, 200) << path << ": " << r->body.substr(0, 200);
        continue;
      }
      const auto e = api_error(r);
      EXPECT_EQ(e.status, 422) << path;
      EXPECT_EQ(e.code, "too_costly") << path;
      EXPECT_TRUE(test::contains(e.message, "65 distinct amplitudes, more than the 64"))
          << e.message;
    }
  }
}

}  // namespace
}  // namespace hem::server
