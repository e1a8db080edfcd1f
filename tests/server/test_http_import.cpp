// Rig profiles over HTTP on a real server and SQLite file: the profiles' CRUD (built-in ones
// read-only, a bad profile refused naming its key), the preview of an import before anything is
// stored, an upload read with a profile (one file, or several making one run), and a failed
// import that stores nothing.

#include <httplib.h>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hem/support/units.hpp"
#include "http_test_server.hpp"

namespace hem {
namespace {

using nlohmann::json;
using test::json_of;

std::string import_fixture(const std::string& name) {
  return test::read_file(test::data_dir() / "rig-exports" / name);
}

std::string replaced_in(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the text");
  return text.replace(at, from.size(), to);
}

long long import_sample(httplib::Client& c) {
  const auto r =
      c.Post("/api/samples", R"({"name": "HEM-A12", "kind": "inertia_track"})", "application/json");
  if (!r || r->status != 201) throw std::runtime_error("sample not created");
  return json_of(r)["id"].get<long long>();
}

std::string files_body(const std::vector<std::pair<std::string, std::string>>& files) {
  json list = json::array();
  for (const auto& [name, text] : files)
    list.push_back({{"name", name}, {"text", text}});
  return json{{"files", list}}.dump();
}

std::size_t import_run_count(httplib::Client& c, long long sample) {
  return json_of(c.Get("/api/samples/" + std::to_string(sample) + "/runs"))["runs"].size();
}

// A lab's own profile: the LMS export with its columns renamed, as another site writes it.
json lab_profile_json(const std::string& name) {
  return {{"name", name},
          {"kind", "frf"},
          {"delimiter", ";"},
          {"decimal_separator", ","},
          {"mapping",
           {{"frequency", {{"column", "f [Hz]"}, {"unit", "Hz"}}},
            {"amplitude", {{"column", "x [um]"}, {"unit", "um"}}},
            {"modulus", {{"column", "|K| [kN/mm]"}, {"unit", "kN/mm"}}},
            {"loss", {{"column", "tan d"}, {"unit", "tan_delta"}}}}}};
}

TEST(HttpProfiles, BuiltInsThenTheLabsStoredByName) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const json listed = json_of(c.Get("/api/profiles"));
  ASSERT_EQ(listed["total"], 3);
  EXPECT_EQ(listed["profiles"][0]["name"], "mts-testsuite-timeseries");
  EXPECT_EQ(listed["profiles"][0]["built_in"], true);
  EXPECT_EQ(listed["profiles"][0]["files_make_one_run"], true);  // one file per dwell
  EXPECT_EQ(listed["profiles"][1]["files_make_one_run"], false);
  EXPECT_EQ(listed["profiles"][2]["kind"], "frf");
  EXPECT_EQ(listed["profiles"][2]["created_at"], nullptr);
  EXPECT_TRUE(listed["next"].is_null());

  // Created, refused a second time, replaced with its created time kept, deleted.
  const auto created =
      c.Post("/api/profiles", lab_profile_json("site-b").dump(), "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  EXPECT_EQ(json_of(created)["built_in"], false);
  EXPECT_EQ(json_of(created)["profile"]["mapping"]["amplitude"]["unit"], "um");
  const auto again = c.Post("/api/profiles", lab_profile_json("site-b").dump(), "application/json");
  EXPECT_EQ(again->status, 409);
  EXPECT_EQ(json_of(again)["error"]["code"], "profile_exists");
  json changed = lab_profile_json("site-b");
  changed["description"] = "site B's analyser";
  const auto put = c.Put("/api/profiles/site-b", changed.dump(), "application/json");
  ASSERT_EQ(put->status, 200) << put->body;
  EXPECT_EQ(json_of(put)["created_at"], json_of(created)["created_at"]);
  EXPECT_EQ(json_of(c.Get("/api/profiles/site-b"))["description"], "site B's analyser");
  json unnamed = lab_profile_json("x");
  unnamed.erase("name");  // the path names it
  EXPECT_EQ(c.Put("/api/profiles/site-c", unnamed.dump(), "application/json")->status, 201);
  const json all = json_of(c.Get("/api/profiles?limit=4"));
  EXPECT_EQ(all["total"], 5);
  EXPECT_EQ(all["profiles"].size(), 4u);
  EXPECT_EQ(all["profiles"][3]["name"], "site-b");
  EXPECT_EQ(all["next"], "/api/profiles?limit=4&offset=4");
  EXPECT_EQ(json_of(c.Get("/api/profiles?limit=4&offset=4"))["profiles"][0]["name"], "site-c");
  EXPECT_EQ(c.Delete("/api/profiles/site-c")->status, 204);
  EXPECT_EQ(c.Delete("/api/profiles/site-c")->status, 404);
  EXPECT_EQ(c.Get("/api/profiles/site-c")->status, 404);

  // hem's own are read-only.
  const auto builtin = c.Put("/api/profiles/lms-testlab-frf",
                             lab_profile_json("lms-testlab-frf").dump(), "application/json");
  EXPECT_EQ(builtin->status, 409);
  EXPECT_EQ(json_of(builtin)["error"]["code"], "built_in_profile");
  EXPECT_EQ(c.Delete("/api/profiles/lms-testlab-frf")->status, 409);
  EXPECT_EQ(json_of(c.Get("/api/profiles"))["total"], 4);
}

TEST(HttpProfiles, ABadProfileIsRefusedNamingTheKey) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const auto refused = [&](const json& body) {
    const auto r = c.Put("/api/profiles/site-b", body.dump(), "application/json");
    EXPECT_EQ(r->status, 400) << r->body;
    return json_of(r)["error"]["message"].get<std::string>();
  };
  json j = lab_profile_json("site-b");
  j["decimal"] = ",";
  EXPECT_EQ(refused(j), "request body: unknown key 'decimal'");
  j = lab_profile_json("site-b");
  j["mapping"]["modulus"]["unit"] = "lbf/in";
  EXPECT_TRUE(test::contains(refused(j),
                             "request body: mapping.modulus.unit: 'lbf/in' is not a "
                             "unit hem reads"));
  j = lab_profile_json("site-b");
  j["mapping"].erase("frequency");
  EXPECT_EQ(refused(j),
            "profile 'site-b': mapping: missing frequency (an frf profile maps "
            "amplitude, frequency, and modulus with loss or k with k2)");
  j = lab_profile_json("site-b");
  j["delimiter"] = ",";
  EXPECT_TRUE(test::contains(refused(j),
                             "decimal_separator: a decimal comma needs another "
                             "delimiter than the comma"));
  EXPECT_EQ(refused(lab_profile_json("site-c")),
            "request body: name 'site-c' is not the path's 'site-b'");
  EXPECT_EQ(c.Post("/api/profiles", lab_profile_json("hem").dump(), "application/json")->status,
            400);
  EXPECT_EQ(c.Get("/api/profiles?sort=name")->status, 400);
  EXPECT_EQ(json_of(c.Get("/api/profiles"))["total"], 3);  // nothing stored
}

TEST(HttpImport, PreviewShowsWhatAProfileReadsAndStoresNothing) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const long long sample = import_sample(c);
  // Detected: the one profile with these columns, semicolons and decimal commas.
  const auto r = c.Post("/api/import/preview?file_name=lms.csv",
                        import_fixture("lms-testlab-frf.csv"), "text/csv");
  ASSERT_EQ(r->status, 200) << r->body;
  const json preview = json_of(r);
  EXPECT_EQ(preview["profile"]["name"], "lms-testlab-frf");
  EXPECT_EQ(preview["profile"]["detected"], true);
  EXPECT_EQ(preview["kind"], "frf");
  EXPECT_EQ(preview["row_columns"],
            (json{"amplitude_m", "frequency_hz", "k_n_per_m", "k2_n_per_m"}));
  EXPECT_EQ(preview["dwell_count"], 20);
  EXPECT_EQ(preview["row_count"], 20);
  ASSERT_EQ(preview["rows"].size(), 10u);
  // Line 12 of the file: "20;0,1;778,035;31,70".
  const json& row = preview["rows"][3];
  EXPECT_EQ(row["line"], 12);
  EXPECT_EQ(row["file"], "lms.csv");
  const double phi = units::deg_to_rad(31.70);
  EXPECT_EQ(row["values"][0], 1e-4);
  EXPECT_EQ(row["values"][1], 20.0);
  EXPECT_TRUE(test::near_rel(row["values"][2].get<double>(), 778035 * std::cos(phi), 1e-14));
  EXPECT_TRUE(test::near_rel(row["values"][3].get<double>(), 778035 * std::sin(phi), 1e-14));
  EXPECT_EQ(preview["columns"][2], (json{{"key", "modulus"},
                                         {"from", "Dynamic stiffness [N/mm]"},
                                         {"column", 3},
                                         {"unit", "N/mm"}}));
  EXPECT_EQ(preview["metadata"]["sample"], "HEM-A12");

  // Named, two files of one dwell each, as JSON: one run of two dwells.
  const auto two = c.Post("/api/import/preview?profile=mts-testsuite-timeseries",
                          files_body({{"d1.csv", import_fixture("mts-testsuite-dwell-1.csv")},
                                      {"d2.csv", import_fixture("mts-testsuite-dwell-2.csv")}}),
                          "application/json");
  ASSERT_EQ(two->status, 200) << two->body;
  const json dwells = json_of(two);
  EXPECT_EQ(dwells["profile"]["detected"], false);
  EXPECT_EQ(dwells["dwell_count"], 2);
  EXPECT_EQ(dwells["row_count"], 2048);
  EXPECT_EQ(dwells["files"][1], (json{{"name", "d2.csv"}, {"dwells", 1}, {"rows", 1024}}));
  EXPECT_EQ(dwells["flagged"], 0);
  // The second dwell was written from |K| = 1350 N/mm at 14 degrees, at 25 Hz.
  const json& point = dwells["points"][1];
  EXPECT_EQ(point["frequency_hz"], 25.0);
  EXPECT_EQ(point["samples"], 1024);
  const std::complex<double> k(point["k_n_per_m"].get<double>(), point["k2_n_per_m"].get<double>());
  EXPECT_TRUE(test::near_rel(k, std::polar(1.35e6, units::deg_to_rad(14)), 1e-5));
  // A hem file previews as hem's own format.
  const auto hem_file = c.Post("/api/import/preview",
                               "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n"
                               "0.1,20,1000,250\n",
                               "text/csv");
  ASSERT_EQ(hem_file->status, 200) << hem_file->body;
  EXPECT_EQ(json_of(hem_file)["profile"]["name"], "hem");
  EXPECT_EQ(json_of(hem_file)["rows"][0]["values"], (json{1e-4, 20.0, 1e6, 2.5e5}));
  EXPECT_EQ(import_run_count(c, sample), 0u);
}

TEST(HttpImport, AnUploadReadWithAProfileIsStored) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const long long sample = import_sample(c);
  const std::string runs = "/api/samples/" + std::to_string(sample) + "/runs";
  const auto test_file = c.Post(runs + "?file_name=test.csv&profile=instron-wavematrix-timeseries",
                                import_fixture("instron-wavematrix-test.csv"), "text/csv");
  ASSERT_EQ(test_file->status, 201) << test_file->body;
  EXPECT_EQ(json_of(test_file)["dwell_count"], 3);
  EXPECT_EQ(json_of(test_file)["format"], "rig profile instron-wavematrix-timeseries");
  EXPECT_EQ(json_of(test_file)["protocol"], "HEM dwell sweep");  // its Method, renamed
  const auto dwells = c.Post(runs,
                             files_body({{"d1.csv", import_fixture("mts-testsuite-dwell-1.csv")},
                                         {"d2.csv", import_fixture("mts-testsuite-dwell-2.csv")}}),
                             "application/json");
  ASSERT_EQ(dwells->status, 201) << dwells->body;
  EXPECT_EQ(json_of(dwells)["dwell_count"], 2);
  EXPECT_EQ(json_of(dwells)["file_name"], "d1.csv, d2.csv");
  EXPECT_EQ(json_of(dwells)["metadata"]["sample"], "HEM-A12");
  // The points as stored, K* of the signals as written (instron: 1200 N/mm at 10 degrees ...).
  const json points = json_of(c.Get("/api/samples/" + std::to_string(sample) + "/frf"))["points"];
  ASSERT_EQ(points.size(), 5u);
  const std::complex<double> expected[] = {
      std::polar(1.2e6, units::deg_to_rad(10)), std::polar(1.5e6, units::deg_to_rad(18)),
      std::polar(1.1e6, units::deg_to_rad(8)), std::polar(1.2e6, units::deg_to_rad(10)),
      std::polar(1.35e6, units::deg_to_rad(14))};
  for (std::size_t i = 0; i < 5; ++i) {
    const std::complex<double> k(points[i]["k_n_per_mm"].get<double>() * 1e3,
                                 points[i]["k2_n_per_mm"].get<double>() * 1e3);
    EXPECT_TRUE(test::near_rel(k, expected[i], 1e-5)) << i;
  }
  // The signals are kept, in SI as read: line 12 of d1.csv, "0.0015625","0.019509","0.043493".
  const long long run = json_of(dwells)["id"].get<long long>();
  const json stored = json_of(c.Get("/api/runs/" + std::to_string(run) + "?signals=1"));
  EXPECT_EQ(stored["dwells"][0]["force_n"][1], 43.493);
  EXPECT_EQ(stored["dwells"][0]["time_s"][1], 0.0015625);
  EXPECT_EQ(import_run_count(c, sample), 2u);
}

TEST(HttpImport, AFailedImportStoresNothingAndSaysWhere) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const long long sample = import_sample(c);
  const std::string runs = "/api/samples/" + std::to_string(sample) + "/runs";
  const auto expect_refused = [&](const httplib::Result& r, const std::string& message,
                                  const std::string& profile) {
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << r->body;
    const json error = json_of(r)["error"];
    EXPECT_EQ(error["message"], message);
    if (!profile.empty()) {
      EXPECT_EQ(error["profile"], profile);
    }
  };
  // A bad cell in the second of two files: the first is not stored either.
  const std::string bad =
      replaced_in(import_fixture("mts-testsuite-dwell-2.csv"), "\"0.019509\"", "\"0.0195O9\"");
  expect_refused(
      c.Post(runs + "?profile=mts-testsuite-timeseries",
             files_body({{"d1.csv", import_fixture("mts-testsuite-dwell-1.csv")}, {"d2.csv", bad}}),
             "application/json"),
      "d2.csv: line 12, column 2 (Axial Displacement): '0.0195O9' is not a number",
      "mts-testsuite-timeseries");
  // A wrong unit: the file has the profile's header, in N where it reads kN.
  expect_refused(c.Post(runs + "?file_name=n.csv",
                        replaced_in(import_fixture("mts-testsuite-dwell-1.csv"),
                                    "\"sec\",\"mm\",\"kN\"", "\"sec\",\"mm\",\"N\""),
                        "text/csv"),
                 "line 10, column 3 (Axial Force): the units row gives 'N'; profile "
                 "'mts-testsuite-timeseries' reads force in kN (the file is in N: choose or make "
                 "a profile that reads force in it)",
                 "mts-testsuite-timeseries");
  // A missing column, with the profile named.
  expect_refused(
      c.Post(runs + "?profile=lms-testlab-frf",
             replaced_in(import_fixture("lms-testlab-frf.csv"), "Loss angle [deg]", "Phase [deg]"),
             "text/csv"),
      "line 8 (the closest to a header row): missing column 'Loss angle [deg]' "
      "(mapping.loss); the row has: Frequency [Hz], Amplitude [mm], Dynamic stiffness "
      "[N/mm], Phase [deg] (no header row with the columns of profile "
      "'lms-testlab-frf' ('Amplitude [mm]', 'Frequency [Hz]', 'Dynamic stiffness "
      "[N/mm]', 'Loss angle [deg]') in lines 1-28)",
      "lms-testlab-frf");
  // An unknown profile, a file no profile reads, a body of neither kind.
  const auto unknown =
      c.Post(runs + "?profile=site-z", import_fixture("lms-testlab-frf.csv"), "text/csv");
  EXPECT_EQ(unknown->status, 400);
  EXPECT_TRUE(test::contains(unknown->body, "no profile 'site-z' (there are: hem, "));
  const auto unreadable = c.Post(runs, import_fixture("analyser-loss-factor.txt"), "text/csv");
  EXPECT_EQ(unreadable->status, 400);
  EXPECT_TRUE(test::contains(unreadable->body, "no rig profile reads it"));
  EXPECT_EQ(c.Post(runs, import_fixture("lms-testlab-frf.csv"), "text/plain")->status, 415);
  EXPECT_EQ(c.Post(runs, R"({"files": []})", "application/json")->status, 400);
  EXPECT_EQ(import_run_count(c, sample), 0u);

  // A lab's own profile, stored, reads its site's file and is detected for it.
  ASSERT_EQ(c.Post("/api/profiles", lab_profile_json("site-b").dump(), "application/json")->status,
            201);
  const std::string site_b = "f [Hz];x [um];|K| [kN/mm];tan d\n20;100;0,778035;0,61752\n";
  const auto stored = c.Post(runs + "?file_name=b.csv", site_b, "text/csv");
  ASSERT_EQ(stored->status, 201) << stored->body;
  EXPECT_EQ(json_of(stored)["format"], "rig profile site-b");
  EXPECT_EQ(import_run_count(c, sample), 1u);
}

}  // namespace
}  // namespace hem
