// The OpenAPI document and the routes are one declaration (server/src/api_routes.hpp): every
// route the document describes answers on a real server (not with the router's "no endpoint"),
// and the regular expressions made from the declarations are the ones the routes were written
// with before.

#include <httplib.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "api_routes.hpp"
#include "http_test_server.hpp"

namespace hem {
namespace {

using nlohmann::json;
using server::http::ApiRoutes;
using server::http::integer_parameter;
using server::http::matching;
using server::http::one_of;

bool is_router_not_found(const httplib::Result& r) {
  if (r->status != 404) return false;
  const json body = json::parse(r->body, nullptr, false);
  return body.is_object() && body.contains("error") &&
         body["error"].value("message", "").rfind("no endpoint", 0) == 0;
}

// The path with each {name} replaced by the example of its declared parameter.
std::string concrete_path(const std::string& path, const json& parameters) {
  std::string out = path;
  for (const auto& p : parameters) {
    if (p["in"] != "path") continue;
    std::string placeholder(1, '{');
    placeholder += p["name"].get<std::string>();
    placeholder += '}';
    const std::string example =
        p["example"].is_string() ? p["example"].get<std::string>() : p["example"].dump();
    const auto at = out.find(placeholder);
    if (at == std::string::npos) throw std::runtime_error(path + ": no " + placeholder);
    out.replace(at, placeholder.size(), example);
  }
  return out;
}

httplib::Result call(httplib::Client& client, const std::string& method, const std::string& path) {
  if (method == "get") return client.Get(path);
  if (method == "post") return client.Post(path, "{}", "application/json");
  if (method == "patch") return client.Patch(path, "{}", "application/json");
  if (method == "put") return client.Put(path, "{}", "application/json");
  if (method == "delete") return client.Delete(path);
  throw std::runtime_error("unknown method " + method);
}

TEST(OpenApiRoutes, EveryDescribedRouteAnswers) {
  test::TestServer server(test::options_at(test::scratch_dir() / "hem.sqlite"));
  auto client = server.client();
  // Sample 1 exists, so that the routes below it reach their handlers' own work.
  const auto created =
      client.Post("/api/samples", R"({"name": "r", "kind": "rubber"})", "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201) << created->body;

  const json document = test::json_of(client.Get("/api/openapi.json"));
  ASSERT_EQ(document["openapi"], "3.0.3");
  const json& paths = document["paths"];
  // Deletes last: what they remove, the other routes are called on.
  std::vector<std::pair<std::string, std::string>> operations;
  for (const auto& [path, item] : paths.items()) {
    for (const auto& [method, operation] : item.items()) {
      if (method == "parameters") continue;
      EXPECT_TRUE(operation.contains("summary")) << method << " " << path;
      EXPECT_TRUE(operation["responses"].is_object()) << method << " " << path;
      operations.emplace_back(method, path);
    }
  }
  std::stable_partition(operations.begin(), operations.end(),
                        [](const auto& o) { return o.first != "delete"; });
  // Every area of the API is there (the dashboard hides what the document does not list).
  EXPECT_GE(operations.size(), 30u);
  for (const auto* path :
       {"/api/health", "/api/samples/{id}/plots/{property}.svg", "/api/samples/{id}/diagnose",
        "/api/jobs/{id}", "/api/rig", "/api/simulate", "/api/effects/{id}", "/api/openapi.json"}) {
    EXPECT_TRUE(paths.contains(path)) << path;
  }

  for (const auto& [method, path] : operations) {
    const json parameters = paths[path].value("parameters", json::array());
    const std::string url = concrete_path(path, parameters);
    const auto answer = call(client, method, url);
    ASSERT_TRUE(answer) << method << " " << url;
    EXPECT_FALSE(is_router_not_found(answer)) << method << " " << url << ": " << answer->body;
    EXPECT_LT(answer->status, 500) << method << " " << url << ": " << answer->body;
  }

  // What the document does not describe, the router does not serve: the check above can fail.
  const auto undescribed = client.Get("/api/samples/1/undescribed");
  ASSERT_TRUE(undescribed);
  EXPECT_TRUE(is_router_not_found(undescribed)) << undescribed->body;
  const auto wrong_method = client.Put("/api/samples", "{}", "application/json");
  ASSERT_TRUE(wrong_method);
  EXPECT_TRUE(is_router_not_found(wrong_method)) << wrong_method->body;
}

TEST(OpenApiRoutes, PatternsAreMadeFromTheDeclaredParameters) {
  EXPECT_EQ(ApiRoutes::pattern("/api/samples/{id}/plots/{property}.svg",
                               {integer_parameter("id"), one_of("property", {"K", "k", "phi"})}),
            R"(/api/samples/(\d+)/plots/(K|k|phi)\.svg)");
  EXPECT_EQ(ApiRoutes::pattern("/api/jobs/{id}", {matching("id", "[A-Za-z0-9]+", "j1")}),
            R"(/api/jobs/([A-Za-z0-9]+))");
  EXPECT_EQ(ApiRoutes::pattern("/api/openapi.json", {}), R"(/api/openapi\.json)");
  // A placeholder without its declaration, or a declaration without its placeholder, is a
  // mistake found when the server starts.
  EXPECT_THROW(ApiRoutes::pattern("/api/samples/{id}", {}), std::logic_error);
  EXPECT_THROW(ApiRoutes::pattern("/api/samples", {integer_parameter("id")}), std::logic_error);
  EXPECT_THROW(ApiRoutes::pattern("/api/samples/{id", {integer_parameter("id")}), std::logic_error);
}

TEST(OpenApiRoutes, ARouteRegisteredTwiceIsRefused) {
  httplib::Server http;
  ApiRoutes routes(http);
  const auto ok = [](const httplib::Request&, httplib::Response&) {};
  routes.add(server::http::Method::get, "/api/x/{id}", {integer_parameter("id")},
             {.summary = "x", .success = "x"}, ok);
  EXPECT_THROW(routes.add(server::http::Method::get, "/api/x/{id}", {integer_parameter("id")},
                          {.summary = "x", .success = "x"}, ok),
               std::logic_error);
  routes.add(server::http::Method::post, "/api/x/{id}", {integer_parameter("id")},
             {.summary = "x", .success = "x"}, ok);
  const json paths = routes.openapi_paths();
  ASSERT_TRUE(paths.contains("/api/x/{id}"));
  EXPECT_TRUE(paths["/api/x/{id}"].contains("get"));
  EXPECT_TRUE(paths["/api/x/{id}"].contains("post"));
  EXPECT_EQ(paths["/api/x/{id}"]["parameters"][0]["schema"]["type"], "integer");
}

}  // namespace
}  // namespace hem
