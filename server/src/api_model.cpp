// Stateless model endpoints: POST /api/simulate, GET /api/presets.

#include <cmath>

#include "api_errors.hpp"
#include "api_routes.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/finite_output.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/units.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/core_json.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/params_json.hpp"
#include "services/simulation_service.hpp"

namespace hem::server::http {
namespace {

// Bounds on one request's work: a dense equivalent-linear grid is cheap, a time-domain dwell
// costs about a millisecond.
constexpr std::size_t kMaxEquivalentLinearPoints = 200000;
constexpr std::size_t kMaxTimeDomainPoints = 2000;

// "params" (a hem-params object) or "preset" (a name), exactly one.
MountParams params_from_body(JsonObjectReader& body) {
  const auto* params = body.raw("params");
  const auto name = body.optional_string("preset");
  if ((params != nullptr) == name.has_value()) {
    throw InvalidInput("request body: give either params (hem-params v1) or preset");
  }
  if (name) return preset(*name).params;
  ParamsDocument document = params_from_json(*params, "params");
  return document.params.complete();
}

void simulate(const httplib::Request& req, httplib::Response& res) {
  const nlohmann::json request_json = json_body(req);
  JsonObjectReader body(request_json, "request body");
  const MountParams params = params_from_body(body);
  const auto amplitudes_mm = body.number_list("amplitudes_mm");
  std::vector<double> frequencies;
  if (const auto list = body.optional_number_list("frequencies_hz")) frequencies = *list;
  if (const auto range = body.optional_string("freq_hz")) {
    if (!frequencies.empty()) throw InvalidInput("request body: give frequencies_hz or freq_hz");
    // Counted before it is made: the grid's bound below must hold before the grid exists.
    if (range_point_count(*range, "freq_hz") >
        kMaxEquivalentLinearPoints / std::max<std::size_t>(amplitudes_mm.size(), 1)) {
      throw TooCostly("request body: freq_hz by amplitudes_mm asks for more than " +
                      std::to_string(kMaxEquivalentLinearPoints) + " points");
    }
    frequencies = parse_range(*range, "freq_hz");
  }
  const std::string method = body.optional_string("method").value_or("equivalent-linear");
  body.finish();
  if (amplitudes_mm.empty() || frequencies.empty()) {
    throw InvalidInput("request body: amplitudes_mm and frequencies need at least one value");
  }
  for (const double a : amplitudes_mm) {
    if (!(a > 0)) throw InvalidInput("request body: amplitudes_mm must be positive");
  }
  for (const double f : frequencies) {
    if (!(f > 0)) throw InvalidInput("request body: frequencies must be positive");
  }
  const std::size_t count = amplitudes_mm.size() * frequencies.size();
  if (method != "equivalent-linear" && method != "time-domain") {
    throw InvalidInput("request body: method must be equivalent-linear or time-domain");
  }
  const std::size_t limit =
      method == "time-domain" ? kMaxTimeDomainPoints : kMaxEquivalentLinearPoints;
  if (count > limit) {
    throw InvalidInput("request body: " + std::to_string(count) + " points asked, at most " +
                       std::to_string(limit) + " for " + method);
  }
  services::SimulationRequest request;
  request.params = params;
  for (const double a_mm : amplitudes_mm)
    request.amplitudes_m.push_back(units::mm_to_m(a_mm));
  request.frequencies_hz = frequencies;
  request.method = method;
  // The point count bounds the frequency-domain work; a time-domain dwell costs from a
  // millisecond to minutes with the model's stiffness, so its work is estimated and budgeted.
  request.cost_advice = "fewer points, or method equivalent-linear";
  const services::SimulationOutcome outcome =
      answer_model_errors_as_422([&] { return services::simulate_grid(request); });
  send_json(res, {{"method", outcome.method},
                  {"points", frf_points_to_json(outcome.points)},
                  {"warnings", outcome.warnings}});
}

void list_presets(const httplib::Request&, httplib::Response& res) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : presets()) {
    nlohmann::json entry = {{"name", p.name},
                            {"kind", to_string(p.kind)},
                            {"description", p.description},
                            {"params", params_to_json(p.params)}};
    if (p.params.Ap_m2 > 0) entry["fn_hz"] = natural_frequency_hz(p.params);
    list.push_back(std::move(entry));
  }
  send_json(res, {{"presets", list}});
}

}  // namespace

void register_model_routes(ApiRoutes& routes) {
  routes.add(Method::post, "/api/simulate", {},
             {.summary = "model FRF: params or preset, amplitudes_mm, frequencies_hz or freq_hz "
                         "LO:HI:STEP, method",
              .success = "{method, points}",
              .request_body = "{params | preset, amplitudes_mm, frequencies_hz | freq_hz, method}"},
             simulate);
  routes.add(Method::get, "/api/presets", {},
             {.summary = "the paper's samples as hem-params", .success = "{presets: [...]}"},
             list_presets);
}

}  // namespace hem::server::http
