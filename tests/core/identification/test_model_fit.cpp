// fit_model: any subset of base and effect parameters, bounded, with a covariance that leaves
// bound-held parameters out. Noise-free data of the harmonic-balance model, so that the fit
// must return the truth to the solver's precision.

#include "hem/identification/model_fit.hpp"

#include <cmath>
#include <vector>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/invariant.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

// Table 3's amplitudes and a frequency grid, K* of `truth`, 1 % uncertainties.
std::vector<FrfPoint> points_of(const MountParams& truth) {
  std::vector<FrfPoint> points;
  for (const double a : {0.1e-3, 0.5e-3, 1.0e-3}) {
    for (double f = 4; f <= 200; f *= 1.25) {
      FrfPoint p;
      p.amplitude_m = a;
      p.frequency_hz = f;
      points.push_back(p);
    }
  }
  const auto k = predict(truth, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].stiffness_n_per_m = k[i];
    points[i].k_uncertainty_n_per_m = 0.01 * std::abs(k[i]);
    points[i].k2_uncertainty_n_per_m = 0.01 * std::abs(k[i]);
  }
  return points;
}

// The drive-point mass as the diagnosis frees it (linear, 0-1 kg).
FreeParameter mass_parameter(const MountParams& p) {
  return effect_candidate("drive_point_mass").parameters(p).front();
}

TEST(ModelFit, ReturnsTheTruthOfNoiseFreeData) {
  MountParams truth = preset("inertia-track-216").params;
  truth.effects.drive_point_mass = DrivePointMass{0.04};
  const auto points = points_of(truth);
  MountParams start = truth;
  start.kr_n_per_m *= 1.3;
  start.Ku_n_per_m5 *= 0.8;
  start.effects.drive_point_mass = DrivePointMass{0.0};
  const std::vector free{base_parameter("kr_n_per_m", start), base_parameter("Ku_n_per_m5", start),
                         mass_parameter(start)};
  const auto fit = fit_model({points, {}, {}}, start, free);
  EXPECT_NEAR(fit.params.kr_n_per_m / truth.kr_n_per_m, 1.0, 1e-6);
  EXPECT_NEAR(fit.params.Ku_n_per_m5 / truth.Ku_n_per_m5, 1.0, 1e-6);
  EXPECT_NEAR(fit.params.effects.drive_point_mass->mr_kg, 0.04, 1e-7);
  EXPECT_LT(fit.chi2, 1e-6);
  EXPECT_EQ(fit.residuals, 2 * static_cast<int>(points.size()));
  ASSERT_TRUE(fit.summary.covariance_ok);
  ASSERT_EQ(fit.uncertainties.size(), 3u);
  for (const double u : fit.uncertainties) {
    EXPECT_TRUE(std::isfinite(u));
    EXPECT_GT(u, 0);
  }
  // The mass is ~11 % of |K*| at 200 Hz and less below: at 1 % a point, ~3.6 g from each of the
  // few top points, more with kr and Ku correlated; 2.0 g is what the Jacobian gives.
  EXPECT_GT(fit.uncertainties[2], 0.5e-3);
  EXPECT_LT(fit.uncertainties[2], 4e-3);
}

TEST(ModelFit, AParameterHeldByItsBoundLeavesTheCovariance) {
  // No mass in the data: the mass ends on its bound at 0, its uncertainty undefined (NaN),
  // the others' determined.
  const MountParams truth = preset("inertia-track-216").params;
  const auto points = points_of(truth);
  MountParams start = truth;
  start.kr_n_per_m *= 1.1;
  start.effects.drive_point_mass = DrivePointMass{0.02};
  const std::vector free{base_parameter("kr_n_per_m", start), mass_parameter(start)};
  const auto fit = fit_model({points, {}, {}}, start, free);
  EXPECT_NEAR(fit.params.effects.drive_point_mass->mr_kg, 0.0, 1e-9);
  EXPECT_NEAR(fit.params.kr_n_per_m / truth.kr_n_per_m, 1.0, 1e-6);
  ASSERT_TRUE(fit.summary.covariance_ok);
  EXPECT_TRUE(std::isfinite(fit.uncertainties[0]));
  EXPECT_TRUE(std::isnan(fit.uncertainties[1]));
}

TEST(ModelFit, RejectsFewerResidualsThanParameters) {
  const MountParams truth = preset("inertia-track-216").params;
  auto points = points_of(truth);
  points.resize(1);  // 2 residuals
  const std::vector free{base_parameter("kr_n_per_m", truth), base_parameter("br_ns_per_m", truth),
                         base_parameter("Ku_n_per_m5", truth)};
  EXPECT_THROW(fit_model({points, {}, {}}, truth, free), InvalidInput);
}

// What only hem itself can get wrong is an InternalError (exit 1 / 500), not the caller's
// InvalidInput (exit 2 / 400): the parameter keys and the corrections are made inside hem.
TEST(ModelFit, BrokenInternalInvariantsAreInternalErrors) {
  const MountParams truth = preset("inertia-track-216").params;
  EXPECT_THROW(base_parameter("no_such_parameter", truth), InternalError);
  const auto points = points_of(truth);
  const std::vector<std::complex<double>> too_few(points.size() - 1, 1.0);
  const std::vector free{base_parameter("kr_n_per_m", truth)};
  try {
    (void)fit_model({points, too_few, {}}, truth, free);
    ADD_FAILURE() << "a correction per point was not checked";
  } catch (const Error&) {
    ADD_FAILURE() << "a broken invariant was reported as the caller's error";
  } catch (const InternalError& e) {
    EXPECT_TRUE(test::contains(e.what(), "model_fit.cpp:"));
    EXPECT_TRUE(test::contains(e.what(), "one correction per point"));
  }
  EXPECT_NO_THROW(check_invariant(true, "holds"));
  EXPECT_THROW(check_invariant(false, "does not hold"), InternalError);
}

}  // namespace
}  // namespace hem
