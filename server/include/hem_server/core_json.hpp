#pragma once
// JSON of core types, in display units with the unit in every key (docs/formats.md): what the
// REST API sends and what the page plots.

#include <nlohmann/json.hpp>
#include <span>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/measurement.hpp"

namespace hem::server {

// {"amplitude_mm", "frequency_hz", "k_n_per_mm", "k2_n_per_mm", "modulus_n_per_mm",
//  "loss_angle_deg", "damping_ns_per_mm"} plus the uncertainties, thd, n_periods and flags the
// point has.
nlohmann::json frf_point_to_json(const FrfPoint& point);
nlohmann::json frf_points_to_json(std::span<const FrfPoint> points);

// docs/formats.md: {"P": [...], "Q": [...], "R": [...], "S": [...], "T": [...]}, each entry
// {"frequency_hz", "value", "spread_hz", "crossings", "frequency_uncertainty_hz",
// "value_uncertainty"}; value in N/mm (K, k, k'), degrees (phi), N s/mm (b); plus
// "amplitudes_mm" and "message".
nlohmann::json fixed_points_to_json(const FixedPointReport& report);
// A property's SI value in display units.
double to_display_units(Property property, double value_in_si);

}  // namespace hem::server
