// The global fit (global_fit.hpp): it finds the parameters of data made by the model itself, and
// its one-sigma uncertainties cover the truth as often as they should (68 %) over many seeds.

#include "hem/identification/global_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hem/identification/model_fit.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using units::mm_to_m;

// A cheap protocol: the Case 1 band at two amplitudes, the high band at a small one.
std::vector<FrfPoint> model_points(const MountParams& params, double noise_rel,
                                   std::uint64_t seed) {
  const EquivalentLinearModel model(params);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  std::vector<FrfPoint> points;
  const auto add = [&](double a_mm, double f) {
    FrfPoint p;
    p.amplitude_m = mm_to_m(a_mm);
    p.frequency_hz = f;
    const auto K = model.stiffness(f, p.amplitude_m);
    const double sigma = noise_rel * std::abs(K);
    p.stiffness_n_per_m = K + std::complex<double>(sigma * normal(random), sigma * normal(random));
    p.k_uncertainty_n_per_m = sigma;
    p.k2_uncertainty_n_per_m = sigma;
    points.push_back(p);
  };
  for (const double a : {0.4, 1.0}) {
    for (double f = 2; f <= 40; f += 2)
      add(a, f);
  }
  for (double f = 50; f <= 200; f += 10)
    add(0.05, f);
  return points;
}

MountParams perturbed(MountParams p, double factor) {
  p.kr_n_per_m *= factor;
  p.br_ns_per_m /= factor;
  p.Ap_m2 *= factor;
  p.Ku_n_per_m5 /= factor;
  p.Df *= factor;
  return p;
}

TEST(GlobalFit, FindsTheModelsOwnParametersFromAFarStart) {
  const MountParams& truth = preset("inertia-track-216").params;
  const auto points = model_points(truth, 0, 1);
  const auto fit = fit_global(points, perturbed(truth, 1.15));
  EXPECT_TRUE(fit.summary.usable) << fit.summary.message;
  EXPECT_FALSE(fit.summary.termination.empty());
  EXPECT_FALSE(fit.summary.message.empty());
  EXPECT_TRUE(test::near_rel(fit.params.kr_n_per_m, truth.kr_n_per_m, 1e-6));
  EXPECT_TRUE(test::near_rel(fit.params.br_ns_per_m, truth.br_ns_per_m, 1e-6));
  EXPECT_TRUE(test::near_rel(fit.params.Ap_m2, truth.Ap_m2, 1e-6));
  EXPECT_TRUE(test::near_rel(fit.params.Ku_n_per_m5, truth.Ku_n_per_m5, 1e-6));
  EXPECT_TRUE(test::near_rel(fit.params.Df, truth.Df, 1e-6));
  EXPECT_EQ(fit.degrees_of_freedom, 2 * static_cast<int>(points.size()) - 5);
}

// One fitter: the global fit is fit_model with the base parameters, and its summary tells a fit
// the iteration limit stopped from one that converged.
TEST(GlobalFit, IsTheModelFitOfTheBaseParametersWithItsSummary) {
  const MountParams& truth = preset("inertia-track-216").params;
  const auto points = model_points(truth, 0.003, 3);
  const MountParams start = perturbed(truth, 1.1);
  GlobalFitOptions options;
  const auto global = fit_global(points, start, options);
  std::vector<FreeParameter> free;
  for (const auto parameter : options.free)
    free.push_back(base_parameter(params_key(parameter), start));
  const auto model = fit_model({points, {}, {}}, start, free, options.solver);
  ASSERT_EQ(global.values.size(), model.values.size());
  for (std::size_t i = 0; i < model.values.size(); ++i) {
    EXPECT_EQ(global.values[i], model.values[i]) << model.keys[i];
    EXPECT_EQ(global.uncertainties[i], model.uncertainties[i]) << model.keys[i];
  }
  EXPECT_EQ(global.chi2, model.chi2);
  EXPECT_TRUE(global.summary.converged) << global.summary.message;
  EXPECT_EQ(global.summary.termination, "CONVERGENCE");
  EXPECT_GT(global.summary.iterations, 1);

  options.solver.max_iterations = 1;
  const auto stopped = fit_global(points, start, options);
  EXPECT_EQ(stopped.summary.termination, "NO_CONVERGENCE");
  EXPECT_FALSE(stopped.summary.converged);
  EXPECT_TRUE(stopped.summary.usable);  // an accepted step, not an optimum
  EXPECT_GT(stopped.chi2, 1.5 * global.chi2);
}

TEST(GlobalFit, ReportsCovarianceChiSquareAndResidualBands) {
  const MountParams& truth = preset("inertia-track-216").params;
  const auto points = model_points(truth, 0.003, 7);
  const auto fit = fit_global(points, truth);
  ASSERT_TRUE(fit.summary.covariance_ok);
  EXPECT_NEAR(fit.reduced_chi2, 1.0, 0.35);
  ASSERT_EQ(fit.correlation.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(fit.correlation[i][i], 1.0, 1e-12);
    EXPECT_GT(fit.uncertainties[i], 0);
    for (std::size_t j = 0; j < 5; ++j) {
      EXPECT_NEAR(fit.correlation[i][j], fit.correlation[j][i], 1e-12);
      EXPECT_LE(std::abs(fit.correlation[i][j]), 1.0 + 1e-12);
    }
  }
  ASSERT_EQ(fit.residuals.size(), 4u);  // k and k2, below and above 50 Hz
  int total = 0;
  for (const auto& r : fit.residuals) {
    total += r.points;
    EXPECT_NEAR(r.rms_normalised, 1.0, 0.5) << r.property << ' ' << r.band;
  }
  EXPECT_EQ(total, 2 * static_cast<int>(points.size()));
}

// The one-sigma intervals cover the truth in 68 % of the seeds (binomial sd over 400 seeds is
// 2.3 %, over 400 seeds x 5 parameters 1.0 %; the tolerance is the brief's 10 %).
TEST(GlobalFit, UncertaintiesCoverTheTruthAt68Percent) {
  const MountParams& truth = preset("inertia-track-216").params;
  const std::vector<FitParameter> free{FitParameter::kr, FitParameter::br, FitParameter::Ap,
                                       FitParameter::Ku, FitParameter::Df};
  const MountParams truth_copy = truth;
  const std::vector<double> truth_values{truth.kr_n_per_m, truth.br_ns_per_m, truth.Ap_m2,
                                         truth.Ku_n_per_m5, truth.Df};
  const int seeds = 400;
  std::vector<int> covered(free.size(), 0);
  std::vector<double> z(free.size(), 0), z2(free.size(), 0);
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto fit =
        fit_global(model_points(truth_copy, 0.005, 1000 + seed), perturbed(truth, 1.02));
    ASSERT_TRUE(fit.summary.usable && fit.summary.covariance_ok) << fit.summary.message;
    for (std::size_t i = 0; i < free.size(); ++i) {
      if (std::abs(fit.values[i] - truth_values[i]) <= fit.uncertainties[i]) ++covered[i];
      z[i] += (fit.values[i] - truth_values[i]) / fit.uncertainties[i];
      z2[i] += std::pow((fit.values[i] - truth_values[i]) / fit.uncertainties[i], 2);
    }
  }
  int all = 0;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const double share = 100.0 * covered[i] / seeds;
    std::printf("coverage of %s: %.1f %% (z mean %.3f, rms %.3f)\n",
                std::string(params_key(free[i])).c_str(), share, z[i] / seeds,
                std::sqrt(z2[i] / seeds));
    EXPECT_NEAR(share, 68.27, 10.0) << params_key(free[i]);
    all += covered[i];
  }
  const double share = 100.0 * all / (seeds * static_cast<int>(free.size()));
  std::printf("coverage over all parameters: %.1f %%\n", share);
  EXPECT_NEAR(share, 68.27, 10.0);
}

// On data of the time-domain rig the equivalent-linear model is biased (reduced chi-square near
// 40 at 1 % noise: Ap +0.4 %, Ku -0.6 %, Df -1.3 % against the rig's truth, far beyond one sigma),
// so the uncertainties are checked against what they describe, the noise: the fit to the same
// protocol without noise is covered by the noisy fits' one-sigma intervals in 68 % of the seeds.
TEST(GlobalFit, OnRigDataUncertaintiesCoverTheNoiseFreeFit) {
#ifdef __SANITIZE_ADDRESS__
  const int seeds = 20;  // the sanitizers make the rig ~5x slower; the Release run does 100
#else
  const int seeds = 100;
#endif
  const MountParams& truth = preset("inertia-track-216").params;
  std::vector<DwellPlan> plan;  // a cheap protocol: 26 dwells
  for (const double a : {0.4, 1.0}) {
    for (double f = 4; f <= 40; f += 4)
      plan.push_back({mm_to_m(a), f});
  }
  for (double f = 50; f <= 200; f += 25)
    plan.push_back({mm_to_m(0.05), f});
  auto clean = estimate_frf(run_rig(truth, plan).dwells);
  for (auto& p : clean) {  // any positive weights: noise-free residuals are the model's error
    p.k_uncertainty_n_per_m = p.k2_uncertainty_n_per_m = 1e-3 * std::abs(p.stiffness_n_per_m);
  }
  const auto limit = fit_global(clean, truth);
  std::vector<int> covered(limit.values.size(), 0);
  int all = 0;
  double chi2 = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    RigOptions options;
    options.noise_rel = 0.01;
    options.seed = static_cast<std::uint64_t>(seed);
    const auto fit = fit_global(estimate_frf(run_rig(truth, plan, options).dwells), truth);
    ASSERT_TRUE(fit.summary.usable && fit.summary.covariance_ok) << fit.summary.message;
    chi2 += fit.reduced_chi2 / seeds;
    for (std::size_t i = 0; i < covered.size(); ++i) {
      const bool in = std::abs(fit.values[i] - limit.values[i]) <= fit.uncertainties[i];
      covered[i] += in;
      all += in;
    }
  }
  for (std::size_t i = 0; i < covered.size(); ++i) {
    std::printf("rig: %s covers the noise-free fit in %.0f %% (noise-free fit vs truth %+.2f %%)\n",
                std::string(params_key(limit.free[i])).c_str(), 100.0 * covered[i] / seeds,
                100 * (limit.values[i] / (i == 0   ? truth.kr_n_per_m
                                          : i == 1 ? truth.br_ns_per_m
                                          : i == 2 ? truth.Ap_m2
                                          : i == 3 ? truth.Ku_n_per_m5
                                                   : truth.Df) -
                       1));
    EXPECT_NEAR(100.0 * covered[i] / seeds, 68.27, 25.0) << params_key(limit.free[i]);
  }
  const double share = 100.0 * all / (seeds * static_cast<int>(covered.size()));
  std::printf("rig: coverage over all parameters %.1f %%, mean reduced chi2 %.1f\n", share, chi2);
#ifndef __SANITIZE_ADDRESS__
  EXPECT_NEAR(share, 68.27, 10.0);
#endif
  EXPECT_GT(chi2, 3);  // the model's own error shows in the chi-square
}

TEST(GlobalFit, RefusesTooFewPoints) {
  const MountParams& truth = preset("inertia-track-216").params;
  auto points = model_points(truth, 0, 1);
  points.resize(2);
  EXPECT_TRUE(test::contains(test::invalid_input_message([&] { (void)fit_global(points, truth); }),
                             "free parameters"));
}

}  // namespace
}  // namespace hem
