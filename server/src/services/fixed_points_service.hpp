#pragma once
// The fixed points P, Q, R, S, T of measured curves (Fan & Lu 2007, Section 2.3), for
// `hem fixed-points --json` and GET /api/samples/{id}/fixed-points alike: one report, one JSON.

#include <nlohmann/json.hpp>
#include <span>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/measurement.hpp"

namespace hem::server::services {

// The stable fields of core_json.hpp's fixed_points_to_json, with each point's member
// crossings, the band and what was left out.
nlohmann::json fixed_points_json(const FixedPointReport& report);

struct FixedPointsOutcome {
  FixedPointReport report;
  nlohmann::json json;
};

// Throws InvalidInput for points that cannot be taken (fewer than two amplitudes, a point that
// is not finite).
FixedPointsOutcome find_fixed_points_of(std::span<const FrfPoint> points,
                                        const FixedPointOptions& options = {});

}  // namespace hem::server::services
