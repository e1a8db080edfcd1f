// GET /api/effects and GET /api/effects/{id}: the effect catalogue of the core, for scripts and
// for the dashboard, which builds its effect forms and help pages from it.

#include <string>

#include "api_routes.hpp"
#include "hem/model/effect_catalogue.hpp"
#include "hem_server/effect_catalogue_json.hpp"

namespace hem::server::http {

void register_effects_routes(ApiRoutes& routes) {
  // The catalogue is constant data: its JSON is made once.
  routes.add(
      Method::get, "/api/effects", {},
      {.summary = "what the paper's model leaves out: per effect id, label, kind, text, "
                  "law, range, parameters (key, units SI and typed, display_scale, "
                  "typical_si, default_si) and the diagnosis's magnitude (name, label, units); "
                  "and the quantities: the base parameters' units; as hem effects --json",
       .success = "{effects: [...], quantities: [...]}",
       .error_responses = false},
      [body = effect_catalogue_to_json().dump()](const httplib::Request&, httplib::Response& res) {
        res.set_content(body, "application/json");
      });
  routes.add(Method::get, "/api/effects/{id}", {matching("id", "[a-z_]+", "drive_point_mass")},
             {.summary = "one effect of the catalogue", .success = "the effect"},
             [](const httplib::Request& req, httplib::Response& res) {
               send_json(res, effect_info_to_json(effect_info(req.matches[1].str())));
             });
}

}  // namespace hem::server::http
