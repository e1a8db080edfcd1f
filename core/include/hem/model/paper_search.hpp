#pragma once
// The paper's own way of finding Y2 (Fan & Lu 2007, Section 3.1, Fig. 10): raise Y2 from zero
// in fixed steps until |Hf(Y2)| Y1 <= Y2. Its precision is its step and its cost grows as
// 1 / step. Kept as the baseline that the exact solve is benchmarked and cross-checked against.

#include <cstdint>

#include "hem/model/equivalent_linear.hpp"

namespace hem {

struct PaperSearchResult {
  double fluid_amplitude_m = 0;  // the first Y2 on the grid k * step with |Hf| Y1 <= Y2
  std::int64_t steps = 0;        // grid points visited
};

// Throws InvalidInput if step_m is not positive and finite, NumericalFailure if max_steps is
// exhausted.
PaperSearchResult paper_search_fluid_amplitude(const EquivalentLinearModel& model,
                                               double frequency_hz, double amplitude_m,
                                               double step_m,
                                               std::int64_t max_steps = 10'000'000'000LL);

}  // namespace hem
