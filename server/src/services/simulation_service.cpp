#include "services/simulation_service.hpp"

#include <cmath>

#include "hem/model/harmonic_balance.hpp"
#include "hem/support/error.hpp"
#include "hem/support/finite_output.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem/support/units.hpp"

namespace hem::server::services {

SimulationOutcome simulate_grid(const SimulationRequest& request) {
  const std::string& method = request.method;
  if (method != "equivalent-linear" && method != "time-domain") {
    throw InvalidInput("method must be equivalent-linear or time-domain, got '" + method + "'");
  }
  if (request.amplitudes_m.empty() || request.frequencies_hz.empty()) {
    throw InvalidInput("at least one amplitude and one frequency are needed");
  }
  for (const double a : request.amplitudes_m) {
    if (!(a > 0) || !std::isfinite(a)) throw InvalidInput("amplitudes must be positive");
  }
  for (const double f : request.frequencies_hz) {
    if (!(f > 0) || !std::isfinite(f)) throw InvalidInput("frequencies must be positive");
  }
  const bool time_domain = method == "time-domain";
  // The frequency-domain model of every term: the method itself, or the reference the time
  // domain is compared to (the describing function's error).
  const HarmonicBalanceModel frequency_domain(request.params);

  // The cost budget: the whole run estimated before the first dwell, and every dwell charged.
  StepBudget budget(request.max_steps > 0 ? request.max_steps : StepBudget::kDefaultLimitSteps,
                    request.cost_advice);
  TimeDomainOptions td_options = request.time_domain;
  if (time_domain) {
    double estimate = 0;
    for (const double a : request.amplitudes_m) {
      for (const double f : request.frequencies_hz)
        estimate += estimated_dwell_steps(request.params, f, a, td_options);
    }
    budget.require_estimate_within(estimate);
    td_options.budget = &budget;
  }

  SimulationOutcome out;
  out.method = method;
  if (time_domain) {
    out.extra_columns = {"thd", "n_periods", "settle_periods", "describing_function_error_rel"};
  }
  // The dwells are independent: integrated on every core, each into its own slot (the same
  // result for any number of threads).
  const std::size_t frequencies = request.frequencies_hz.size();
  std::vector<TimeDomainResult> dwells;
  if (time_domain) {
    dwells.resize(request.amplitudes_m.size() * frequencies);
    parallel_for(dwells.size(), [&](std::size_t i) {
      dwells[i] = simulate_dwell(request.params, request.frequencies_hz[i % frequencies],
                                 request.amplitudes_m[i / frequencies], td_options);
    });
  }
  int unsettled = 0;
  // Beside the time domain the frequency-domain model is only a reference: where its amplitude
  // solve fails (a membrane bottoming hard), the run goes on without the comparison.
  bool reference = true;
  for (const double a : request.amplitudes_m) {
    for (const double f : request.frequencies_hz) {
      FrfPoint point;
      point.amplitude_m = a;
      point.frequency_hz = f;
      if (!time_domain) {
        point.stiffness_n_per_m = frequency_domain.stiffness(f, a);
      } else {
        const auto& dwell = dwells[out.points.size()];
        point.stiffness_n_per_m = dwell.stiffness_n_per_m;
        point.extra = {{"thd", dwell.total_harmonic_distortion},
                       {"n_periods", td_options.recorded_periods},
                       {"settle_periods", dwell.summary.settle_periods}};
        if (reference) {
          try {
            const std::complex<double> k_fd = frequency_domain.stiffness(f, a);
            const double error = std::abs(dwell.stiffness_n_per_m - k_fd) / std::abs(k_fd);
            point.extra["describing_function_error_rel"] = error;
            if (error > out.worst_describing_function_error) {
              out.worst_describing_function_error = error;
              out.worst_frequency_hz = f;
              out.worst_amplitude_m = a;
            }
          } catch (const NumericalFailure&) {
            reference = false;
          }
        }
        if (!dwell.summary.converged) ++unsettled;
      }
      out.points.push_back(std::move(point));
    }
  }
  if (time_domain && !reference) {
    for (auto& p : out.points)
      p.extra.erase("describing_function_error_rel");
    out.extra_columns.pop_back();
    out.worst_describing_function_error = -1;
  }
  require_finite(out.points);
  if (unsettled > 0) {
    out.warnings.push_back(std::to_string(unsettled) + " dwell(s) did not settle to the tolerance");
  }
  return out;
}

}  // namespace hem::server::services
