#include "hem/model/paper_search.hpp"

#include <cmath>
#include <complex>
#include <string>

#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {

PaperSearchResult paper_search_fluid_amplitude(const EquivalentLinearModel& model,
                                               double frequency_hz, double amplitude_m,
                                               double step_m, std::int64_t max_steps) {
  if (!(step_m > 0) || !std::isfinite(step_m)) {
    throw InvalidInput("search step must be positive and finite");
  }
  // Fig. 10 of the paper: Y2 starts at zero and grows by the step until the amplitude it
  // implies, |Hf(Y2)| Y1, no longer exceeds it. |Hf|^2 = E^2 / ((1 - l^2)^2 + g^2) with
  // g = C l / wn + D Y2 l^2 (Eq. 23) is evaluated in real arithmetic, so the baseline is as
  // fast as the method allows.
  const auto& c = model.coefficients();
  const double lambda = units::hz_to_rad_per_s(frequency_hz) / c.omega_n_rad_per_s;
  const double a2 = (1 - lambda * lambda) * (1 - lambda * lambda);
  const double laminar = c.C_per_s * lambda / c.omega_n_rad_per_s;
  const double local = c.D_per_m * lambda * lambda;
  const double target2 = c.E * c.E * amplitude_m * amplitude_m;
  for (std::int64_t k = 0; k <= max_steps; ++k) {
    const double y2 = static_cast<double>(k) * step_m;
    const double g = laminar + local * y2;
    if (target2 <= y2 * y2 * (a2 + g * g)) return {y2, k};  // |Hf| Y1 <= Y2
  }
  throw NumericalFailure("the paper's search did not reach the fluid amplitude in " +
                         std::to_string(max_steps) + " steps");
}

}  // namespace hem
