// The cost budget of time-domain requests: the a-priori estimate, the backstop in the
// integrator, and the step count that keeps RK4 stable on a stiff track.

#include "hem/support/step_budget.hpp"

#include <cmath>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using units::mm_to_m;

// The sample-1 mount with a track diameter of `di_m`: the laminar friction 32 mu / (rho di^2)
// is a decay rate of 65,000 /s at 0.1 mm, 6.5e8 /s at 1 um.
MountParams narrow_track(double di_m) {
  MountParams p = preset("sample1").params;
  p.di_m = di_m;
  return p;
}

TEST(StepBudget, RefusesAnEstimateAboveTheLimitWithTheAdvice) {
  const StepBudget budget(2e8, "fewer points, or --method equivalent-linear");
  EXPECT_NO_THROW(budget.require_estimate_within(2e8));
  try {
    budget.require_estimate_within(4.2e9);
    FAIL() << "an estimate above the limit passed";
  } catch (const TooCostly& e) {
    EXPECT_STREQ(e.what(),
                 "this request needs about 4.2e+09 integration steps; the limit is 2e+08 (fewer "
                 "points, or --method equivalent-linear)");
  }
  // An overflowing estimate is over any limit.
  EXPECT_THROW(budget.require_estimate_within(std::numeric_limits<double>::infinity()), TooCostly);
  EXPECT_THROW(budget.require_estimate_within(std::nan("")), TooCostly);
  EXPECT_THROW(StepBudget(0), InvalidInput);
}

TEST(StepBudget, ChargesUntilTheLimit) {
  StepBudget budget(1000);
  budget.charge(600);
  budget.charge(400);
  EXPECT_EQ(budget.used_steps(), 1000);
  EXPECT_THROW(budget.charge(1), TooCostly);
}

TEST(StepBudget, TheIntegratorStopsAtTheLimit) {
  // sample1 at 16 Hz integrates about 45 periods of 256 steps: a budget of 20 periods stops it.
  StepBudget budget(20 * 256);
  TimeDomainOptions options;
  options.budget = &budget;
  try {
    (void)simulate_dwell(preset("sample1").params, 16, mm_to_m(1), options);
    FAIL() << "the dwell ran past its budget";
  } catch (const TooCostly& e) {
    EXPECT_TRUE(test::contains(e.what(), "more than the limit of 5.1e+03 integration steps"));
  }
  EXPECT_LE(budget.used_steps(), 20 * 256 + 256);
}

TEST(StepBudget, TheEstimateIsWithinAFactorOfTwoOfTheStepsTaken) {
  struct Case {
    const char* preset;
    double frequency_hz, amplitude_mm;
  };
  for (const Case c : {Case{"sample1", 16, 1.0}, Case{"sample1", 2, 0.4},
                       Case{"orifice-785", 2, 0.4}, Case{"sample1", 150, 0.05}}) {
    const MountParams& p = preset(c.preset).params;
    const auto r = simulate_dwell(p, c.frequency_hz, mm_to_m(c.amplitude_mm));
    const double estimate = estimated_dwell_steps(p, c.frequency_hz, mm_to_m(c.amplitude_mm));
    EXPECT_GT(r.summary.integration_steps, 0);
    EXPECT_GT(estimate, 0.5 * r.summary.integration_steps) << c.preset << " " << c.frequency_hz;
    EXPECT_LT(estimate, 2.0 * r.summary.integration_steps) << c.preset << " " << c.frequency_hz;
  }
}

TEST(StepBudget, AStiffTrackGetsAStableStep) {
  // At 10 Hz the oscillations ask for 256 steps a period (h = 0.39 ms), but a 0.1 mm track decays
  // at 65,000 /s: h C = 25, far outside RK4's stability limit of 2.79, and the dwell blew up to
  // NaN. Sized for the decay, it agrees with the equivalent-linear model, exact here (the fluid
  // hardly moves, so the quadratic loss is negligible).
  const MountParams p = narrow_track(1e-4);
  const auto r = simulate_dwell(p, 10, mm_to_m(1));
  EXPECT_GE(r.summary.steps_per_period, 3265);
  EXPECT_TRUE(r.summary.converged) << r.summary.message;
  EXPECT_TRUE(
      near_rel(r.stiffness_n_per_m, EquivalentLinearModel(p).stiffness(10, mm_to_m(1)), 1e-6));
}

TEST(StepBudget, AHopelesslyStiffTrackIsRefusedBeforeAnyStep) {
  // A 1 um track needs 3.3e7 steps a period at 10 Hz: refused at once, not integrated for minutes.
  const MountParams p = narrow_track(1e-6);
  EXPECT_GT(estimated_dwell_steps(p, 10, mm_to_m(1)), 1e9);
  // The message is the estimate's, made before the first step (no timing: a timed assertion
  // would test the machine; an integration would take minutes and give no refusal).
  try {
    (void)simulate_dwell(p, 10, mm_to_m(1));
    FAIL() << "the stiff track was integrated";
  } catch (const TooCostly& e) {
    EXPECT_TRUE(test::contains(e.what(), "steps a period needed at 10 Hz"));
  }
}

}  // namespace
}  // namespace hem
