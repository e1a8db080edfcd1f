// The virtual rig: protocols, noise, scatter, reproducibility, and the paper's scalars recovered
// from its data through the same FRF estimator a user's data goes through.

#include "hem/measurement/rig.hpp"

#include <cmath>
#include <complex>
#include <iostream>
#include <map>

#include "hem/measurement/signal.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/test_drift.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using units::mm_to_m;

TEST(Rig, ProtocolsAreTable3) {
  const auto case1 = protocol("case1");
  const auto case2 = protocol("case2");
  ASSERT_EQ(case1.size(), 100u);  // 25 frequencies x 4 amplitudes
  ASSERT_EQ(case2.size(), 74u);   // 37 frequencies x 2 amplitudes
  EXPECT_EQ(protocol("paper-table3").size(), 174u);
  const auto& t3 = test::paper()["table3_protocol"];
  EXPECT_DOUBLE_EQ(case1.front().frequency_hz, t3["case1"]["frequency_hz"][0].get<double>());
  EXPECT_DOUBLE_EQ(case1.back().frequency_hz, t3["case1"]["frequency_hz"][1].get<double>());
  EXPECT_DOUBLE_EQ(case1.back().amplitude_m, mm_to_m(t3["case1"]["amplitude_mm"][3].get<double>()));
  EXPECT_DOUBLE_EQ(case2.back().frequency_hz, t3["case2"]["frequency_hz"][1].get<double>());
  EXPECT_DOUBLE_EQ(case2.front().amplitude_m,
                   mm_to_m(t3["case2"]["amplitude_mm"][0].get<double>()));
  EXPECT_THROW((void)protocol("case3"), InvalidInput);
}

TEST(Rig, RecordsThirtyTwoPeriodsOfThirtyTwoPoints) {
  const auto plan = protocol_grid(std::vector{mm_to_m(0.4)}, std::vector{10.0, 20.0});
  const auto run = run_rig(preset("sample1").params, plan);
  ASSERT_EQ(run.dwells.size(), 2u);
  EXPECT_EQ(run.unsettled_dwells, 0);
  for (const auto& dwell : run.dwells) {
    ASSERT_EQ(dwell.time_s.size(), 1024u);
    EXPECT_NEAR(dwell.time_s.back() + dwell.time_s[1], 32.0 / dwell.frequency_hz, 1e-12);
  }
}

TEST(Rig, NoiseFreeDataGiveTheTimeDomainStiffness) {
  const auto& p = preset("sample1").params;
  const auto plan = protocol_grid(std::vector{mm_to_m(1.0)}, std::vector{8.0, 16.0, 40.0});
  const auto run = run_rig(p, plan);
  for (const auto& dwell : run.dwells) {
    const auto estimate = estimate_dwell(dwell);
    const auto direct = simulate_dwell(p, dwell.frequency_hz, dwell.amplitude_m).stiffness_n_per_m;
    // 32 samples a period alias harmonics 31 and 33 onto the fundamental: a few 1e-7.
    EXPECT_TRUE(near_rel(estimate.point.stiffness_n_per_m, direct, 1e-6)) << dwell.frequency_hz;
    EXPECT_TRUE(estimate.point.flags.empty());
  }
}

TEST(Rig, NoiseHasTheRequestedLevelAndIsReproducible) {
  const auto plan = protocol_grid(std::vector{mm_to_m(0.4)}, std::vector{30.0});
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 42;
  const auto clean = run_rig(preset("sample1").params, plan);
  const auto noisy = run_rig(preset("sample1").params, plan, options);
  const auto again = run_rig(preset("sample1").params, plan, options);
  options.seed = 43;
  const auto other = run_rig(preset("sample1").params, plan, options);
  const auto& c = clean.dwells[0];
  const auto& n = noisy.dwells[0];
  double noise2 = 0, signal2 = 0;
  for (std::size_t k = 0; k < c.force_n.size(); ++k) {
    noise2 += std::pow(n.force_n[k] - c.force_n[k], 2);
    signal2 += c.force_n[k] * c.force_n[k];
  }
  EXPECT_NEAR(std::sqrt(noise2 / signal2), 0.01, 0.001);  // 1024 samples: +-5 % of the level
  EXPECT_EQ(n.force_n, again.dwells[0].force_n);
  EXPECT_EQ(n.displacement_m, again.dwells[0].displacement_m);
  EXPECT_NE(n.force_n, other.dwells[0].force_n);
}

TEST(Rig, ScatterVariesTheSampleByTheRequestedFraction) {
  const auto& p = preset("sample1").params;
  double sum = 0, sum2 = 0;
  const int n = 400;
  for (int seed = 0; seed < n; ++seed) {
    const double ratio =
        scattered(p, 0.03, static_cast<std::uint64_t>(seed)).Ku_n_per_m5 / p.Ku_n_per_m5 - 1;
    sum += ratio;
    sum2 += ratio * ratio;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 3 * 0.03 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.03, 0.003);
  EXPECT_EQ(scattered(p, 0.0, 5).Ku_n_per_m5, p.Ku_n_per_m5);
  EXPECT_EQ(scattered(p, 0.03, 5).li_m, p.li_m);  // geometry is not scattered
}

TEST(Rig, RejectsBadOptions) {
  const auto plan = protocol("case2");
  RigOptions options;
  options.noise_rel = -0.1;
  EXPECT_THROW((void)run_rig(preset("sample1").params, plan, options), InvalidInput);
  options = {};
  options.scatter_rel = std::nan("");
  EXPECT_THROW((void)run_rig(preset("sample1").params, plan, options), InvalidInput);
  EXPECT_THROW((void)run_rig(preset("sample1").params, {}, {}), InvalidInput);
  options = {};
  options.noise_ar1 = 1;
  EXPECT_THROW((void)run_rig(preset("sample1").params, plan, options), InvalidInput);
  options = {};
  options.force_drift_n = std::nan("");
  EXPECT_THROW((void)run_rig(preset("sample1").params, plan, options), InvalidInput);
  options = {};
  options.time_domain.drive_harmonics = {{2, 0.7}};
  EXPECT_THROW((void)run_rig(preset("sample1").params, plan, options), InvalidInput);
}

// The nuisances of a real test, one by one: the mount warming through the test, a force
// channel's offset and creep, coloured noise, a distorted drive. Each is seen where the FRF
// estimate says it should be, and none moves K* beyond its noise.
TEST(Rig, NuisancesOfARealTest) {
  MountParams p = preset("sample1").params;
  const std::vector<DwellPlan> plan{{mm_to_m(1.0), 10}, {mm_to_m(1.0), 10}, {mm_to_m(1.0), 10}};
  const auto clean = estimate_frf(run_rig(p, plan).dwells);
  // Drift: the middle dwell is the mount at mid-test, the first a stiffer one.
  p.effects.test_drift = TestDrift{0.04, 0.0};
  const auto drifting = estimate_frf(run_rig(p, plan).dwells);
  EXPECT_TRUE(near_rel(drifting[1].stiffness_n_per_m, clean[1].stiffness_n_per_m, 1e-9));
  EXPECT_GT(drifting[0].stiffness_n_per_m.real(), clean[0].stiffness_n_per_m.real() * 1.005);
  EXPECT_LT(drifting[2].stiffness_n_per_m.real(), clean[2].stiffness_n_per_m.real() * 0.995);
  p.effects.test_drift.reset();
  // A force offset of 5 N creeping 2 N over each dwell: reported, removed from K*.
  RigOptions options;
  options.force_offset_n = 5;
  options.force_drift_n = 2;
  const auto creeping = estimate_frf(run_rig(p, plan, options).dwells);
  EXPECT_NEAR(*creeping[0].force_drift_n, 2.0, 1e-4);
  EXPECT_TRUE(near_rel(creeping[0].stiffness_n_per_m, clean[0].stiffness_n_per_m, 1e-9));
  // Coloured noise: its colour is found and the uncertainty scaled.
  options = {};
  options.noise_rel = 0.01;
  options.noise_ar1 = 0.9;
  for (const auto& dwell : run_rig(p, plan, options).dwells) {
    const DwellEstimate e = estimate_dwell(dwell);
    EXPECT_TRUE(e.summary.colour_applied) << e.summary.message;
    EXPECT_NEAR(e.summary.force_noise_colour, 2.07, 0.5);
  }
  // A drive with 2 % second and 1 % third harmonic: the displacement's THD, and a K* within
  // 0.5 % of the pure drive's: near fn the track's quadratic loss carries the harmonics into the
  // fundamental (+0.25 % at 10 Hz, 1 mm), a real bias of a distorted drive on this mount.
  options = {};
  options.time_domain.drive_harmonics = {{2, 0.02}, {3, std::complex<double>(0, 0.01)}};
  const auto distorted = estimate_frf(run_rig(p, plan, options).dwells);
  EXPECT_NEAR(*distorted[0].displacement_thd, std::sqrt(5e-4), 1e-4);
  EXPECT_TRUE(near_rel(distorted[0].stiffness_n_per_m, clean[0].stiffness_n_per_m, 5e-3));
  EXPECT_FALSE(near_rel(distorted[0].stiffness_n_per_m, clean[0].stiffness_n_per_m, 1e-3));
  EXPECT_LT(*clean[0].displacement_thd, 1e-6);
  // The point carries the drive's harmonics in the model's form, for the model of its dwell.
  EXPECT_TRUE(clean[0].drive_harmonics.empty());
  ASSERT_EQ(distorted[0].drive_harmonics.size(), 4u);
  EXPECT_LT(std::abs(distorted[0].drive_harmonics[0] - 0.02), 1e-6);
  EXPECT_LT(std::abs(distorted[0].drive_harmonics[1] - std::complex<double>(0, 0.01)), 1e-6);
  EXPECT_LT(std::abs(distorted[0].drive_harmonics[2]), 1e-6);
}

// The in-phase curves of two amplitudes cross at the fixed point Q: found on the measured grid
// by linear interpolation of their difference.
double q_from_data(const std::vector<FrfPoint>& points, double a_m, double b_m, double lo_hz,
                   double hi_hz) {
  std::map<double, double> difference;
  for (const auto& p : points) {
    if (p.frequency_hz < lo_hz || p.frequency_hz > hi_hz) continue;
    if (p.amplitude_m == a_m) difference[p.frequency_hz] += p.stiffness_n_per_m.real();
    if (p.amplitude_m == b_m) difference[p.frequency_hz] -= p.stiffness_n_per_m.real();
  }
  for (auto it = difference.begin(); std::next(it) != difference.end(); ++it) {
    const auto next = std::next(it);
    if ((it->second > 0) != (next->second > 0)) {
      return it->first + (next->first - it->first) * it->second / (it->second - next->second);
    }
  }
  return std::nan("");
}

TEST(Rig, DataReproduceThePapersFixedPointsAndHighBand) {
  const auto& fq = test::paper()["identified"]["fn_from_Q_hz"];
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 3;
  struct Case {
    const char* preset;
    const char* protocol;
    double a_mm, b_mm, paper_hz;
  } cases[] = {
      {"inertia-track-216", "case1", 0.4, 1.0, fq["li_216.59"]},
      {"inertia-track-121", "case1", 0.4, 1.0, fq["li_121.29"]},
      {"inertia-track-76", "case1", 0.4, 1.0, fq["li_75.81"]},
      {"orifice-144", "case2", 0.05, 0.10, fq["orifice_144mm2"]},
      {"orifice-785", "case2", 0.05, 0.10, fq["orifice_785mm2"]},
  };
  for (const auto& c : cases) {
    const auto run = run_rig(preset(c.preset).params, protocol(c.protocol), options);
    const auto points = estimate_frf(run.dwells);
    const double q =
        q_from_data(points, mm_to_m(c.a_mm), mm_to_m(c.b_mm), c.paper_hz * 0.7, c.paper_hz * 1.3);
    std::cout << "[ rig ] " << c.preset << ": Q from rig data " << q << " Hz (paper " << c.paper_hz
              << " Hz)\n";
    EXPECT_NEAR(q, c.paper_hz, 1.0) << c.preset;
  }
  // The high band of the average-Ku track: the mean in-phase stiffness over 50-200 Hz at 0.05 mm.
  const auto& p = preset("inertia-track-216-avg").params;
  const auto run = run_rig(p, protocol("case2"), options);
  double sum = 0;
  int n = 0;
  for (const auto& point : estimate_frf(run.dwells)) {
    if (point.amplitude_m == mm_to_m(0.05) && point.frequency_hz >= 50) {
      sum += point.stiffness_n_per_m.real();
      ++n;
    }
  }
  const double measured = sum / n * 1e-3;
  const double model_mean =
      mean_inphase_stiffness_n_per_m(EquivalentLinearModel(p), mm_to_m(0.05), 50, 200, 5) * 1e-3;
  const double paper = test::paper()["measured"]["type1_high_band_inphase_kinf_n_per_mm"];
  std::cout << "[ rig ] 50-200 Hz mean of k at 0.05 mm: rig " << measured << " N/mm, model "
            << model_mean << " N/mm, paper " << paper << " N/mm, kr + Ap^2 Ku "
            << high_band_inphase_limit_n_per_m(p) * 1e-3 << " N/mm\n";
  EXPECT_NEAR(measured, model_mean, 1.0);
  EXPECT_NEAR(measured, paper, 0.03 * paper);
}

}  // namespace
}  // namespace hem
