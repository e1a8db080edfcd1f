#pragma once
// Internal to the HTTP server: the API's routes, each registered together with its OpenAPI
// description. A route is declared once, by its OpenAPI path ("/api/samples/{id}/runs") and the
// type of each path parameter; the regular expression httplib matches is made from that
// declaration, so the document GET /api/openapi.json serves cannot describe a route that does
// not exist, nor miss one that does (tests/server/test_openapi_routes.cpp asks every described
// route for an answer).

#include <string>
#include <vector>

#include "http_common.hpp"

namespace hem::server::http {

enum class Method { get, post, patch, put, delete_ };
std::string_view to_string(Method method);  // lower case, as OpenAPI writes it

// A {name} in a route's path: what it matches, as a regular expression without groups, and an
// example value for the document and for the test that calls every route.
struct PathParameter {
  std::string name;
  std::string type;                 // OpenAPI schema type: "integer" or "string"
  std::string pattern;              // what the path segment matches
  std::vector<std::string> values;  // the allowed values, when they are a closed list
  std::string example;
};
PathParameter integer_parameter(std::string name);  // a positive whole number (a stored id)
PathParameter one_of(std::string name, std::vector<std::string> values);
PathParameter matching(std::string name, std::string pattern, std::string example);

struct QueryParameter {
  std::string name;
  std::string description;
};

struct Operation {
  std::string summary;
  std::string success;  // what a successful answer holds
  int success_status = 200;
  bool error_responses = true;  // 400/401/404/413/415 described
  std::vector<QueryParameter> query = {};
  std::string request_body = {};  // what the body holds, when the route reads one
};

struct Route {
  Method method;
  std::string path;  // OpenAPI path
  std::vector<PathParameter> parameters;
  Operation operation;
};

// The query of a paged list (services/list_service.hpp): limit, offset, cursor, sort, and for
// the sample list its filters.
std::vector<QueryParameter> page_query(bool samples = false);

class ApiRoutes {
 public:
  explicit ApiRoutes(httplib::Server& server) : server_(server) {}

  // Registers `handler` for `method` on `path` and records its description. Every {name} of the
  // path must be declared in `parameters` (else std::logic_error: a programming mistake found at
  // start-up, not a caller's).
  void add(Method method, std::string path, std::vector<PathParameter> parameters,
           Operation operation, httplib::Server::Handler handler);

  const std::vector<Route>& routes() const { return routes_; }
  // The OpenAPI "paths" object of every route added so far.
  nlohmann::json openapi_paths() const;

  // The regular expression httplib matches for an OpenAPI path (exposed for the tests).
  static std::string pattern(const std::string& path, const std::vector<PathParameter>& parameters);

 private:
  httplib::Server& server_;
  std::vector<Route> routes_;
};

}  // namespace hem::server::http
