// GET /api/paper/figures: the numbers the paper prints for its figures (measured extrema and
// mean levels of K), which the dashboard marks beside the curves of its Fig. 5.

#include "hem/paper_figures.hpp"
#include "http_common.hpp"

namespace hem::server::http {

void register_paper_routes(httplib::Server& server) {
  server.Get("/api/paper/figures", [](const httplib::Request&, httplib::Response& res) {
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
