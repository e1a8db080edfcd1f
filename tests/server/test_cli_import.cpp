// `hem import` and `hem profiles`, and their parity with the REST API: the same files read with
// the same profile store the same points (bit for bit) and preview the same JSON both ways
// (services/import_service.hpp is the one code path).

#include <httplib.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem_db/store.hpp"
#include "hem_server/rig_profile_json.hpp"
#include "http_test_server.hpp"

namespace hem {
namespace {

using nlohmann::json;
using test::expect_usage_error;
using test::json_of;
using test::run_hem;

std::string rig_export_path(const std::string& name) {
  return (test::data_dir() / "rig-exports" / name).string();
}

// The points of a sample as the Store reads them from its file.
std::vector<FrfPoint> stored_points(const std::filesystem::path& database, db::Id sample) {
  db::Store store(database);
  return store.frf_points_of_sample(sample);
}

bool same_points(const std::vector<FrfPoint>& a, const std::vector<FrfPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x[] = {a[i].amplitude_m, a[i].frequency_hz, a[i].stiffness_n_per_m.real(),
                        a[i].stiffness_n_per_m.imag()};
    const double y[] = {b[i].amplitude_m, b[i].frequency_hz, b[i].stiffness_n_per_m.real(),
                        b[i].stiffness_n_per_m.imag()};
    if (std::memcmp(x, y, sizeof x) != 0 || a[i].flags != b[i].flags) return false;
  }
  return true;
}

TEST(CliRestImportParity, ImportWithAProfileStoresAndPreviewsTheSameBothWays) {
  const auto dir = test::scratch_dir();
  const std::string d1 = rig_export_path("mts-testsuite-dwell-1.csv");
  const std::string d2 = rig_export_path("mts-testsuite-dwell-2.csv");
  // The command line, into a database of its own.
  const auto cli_db = dir / "cli.sqlite";
  db::Id cli_sample = 0;
  {
    db::Store store(cli_db);
    db::NewSample sample;
    sample.name = "HEM-A12";
    cli_sample = store.create_sample(sample).id;
  }
  const auto stored =
      run_hem("import --profile mts-testsuite-timeseries " + d1 + " " + d2 + " --db " +
              cli_db.string() + " --sample " + std::to_string(cli_sample) + " --json");
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  const json cli_run = json::parse(stored.out);
  // The REST API, into the server's.
  test::TestServer server(test::options_at(dir / "rest.sqlite"));
  auto c = server.client();
  const auto created = c.Post("/api/samples", R"({"name": "HEM-A12"})", "application/json");
  const long long rest_sample = json_of(created)["id"].get<long long>();
  const json body = {{"files",
                      {{{"name", "mts-testsuite-dwell-1.csv"}, {"text", test::read_file(d1)}},
                       {{"name", "mts-testsuite-dwell-2.csv"}, {"text", test::read_file(d2)}}}}};
  const auto uploaded = c.Post(
      "/api/samples/" + std::to_string(rest_sample) + "/runs?profile=mts-testsuite-timeseries",
      body.dump(), "application/json");
  ASSERT_EQ(uploaded->status, 201) << uploaded->body;
  const json rest_run = json_of(uploaded);
  for (const char* key : {"dwell_count", "format", "file_name", "file_sha256", "file_size_bytes",
                          "metadata", "protocol"}) {
    EXPECT_EQ(cli_run[key], rest_run[key]) << key;
  }
  const auto cli_points = stored_points(cli_db, cli_sample);
  ASSERT_EQ(cli_points.size(), 2u);
  EXPECT_TRUE(same_points(cli_points, stored_points(dir / "rest.sqlite", rest_sample)));

  // The preview of a detected profile: the same JSON.
  const std::string lms = rig_export_path("lms-testlab-frf.csv");
  const auto cli_preview = run_hem("import " + lms + " --preview --json");
  ASSERT_EQ(cli_preview.exit_code, 0) << cli_preview.err;
  const auto rest_preview =
      c.Post("/api/import/preview?file_name=lms-testlab-frf.csv", test::read_file(lms), "text/csv");
  ASSERT_EQ(rest_preview->status, 200);
  EXPECT_EQ(json::parse(cli_preview.out), json_of(rest_preview));
}

TEST(CliImport, PreviewWriteHemFormatAndErrors) {
  const std::string lms = rig_export_path("lms-testlab-frf.csv");
  const auto preview = run_hem("import " + lms + " --preview");
  ASSERT_EQ(preview.exit_code, 0) << preview.err;
  EXPECT_TRUE(test::contains(preview.out, "profile: lms-testlab-frf (detected)"));
  EXPECT_TRUE(test::contains(preview.out, "loss       column 4 (Loss angle [deg])          deg"));
  EXPECT_TRUE(test::contains(preview.out, "1 file, 20 rows, 20 points, 0 flagged"));
  // --out: hem-frf v1 that hem reads back to the same points.
  const auto out = run_hem("import " + lms + " --profile lms-testlab-frf --out -");
  ASSERT_EQ(out.exit_code, 0) << out.err;
  std::istringstream written(out.out);
  const FrfCsv frf = read_frf_csv(written);
  ASSERT_EQ(frf.points.size(), 20u);
  EXPECT_EQ(find_metadata(frf.header.metadata, "sample"), "HEM-A12");
  EXPECT_TRUE(test::near_rel(std::abs(frf.points[3].stiffness_n_per_m), 778035, 1e-14));
  // A time series as hem-timeseries v1, signals in SI written in mm.
  const auto series =
      run_hem("import " + rig_export_path("instron-wavematrix-test.csv") + " --out -");
  ASSERT_EQ(series.exit_code, 0) << series.err;
  std::istringstream timeseries_text(series.out);
  const TimeseriesCsv timeseries = read_timeseries_csv(timeseries_text);
  ASSERT_EQ(timeseries.dwells.size(), 3u);
  EXPECT_EQ(timeseries.dwells[0].force_n[1], 43.4926);
  EXPECT_EQ(timeseries.dwells[2].amplitude_m, 5e-4);

  // Errors name the file, line and column, and nothing is written.
  const auto dir = test::scratch_dir();
  std::string bad = test::read_file(lms);
  bad.replace(bad.find("15;0,1"), 6, "15;0;1");
  test::write_file(dir / "bad.csv", bad);
  expect_usage_error("import " + (dir / "bad.csv").string() + " --preview",
                     (dir / "bad.csv").string() +
                         ": line 11, column 5 (no column): extra "
                         "field '36,44': the row has 5 fields, the header 4");
  expect_usage_error("import " + lms + " --profile site-z --preview",
                     "--profile: no profile 'site-z' (there are: hem, mts-testsuite-timeseries");
  expect_usage_error("import " + lms,
                     "give one of --preview, --out FILE, or --db FILE --sample ID");
  expect_usage_error("import " + lms + " --db x.sqlite", "--db and --sample go together");
  expect_usage_error("import " + rig_export_path("analyser-loss-factor.txt") + " --preview",
                     "no rig profile reads it");
}

TEST(CliProfiles, ListShowStoreAndUseALabsProfile) {
  const auto list = run_hem("profiles");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_TRUE(
      test::contains(list.out, "lms-testlab-frf                frf         hem  a run each"));
  // One profile as its JSON form: a lab's own starts from it.
  const auto shown = run_hem("profiles lms-testlab-frf");
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  json mine = json::parse(shown.out);
  EXPECT_EQ(server::rig_profile_to_json(server::rig_profile_from_json(mine, "shown")), mine);
  mine["name"] = "lms-points";
  mine["decimal_separator"] = ".";
  const auto dir = test::scratch_dir();
  test::write_file(dir / "mine.json", mine.dump());
  const auto database = dir / "hem.sqlite";
  { db::Store store(database); }
  expect_usage_error("profiles --put " + (dir / "mine.json").string(),
                     "--put and --delete need --db");
  const auto put =
      run_hem("profiles --db " + database.string() + " --put " + (dir / "mine.json").string());
  ASSERT_EQ(put.exit_code, 0) << put.err;
  EXPECT_EQ(put.out, "stored profile lms-points\n");
  const auto listed = run_hem("profiles --db " + database.string() + " --json");
  EXPECT_EQ(json::parse(listed.out)["total"], 4);
  // A file with decimal points and LMS's columns is now detected: only the lab's profile reads it.
  std::string points = test::read_file(rig_export_path("lms-testlab-frf.csv"));
  for (auto at = points.find(','); at != std::string::npos; at = points.find(',', at))
    points[at] = '.';
  test::write_file(dir / "points.csv", points);
  const auto detected = run_hem("import " + (dir / "points.csv").string() + " --db " +
                                database.string() + " --sample 1 --json");
  EXPECT_EQ(detected.exit_code, 2);  // no sample 1 yet
  EXPECT_TRUE(test::contains(detected.err, "sample 1 not found"));
  const auto preview = run_hem("import " + (dir / "points.csv").string() + " --db " +
                               database.string() + " --sample 1 --preview");
  EXPECT_EQ(preview.exit_code, 2);  // --preview with --db: one target only
  {
    db::Store store(database);
    db::NewSample sample;
    sample.name = "s";
    store.create_sample(sample);
  }
  const auto imported = run_hem("import " + (dir / "points.csv").string() + " --db " +
                                database.string() + " --sample 1");
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_EQ(imported.out, "run 1 of sample 1: 20 dwells (rig profile lms-points)\n");
  expect_usage_error("profiles --db " + database.string() + " --delete lms-testlab-frf",
                     "profile 'lms-testlab-frf' is built in and cannot be deleted");
  EXPECT_EQ(run_hem("profiles --db " + database.string() + " --delete lms-points").out,
            "deleted profile lms-points\n");
  expect_usage_error("profiles --db " + database.string() + " --delete lms-points",
                     "rig profile 'lms-points' not found");
}

}  // namespace
}  // namespace hem
