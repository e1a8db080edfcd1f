// GET /api/effects and GET /api/effects/{id}: the effect catalogue of the core, for scripts and
// for the dashboard, which builds its effect forms and help pages from it.

#include <string>

#include "hem/effect_catalogue.hpp"
#include "hem_server/effect_catalogue_json.hpp"
#include "http_common.hpp"

namespace hem::server::http {

void register_effects_routes(httplib::Server& server) {
  // The catalogue is constant data: its JSON is made once.
  server.Get("/api/effects", [body = effect_catalogue_to_json().dump()](const httplib::Request&,
                                                                        httplib::Response& res) {
    res.set_content(body, "application/json");
  });
  server.Get(R"(/api/effects/([a-z_]+))", [](const httplib::Request& req, httplib::Response& res) {
    send_json(res, effect_info_to_json(effect_info(req.matches[1].str())));
  });
}

}  // namespace hem::server::http
