// GET /api/paper/figures: the numbers the paper prints for its figures (measured extrema and
// mean levels of K), which the dashboard marks beside the curves of its Fig. 5.

#include "api_routes.hpp"
#include "hem/model/paper_figures.hpp"

namespace hem::server::http {

void register_paper_routes(ApiRoutes& routes) {
  routes.add(
      Method::get, "/api/paper/figures", {},
      {.summary = "the numbers the paper prints for its figures: per number figure, kind, label, "
                  "property K, modulus_n_per_mm and frequency_hz (an extremum) or from_hz, to_hz "
                  "(a mean level)",
       .success = "{source, numbers: [...]}",
       .error_responses = false},
      [](const httplib::Request&, httplib::Response& res) {
        nlohmann::json numbers = nlohmann::json::array();
        for (const auto& n : paper_figure_numbers()) {
          nlohmann::json j{{"figure", n.figure},
                           {"kind", n.kind},
                           {"label", n.label},
                           {"property", "K"},
                           {"modulus_n_per_mm", n.modulus_n_per_mm}};
          if (n.from_hz == n.to_hz) {
            j["frequency_hz"] = n.from_hz;
          } else {
            j["from_hz"] = n.from_hz;
            j["to_hz"] = n.to_hz;
          }
          numbers.push_back(j);
        }
        send_json(res, {{"source", "R. Fan, Z. Lu, J. Sound Vib. 305 (2007) 703-727, Section 2.2"},
                        {"numbers", numbers}});
      });
}

}  // namespace hem::server::http
