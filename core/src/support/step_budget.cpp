#include "hem/support/step_budget.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace hem {
namespace {

// Two significant digits: the estimate is an order of magnitude, not a count.
std::string rounded(double steps) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2g", steps);
  return buffer;
}

}  // namespace

StepBudget::StepBudget(double limit_steps, std::string advice)
    : limit_(limit_steps), advice_(std::move(advice)) {
  if (!(limit_steps > 0) || !std::isfinite(limit_steps)) {
    throw InvalidInput("the integration step limit must be positive and finite");
  }
}

void StepBudget::require_estimate_within(double estimated_steps) const {
  // A non-finite estimate (an overflowing time scale) is over any limit.
  if (estimated_steps <= limit_) return;
  throw TooCostly("this request needs about " + rounded(estimated_steps) +
                  " integration steps; the limit is " + rounded(limit_) +
                  (advice_.empty() ? "" : " (" + advice_ + ")"));
}

void StepBudget::charge(double steps) {
  if (used_.fetch_add(steps) + steps <= limit_) return;
  throw TooCostly("this request took more than the limit of " + rounded(limit_) +
                  " integration steps and was stopped" +
                  (advice_.empty() ? "" : " (" + advice_ + ")"));
}

}  // namespace hem
