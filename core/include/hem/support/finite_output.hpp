#pragma once
// The last check before a result leaves hem: every number a CSV row or a JSON answer promises
// must be a finite number. The methods refuse the inputs they cannot take; this guard turns
// whatever slips past them into an error naming the point, instead of a file that says "nan"
// (JSON would even print null) and a caller that exits 0.

#include <span>

#include "hem/measurement/measurement.hpp"

namespace hem {

// Throws NumericalFailure ("the point at 1 mm, 16 Hz has a non-finite k2_uncertainty (nan)")
// unless amplitude, frequency, K* and every optional and extra value of every point is finite.
void require_finite(std::span<const FrfPoint> points);

// The same for recorded signals: amplitude, frequency and every sample.
void require_finite(std::span<const DwellSignals> dwells);

}  // namespace hem
