// What a user reads names nothing they lack: `hem effects`, GET /api/effects and docs/effects.md
// show the core's one catalogue; the help pages are served by hem serve; the docs, the help texts
// and the dashboard send nobody to files outside the repository.

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "hem/model/effect_catalogue.hpp"
#include "hem/model/params.hpp"
#include "hem_server/effect_catalogue_json.hpp"
#include "hem_server/effects_json.hpp"
#include "hem_test.hpp"
#include "http_test_server.hpp"

namespace hem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::contains;
using test::run_hem;

const fs::path kSource = HEM_SOURCE_DIR;

// Every example in the catalogue is what hem-params `effects` takes, and reads back unchanged:
// the catalogue's keys are the parser's.
TEST(EffectCatalogueJson, ExamplesAreWhatTheParamsReaderTakes) {
  for (const auto& effect : effect_catalogue()) {
    SCOPED_TRACE(std::string(effect.id));
    const json object = {{std::string(effect.id), server::effect_example_params(effect)}};
    const Effects parsed = server::effects_from_json(object, "catalogue");
    EXPECT_EQ(server::effects_to_json(parsed), object);
  }
}

// GET /api/effects (and hem effects --json) names the units the dashboard shows values in: each
// effect's diagnosis size and every base parameter of hem-params, SI and display.
TEST(EffectCatalogueJson, NamesTheUnitsOfEverySizeAndBaseParameter) {
  const json catalogue = server::effect_catalogue_to_json();
  std::set<std::string> keys;
  for (const auto& q : catalogue["quantities"]) {
    keys.insert(q["key"].get<std::string>());
    for (const char* field : {"label", "unit_si", "unit_display"})
      EXPECT_FALSE(q[field].get<std::string>().empty()) << q.dump();
    EXPECT_GT(q["display_scale"].get<double>(), 0) << q.dump();
  }
  for (const auto key : params_keys())
    EXPECT_TRUE(keys.contains(std::string(key))) << key;
  for (const char* key : {"fn_hz", "k_inf_n_per_m", "li_equivalent_m"})
    EXPECT_TRUE(keys.contains(key)) << key;
  const auto quantity = [&](const std::string& key) {
    for (const auto& q : catalogue["quantities"])
      if (q["key"] == key) return q;
    return json();
  };
  EXPECT_EQ(quantity("kr_n_per_m"), (json{{"key", "kr_n_per_m"},
                                          {"label", "kr"},
                                          {"unit_si", "N/m"},
                                          {"unit_display", "N/mm"},
                                          {"display_scale", 1e3}}));
  EXPECT_EQ(quantity("Ku_n_per_m5")["unit_display"], "GN/m⁵");
  ASSERT_EQ(catalogue["effects"].size(), effect_catalogue().size());
  for (const auto& effect : catalogue["effects"]) {
    SCOPED_TRACE(effect["id"].get<std::string>());
    ASSERT_TRUE(effect["magnitude"].is_object());
    EXPECT_FALSE(effect["magnitude"]["label"].get<std::string>().empty());
    EXPECT_FALSE(effect["magnitude"]["unit_si"].get<std::string>().empty());
  }
  const json& mass = catalogue["effects"][1];
  ASSERT_EQ(mass["id"], "drive_point_mass");
  EXPECT_EQ(mass["magnitude"], (json{{"name", "mr_kg"},
                                     {"label", "mr"},
                                     {"unit_si", "kg"},
                                     {"unit_display", "g"},
                                     {"display_scale", 1e-3}}));
}

TEST(EffectsCommand, ListsEveryEffectAndShowsOneWithUnitsAndRanges) {
  const auto list = run_hem("effects");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const auto& effect : effect_catalogue())
    EXPECT_TRUE(contains(list.out, std::string(effect.id)));
  const auto one = run_hem("effects entrained_air");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(contains(one.out, "V0_m3"));
  EXPECT_TRUE(contains(one.out, "cm³"));
  EXPECT_TRUE(contains(one.out, "\"effects\": {\"entrained_air\": {\"V0_m3\":"));
  const auto as_json = run_hem("effects force_sensor_lag --json");
  ASSERT_EQ(as_json.exit_code, 0) << as_json.err;
  const json parsed = json::parse(as_json.out);
  EXPECT_EQ(parsed["parameters"][0]["unit_display"], "µs");
  EXPECT_EQ(parsed["parameters"][0]["display_scale"], 1e-6);
  const auto unknown = run_hem("effects air");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(contains(unknown.err, "entrained_air"));
}

// Whether `text` names effects.md other than as a path (docs/effects.md). Plain string search:
// std::regex trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.
bool names_bare_effects_page(const std::string& text) {
  for (auto at = text.find("effects.md"); at != std::string::npos;
       at = text.find("effects.md", at + 1)) {
    if (at == 0 || text[at - 1] != '/') return true;
  }
  return false;
}

// The targets of the Markdown links [..](page.md) and [..](page.md#part) in `text`.
std::vector<std::string> page_links(const std::string& text) {
  std::vector<std::string> pages;
  for (auto at = text.find("]("); at != std::string::npos; at = text.find("](", at + 2)) {
    const auto end = text.find(')', at + 2);
    if (end == std::string::npos) break;
    std::string target = text.substr(at + 2, end - at - 2);
    target = target.substr(0, target.find('#'));
    const bool is_page = target.size() > 3 && target.ends_with(".md") &&
                         target.find_first_of(" \t\n") == std::string::npos;
    if (is_page) pages.push_back(target);
  }
  return pages;
}

bool points_outside(const std::string& text) {
  for (const char* place : {"../shared", "shared/data", "shared/docs", "HEM_SHARED_DIR"}) {
    if (text.find(place) != std::string::npos) return true;
  }
  return false;
}

TEST(EffectsCommand, HelpTextsPointToHemEffectsNotToAMissingFile) {
  for (const std::string command : {"--help", "diagnose --help", "effects --help"}) {
    const auto help = run_hem(command);
    ASSERT_EQ(help.exit_code, 0) << command;
    EXPECT_FALSE(names_bare_effects_page(help.out)) << command << ":\n" << help.out;
    EXPECT_TRUE(contains(help.out, "hem effects")) << command;
  }
}

// docs/effects.md holds what `hem effects --markdown` prints between its two markers.
TEST(Docs, EffectsPageIsTheCatalogue) {
  const std::string page = test::read_file(kSource / "docs" / "effects.md");
  const std::string begin = "<!-- begin: hem effects --markdown -->\n";
  const std::string end = "<!-- end: hem effects --markdown -->";
  const auto from = page.find(begin);
  const auto to = page.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  const auto generated = run_hem("effects --markdown");
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  EXPECT_EQ(page.substr(from + begin.size(), to - from - begin.size()), generated.out)
      << "regenerate docs/effects.md: the catalogue changed (see its README line)";
}

// Each link from one page of docs/ to another names a page that exists.
TEST(Docs, LinksBetweenPagesResolve) {
  int links = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "docs")) {
    for (const auto& page : page_links(test::read_file(entry.path()))) {
      ++links;
      EXPECT_TRUE(fs::exists(entry.path().parent_path() / page))
          << entry.path().filename() << " links to " << page;
    }
  }
  EXPECT_GT(links, 10);
}

// A clone has no ../shared beside it: nothing a user or a build reads may send there.
TEST(Docs, NothingSendsReadersOutsideTheRepository) {
  int files = 0;
  for (const auto* folder : {"docs", "web", "core", "server", "db", "docker", "tests/support"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kSource / folder)) {
      if (!entry.is_regular_file()) continue;
      ++files;
      const std::string text = test::read_file(entry.path());
      EXPECT_FALSE(points_outside(text)) << entry.path();
    }
  }
  EXPECT_GT(files, 100);
  for (const auto* file : {"CMakeLists.txt", "tests/CMakeLists.txt", "README.md"}) {
    EXPECT_FALSE(points_outside(test::read_file(kSource / file))) << file;
  }
}

TEST(HttpHelp, EffectsAndDocsAreServed) {
  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto client = server.client();
  const auto all = client.Get("/api/effects");
  ASSERT_TRUE(all);
  ASSERT_EQ(all->status, 200);
  EXPECT_EQ(json::parse(all->body), server::effect_catalogue_to_json());
  const auto one = client.Get("/api/effects/decoupler");
  ASSERT_TRUE(one);
  // Six of the rigid membrane, four more of the compliant one (optional).
  EXPECT_EQ(json::parse(one->body)["parameters"].size(), 10u);
  const auto missing = client.Get("/api/effects/air");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_TRUE(contains(missing->body, "entrained_air"));

  const auto pages = client.Get("/api/docs");
  ASSERT_TRUE(pages);
  std::set<std::string> names;
  // The parsed document outlives the loop (a range-for keeps only the outer temporary alive).
  const json listed = json::parse(pages->body);
  for (const auto& page : listed["pages"])
    names.insert(page["name"]);
  for (const auto* name : {"model", "effects", "diagnosis", "formats", "api"})
    EXPECT_TRUE(names.contains(name)) << name;
  const auto model = client.Get("/api/docs/model");
  ASSERT_TRUE(model);
  EXPECT_EQ(model->status, 200);
  EXPECT_TRUE(contains(model->get_header_value("Content-Type"), "text/markdown"));
  EXPECT_EQ(model->body, test::read_file(kSource / "docs" / "model.md"));
  const auto absent = client.Get("/api/docs/nothing-here");
  ASSERT_TRUE(absent);
  EXPECT_EQ(absent->status, 404);
  const auto climbing = client.Get("/api/docs/..%2FREADME");
  ASSERT_TRUE(climbing);
  EXPECT_EQ(climbing->status, 404);

  const json openapi = json::parse(client.Get("/api/openapi.json")->body);
  EXPECT_TRUE(openapi["paths"].contains("/api/effects"));
  EXPECT_TRUE(openapi["paths"].contains("/api/docs/{page}"));
}

}  // namespace
}  // namespace hem
