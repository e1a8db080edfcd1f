#include "services/fixed_points_service.hpp"

#include <cmath>

#include "hem/support/units.hpp"
#include "hem_server/core_json.hpp"

namespace hem::server::services {
namespace {

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

}  // namespace

// The stable fields (core_json.hpp) plus what a person checking a
// fixed point wants: each member crossing, the band, what was left out.
nlohmann::json fixed_points_json(const FixedPointReport& report) {
  nlohmann::json json = fixed_points_to_json(report);
  for (const Property property : kProperties) {
    auto& list = json[std::string(1, fixed_point_label(property))];
    const auto& points = report.of(property);
    for (std::size_t i = 0; i < points.size() && i < list.size(); ++i) {
      list[i]["property"] = std::string(to_string(property));
      list[i]["closed_form"] = points[i].closed_form;
      nlohmann::json members = nlohmann::json::array();
      for (const auto& c : points[i].members) {
        members.push_back({{"amplitude_a_mm", units::m_to_mm(c.amplitude_a_m)},
                           {"amplitude_b_mm", units::m_to_mm(c.amplitude_b_m)},
                           {"frequency_hz", c.frequency_hz},
                           {"value", to_display_units(property, c.value)},
                           {"frequency_uncertainty_hz", finite_or_null(c.frequency_uncertainty_hz)},
                           {"value_uncertainty",
                            finite_or_null(to_display_units(property, c.value_uncertainty))}});
      }
      list[i]["members"] = members;
    }
  }
  json["lo_hz"] = report.lo_hz;
  json["hi_hz"] = report.hi_hz;
  json["coincident_stretches"] = report.coincident_stretches;
  json["shallow_crossings"] = report.shallow_crossings;
  json["units"] = {{"frequency_hz", "Hz"}, {"P", "N/mm"},   {"Q", "N/mm"},          {"R", "deg"},
                   {"S", "N/mm"},          {"T", "N s/mm"}, {"amplitudes_mm", "mm"}};
  return json;
}

FixedPointsOutcome find_fixed_points_of(std::span<const FrfPoint> points,
                                        const FixedPointOptions& options) {
  FixedPointsOutcome out;
  out.report = find_fixed_points(points, options);
  out.json = fixed_points_json(out.report);
  return out;
}

}  // namespace hem::server::services
