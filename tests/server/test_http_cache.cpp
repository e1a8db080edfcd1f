// The FRF points and plots of a sample are served from a cache until the database changes: an
// upload, a PATCH (name, geometry), a model, a DELETE, and a write by another connection to the
// same file (another process) must each be seen by the very next read.

#include <httplib.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "hem/io/frf_csv.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem_db/sha256.hpp"
#include "hem_db/store.hpp"
#include "hem_server/params_json.hpp"
#include "http_test_server.hpp"

namespace hem::server {
namespace {

using test::json_of;
using test::TestServer;

constexpr double kFrequenciesHz[] = {10, 12, 14, 16, 18, 20, 22};

// k and k' of the uploaded points, N/mm: distinct for every amplitude, frequency and run.
double k_of(double amplitude_mm, double frequency_hz, double offset) {
  return 200 + 10 * amplitude_mm + frequency_hz + offset;
}
double k2_of(double amplitude_mm, double frequency_hz) {
  return 20 + amplitude_mm + 0.5 * frequency_hz;
}

std::string frf_csv(const std::vector<double>& amplitudes_mm, double offset) {
  std::string csv = "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n";
  for (const double a : amplitudes_mm) {
    for (const double f : kFrequenciesHz) {
      csv += format_number(a) + "," + format_number(f) + "," + format_number(k_of(a, f, offset)) +
             "," + format_number(k2_of(a, f)) + "\n";
    }
  }
  return csv;
}

// The points of GET frf from `first` on equal the upload of `amplitudes_mm` with `offset`.
void expect_points(const nlohmann::json& points, std::size_t first,
                   const std::vector<double>& amplitudes_mm, double offset) {
  std::size_t i = first;
  for (const double a : amplitudes_mm) {
    for (const double f : kFrequenciesHz) {
      ASSERT_LT(i, points.size());
      const auto& p = points[i++];
      EXPECT_NEAR(p["amplitude_mm"].get<double>(), a, 1e-12);
      EXPECT_NEAR(p["frequency_hz"].get<double>(), f, 1e-12);
      EXPECT_TRUE(test::near_rel(p["k_n_per_mm"].get<double>(), k_of(a, f, offset), 1e-12));
      EXPECT_TRUE(test::near_rel(p["k2_n_per_mm"].get<double>(), k2_of(a, f), 1e-12));
    }
  }
}

std::size_t count_of(const nlohmann::json& plot, const std::string& kind) {
  std::size_t n = 0;
  for (const auto& s : plot["series"])
    n += s["kind"] == kind ? 1 : 0;
  return n;
}

TEST(HttpCache, EveryWriteRetiresTheCachedFrfAndPlots) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  ServerOptions o;
  o.database = database;
  o.seed_demo_data = false;
  TestServer server(o);
  auto c = server.client();
  const auto created =
      c.Post("/api/samples", R"({"name": "before", "Ai_m2": 5.69e-5})", "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  const long long id = json_of(created)["id"].get<long long>();
  const std::string sample = "/api/samples/" + std::to_string(id);
  const auto upload = [&](const std::vector<double>& amplitudes_mm, double offset) {
    const auto r = c.Post(sample + "/runs", frf_csv(amplitudes_mm, offset), "text/csv");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
  };

  // First upload: two amplitudes, read twice (the second read is the cached answer).
  upload({0.4, 1.0}, 0);
  const auto frf = c.Get(sample + "/frf");
  ASSERT_EQ(frf->status, 200);
  EXPECT_EQ(frf->get_header_value("Content-Type"), "application/json");
  ASSERT_EQ(json_of(frf)["points"].size(), 14u);
  expect_points(json_of(frf)["points"], 0, {0.4, 1.0}, 0);
  EXPECT_EQ(c.Get(sample + "/frf")->body, frf->body);
  const auto svg = c.Get(sample + "/plots/k.svg");
  ASSERT_EQ(svg->status, 200);
  EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_TRUE(test::contains(svg->body, "<title>before</title>"));
  EXPECT_EQ(c.Get(sample + "/plots/k.svg")->body, svg->body);
  EXPECT_EQ(count_of(json_of(c.Get(sample + "/plots/k.json")), "measured"), 2u);

  // An upload: the next read has its points.
  upload({0.7}, 5);
  const auto after_upload = json_of(c.Get(sample + "/frf"))["points"];
  ASSERT_EQ(after_upload.size(), 21u);
  expect_points(after_upload, 0, {0.4, 1.0}, 0);
  expect_points(after_upload, 14, {0.7}, 5);
  EXPECT_EQ(count_of(json_of(c.Get(sample + "/plots/k.json")), "measured"), 3u);

  // A PATCH of the name: the plots' title follows.
  ASSERT_EQ(c.Patch(sample, R"({"name": "after"})", "application/json")->status, 200);
  const auto renamed = c.Get(sample + "/plots/k.svg")->body;
  EXPECT_TRUE(test::contains(renamed, "<title>after</title>"));
  EXPECT_FALSE(test::contains(renamed, "<title>before</title>"));

  // A PATCH completing the geometry: the plots overlay the model, with its values.
  nlohmann::json geometry = params_to_json(preset("sample1").params);
  geometry.erase("format");
  const auto patched = c.Patch(sample, geometry.dump(), "application/json");
  ASSERT_EQ(patched->status, 200) << patched->body;
  const auto with_model = json_of(c.Get(sample + "/plots/k.json"));
  ASSERT_EQ(count_of(with_model, "model"), 3u);
  const EquivalentLinearModel model(preset("sample1").params);
  for (const auto& s : with_model["series"]) {
    if (s["kind"] != "model") continue;
    const double a_m = std::stod(s["label"].get<std::string>().substr(6)) * 1e-3;  // "model X mm"
    for (const auto& point : s["points"]) {
      const double f = point[0].get<double>();
      EXPECT_TRUE(
          test::near_rel(point[1].get<double>(), model.stiffness(f, a_m).real() * 1e-3, 1e-9))
          << s["label"] << " at " << f << " Hz";
    }
  }

  // Another connection to the file (as another process would) adds a run behind the server,
  // after both answers were cached at the server's latest generation.
  ASSERT_EQ(json_of(c.Get(sample + "/frf"))["points"].size(), 21u);
  ASSERT_EQ(count_of(json_of(c.Get(sample + "/plots/k.json")), "measured"), 3u);
  {
    db::Store other(database);
    db::NewRun run;
    run.format = "hem-frf v1";
    run.file_sha256_hex = db::sha256_hex("behind the server's back");
    db::NewDwell dwell;
    dwell.point.amplitude_m = 0.05e-3;
    dwell.point.frequency_hz = 30;
    dwell.point.stiffness_n_per_m = {321.5e3, 12.25e3};
    run.dwells.push_back(dwell);
    other.add_run(id, run);
  }
  const auto after_other = json_of(c.Get(sample + "/frf"))["points"];
  ASSERT_EQ(after_other.size(), 22u);
  EXPECT_NEAR(after_other[21]["amplitude_mm"].get<double>(), 0.05, 1e-12);
  EXPECT_TRUE(test::near_rel(after_other[21]["k_n_per_mm"].get<double>(), 321.5, 1e-12));
  EXPECT_TRUE(test::near_rel(after_other[21]["k2_n_per_mm"].get<double>(), 12.25, 1e-12));
  EXPECT_EQ(count_of(json_of(c.Get(sample + "/plots/k.json")), "measured"), 4u);

  // A DELETE: nothing is served from the cache any more.
  ASSERT_EQ(c.Delete(sample)->status, 204);
  const auto gone = c.Get(sample + "/frf");
  EXPECT_EQ(gone->status, 404);
  EXPECT_EQ(json_of(gone)["error"]["code"], "not_found");
  EXPECT_EQ(c.Get(sample + "/plots/k.svg")->status, 404);
  EXPECT_EQ(c.Get(sample + "/plots/k.json")->status, 404);
}

// A sample created under an id that a deleted one had does not get the old one's answers.
TEST(HttpCache, AReusedIdIsANewSample) {
  ServerOptions o;
  o.database = test::scratch_dir() / "hem.sqlite";
  o.seed_demo_data = false;
  TestServer server(o);
  auto c = server.client();
  const auto create = [&] {
    const auto r = c.Post("/api/samples", R"({"name": "s"})", "application/json");
    return json_of(r)["id"].get<long long>();
  };
  const long long first = create();
  const std::string sample = "/api/samples/" + std::to_string(first);
  ASSERT_EQ(c.Post(sample + "/runs", frf_csv({0.4}, 0), "text/csv")->status, 201);
  ASSERT_EQ(json_of(c.Get(sample + "/frf"))["points"].size(), 7u);
  ASSERT_EQ(c.Delete(sample)->status, 204);
  const long long second = create();
  ASSERT_EQ(second, first);  // SQLite reuses the largest rowid once it is gone
  ASSERT_EQ(c.Post(sample + "/runs", frf_csv({1.0, 0.7}, 3), "text/csv")->status, 201);
  const auto points = json_of(c.Get(sample + "/frf"))["points"];
  ASSERT_EQ(points.size(), 14u);
  expect_points(points, 0, {1.0, 0.7}, 3);
}

// Readers on other connections while a client uploads: no reader ever gets an answer older than
// one it already had, and the uploader reads each upload back at once.
TEST(HttpCache, ConcurrentReadersNeverSeeAnOlderAnswer) {
  ServerOptions o;
  o.database = test::scratch_dir() / "hem.sqlite";
  o.seed_demo_data = false;
  TestServer server(o);
  auto c = server.client();
  const auto r = c.Post("/api/samples", R"({"name": "s"})", "application/json");
  const std::string sample = "/api/samples/" + std::to_string(json_of(r)["id"].get<long long>());
  constexpr int kUploads = 20, kReaders = 4;
  std::atomic<bool> done{false};
  std::atomic<int> reads{0}, older{0}, torn{0};
  std::vector<std::thread> readers;
  struct JoinReaders {  // also when an assertion below returns early
    std::atomic<bool>& done;
    std::vector<std::thread>& threads;
    void operator()() {
      done = true;
      for (auto& t : threads)
        if (t.joinable()) t.join();
    }
    ~JoinReaders() { (*this)(); }
  } join_readers{done, readers};
  for (int t = 0; t < kReaders; ++t) {
    readers.emplace_back([&] {
      auto reader = server.client();
      std::size_t seen = 0;
      while (!done) {
        const auto answer = reader.Get(sample + "/frf");
        if (!answer || answer->status != 200) continue;
        const std::size_t n = json_of(answer)["points"].size();
        if (n < seen) ++older;
        if (n % 7 != 0) ++torn;  // whole runs of 7 points only
        seen = n;
        ++reads;
      }
    });
  }
  for (int i = 0; i < kUploads; ++i) {
    ASSERT_EQ(c.Post(sample + "/runs", frf_csv({0.4}, i), "text/csv")->status, 201);
    const auto points = json_of(c.Get(sample + "/frf"))["points"];
    ASSERT_EQ(points.size(), 7u * (i + 1));
    expect_points(points, 7u * i, {0.4}, i);
  }
  join_readers();
  EXPECT_EQ(older.load(), 0);
  EXPECT_EQ(torn.load(), 0);
  EXPECT_GT(reads.load(), kUploads);
}

}  // namespace
}  // namespace hem::server

namespace hem::server {
namespace {

// Curves of k that all cross at 15 Hz, so that every pair of amplitudes adds a crossing.
std::string crossing_csv(const std::vector<double>& amplitudes_mm) {
  std::string csv = "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n";
  for (const double a : amplitudes_mm) {
    for (const double f : kFrequenciesHz) {
      csv += format_number(a) + "," + format_number(f) + "," +
             format_number(300 + 4 * a * (f - 15)) + "," + format_number(k2_of(a, f)) + "\n";
    }
  }
  return csv;
}

// The fixed points of a large sample cost up to 0.7 s: cached, and retired by a write like the
// FRF points (the answer after a write is what a server with an empty cache computes).
TEST(HttpCache, FixedPointsAreCachedUntilAWrite) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  TestServer server(test::options_at(database));
  auto c = server.client();
  const auto created = c.Post("/api/samples", R"({"name": "s"})", "application/json");
  const std::string sample = "/api/samples/" + std::to_string(json_of(created)["id"].get<int>());
  ASSERT_EQ(c.Post(sample + "/runs", crossing_csv({0.4, 1.0}), "text/csv")->status, 201);
  const auto first = c.Get(sample + "/fixed-points");
  ASSERT_EQ(first->status, 200);
  EXPECT_EQ(c.Get(sample + "/fixed-points")->body, first->body);
  ASSERT_EQ(c.Post(sample + "/runs", crossing_csv({0.7}), "text/csv")->status, 201);
  const auto after = c.Get(sample + "/fixed-points");
  ASSERT_EQ(after->status, 200);
  EXPECT_NE(after->body, first->body);
  TestServer fresh(test::options_at(database));
  EXPECT_EQ(fresh.client().Get(sample + "/fixed-points")->body, after->body);
}

}  // namespace
}  // namespace hem::server
