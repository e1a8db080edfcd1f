// The diagnosis on virtual-rig data (Table 3, 1 % noise) with an effect hidden in it: the cause
// named, the fitted size of the effect, the gain on held-out data; `none` on data without an
// effect; the lower chamber's blind spot without the rubber-only mount. The CI share of the
// study; tests/study/diagnosis_study.cpp runs every effect x magnitude x seed (README table).

#include "hem/diagnosis/diagnosis.hpp"

#include <algorithm>
#include <cmath>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/identification/identify.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"
#include "hidden_effects.hpp"
#include "report_text_checks.hpp"

namespace hem {
namespace {

using test::sample1;

struct Named {
  std::string id;
  int level;
  std::uint64_t seed;
};

// `after`: the extended model's held-out RMS at most this (1.5 sigma). For a decoupler the
// extended model is left 5-15 sigma off (README): the rig's membrane seats smoothly, the
// model's contact is a sharp dead zone, and at 0.4-1 mm the membrane bottoms, where the
// one-harmonic balance itself is 8.6 % off; the gain is still 50-130.
[[maybe_unused]] void expect_named(const Named& c, double after = 1.5) {
  const MountParams truth = study::with_hidden_effect(sample1(), c.id, c.level);
  const DiagnosisReport r = diagnose(study::rig_input(truth, c.seed, study::needs_rubber(c.id)));
  std::printf("%s level %d seed %llu: cause %s, gain %.1f, held-out RMS %.2f -> %.2f, %.1f s\n",
              c.id.c_str(), c.level, static_cast<unsigned long long>(c.seed), r.cause.c_str(),
              r.gain, r.baseline.heldout_rms, r.extended.heldout_rms, r.seconds);
  EXPECT_EQ(r.cause, c.id) << r.summary;
  EXPECT_GE(r.gain, 2.0);
  // The extended model predicts held-out data to within the noise.
  EXPECT_LT(r.extended.heldout_rms, after);
  ASSERT_TRUE(r.extended.magnitude.has_value());
  const double hidden = study::hidden_magnitude(truth, c.id);
  EXPECT_NEAR(*r.extended.magnitude / hidden, 1.0, 0.2)
      << r.extended.magnitude_name << ": fitted " << *r.extended.magnitude << ", hidden " << hidden;
  // The extended model is a parameter set the models accept as it is.
  EXPECT_NO_THROW(HarmonicBalanceModel(r.extended.params).stiffness(100, 1e-4));
  EXPECT_NE(r.summary.find(c.id), std::string::npos);
  // An effect is smooth in frequency: no dwell of it is taken for a lone bad one.
  EXPECT_TRUE(r.excluded_dwells.empty()) << r.excluded_dwells.front().text;
}

TEST(Diagnosis, NullDataGivesNone) {
  const DiagnosisReport r = diagnose(study::rig_input(sample1(), 501, false));
  std::printf("null: cause %s, held-out RMS %.3f, reduced chi2 %.3f, best gain %.3f, %.1f s\n",
              r.cause.c_str(), r.baseline.heldout_rms, r.baseline.fit.reduced_chi2,
              r.ranking.front().gain, r.seconds);
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_TRUE(r.causes.empty());
  EXPECT_DOUBLE_EQ(r.gain, 1.0);
  // The paper's model explains the data to within their noise once the describing function's
  // error (up to 2.2 % near fn at 1 mm) is taken out with the time-domain model.
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.25);
  EXPECT_NEAR(r.baseline.fit.reduced_chi2, 1.0, 0.25);
  EXPECT_GT(r.describing_function.max_rel, 0.01);
  EXPECT_LT(r.describing_function.max_rel, 0.03);
  EXPECT_TRUE(r.findings.empty());
  EXPECT_EQ(r.ranking.size(), effect_candidates().size());
  // Baseline and extended series are the same model; one series per property and amplitude.
  EXPECT_EQ(r.series.size(), 2u * 6u);
  for (const auto& s : r.series)
    EXPECT_EQ(s.baseline, s.extended);
  EXPECT_NE(r.summary.find("no cause is named"), std::string::npos);
  EXPECT_TRUE(r.excluded_dwells.empty());
  // Its texts in display units, every detection limit's range low to high.
  test::expect_readable_report(r);
}

#if !HEM_TESTS_SANITIZED
// A dwell whose grip slipped (issue 28): |K| 9.9 % low and its phase 1° off at 1 mm, 20 Hz, in
// data without an effect. It is named with its place and size and left out, and nothing is
// named for the mount: before, the diagnosis reported a band ("1 mm in 2-34 Hz by up to 9.9 %").
TEST(Diagnosis, ALoneSlippedDwellIsNamedAndLeftOut) {
  DiagnosisInput input = study::rig_input(sample1(), 501, false);
  const auto slipped = std::find_if(input.points.begin(), input.points.end(), [](const auto& p) {
    return std::abs(p.amplitude_m - 1e-3) < 1e-9 && std::abs(p.frequency_hz - 20) < 1e-9;
  });
  ASSERT_NE(slipped, input.points.end());
  slipped->stiffness_n_per_m *= std::polar(0.901, units::deg_to_rad(1.0));
  const DiagnosisReport r = diagnose(input);
  std::printf("slipped dwell: cause %s, %zu excluded, held-out RMS %.3f\n%s\n", r.cause.c_str(),
              r.excluded_dwells.size(), r.baseline.heldout_rms, r.summary.c_str());
  EXPECT_EQ(r.cause, "none") << r.summary;
  ASSERT_EQ(r.excluded_dwells.size(), 1u);
  const ExcludedDwell& d = r.excluded_dwells.front();
  EXPECT_DOUBLE_EQ(d.amplitude_m, 1e-3);
  EXPECT_DOUBLE_EQ(d.frequency_hz, 20);
  EXPECT_NEAR(d.modulus_rel, -0.099, 0.005);
  EXPECT_NEAR(d.loss_angle_deg, 1.0, 0.2);
  EXPECT_GT(d.sigmas, 50);
  EXPECT_LT(d.neighbours_sigmas, 2.5);
  // Without it the paper's model explains the rest to within the noise, as on the clean data.
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.25);
  EXPECT_TRUE(r.findings.empty()) << r.findings.front().text;
  EXPECT_EQ(r.summary.rfind("1 lone bad dwell left out", 0), 0u) << r.summary;
  EXPECT_EQ(d.text.rfind("1 mm, 20 Hz: |K| 9.", 0), 0u) << d.text;
  EXPECT_NE(d.text.find("% below the model"), std::string::npos) << d.text;
}
#endif

#if !HEM_TESTS_SANITIZED
TEST(Diagnosis, NamesADrivePointMass) {
  expect_named({"drive_point_mass", 1, 11});
}
TEST(Diagnosis, NamesAForceSensorLag) {
  expect_named({"force_sensor_lag", 1, 12});
}
// An uncompensated low-pass on the displacement channel (100 us): a mass plus chamber-wall
// damping imitate it (issue 28: named so before the channel filter was a candidate); it is the
// rig's, named as such with its channel and size.
TEST(Diagnosis, NamesADisplacementChannelFilterNotAMass) {
  expect_named({"channel_filter", 1, 16});
}
TEST(Diagnosis, NamesEntrainedAir) {
  expect_named({"entrained_air", 1, 13});
}
TEST(Diagnosis, NamesRubberViscoelasticity) {
  expect_named({"rubber_viscoelasticity", 1, 14});
}
// The lower chamber trades exactly against kr, Ku and Ap on the mount's points; only the
// rubber part tells it apart, by the tension between the two rubbers' kr (better_than).
[[maybe_unused]] void expect_named_by_the_rubber_part(int level, double scatter) {
  const MountParams truth = study::with_hidden_effect(sample1(), "lower_chamber_compliance", level);
  DiagnosisOptions options;
  options.fit.rubber_part_scatter = scatter;
  const DiagnosisReport r = diagnose(study::rig_input(truth, 15, true), options);
  std::printf("Kl level %d, scatter %.2f: cause %s, tension %.1f -> %.1f sigma\n", level, scatter,
              r.cause.c_str(), std::sqrt(r.baseline.fit.rubber_part->tension_chi2),
              std::sqrt(r.extended.fit.rubber_part->tension_chi2));
  ASSERT_EQ(r.cause, "lower_chamber_compliance") << r.summary;
  EXPECT_GT(r.baseline.fit.rubber_part->tension_chi2, options.rubber_part_tension_chi2);
  EXPECT_LT(r.extended.fit.rubber_part->tension_chi2, 1.0);
  EXPECT_NEAR(r.extended.heldout_rms, r.baseline.heldout_rms, 0.05);
  ASSERT_TRUE(r.extended.magnitude.has_value());
  EXPECT_NEAR(*r.extended.magnitude / study::hidden_magnitude(truth, "lower_chamber_compliance"),
              1.0, 0.2);
  EXPECT_TRUE(test::contains(r.summary, "The evidence is the rubber part")) << r.summary;
}
// The detection limits the report states for these data (a Fisher-information estimate) hold
// where it matters: the effect injected at twice its limit is named, at half of it is not. On
// sample 1 at 1 % noise a mass of 0.3 g and a lag of 3 us are the limits: the 174 dwells of 32
// periods make each point's sigma 0.04 % of |K*|.
TEST(Diagnosis, ItsDetectionLimitsHoldInInjections) {
  const DiagnosisReport null = diagnose(study::rig_input(sample1(), 511, false));
  const auto limit_of = [&](const std::string& id) {
    for (const auto& d : null.detection_limits)
      if (d.effect == id) return d;
    ADD_FAILURE() << "no detection limit for " << id;
    return DetectionLimit{};
  };
  EXPECT_EQ(null.detection_limits.size(), effect_candidates().size() - 1);  // less the bellow's
  EXPECT_TRUE(study::has_note(null, "What these data would have named"));
  const DetectionLimit mass = limit_of("drive_point_mass"), lag = limit_of("force_sensor_lag");
  std::printf("limits: mass %.3g kg, lag %.3g s\n", mass.limit, lag.limit);
  EXPECT_GT(mass.limit, 1e-4);
  EXPECT_LT(mass.limit, 2e-3);
  EXPECT_GT(lag.limit, 1e-6);
  EXPECT_LT(lag.limit, 1e-5);
  for (const double factor : {2.0, 0.5}) {
    MountParams with_mass = sample1(), with_lag = sample1();
    with_mass.effects.drive_point_mass = DrivePointMass{factor * mass.limit};
    with_lag.effects.force_sensor_lag = ForceSensorLag{factor * lag.limit};
    const DiagnosisReport m = diagnose(study::rig_input(with_mass, 512, false));
    const DiagnosisReport l = diagnose(study::rig_input(with_lag, 513, false));
    std::printf("x%.1f the limit: mass -> %s, lag -> %s\n", factor, m.cause.c_str(),
                l.cause.c_str());
    EXPECT_EQ(m.cause, factor > 1 ? "drive_point_mass" : "none") << m.summary;
    // At 8 us a delay and a low-pass between the channels differ by (w tau)^2 / 2 = 1e-5 in |K|
    // at 200 Hz: either is the right answer (the channel's artefact), and the report says so.
    if (factor > 1) {
      EXPECT_TRUE(l.cause == "force_sensor_lag" || l.cause == "channel_filter") << l.summary;
      EXPECT_TRUE(test::contains(l.summary, "τ = ")) << l.summary;
    } else {
      EXPECT_EQ(l.cause, "none") << l.summary;
    }
  }
}

// Plans other than Table 3: log-spaced frequencies at three amplitudes with a reference dwell
// repeated through the test is diagnosed like Table 3 (folds from its own amplitudes and bands)
// and needs no advice on amplitudes or drift; a plan that ties amplitude to band gets the advice
// that would tell softening with amplitude from stiffening with frequency; Table 3 repeats no
// dwell.
TEST(Diagnosis, AnyTestPlanAndAdviceOnIt) {
  const auto advises = [](const DiagnosisReport& r, const std::string& what) {
    return std::any_of(r.plan_advice.begin(), r.plan_advice.end(),
                       [&](const std::string& a) { return test::contains(a, what); });
  };
  const auto diagnose_plan = [](const std::vector<DwellPlan>& plan, std::uint64_t seed) {
    RigOptions rig;
    rig.noise_rel = 0.01;
    rig.seed = seed;
    DiagnosisInput input;
    input.points = estimate_frf(run_rig(sample1(), plan, rig).dwells);
    input.known = study::known_geometry(sample1());
    rig.seed = seed + 1000;
    input.rubber_points =
        estimate_frf(run_rig(rubber_only(sample1()), protocol("case2"), rig).dwells);
    return diagnose(input);
  };
  std::vector<DwellPlan> logarithmic;
  for (const double a : {0.1, 0.4, 1.0}) {
    for (int i = 0; i < 16; ++i)
      logarithmic.push_back({units::mm_to_m(a), 2 * std::pow(100.0, i / 15.0)});
    logarithmic.push_back(logarithmic.front());  // the reference dwell again
  }
  // Identification and the fixed points read the same plan: the global fit's Ku within 3 % of
  // the truth, Q between the amplitudes' curves near the model's.
  {
    RigOptions rig;
    rig.noise_rel = 0.01;
    rig.seed = 520;
    const auto points = estimate_frf(run_rig(sample1(), logarithmic, rig).dwells);
    const IdentificationSample sample{"log-spaced", points, study::known_geometry(sample1())};
    const auto identified = identify(std::span(&sample, 1), {});
    const MountParams& best = identified.samples.front().best;
    std::printf("log-spaced plan: %s, Ku %.4g (truth %.4g), Q %.2f Hz\n",
                identified.samples.front().best_source.c_str(), best.Ku_n_per_m5,
                sample1().Ku_n_per_m5, identified.samples.front().fq_hz);
    EXPECT_NEAR(best.Ku_n_per_m5 / sample1().Ku_n_per_m5, 1.0, 0.03);
    const FixedPointReport fixed = find_fixed_points(points);
    ASSERT_FALSE(fixed.Q.empty()) << fixed.message;
    const double amplitudes[] = {1e-4, 4e-4, 1e-3};
    const FixedPointReport model = predicted_fixed_points(sample1(), amplitudes, 2, 200);
    ASSERT_FALSE(model.Q.empty());
    EXPECT_NEAR(fixed.Q.front().frequency_hz, model.Q.front().frequency_hz, 0.5);
  }
  const DiagnosisReport log_plan = diagnose_plan(logarithmic, 521);
  std::printf("log-spaced plan: cause %s, %.2f sigma, %zu folds, %zu advice\n",
              log_plan.cause.c_str(), log_plan.baseline.heldout_rms, log_plan.fold_names.size(),
              log_plan.plan_advice.size());
  EXPECT_EQ(log_plan.cause, "none") << log_plan.summary;
  EXPECT_NEAR(log_plan.baseline.heldout_rms, 1.0, 0.3);
  EXPECT_FALSE(advises(log_plan, "No three amplitudes"));
  EXPECT_FALSE(advises(log_plan, "no dwell is repeated"));

  std::vector<DwellPlan> tied;
  for (const double a : {0.5, 1.0})
    for (double f = 2; f <= 40; f += 2)
      tied.push_back({units::mm_to_m(a), f});
  for (const double a : {0.05, 0.1})
    for (double f = 60; f <= 200; f += 10)
      tied.push_back({units::mm_to_m(a), f});
  const DiagnosisReport tied_plan = diagnose_plan(tied, 522);
  EXPECT_EQ(tied_plan.cause, "none") << tied_plan.summary;
  EXPECT_TRUE(advises(tied_plan, "No three amplitudes a factor 5 apart share three frequencies"));
  EXPECT_TRUE(advises(tied_plan, "no dwell is repeated"));

  const DiagnosisReport table3 = diagnose(study::rig_input(sample1(), 523, true));
  EXPECT_FALSE(advises(table3, "No three amplitudes"));
  EXPECT_TRUE(advises(table3, "no dwell is repeated"));
  EXPECT_FALSE(advises(table3, "Without the main-rubber-only mount"));
  EXPECT_TRUE(study::has_note(table3, "On the test plan: "));
}

TEST(Diagnosis, NamesTheLowerChamberWithTheRubberOnlyMount) {
  // Kl = 0.1 Ku: kr 4.4 times the default 3 % part-to-part scatter off the rubber part's.
  expect_named_by_the_rubber_part(2, kDefaultRubberPartScatter);
}
TEST(Diagnosis, TheLowerChambersLimitFollowsThePartToPartScatter) {
  // Kl = 0.05 Ku is within 3.4 sigma of the default scatter: not named...
  const MountParams truth = study::with_hidden_effect(sample1(), "lower_chamber_compliance", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 15, true));
  std::printf("Kl level 1, scatter 0.03: cause %s, tension %.1f sigma\n", r.cause.c_str(),
              std::sqrt(r.baseline.fit.rubber_part->tension_chi2));
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_TRUE(study::has_note(r, "What only the rubber part shows"));
  // ... but named where the lab knows its parts to 1 %.
  expect_named_by_the_rubber_part(1, 0.01);
}
TEST(Diagnosis, NamesADecoupler) {
  expect_named({"decoupler", 1, 16}, 20.0);
}
TEST(Diagnosis, FitsALargeLagToItsSize) {
  // 300 us: the paper's model pushes br to its floor; the lag's fit must not inherit that floor
  // as a bound (it stopped at 160 us, 9 sigma off, before the start took a typical br).
  expect_named({"force_sensor_lag", 2, 202});
}
TEST(Diagnosis, NamesBothEffectsOfAPairThatAThirdImitates) {
  // Rubber viscoelasticity and entrained air in the orifice: alone, a force-sensor lag explains
  // the sum best (39 sigma left), rubber 42, air 66; the pair of the second and third leaders
  // brings the held-out RMS to the noise.
  const MountParams orifice = preset("orifice-144").params;
  const MountParams truth = study::with_hidden_effect(
      study::with_hidden_effect(orifice, "rubber_viscoelasticity", 1), "entrained_air", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 700, false));
  std::printf("pair: causes %zu, gain %.1f, held-out RMS %.2f -> %.2f, %.1f s\n", r.causes.size(),
              r.gain, r.baseline.heldout_rms, r.extended.heldout_rms, r.seconds);
  ASSERT_EQ(r.causes.size(), 2u) << r.summary;
  EXPECT_EQ(r.causes[0], "rubber_viscoelasticity");
  EXPECT_EQ(r.causes[1], "entrained_air");
  ASSERT_GE(r.ranking.size(), 2u);
  EXPECT_EQ(r.ranking[0].effect, "rubber_viscoelasticity");
  EXPECT_EQ(r.ranking[1].effect, "entrained_air");
  EXPECT_EQ(r.extended.effect, "rubber_viscoelasticity+entrained_air");
  EXPECT_LT(r.extended.heldout_rms, 1.5);
  EXPECT_GT(r.gain, 20);
  // Both hidden sizes come back in the extended model.
  ASSERT_TRUE(r.extended.params.effects.rubber_viscoelasticity &&
              r.extended.params.effects.entrained_air);
  EXPECT_NEAR(study::hidden_magnitude(r.extended.params, "rubber_viscoelasticity") /
                  study::hidden_magnitude(truth, "rubber_viscoelasticity"),
              1.0, 0.2);
  EXPECT_NEAR(study::hidden_magnitude(r.extended.params, "entrained_air") /
                  study::hidden_magnitude(truth, "entrained_air"),
              1.0, 0.2);
}
#endif

TEST(Diagnosis, FindsWhatTheModelGetsWrongAndWhere) {
  // A drive-point mass of 0.04 kg: k over-predicted in the high band, growing with f.
  const MountParams truth = study::with_hidden_effect(sample1(), "drive_point_mass", 1);
  DiagnosisOptions options;
  options.candidates = {"drive_point_mass", "force_sensor_lag", "rubber_viscoelasticity"};
  options.pairs = false;
  const DiagnosisReport r = diagnose(study::rig_input(truth, 21, false), options);
  EXPECT_EQ(r.cause, "drive_point_mass");
  // What a person reads of it: display units, ranges low to high, the fitted mass ± σ in g.
  test::expect_readable_report(r);
  test::expect_fitted_size_in_summary(r, "drive_point_mass.mr_kg", "mr", "g");
  ASSERT_FALSE(r.findings.empty());
  const Finding& worst = r.findings.front();
  EXPECT_EQ(worst.property, "k");
  EXPECT_GT(worst.max_rel, 0.03);  // over-predicted: 0.04 kg x w^2 at 200 Hz is 63 N/mm of ~550
  EXPECT_GE(worst.lo_hz, 100);
  ASSERT_TRUE(worst.growth_exponent.has_value());
  EXPECT_GT(*worst.growth_exponent, 1.5);
  EXPECT_NE(worst.text.find("over-predicted"), std::string::npos);
  EXPECT_EQ(r.ranking.size(), 3u);
  EXPECT_TRUE(r.pairs.empty());
  // A lag fits these data no better than the paper's model (BIC): it is not scored on the
  // folds, keeps the baseline's held-out numbers and says why.
  const auto lag = std::find_if(r.ranking.begin(), r.ranking.end(),
                                [](const ModelScore& m) { return m.effect == "force_sensor_lag"; });
  ASSERT_NE(lag, r.ranking.end());
  EXPECT_FALSE(lag->scored);
  EXPECT_FALSE(lag->significant);
  EXPECT_GT(lag->bic, r.baseline.bic - 10);
  EXPECT_DOUBLE_EQ(lag->heldout_rms, r.baseline.heldout_rms);
  EXPECT_DOUBLE_EQ(lag->gain, 1.0);
  EXPECT_NE(lag->note.find("not scored on held-out data"), std::string::npos) << lag->note;
  EXPECT_TRUE(r.ranking.front().scored);

  // The rule's minimum gain: a mass that brings the held-out RMS down by ~60x is no cause when
  // 100x is asked.
  options.candidates = {"drive_point_mass"};
  options.min_heldout_gain = 100;
  const DiagnosisReport strict = diagnose(study::rig_input(truth, 21, false), options);
  EXPECT_EQ(strict.cause, "none");
  ASSERT_EQ(strict.ranking.size(), 1u);
  EXPECT_GT(strict.ranking.front().gain, 20);
  EXPECT_FALSE(strict.ranking.front().significant);
}

TEST(Diagnosis, TheLowerChamberIsABlindSpotWithoutTheRubberOnlyMount) {
  const MountParams truth = study::with_hidden_effect(sample1(), "lower_chamber_compliance", 2);
  DiagnosisOptions options;
  options.candidates = {"lower_chamber_compliance"};
  const DiagnosisReport r = diagnose(study::rig_input(truth, 22, false), options);
  // kr' = kr + Ap^2 Ku Kl/(Ku+Kl), Ku' = Ku + Kl, Ap' = Ap Ku/(Ku+Kl) fit exactly: nothing to
  // name, and the report says why instead of naming it at random.
  EXPECT_EQ(r.cause, "none");
  EXPECT_FALSE(r.ranking.front().identifiable);
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.3);
  EXPECT_TRUE(study::has_note(r, "rubber"));
}

// "Within the noise" only when the reduced chi-square is inside its 99 % band: the same null
// data with their uncertainties understated by half leave a misfit that no effect explains.
TEST(Diagnosis, AMisfitNoEffectExplainsIsCalledSoNotNoise) {
  DiagnosisInput input = study::rig_input(sample1(), 25, false);
  DiagnosisOptions options;
  options.candidates = {"drive_point_mass"};
  const DiagnosisReport honest = diagnose(input, options);
  EXPECT_TRUE(honest.within_noise) << honest.summary;
  EXPECT_LT(honest.reduced_chi2_band_lo, 1.0);
  EXPECT_GT(honest.reduced_chi2_band_hi, 1.0);
  // About 340 degrees of freedom: the band is 1 -+ 0.2.
  EXPECT_NEAR(honest.reduced_chi2_band_hi, 1.21, 0.03);
  EXPECT_TRUE(test::contains(honest.summary, "explains the data to within their noise"));
  for (auto& p : input.points) {
    p.k_uncertainty_n_per_m = 0.5 * *p.k_uncertainty_n_per_m;
    p.k2_uncertainty_n_per_m = 0.5 * *p.k2_uncertainty_n_per_m;
  }
  const DiagnosisReport understated = diagnose(input, options);
  std::printf("understated: cause %s, reduced chi2 %.2f (band %.2f-%.2f)\n",
              understated.cause.c_str(), understated.baseline.fit.reduced_chi2,
              understated.reduced_chi2_band_lo, understated.reduced_chi2_band_hi);
  EXPECT_EQ(understated.cause, "none");
  EXPECT_FALSE(understated.within_noise);
  EXPECT_NEAR(understated.baseline.fit.reduced_chi2, 4 * honest.baseline.fit.reduced_chi2, 0.5);
  EXPECT_TRUE(test::contains(understated.summary, "an unexplained misfit, not attributable"))
      << understated.summary;
  EXPECT_FALSE(test::contains(understated.summary, "within their noise"));
}

TEST(Diagnosis, RejectsBadInput) {
  DiagnosisInput input = study::rig_input(sample1(), 23, false);
  DiagnosisInput few = input;
  few.points.resize(5);
  EXPECT_THROW(diagnose(few), InvalidInput);
  DiagnosisInput one_amplitude = input;
  std::erase_if(one_amplitude.points,
                [](const FrfPoint& p) { return std::abs(p.amplitude_m - 1e-3) > 1e-9; });
  EXPECT_THROW(diagnose(one_amplitude), NotFound);
  DiagnosisInput no_geometry = input;
  no_geometry.known.Ai_m2.reset();
  EXPECT_THROW(diagnose(no_geometry), InvalidInput);
  DiagnosisOptions unknown;
  unknown.candidates = {"gremlins"};
  try {
    diagnose(input, unknown);
    ADD_FAILURE() << "an unknown effect was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("gremlins"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("decoupler"), std::string::npos);
  }
}

TEST(Diagnosis, ReportsProgressToTheEnd) {
  DiagnosisOptions options;
  options.candidates = {"drive_point_mass"};
  std::vector<double> fractions;
  options.progress = [&](double f, const std::string& stage) {
    fractions.push_back(f);
    EXPECT_FALSE(stage.empty());
  };
  (void)diagnose(study::rig_input(sample1(), 24, false), options);
  ASSERT_GE(fractions.size(), 3u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
}

}  // namespace
}  // namespace hem
