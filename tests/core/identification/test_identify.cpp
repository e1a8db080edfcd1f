// Identification end to end (identify.hpp) on data of the virtual rig: the paper's flow (three
// tracks on one rubber, the rubber-only mount, orifices taking the tracks' Ku and Ap), two rig
// samples per configuration with 1 % transducer noise, against the rig's truth.

#include "hem/identification/identify.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/decoupler.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

// Two samples of one configuration (scatter 0, seeds differ), reduced to FRF points and
// averaged point by point as the paper's two samples.
std::vector<FrfPoint> rig_points(const MountParams& params, std::string_view protocol_name,
                                 std::uint64_t seed) {
  std::vector<FrfPoint> both;
  for (const std::uint64_t s : {seed, seed + 1000}) {
    RigOptions options;
    options.noise_rel = 0.01;
    options.seed = s;
    const auto run = run_rig(params, protocol(protocol_name), options);
    const auto points = estimate_frf(run.dwells);
    both.insert(both.end(), points.begin(), points.end());
  }
  return average_repeated_points(both);
}

PartialMountParams geometry(const MountParams& p, bool with_length) {
  PartialMountParams g;
  g.Ai_m2 = p.Ai_m2;
  g.di_m = p.di_m;
  g.rho_kg_per_m3 = p.rho_kg_per_m3;
  g.mu_pa_s = p.mu_pa_s;
  if (with_length) g.li_m = p.li_m;
  return g;
}

struct Config {
  const char* preset;
  bool track;
};
constexpr Config kConfigs[] = {{"inertia-track-216", true}, {"inertia-track-121", true},
                               {"inertia-track-76", true},  {"orifice-144", false},
                               {"orifice-785", false},      {"orifice-785-plate", false}};

// The six rig runs of the paper's samples and the rubber's, identified once. One test checks
// them in four parts: ctest runs each test as a process of its own, so a fixture shared by four
// tests was computed four times (40 s of the sanitizer run).
struct PaperFlowData {
  std::vector<FrfPoint> rubber;
  IdentificationReport report;

  const SampleIdentification& sample(std::string_view name) const {
    for (const auto& s : report.samples) {
      if (s.name == name) return s;
    }
    throw std::runtime_error("no sample");
  }
};

PaperFlowData paper_flow() {
  std::vector<IdentificationSample> samples;
  std::uint64_t seed = 11;
  for (const auto& c : kConfigs) {
    const MountParams& p = preset(c.preset).params;
    samples.push_back({c.preset, rig_points(p, c.track ? "paper-table3" : "case2", seed++),
                       geometry(p, c.track)});
  }
  PaperFlowData flow;
  flow.rubber = rig_points(preset("rubber").params, "case1", 99);
  flow.report = identify(samples, flow.rubber);
  return flow;
}

void print(const char* what, const MountParams& p, const MountParams& truth) {
  std::printf(
      "  %-14s fn %8.3f Hz (%+.3f)  Ku %6.2f GN/m5 (%+.2f %%)  Ap %7.1f mm2 (%+.2f %%)  "
      "li %6.2f mm (%+.2f %%)  Df %6.2f (%+.2f %%)\n",
      what, natural_frequency_hz(p), natural_frequency_hz(p) - natural_frequency_hz(truth),
      p.Ku_n_per_m5 * 1e-9, 100 * (p.Ku_n_per_m5 / truth.Ku_n_per_m5 - 1), p.Ap_m2 * 1e6,
      100 * (p.Ap_m2 / truth.Ap_m2 - 1), p.li_m * 1e3, 100 * (p.li_m / truth.li_m - 1), p.Df,
      100 * (p.Df / truth.Df - 1));
}

void rubber_gives_kr_and_br(const PaperFlowData& flow) {
  const MountParams& truth = preset("rubber").params;
  ASSERT_TRUE(flow.report.rubber);
  EXPECT_TRUE(test::near_rel(flow.report.rubber->kr_n_per_m.value, truth.kr_n_per_m, 0.005));
  EXPECT_TRUE(test::near_rel(flow.report.rubber->br_ns_per_m.value, truth.br_ns_per_m, 0.02));
}

void corrected_pim_matches_the_rigs_truth(const PaperFlowData& flow) {
  for (const auto& c : kConfigs) {
    const auto& s = flow.sample(c.preset);
    const MountParams& truth = preset(c.preset).params;
    std::printf("%s (route %s, fq %.3f Hz, kr from %s)\n", c.preset,
                s.route == IdentificationRoute::inertia_track ? "track" : "orifice", s.fq_hz,
                s.kr_source.c_str());
    print("truth", truth, truth);
    print("pim", s.pim.params, truth);
    print("pim_corrected", s.pim_corrected.params, truth);
    if (s.global_fit) {
      print("global_fit", s.global_fit->params, truth);
      std::printf("  global fit reduced chi2 %.1f, %s\n", s.global_fit->reduced_chi2,
                  s.global_fit->summary.termination.c_str());
    }
    if (s.pim_corrected.Ap_m2_from_p_and_q) {
      std::printf("  Ap from P and Q %.1f mm2 (%+.2f %%), k_inf bias %.2f N/mm\n",
                  *s.pim_corrected.Ap_m2_from_p_and_q * 1e6,
                  100 * (*s.pim_corrected.Ap_m2_from_p_and_q / truth.Ap_m2 - 1),
                  s.pim_corrected.k_inf_bias_n_per_m * 1e-3);
    }
    const MountParams& id = s.pim_corrected.params;
    EXPECT_EQ(s.route, c.track ? IdentificationRoute::inertia_track : IdentificationRoute::orifice);
    // The rig's time-domain curves cross at Q 0.17 Hz below fn of Eq. (18) for the orifice with
    // the plate (the quadratic loss is large there and the equivalent-linear Q is not exact in
    // the time domain), hence its wider tolerance.
    const double fn_tolerance = std::string_view(c.preset) == "orifice-785-plate" ? 0.2 : 0.1;
    EXPECT_NEAR(natural_frequency_hz(id), natural_frequency_hz(truth), fn_tolerance) << c.preset;
    EXPECT_TRUE(test::near_rel(id.Ku_n_per_m5, truth.Ku_n_per_m5, 0.02)) << c.preset;
    EXPECT_TRUE(test::near_rel(id.Ap_m2, truth.Ap_m2, 0.01)) << c.preset;
    EXPECT_TRUE(test::near_rel(id.Df, truth.Df, 0.05)) << c.preset;
    if (!c.track) {
      EXPECT_TRUE(test::near_rel(id.li_m, truth.li_m, 0.01)) << c.preset;
    }
    EXPECT_EQ(s.kr_source, "rubber");
  }
}

// The paper's own k_inf (the band mean) biases Ap high; the correction removes it.
void paper_pim_is_biased_and_the_correction_removes_it(const PaperFlowData& flow) {
  for (const char* name : {"inertia-track-216", "inertia-track-121", "inertia-track-76"}) {
    const auto& s = flow.sample(name);
    const double truth = preset(name).params.Ap_m2;
    EXPECT_GT(s.pim.Ap_m2.value / truth - 1, 0.01) << name;
    EXPECT_GT(s.pim_corrected.k_inf_bias_n_per_m, 0) << name;
    EXPECT_LT(std::abs(s.pim_corrected.Ap_m2.value / truth - 1),
              std::abs(s.pim.Ap_m2.value / truth - 1))
        << name;
    ASSERT_TRUE(s.pim_corrected.Ap_m2_from_p_and_q) << name;
    EXPECT_TRUE(test::near_rel(*s.pim_corrected.Ap_m2_from_p_and_q, truth, 0.03)) << name;
  }
  ASSERT_TRUE(flow.report.Ku_average_n_per_m5);
  EXPECT_TRUE(test::near_rel(flow.report.Ku_average_n_per_m5->value, 38.6e9, 0.01));
}

void global_fit_runs_from_the_pim(const PaperFlowData& flow) {
  for (const auto& c : kConfigs) {
    const auto& s = flow.sample(c.preset);
    ASSERT_TRUE(s.global_fit) << c.preset;
    const auto& fit = *s.global_fit;
    EXPECT_TRUE(fit.summary.usable) << fit.summary.message;
    EXPECT_TRUE(fit.summary.covariance_ok);
    EXPECT_FALSE(fit.residuals.empty());
    // With the describing function's error taken out by the time-domain model, the fit
    // describes the rig's data to within their noise and becomes the best estimate.
    EXPECT_LT(fit.reduced_chi2, 1.5) << c.preset;
    EXPECT_GT(fit.reduced_chi2, 0.6) << c.preset;
    EXPECT_GT(s.describing_function_max_rel, c.track ? 0.01 : 0.0) << c.preset;
    EXPECT_EQ(s.best_source, "global_fit");
    const MountParams& truth = preset(c.preset).params;
    EXPECT_TRUE(test::near_rel(fit.params.Df, truth.Df, 0.05)) << c.preset;
    // fn of the fit within 0.1 Hz of the rig's (the Q crossing of the orifice with the plate
    // misses it by 0.17 Hz: the crossing itself moves with the describing function's error).
    EXPECT_NEAR(natural_frequency_hz(fit.params), natural_frequency_hz(truth), 0.1) << c.preset;
    for (const auto parameter : fit.free)
      EXPECT_GT(fit.uncertainty(parameter), 0) << c.preset << " " << params_key(parameter);
  }
}

TEST(PaperFlow, IdentifiesTheRubberAndTheSixSamplesThePapersWay) {
  const PaperFlowData flow = paper_flow();
  {
    SCOPED_TRACE("the rubber gives kr and br");
    rubber_gives_kr_and_br(flow);
  }
  {
    SCOPED_TRACE("the corrected PIM meets the rig's truth");
    corrected_pim_matches_the_rigs_truth(flow);
  }
  {
    SCOPED_TRACE("the paper's PIM is biased and the correction removes it");
    paper_pim_is_biased_and_the_correction_removes_it(flow);
  }
  {
    SCOPED_TRACE("the global fit runs from the PIM");
    global_fit_runs_from_the_pim(flow);
  }
}

#if !HEM_TESTS_SANITIZED
// The global fit's 1-sigma uncertainties cover the rig's truth in 68 % +- 10 % of 100 seeds
// (Table 3, 1 % noise, no scatter): they are honest once the describing function's error is
// taken out; without it they covered Ap, Ku and Df in none.
TEST(GlobalFitUncertainty, CoversTheTruthInTwoThirdsOfSeeds) {
  const MountParams& truth = preset("inertia-track-216").params;
  std::map<std::string, int> covered;
  const int seeds = 100;
  for (int seed = 1; seed <= seeds; ++seed) {
    IdentificationSample s{"seed", rig_points(truth, "paper-table3", 1000 + seed),
                           geometry(truth, true)};
    const auto report = identify(std::span(&s, 1), {});
    const auto& fit = *report.samples.front().global_fit;
    for (const auto parameter : fit.free) {
      const MountParams& t = truth;
      const double error = std::abs(fit.value(parameter) - [&] {
        switch (parameter) {
          case FitParameter::kr:
            return t.kr_n_per_m;
          case FitParameter::br:
            return t.br_ns_per_m;
          case FitParameter::Ap:
            return t.Ap_m2;
          case FitParameter::Ku:
            return t.Ku_n_per_m5;
          case FitParameter::Df:
            return t.Df;
          default:
            return 0.0;
        }
      }());
      covered[std::string(params_key(parameter))] += error <= fit.uncertainty(parameter);
    }
  }
  for (const auto& [key, n] : covered) {
    std::printf("1-sigma coverage of %s over %d seeds: %d %%\n", key.c_str(), seeds,
                100 * n / seeds);
    EXPECT_GE(n, 58) << key;
    EXPECT_LE(n, 78) << key;
  }
  EXPECT_EQ(covered.size(), 5u);
}
#endif

// ---- Bad input ----

IdentificationSample one_track(double amplitude_mm) {
  const MountParams& p = preset("inertia-track-216").params;
  const EquivalentLinearModel model(p);
  IdentificationSample s{"one amplitude", {}, geometry(p, true)};
  for (double f = 2; f <= 200; f += 2) {
    FrfPoint point;
    point.amplitude_m = units::mm_to_m(amplitude_mm);
    point.frequency_hz = f;
    point.stiffness_n_per_m = model.stiffness(f, point.amplitude_m);
    s.points.push_back(point);
  }
  return s;
}

TEST(Identify, MissingGeometryKeyIsNamed) {
  auto s = one_track(0.4);
  s.known.di_m.reset();
  EXPECT_TRUE(test::contains(
      test::invalid_input_message([&] { (void)identify(std::span(&s, 1), {}); }), "di_m"));
  auto orifice = one_track(0.4);
  orifice.known.li_m.reset();
  EXPECT_TRUE(test::contains(
      test::invalid_input_message([&] { (void)identify(std::span(&orifice, 1), {}); }), "li_m"));
}

TEST(Identify, OneAmplitudeHasNoQ) {
  const auto s = one_track(0.4);
  try {
    (void)identify(std::span(&s, 1), {});
    ADD_FAILURE() << "no NotFound";
  } catch (const NotFound& e) {
    EXPECT_TRUE(test::contains(e.what(), "no fixed point Q"));
  }
}

TEST(Identify, RubberDataWithAFluidResonanceIsRefused) {
  auto s = one_track(0.4);
  const auto track = one_track(1.0);
  s.points.insert(s.points.end(), track.points.begin(), track.points.end());
  EXPECT_TRUE(test::contains(
      test::invalid_input_message([&] { (void)identify(std::span(&s, 1), track.points); }),
      "fluid resonance"));
}

// A decoupler's membrane can add loss at fn: Eq. (47) then has no Df (it asks for a negative
// one) and says so; a Df the caller knows is taken as it is instead of solving it. The
// catalogue's rigid membrane on sample 1 does (the track-decoupler preset's of before).
TEST(Identify, AKnownDfIsTakenWhereEquation47HasNone) {
  MountParams p = preset("inertia-track-216").params;
  p.effects.decoupler = example_rigid_membrane();
  RigOptions options;
  options.noise_rel = 0.01;
  options.scatter_rel = 0.02;
  options.seed = 3;  // demo sample 3
  IdentificationSample s{"decoupler",
                         estimate_frf(run_rig(p, protocol("paper-table3"), options).dwells),
                         geometry(p, true)};
  options.seed = 7;  // demo sample 7, the rubber part the dashboard offers first
  const auto rubber =
      estimate_frf(run_rig(preset("rubber").params, protocol("paper-table3"), options).dwells);
  IdentifyOptions low_band;  // the decoupler's dip and peak fill the paper's 50-200 Hz
  low_band.high_band_lo_hz = 30;
  low_band.high_band_hi_hz = 90;
  low_band.global_fit = false;
  try {
    (void)identify(std::span(&s, 1), rubber, low_band);
    ADD_FAILURE() << "Eq. (47) gave a Df";
  } catch (const NumericalFailure& e) {
    EXPECT_TRUE(test::contains(e.what(), "no local loss to fit")) << e.what();
  }
  s.known.Df = 1.5;
  const auto report = identify(std::span(&s, 1), rubber, low_band);
  EXPECT_DOUBLE_EQ(report.samples.front().pim.Df.Df, 1.5);
  EXPECT_DOUBLE_EQ(report.samples.front().best.Df, 1.5);
}

TEST(Identify, AverageRepeatedPoints) {
  FrfPoint a;
  a.amplitude_m = 1e-3;
  a.frequency_hz = 10;
  a.stiffness_n_per_m = {100, 10};
  a.k_uncertainty_n_per_m = 2;
  a.k2_uncertainty_n_per_m = 2;
  FrfPoint b = a;
  b.stiffness_n_per_m = {110, 20};
  FrfPoint c = a;
  c.frequency_hz = 12;
  const std::vector<FrfPoint> points{a, c, b};
  const auto merged = average_repeated_points(points);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_DOUBLE_EQ(merged[0].stiffness_n_per_m.real(), 105);
  EXPECT_DOUBLE_EQ(merged[0].stiffness_n_per_m.imag(), 15);
  EXPECT_NEAR(*merged[0].k_uncertainty_n_per_m, std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(merged[1].frequency_hz, 12);
}

}  // namespace
}  // namespace hem
