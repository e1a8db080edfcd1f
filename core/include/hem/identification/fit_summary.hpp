#pragma once
// How a least-squares fit ended, shaped like Ceres' Solver::Summary (ceres/solver.h), for every
// fit hem makes (fit_model, which the global fit of the identification and the diagnosis both
// use). Callers check `usable` before they use a fit's parameters, and `converged` before they
// call its uncertainties those of an optimum.

#include <string>

namespace hem {

struct FitSummary {
  // Ceres' TerminationType: CONVERGENCE (a tolerance was met), NO_CONVERGENCE (the iteration
  // limit stopped it), FAILURE (no step could be taken), USER_SUCCESS, USER_FAILURE.
  std::string termination;
  std::string message;         // Ceres' reason, for a person
  bool usable = false;         // the solution is an accepted point (Ceres' IsSolutionUsable)
  bool converged = false;      // termination is CONVERGENCE
  int iterations = 0;          // Levenberg-Marquardt iterations taken
  double initial_cost = 0;     // 1/2 chi-square at the start
  double final_cost = 0;       // 1/2 chi-square at the solution, evaluated again
  bool covariance_ok = false;  // the Jacobian of the parameters inside their bounds had full rank
  std::string brief_report;    // Ceres' one-line report
};

}  // namespace hem
