#include "hem_server/core_json.hpp"

#include <cmath>

#include "hem/measurement/dynamic_properties.hpp"
#include "hem/support/units.hpp"

namespace hem::server {

nlohmann::json frf_point_to_json(const FrfPoint& point) {
  const auto p = dynamic_properties(point.stiffness_n_per_m, point.frequency_hz);
  nlohmann::json out = {
      {"amplitude_mm", units::m_to_mm(point.amplitude_m)},
      {"frequency_hz", point.frequency_hz},
      {"k_n_per_mm", units::n_per_m_to_n_per_mm(p.inphase_n_per_m)},
      {"k2_n_per_mm", units::n_per_m_to_n_per_mm(p.quadrature_n_per_m)},
      {"modulus_n_per_mm", units::n_per_m_to_n_per_mm(p.modulus_n_per_m)},
      {"loss_angle_deg", units::rad_to_deg(p.loss_angle_rad)},
      {"damping_ns_per_mm", units::ns_per_m_to_ns_per_mm(p.damping_ns_per_m)},
  };
  if (point.k_uncertainty_n_per_m) {
    out["k_uncertainty_n_per_mm"] = units::n_per_m_to_n_per_mm(*point.k_uncertainty_n_per_m);
  }
  if (point.k2_uncertainty_n_per_m) {
    out["k2_uncertainty_n_per_mm"] = units::n_per_m_to_n_per_mm(*point.k2_uncertainty_n_per_m);
  }
  if (point.thd) out["thd"] = *point.thd;
  if (point.displacement_thd) out["displacement_thd"] = *point.displacement_thd;
  if (point.force_drift_n) out["force_drift_n"] = *point.force_drift_n;
  if (point.n_periods) out["n_periods"] = *point.n_periods;
  if (!point.flags.empty()) out["flags"] = point.flags;
  for (const auto& [key, value] : point.extra)
    out[key] = value;
  return out;
}

nlohmann::json frf_points_to_json(std::span<const FrfPoint> points) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& point : points)
    list.push_back(frf_point_to_json(point));
  return list;
}

double to_display_units(Property property, double value_in_si) {
  switch (property) {
    case Property::loss_angle:
      return units::rad_to_deg(value_in_si);
    case Property::damping:
      return units::ns_per_m_to_ns_per_mm(value_in_si);
    default:
      return units::n_per_m_to_n_per_mm(value_in_si);
  }
}

nlohmann::json fixed_points_to_json(const FixedPointReport& report) {
  nlohmann::json out = nlohmann::json::object();
  for (const Property property : kProperties) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& fp : report.of(property)) {
      const auto finite_or_null = [](double v) {
        return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
      };
      list.push_back({{"frequency_hz", fp.frequency_hz},
                      {"value", to_display_units(property, fp.value)},
                      {"spread_hz", fp.spread_hz},
                      {"crossings", fp.crossings},
                      {"frequency_uncertainty_hz", finite_or_null(fp.frequency_uncertainty_hz)},
                      {"value_uncertainty",
                       finite_or_null(to_display_units(property, fp.value_uncertainty))}});
    }
    out[std::string(1, fixed_point_label(property))] = list;
  }
  nlohmann::json amplitudes = nlohmann::json::array();
  for (const double a : report.amplitudes_m)
    amplitudes.push_back(units::m_to_mm(a));
  out["amplitudes_mm"] = amplitudes;
  out["message"] = report.message;
  return out;
}

}  // namespace hem::server
