// GET /api/openapi.json: every endpoint of the API, for scripts and for people. The paths come
// from the routes themselves (api_routes.hpp): each is described where it is registered.

#include <memory>

#include "api_routes.hpp"

namespace hem::server::http {
namespace {

using nlohmann::json;

json build(const json& paths) {
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "hem REST API"},
            {"version", HEM_VERSION},
            {"description",
             "Hydraulic engine mounts: stored samples and runs, dynamic stiffness, "
             "fixed points, identification, simulation, the virtual rig."}}},
          {"paths", paths},
          {"components",
           {{"schemas",
             {{"Error",
               {{"type", "object"},
                {"properties",
                 {{"error",
                   {{"type", "object"},
                    {"properties",
                     {{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}}}}}}}}}}},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace

void register_openapi_route(ApiRoutes& routes) {
  // Written once every route is added (this one last), before the server listens.
  auto document = std::make_shared<std::string>();
  routes.add(Method::get, "/api/openapi.json", {},
             {.summary = "this document", .success = "OpenAPI 3.0", .error_responses = false},
             [document](const httplib::Request&, httplib::Response& res) {
               res.set_content(*document, "application/json");
             });
  *document = build(routes.openapi_paths()).dump();
}

}  // namespace hem::server::http
