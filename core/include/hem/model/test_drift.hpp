#pragma once
// The mount at one moment of its test, for the test_drift nuisance
// (core/src/effects/test_drift.cpp): kr and the fluid's viscosity as they were at that dwell, the
// drift itself removed.

#include <optional>

#include "hem/model/params.hpp"

namespace hem {

// `params` at `test_position` (-1/2: the first dwell of the test, 1/2: the last); `params`
// itself where it carries no test_drift or the position is unknown.
MountParams drifted_to(const MountParams& params, std::optional<double> test_position);

// Whether the parameters carry a drift through the test.
inline bool drifts_through_test(const MountParams& params) {
  return params.effects.test_drift.has_value();
}

}  // namespace hem
