// Safe output (issue 29, item 6), on a real server on loopback and a real file: the security
// headers on every answer, SVG that stays XML whatever a stored name holds, text fields bounded
// and free of control characters at input, CSV cells that a spreadsheet cannot run, and a
// database that is not hem's refused by `hem serve` with exit 2.

#include <sqlite3.h>

#include <fstream>
#include <string>

#include "api_error_reply.hpp"
#include "hem/io/csv_safety.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem_db/store.hpp"
#include "http_test_server.hpp"

namespace hem::server {
namespace {

using nlohmann::json;
using test::api_error;
using test::TestServer;

const std::string kHemFrf =
    "# hem-frf v1\namplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm\n"
    "0.1,10,250,40\n0.1,20,260,50\n0.1,30,270,60\n1,10,240,42\n1,20,262,48\n1,30,280,58\n";

TEST(OutputSafety, EveryAnswerCarriesTheSecurityHeaders) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const httplib::Result answers[] = {
      c.Get("/api/health"),                                        // JSON
      c.Get("/"),                                                  // the dashboard
      c.Get("/js/app-does-not-exist.js"),                          // 404 of a file
      c.Get("/api/samples/x"),                                     // 400
      c.Post("/api/samples", "{}", "text/plain"),                  // 415
      c.Get("/api/health", {{"Host", "evil.example"}}),            // 421, before routing
      c.Post("/api/simulate", "[1111111111", "application/json"),  // 400
  };
  for (const auto& r : answers) {
    ASSERT_TRUE(r);
    EXPECT_EQ(r->get_header_value("Content-Security-Policy"),
              "default-src 'self'; frame-ancestors 'none'")
        << r->status;
    EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff") << r->status;
    EXPECT_EQ(r->get_header_value("Referrer-Policy"), "no-referrer") << r->status;
    EXPECT_EQ(r->get_header_value("X-Frame-Options"), "DENY") << r->status;
  }
  EXPECT_EQ(answers[5]->status, 421);
}

TEST(OutputSafety, AStoredNameWithControlCharactersStillGivesValidSvg) {
  // A name stored before names were checked (or by another client of the file).
  const auto database = test::scratch_dir() / "hem.sqlite";
  long long id = 0;
  {
    db::Store store(database);
    db::NewSample sample;
    sample.name = std::string("a\x01<b>\x1F & \x7F") + "c\xFF";
    id = store.create_sample(sample).id;
  }
  TestServer server(test::options_at(database));
  auto c = server.client();
  const std::string base = "/api/samples/" + std::to_string(id);
  ASSERT_EQ(c.Post(base + "/runs?file_name=r.csv", kHemFrf, "text/csv")->status, 201);
  for (const char* property : {"K", "k", "phi"}) {
    const auto svg = c.Get(base + "/plots/" + property + ".svg");
    ASSERT_EQ(svg->status, 200) << svg->body;
    EXPECT_TRUE(test::is_well_formed_xml(svg->body)) << svg->body.substr(0, 400);
    EXPECT_TRUE(test::contains(svg->body, "a\xEF\xBF\xBD&lt;b&gt;")) << svg->body.substr(0, 400);
  }
}

TEST(OutputSafety, TextFieldsAreBoundedAndFreeOfControlCharacters) {
  TestServer server(test::scratch_options());
  auto c = server.client();
  const auto post = [&](const json& body) {
    return c.Post("/api/samples", body.dump(), "application/json");
  };
  // At the limits: 200 characters of a name (400 bytes of ü), 64 KiB of notes with lines.
  std::string umlauts;
  for (int i = 0; i < 200; ++i)
    umlauts += "\xC3\xBC";
  std::string notes(64 * 1024, 'n');
  notes[10] = '\n';
  notes[11] = '\t';
  const auto created = post({{"name", umlauts}, {"notes", notes}});
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string path =
      "/api/samples/" + std::to_string(test::json_of(created)["id"].get<int>());
  const struct {
    json body;
    const char* message;
  } refused[] = {
      {{{"name", std::string(201, 'x')}}, "request body: name is 201 characters long, at most 200"},
      {{{"name", "s"}, {"notes", notes + "n"}},
       "request body: notes is 65537 bytes long, at most 65536"},
      {{{"name", "a\x01z"}},
       "request body: name holds a control character (U+0001 at character 2); only tab is "
       "allowed"},
      {{{"name", "two\nlines"}},
       "request body: name holds a control character (U+000A at character 4); only tab is "
       "allowed"},
      {{{"name", "s"}, {"notes", std::string("bell\x07")}},
       "request body: notes holds a control character (U+0007 at character 5); only tab, line "
       "feed and return are allowed"},
  };
  for (const auto& each : refused) {
    const auto e = api_error(post(each.body));
    EXPECT_EQ(e.status, 400) << each.message;
    EXPECT_EQ(e.message, each.message);
  }
  // PATCH takes the same checks; the sample keeps its name.
  EXPECT_EQ(
      api_error(c.Patch(path, json{{"name", std::string(300, 'y')}}.dump(), "application/json"))
          .message,
      "request body: name is 300 characters long, at most 200");
  EXPECT_EQ(test::json_of(c.Get(path))["name"], umlauts);
  // An upload's file name, a model's label, a rig sample's name.
  auto e =
      api_error(c.Post(path + "/runs?file_name=" + std::string(256, 'f'), kHemFrf, "text/csv"));
  EXPECT_EQ(e.message, "query: file_name is 256 characters long, at most 255");
  e = api_error(c.Post(path + "/models",
                       json{{"params", "x"}, {"label", std::string(201, 'l')}}.dump(),
                       "application/json"));
  EXPECT_EQ(e.message, "request body: label is 201 characters long, at most 200");
  e = api_error(c.Post("/api/rig", json{{"preset", "sample1"}, {"name", "\x1B[31mred"}}.dump(),
                       "application/json"));
  EXPECT_EQ(e.status, 400);
  EXPECT_TRUE(test::contains(e.message, "request body: name holds a control character (U+001B"));
  EXPECT_EQ(test::json_of(c.Get("/api/samples"))["samples"].size(), 1u);
}

TEST(OutputSafety, CsvCellsCannotBeRunAsFormulas) {
  EXPECT_EQ(csv_safe_cell("=HYPERLINK(\"http://x\")"), "'=HYPERLINK(\"http://x\")");
  for (const char* formula : {"+A1", "-A1", "@SUM(A1)", "\tx", "\rx", "+-1", "-"})
    EXPECT_EQ(csv_safe_cell(formula), std::string("'") + formula) << formula;
  for (const char* kept : {"-1.5", "+3e-4", "-0", "12", "name", "", "a=b"})
    EXPECT_EQ(csv_safe_cell(kept), kept) << kept;
  EXPECT_EQ(csv_safe_line("# sample: S1,=1+1,-2"), "# sample: S1,'=1+1,-2");
  EXPECT_EQ(csv_safe_line("# note: one\r\n@two"), "# note: one  @two");  // one row
  // What hem writes: metadata and extra column names of a hem-frf file.
  FrfCsvOptions options;
  options.metadata = {{"sample", "S1,=cmd|' /C calc'!A0"}, {"operator", "two\n=lines"}};
  std::ostringstream out;
  write_frf_csv(out, {}, options);
  EXPECT_TRUE(test::contains(out.str(), "# sample: S1,'=cmd|' /C calc'!A0\n")) << out.str();
  EXPECT_TRUE(test::contains(out.str(), "# operator: two =lines\n")) << out.str();
}

// A path with %0A (or any control character) cannot write a log line of its own: the log has
// one line a request, the client's bytes escaped.
TEST(OutputSafety, ALogLineCannotBeForged) {
  std::ostringstream log;
  auto options = test::scratch_options();
  options.log = &log;
  {
    TestServer server(options);
    auto c = server.client();
    c.Get("/api/x%0A2026-12-24T00:00:00Z%20127.0.0.1%20DELETE%20/api/samples/1%20204%200");
    c.Get("/api/y%0D%1B%5C");
  }
  std::istringstream lines(log.str());
  int requests = 0;
  for (std::string line; std::getline(lines, line);) {
    EXPECT_FALSE(line.starts_with("2026-12-24T00:00:00Z")) << line;  // no forged line
    if (line.find(" GET /api/") != std::string::npos) ++requests;
  }
  EXPECT_GE(requests, 2);
  EXPECT_TRUE(test::contains(log.str(), "GET /api/x\\x0A2026-12-24T00:00:00Z 127.0.0.1 DELETE"))
      << log.str();
  EXPECT_TRUE(test::contains(log.str(), "GET /api/y\\x0D\\x1B\\\\ 404")) << log.str();
}

TEST(OutputSafety, ServeRefusesADatabaseItCannotUseWithExit2) {
  const auto dir = test::scratch_dir();
  const auto other = dir / "other.sqlite";
  sqlite3* connection = nullptr;  // as another program writes it: a rollback journal
  ASSERT_EQ(sqlite3_open(other.c_str(), &connection), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(connection, "CREATE TABLE users (id INTEGER PRIMARY KEY)", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(connection);
  const auto corrupt = dir / "corrupt.sqlite";
  test::write_file(corrupt, std::string(4096, 'x'));
  const auto newer = dir / "newer.sqlite";
  {
    db::Store store(newer);
    store.connection().execute("PRAGMA user_version = 999");
  }
  const struct {
    std::filesystem::path path;
    std::string says;
  } cases[] = {{other, "is not hem's: it holds 1 table(s), such as 'users'"},
               {corrupt, "cannot use the database " + corrupt.string() + ": " +
                             "executing SQL: file is not a database"},
               {newer, "has schema version 999, newer than"}};
  for (const auto& each : cases) {
    const auto before = test::read_file(each.path);
    const auto result =
        test::run_hem("serve --port 0 --no-demo --db \"" + each.path.string() + "\"");
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_TRUE(test::contains(result.err, "hem serve: error: ")) << result.err;
    EXPECT_TRUE(test::contains(result.err, each.path.string())) << result.err;
    EXPECT_TRUE(test::contains(result.err, each.says)) << result.err;
    EXPECT_EQ(test::read_file(each.path), before) << each.path;  // neither migrated nor seeded
  }
}

}  // namespace
}  // namespace hem::server
