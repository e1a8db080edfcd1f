#pragma once
// A bound on the work one request may make the time-domain model do, counted in RK4 steps.
// Two checks share it: the a-priori estimate of the whole request (points x steps per dwell,
// estimated from the model's fastest time scale) is refused before any work starts, and the
// integrator charges every period it integrates, so that a request the estimate misjudged still
// stops at the limit with a clean error instead of holding a core for minutes.

#include <atomic>
#include <cstdint>
#include <string>

#include "hem/support/error.hpp"

namespace hem {

// The request would need more work than its budget allows. The request has to change (fewer
// points, another method), so it is the caller's input error: CLI exit 2, HTTP 422.
class TooCostly : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

// One request's budget, shared by the dwells of the request that run on the thread pool at the
// same time: charge() is thread-safe. Whether a request is stopped does not depend on the
// threads: the charges of its dwells are fixed, and whichever crosses the limit throws.
class StepBudget {
 public:
  // 2e8 RK4 steps: 30 s of one core of the 2-core build machine while it was loaded (160 ns a
  // step, sample1 with a 10 um track). The Table 3 protocol of sample1 is estimated at 2.2e6,
  // of the decoupler preset at 2.3e7; 2000 time-domain points of sample1 (the REST point
  // limit) at 2.4e7.
  static constexpr double kDefaultLimitSteps = 2e8;

  // `advice` ends the message: what the caller can change ("fewer points, or --method
  // equivalent-linear").
  explicit StepBudget(double limit_steps = kDefaultLimitSteps, std::string advice = "");

  double limit_steps() const { return limit_; }
  double used_steps() const { return used_.load(); }

  // Throws TooCostly "this request needs about 4e+09 integration steps; the limit is 2e+08
  // (advice)" when the estimate is above the limit.
  void require_estimate_within(double estimated_steps) const;

  // Counts `steps` as done; throws TooCostly once the total passes the limit.
  void charge(double steps);

 private:
  double limit_;
  std::atomic<double> used_{0};
  std::string advice_;
};

}  // namespace hem
