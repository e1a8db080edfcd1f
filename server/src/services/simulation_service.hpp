#pragma once
// The model's dynamic stiffness on a grid of amplitudes and frequencies, for `hem simulate` and
// POST /api/simulate alike (same points, same warnings, same cost budget).
//
// Methods: "equivalent-linear" (the default) is the frequency-domain model of every term: the
// paper's equivalent-linear closed forms (Eqs. 18-24) where the parameters hold no nonlinear
// effect, else the one-harmonic balance of harmonic_balance.hpp, so any params file the
// diagnosis writes simulates; "time-domain" integrates the nonlinear model to its periodic
// state, each point with its distortion, settling and the describing function's error.

#include <string>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"
#include "hem/model/time_domain.hpp"

namespace hem::server::services {

struct SimulationRequest {
  MountParams params;
  std::vector<double> amplitudes_m;
  std::vector<double> frequencies_hz;
  std::string method = "equivalent-linear";
  TimeDomainOptions time_domain;  // its budget is set by the service
  double max_steps = 0;           // RK4 steps the run may take (0: StepBudget's default)
  std::string cost_advice;        // ends a TooCostly message: what the caller can change
};

struct SimulationOutcome {
  std::string method;
  std::vector<FrfPoint> points;            // amplitude-major, as requested
  std::vector<std::string> extra_columns;  // of the points' `extra`, in CSV order
  std::vector<std::string> warnings;       // for a person (dwells that did not settle)
  // time-domain: the largest |K*td - K*fd| / |K*fd| and where (negative when not computed).
  double worst_describing_function_error = -1;
  double worst_frequency_hz = 0, worst_amplitude_m = 0;
};

// Throws InvalidInput (an unknown method, no amplitude or frequency, a value not positive),
// TooCostly when the time-domain work would exceed the budget, NumericalFailure when the model
// cannot give a finite answer.
SimulationOutcome simulate_grid(const SimulationRequest& request);

}  // namespace hem::server::services
