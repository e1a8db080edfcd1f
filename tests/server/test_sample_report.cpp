// A sample's report (GET /api/samples/{id}/report.html, hem report) on a real server and SQLite
// file: one well-formed page with every section, the numbers of the other routes, the findings
// and flagged dwells marked on the residual plots, its own CSP matching its style; a hostile
// name escaped everywhere; "not available" for what a sample has not got; 404, 400; the CLI's
// file the same bytes as the REST body.

#include <httplib.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "hem/measurement/rig.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"
#include "hem_db/store.hpp"
#include "hem_server/params_json.hpp"
#include "http_test_server.hpp"
#include "xpath_values.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::json_of;
using test::xpath_values;

// The paper's sample 1 as a bench would measure it on a protocol (Table 3's: 174 dwells, 6
// amplitudes), from the equivalent-linear model (no rig: a test of the report, not of the
// estimation) with 0.5 % noise on k and k' (uniform, of a fixed seed) and 0.5 % sigma; the dwells
// at 1 mm, 12 Hz and 0.4 mm, 30 Hz flagged.
std::vector<FrfPoint> bench_points(std::string_view plan) {
  const EquivalentLinearModel model(preset("sample1").params);
  std::mt19937 random(4711);  // its numbers are the same on every library, unlike distributions'
  const auto noise = [&] {
    return 0.005 * std::sqrt(3.0) * (2.0 * random() / std::mt19937::max() - 1);
  };
  std::vector<FrfPoint> points;
  for (const DwellPlan& dwell : protocol(plan)) {
    FrfPoint p;
    p.amplitude_m = dwell.amplitude_m;
    p.frequency_hz = dwell.frequency_hz;
    const std::complex<double> k = model.stiffness(p.frequency_hz, p.amplitude_m);
    const double in_phase = noise(), quadrature = noise();  // in this order
    p.stiffness_n_per_m = k + std::abs(k) * std::complex<double>(in_phase, quadrature);
    p.k_uncertainty_n_per_m = 0.005 * std::abs(k);
    p.k2_uncertainty_n_per_m = 0.005 * std::abs(k);
    const double amplitude_mm = units::m_to_mm(p.amplitude_m);
    if (std::abs(amplitude_mm - 1.0) < 1e-9 && p.frequency_hz == 12) p.flags = {"drift"};
    if (std::abs(amplitude_mm - 0.4) < 1e-9 && p.frequency_hz == 30) {
      p.flags = {"few_periods", "clipping"};
    }
    points.push_back(p);
  }
  return points;
}

db::Id store_bench_sample(db::Store& store, const std::string& name,
                          std::string_view plan = "paper-table3") {
  db::NewSample sample;
  sample.name = name;
  sample.notes = "mount 4711, rig B\nsecond line";
  const MountParams& p = preset("sample1").params;
  sample.geometry.Ai_m2 = p.Ai_m2;
  sample.geometry.li_m = p.li_m;
  sample.geometry.di_m = p.di_m;
  sample.geometry.rho_kg_per_m3 = p.rho_kg_per_m3;
  sample.geometry.mu_pa_s = p.mu_pa_s;
  const db::Id id = store.create_sample(sample).id;
  db::NewRun run;
  run.protocol = std::string(plan);
  run.format = "hem-frf v1";
  run.file_name = "bench-4711.csv";
  run.file_sha256_hex = std::string(64, 'a');
  run.file_size_bytes = 12345;
  run.metadata = {{"operator", "R. Fan"}};
  for (auto& point : bench_points(plan))
    run.dwells.push_back({point, std::nullopt});
  store.add_run(id, run);
  return id;
}

// A diagnosis as diagnosis_json() stores it, of k and k' at 0.1 and 1 mm: two located findings
// and one that locates nothing.
json stored_diagnosis(const std::vector<FrfPoint>& points) {
  json series = json::array();
  for (const char* property : {"k", "k2"}) {
    for (const double amplitude_mm : {0.1, 1.0}) {
      json s = {{"property", property}, {"amplitude_mm", amplitude_mm}};
      for (const auto& p : points) {
        if (std::abs(units::m_to_mm(p.amplitude_m) - amplitude_mm) > 1e-9) continue;
        const double v = units::n_per_m_to_n_per_mm(
            std::string(property) == "k" ? p.stiffness_n_per_m.real() : p.stiffness_n_per_m.imag());
        s["frequency_hz"].push_back(p.frequency_hz);
        s["measured"].push_back(v);
        s["baseline"].push_back(v * 1.01);
        s["extended"].push_back(v * 1.001);
        s["uncertainty"].push_back(0.005 * std::abs(v) + 0.01);
      }
      series.push_back(s);
    }
  }
  const json findings = {
      {{"property", "k"},
       {"amplitude_mm", 1.0},
       {"lo_hz", 10},
       {"hi_hz", 20},
       {"text", "k (in-phase) is over-predicted at 1 mm in 10-20 Hz by up to 1 %"}},
      {{"property", "k2"},
       {"amplitude_mm", 0.1},
       {"lo_hz", 60},
       {"hi_hz", 200},
       {"text", "k' (out-of-phase) is over-predicted at 0.1 mm in 60-200 Hz"}},
      {{"text", "the Q crossing moves 0.2 Hz"}}};
  return {{"cause", "drive_point_mass"},
          {"causes", {"drive_point_mass"}},
          {"gain", 12.5},
          {"within_noise", false},
          {"baseline", {{"heldout_rms", 30.0}}},
          {"extended", {{"heldout_rms", 2.4}}},
          {"summary", "A drive-point mass explains what the paper's model misses."},
          {"findings", findings},
          {"notes", {"without the rubber-only mount Kl trades against kr"}},
          {"series", series}};
}

// The leading number of a table cell such as "16.524 ± 0.003".
double leading_number(const std::string& cell) {
  return cell.empty() ? std::nan("") : std::stod(cell);
}

// The Content-Security-Policy's style hash, against python's sha256 of the style element.
void expect_policy_matches_style(const std::string& html, const std::string& policy) {
  const auto open = html.find("<style>") + 7, close = html.find("</style>");
  ASSERT_LT(open, close);
  const auto style = test::test_dir() / "style.css";
  const auto digest = test::test_dir() / "digest.txt";
  test::write_file(style, html.substr(open, close - open));
  ASSERT_EQ(std::system(("python3 -c 'import base64, hashlib, sys; print(base64.b64encode("
                         "hashlib.sha256(open(sys.argv[1], \"rb\").read()).digest()).decode(), "
                         "end=\"\")' \"" +
                         style.string() + "\" > \"" + digest.string() + "\"")
                            .c_str()),
            0);
  EXPECT_EQ(policy, "default-src 'none'; style-src 'sha256-" + test::read_file(digest) +
                        "'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'");
}

std::string section_xpath(const std::string& id) {
  return "//section[@id='" + id + "']";
}

TEST(SampleReport, EverySectionWithTheNumbersOfTheOtherRoutes) {
  const auto database = test::scratch_dir() / "hem.sqlite";
  db::Id id = 0;
  {
    db::Store store(database);
    id = store_bench_sample(store, "bench 4711");
  }
  test::TestServer server(test::options_at(database));
  auto c = server.client();
  const std::string base = "/api/samples/" + std::to_string(id);
  // The global fit (with its describing-function correction) is the costly part: the PIM alone
  // under the sanitizers.
  const bool global_fit = !HEM_TESTS_SANITIZED;
  const auto identified =
      c.Post(base + "/identify", json{{"global_fit", global_fit}}.dump(), "application/json");
  ASSERT_EQ(identified->status, 201) << identified->body;
  const json identification = json_of(identified);
  {
    db::Store store(database);
    const json diagnosis = stored_diagnosis(store.frf_points_of_sample(id));
    store.add_diagnosis(id, {"drive_point_mass", diagnosis.dump(), std::nullopt});
  }
  const auto r = c.Get(base + "/report.html");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(r->get_header_value_count("Content-Security-Policy"), 1u);
  expect_policy_matches_style(r->body, r->get_header_value("Content-Security-Policy"));
  const std::string& html = r->body;
  ASSERT_TRUE(test::is_well_formed_xml(html)) << html.substr(0, 300);
  EXPECT_EQ(html.find("<script"), std::string::npos);

  // Every section, in order, with its heading.
  std::size_t at = 0;
  for (const char* title : {"1 Sample", "2 Provenance of the data", "3 Curves", "4 Fixed points",
                            "5 Identification", "6 Diagnosis"}) {
    const auto found = html.find(std::string("<h2>") + title + "</h2>");
    ASSERT_NE(found, std::string::npos) << title;
    EXPECT_GT(found, at) << title;
    at = found;
  }
  EXPECT_EQ(html.find("Not available"), std::string::npos);
  // The running header: the sample's name and hem's version in @page's margin boxes.
  EXPECT_NE(html.find("@top-left { content: \"bench 4711\""), std::string::npos);
  std::string version = HEM_VERSION;  // its points as CSS escapes
  for (std::size_t dot = version.find('.'); dot != std::string::npos; dot = version.find('.', dot))
    version.replace(dot, 1, "\\2e ");
  EXPECT_NE(html.find("@top-right { content: \"hem " + version), std::string::npos) << version;

  const json model = json_of(c.Get(base + "/models"))["models"].back();
  const json fixed = json_of(c.Get(base + "/fixed-points"));
  const std::string flagged = section_xpath("provenance") + "//table[2]/tbody/tr";
  const std::string q_row = section_xpath("fixed-points") + "//tr[td[1]='Q']";
  const std::string table = section_xpath("identification") + "//table";
  const std::string k_plot = section_xpath("diagnosis") + "/figure[1]";
  const std::string k2_plot = section_xpath("diagnosis") + "/figure[2]";
  const std::string span = "//*[local-name()='g'][@class='span']";
  auto v = xpath_values(
      html, {{"notes", section_xpath("sample") + "//dd[preceding-sibling::dt[1]='notes']"},
             {"provenance", section_xpath("provenance")},
             {"flagged", "count(" + flagged + ")"},
             {"flagged 1 amplitude", flagged + "[1]/td[1]"},
             {"flagged 1 frequency", flagged + "[1]/td[2]"},
             {"flagged 1 flags", flagged + "[1]/td[4]"},
             {"flagged 2 amplitude", flagged + "[2]/td[1]"},
             {"flagged 2 frequency", flagged + "[2]/td[2]"},
             {"curves", "count(" + section_xpath("curves") + "//figure)"},
             {"dashed", "count(" + section_xpath("curves") +
                            "//figure[1]//*[local-name()='path'][@stroke-dasharray])"},
             {"model line", section_xpath("curves") + "/p[1]"},
             {"figures", "count(//figure)"},
             {"clip paths", "count(//*[local-name()='clipPath'])"},
             {"Q f", q_row + "/td[3]"},
             {"Q crossings", q_row + "/td[7]"},
             {"identification columns", "count(" + table + "/thead/tr/th)"},
             {"fn", table + "//tr[td[1]='fn']/td[last()]"},
             {"kr", table + "//tr[td[1]='kr']/td[last()]"},
             {"Ap", table + "//tr[td[1]='Ap']/td[last()]"},
             {"diagnosis", section_xpath("diagnosis")},
             {"k spans", "count(" + k_plot + span + ")"},
             {"k span", k_plot + span + "/*[local-name()='text']"},
             {"k2 span", k2_plot + span + "/*[local-name()='text']"},
             {"k crosses", "count(" + k_plot + "//*[local-name()='g'][@class='flagged'])"},
             {"k caption", k_plot + "/figcaption"}});

  // The sample and its provenance: the file, its metadata, both flagged dwells by amplitude
  // and frequency.
  EXPECT_EQ(v["notes"], "mount 4711, rig B\nsecond line");
  for (const char* text :
       {"bench-4711.csv", "# operator: R. Fan", "SHA-256 aaaaaaaaaaaaaaaa", "12345 bytes",
        "paper-table3", "174 (6 amplitudes)", "2 of 174: clipping 1, drift 1, few_periods 1"}) {
    EXPECT_NE(v["provenance"].find(text), std::string::npos) << text << "\n" << v["provenance"];
  }
  EXPECT_EQ(v["flagged"], "2");
  EXPECT_EQ(v["flagged 1 amplitude"], "0.4");  // by amplitude
  EXPECT_EQ(v["flagged 1 frequency"], "30");
  EXPECT_EQ(v["flagged 1 flags"], "few_periods, clipping");
  EXPECT_EQ(v["flagged 2 amplitude"], "1");
  EXPECT_EQ(v["flagged 2 frequency"], "12");

  // The curves: the five plots of the page, the identified model dashed in each; seven figures
  // in all, their SVG ids apart.
  EXPECT_EQ(v["curves"], "5");
  EXPECT_EQ(v["dashed"], "6");  // a model curve per amplitude
  EXPECT_NE(v["model line"].find("Dashed: model #" + std::to_string(model["id"].get<long long>())),
            std::string::npos)
      << v["model line"];
  EXPECT_EQ(v["figures"], "7");
  EXPECT_EQ(v["clip paths"], "7");
  EXPECT_NE(html.find("id=\"fig7-frame\""), std::string::npos);

  // The fixed points: Q as GET .../fixed-points finds it (rounded to its uncertainty).
  ASSERT_FALSE(fixed["Q"].empty());
  const json& q_sigma = fixed["Q"][0]["frequency_uncertainty_hz"];
  ASSERT_TRUE(q_sigma.is_number()) << fixed["Q"][0].dump();
  EXPECT_NEAR(leading_number(v["Q f"]), fixed["Q"][0]["frequency_hz"].get<double>(),
              std::max(q_sigma.get<double>(), 0.005));
  EXPECT_NE(v["Q f"].find(" \u00b1 "), std::string::npos) << v["Q f"];
  EXPECT_EQ(v["Q crossings"], std::to_string(fixed["Q"][0]["crossings"].get<int>()));

  // The identification: the reported values as POST identify answered, in display units.
  EXPECT_EQ(v["identification columns"], global_fit ? "6" : "5");
  const auto near = [](const std::string& cell, double expected) {
    EXPECT_NEAR(leading_number(cell), expected, 5e-4 * expected) << cell;
  };
  near(v["fn"], identification["fn_hz"].get<double>());
  near(v["kr"], identification["kr_n_per_m"].get<double>() / 1e3);
  near(v["Ap"], identification["Ap_m2"].get<double>() * 1e6);

  // The diagnosis: its cause, gain, the findings numbered, and its residual plots with the
  // located findings as spans and the flagged dwells (1 mm, 12 Hz is plotted) as crosses.
  for (const char* text : {"Cause: drive-point mass (drive_point_mass)", "Gain \u00d712.5",
                           "paper's model 30.0, of the extended model 2.40",
                           "F1 \u2014 k (in-phase) is over-predicted at 1 mm",
                           "F3 \u2014 the Q crossing moves 0.2 Hz", "Kl trades against kr"}) {
    EXPECT_NE(v["diagnosis"].find(text), std::string::npos) << text << "\n" << v["diagnosis"];
  }
  EXPECT_EQ(v["k spans"], "1");
  EXPECT_EQ(v["k span"], "F1 1 mm");
  EXPECT_EQ(v["k2 span"], "F2 0.1 mm");
  EXPECT_EQ(v["k crosses"], "1");
  EXPECT_NE(v["k caption"].find("shaded the findings F1;"), std::string::npos) << v["k caption"];
}

TEST(SampleReport, AHostileNameIsTextEverywhere) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const std::string name = "</title><script>alert(1)</script>\" '&amp; \\\" */ }";
  const json body = {{"name", name},
                     {"kind", "orifice"},
                     {"notes", "</style><script>steal()</script>\n<img src=x onerror=y>"}};
  const auto created = c.Post("/api/samples", body.dump(), "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  const long long id = json_of(created)["id"].get<long long>();
  const auto r = c.Get("/api/samples/" + std::to_string(id) + "/report.html");
  ASSERT_EQ(r->status, 200) << r->body;
  const std::string& html = r->body;
  ASSERT_TRUE(test::is_well_formed_xml(html));
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  // The name and notes come back as text where they are shown.
  auto v = xpath_values(
      html, {{"h1", "//h1"},
             {"title", "//title"},
             {"notes", section_xpath("sample") + "//dd[preceding-sibling::dt[1]='notes']"}});
  EXPECT_EQ(v["h1"], "Sample report: " + name);
  EXPECT_EQ(v["title"], "hem report: " + name);
  EXPECT_EQ(v["notes"], "</style><script>steal()</script>\n<img src=x onerror=y>");
  // In the style, every character of it but letters, digits and spaces is a CSS escape: the
  // element holds no markup and its string no quote.
  const std::string style =
      html.substr(html.find("<style>") + 7, html.find("</style>") - html.find("<style>") - 7);
  EXPECT_EQ(style.find('<'), std::string::npos);
  EXPECT_NE(
      style.find("@top-left { content: \"\\3c \\2f title\\3e \\3c script\\3e alert\\28 1\\29 "),
      std::string::npos)
      << style.substr(0, 300);
  expect_policy_matches_style(html, r->get_header_value("Content-Security-Policy"));
}

TEST(SampleReport, ASampleWithoutRunsSaysWhatIsNotAvailable) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const auto created = c.Post("/api/samples", R"({"name": "new mount"})", "application/json");
  ASSERT_EQ(created->status, 201);
  const long long id = json_of(created)["id"].get<long long>();
  const auto r = c.Get("/api/samples/" + std::to_string(id) + "/report.html");
  ASSERT_EQ(r->status, 200) << r->body;
  const std::string& html = r->body;
  ASSERT_TRUE(test::is_well_formed_xml(html));
  const std::vector<std::string> sections{"provenance", "curves", "fixed-points", "identification",
                                          "diagnosis"};
  std::vector<std::pair<std::string, std::string>> expressions{{"figures", "count(//figure)"}};
  for (const auto& section : sections)
    expressions.emplace_back(section, section_xpath(section) + "/p[@class='na']");
  auto v = xpath_values(html, expressions);
  for (const auto& section : sections)
    EXPECT_EQ(v[section].substr(0, 15), "Not available: ") << section << ": " << v[section];
  EXPECT_EQ(v["figures"], "0");
  EXPECT_NE(html.find("Not available: the sample has no runs yet"), std::string::npos);
  EXPECT_NE(html.find("Not available: no geometry stored"), std::string::npos);
}

TEST(SampleReport, UnknownSampleAndUndeclaredParametersAreRefused) {
  test::TestServer server(test::scratch_options());
  auto c = server.client();
  const auto unknown = c.Get("/api/samples/999/report.html");
  ASSERT_EQ(unknown->status, 404);
  EXPECT_EQ(json_of(unknown)["error"]["code"], "not_found");
  ASSERT_EQ(c.Post("/api/samples", R"({"name": "m"})", "application/json")->status, 201);
  const auto extra = c.Get("/api/samples/1/report.html?format=pdf");
  ASSERT_EQ(extra->status, 400);
  EXPECT_NE(json_of(extra)["error"]["message"].get<std::string>().find("format"),
            std::string::npos);
  EXPECT_EQ(c.Get("/api/samples/1/report.html")->status, 200);
}

// The CLI and the REST API are one service: the file `hem report` writes is the body the
// server sends, byte for byte (the report's date is its data's, not the clock's).
TEST(SampleReportParity, TheCliFileIsTheRestBody) {
  const auto dir = test::scratch_dir();
  const auto database = dir / "hem.sqlite";
  db::Id id = 0;
  {
    db::Store store(database);
    id = store_bench_sample(store, "parity <mount>", "case2");  // 74 dwells: bytes are bytes
  }
  std::string rest;
  {
    test::TestServer server(test::options_at(database));
    const auto r = server.client().Get("/api/samples/" + std::to_string(id) + "/report.html");
    ASSERT_EQ(r->status, 200);
    rest = r->body;
  }
  const auto file = dir / "report.html";
  const std::string common =
      "report --db \"" + database.string() + "\" --sample " + std::to_string(id);
  const auto written = test::run_hem(common + " -o \"" + file.string() + "\"");
  ASSERT_EQ(written.exit_code, 0) << written.err;
  EXPECT_TRUE(written.out.empty());
  EXPECT_EQ(test::read_file(file), rest);
  const auto printed = test::run_hem(common);
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_EQ(printed.out, rest);

  // Bad input: exit 2 with what and where, and no file left behind.
  const auto missing = dir / "missing.html";
  const auto unknown = test::run_hem("report --db \"" + database.string() + "\" --sample 99 -o \"" +
                                     missing.string() + "\"");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("sample 99 not found"), std::string::npos) << unknown.err;
  EXPECT_FALSE(std::filesystem::exists(missing));
  const auto bad_id = test::run_hem("report --db \"" + database.string() + "\" --sample 1x");
  EXPECT_EQ(bad_id.exit_code, 2);
  EXPECT_NE(bad_id.err.find("--sample must be a sample's id"), std::string::npos) << bad_id.err;
  const auto no_db =
      test::run_hem("report --db \"" + (dir / "none.sqlite").string() + "\" --sample 1");
  EXPECT_EQ(no_db.exit_code, 2);
  EXPECT_NE(no_db.err.find("no hem database at"), std::string::npos) << no_db.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "none.sqlite"));
  const auto no_sample = test::run_hem("report --db \"" + database.string() + "\"");
  EXPECT_EQ(no_sample.exit_code, 2);
  EXPECT_NE(no_sample.err.find("--sample"), std::string::npos) << no_sample.err;
}

}  // namespace
}  // namespace hem::server
