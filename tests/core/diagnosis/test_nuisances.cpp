// Nuisances are not causes (issue 13): rubber that softens with amplitude (Payne) is fitted on
// the baseline, kept in it where the data support it and reported apart; before, the same data
// named rubber viscoelasticity as the cause (6 of 6).

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem_test.hpp"
#include "real_test_nuisances.hpp"

namespace hem {
namespace {

using test::sample1;

[[maybe_unused]] const ModelScore* nuisance_named(const DiagnosisReport& r, const std::string& id) {
  for (const auto& n : r.nuisances)
    if (n.effect == id) return &n;
  return nullptr;
}

TEST(Nuisances, AreNotCandidateCauses) {
  for (const auto& c : effect_candidates())
    EXPECT_NE(c.id, "rubber_amplitude_softening");
  ASSERT_EQ(nuisance_candidates().size(), 2u);
  EXPECT_EQ(nuisance_candidates()[0].id, "rubber_amplitude_softening");
  EXPECT_EQ(nuisance_candidates()[1].id, "test_drift");
  for (const auto& c : effect_candidates())
    EXPECT_NE(c.id, "test_drift");
}

#if !HEM_TESTS_SANITIZED
TEST(Nuisances, RubberSofteningIsKeptInTheBaselineNotNamed) {
  // s = d = 4 %, corner 0.3 mm: kr falls 3.0 % from 0.05 to 1 mm.
  const MountParams truth = study::with_hidden_effect(sample1(), "rubber_amplitude_softening", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 51, true));
  const ModelScore* softening = nuisance_named(r, "rubber_amplitude_softening");
  ASSERT_NE(softening, nullptr);
  std::printf("softening: cause %s, kept %d, gain %.2f, fall %.2f %% (hidden %.2f %%)\n",
              r.cause.c_str(), softening->significant, softening->gain,
              softening->magnitude.value_or(-1), nuisance_candidates().front().magnitude(truth));
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_TRUE(softening->significant);
  ASSERT_TRUE(softening->magnitude.has_value());
  EXPECT_NEAR(*softening->magnitude, nuisance_candidates().front().magnitude(truth), 0.6);
  // The baseline carries it, and explains the data to within their noise.
  EXPECT_TRUE(r.baseline.params.effects.rubber_amplitude_softening.has_value());
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.3);
  EXPECT_TRUE(study::has_note(r, "A nuisance, kept in the baseline and not a cause"));
}

TEST(Nuisances, NullDataKeepNone) {
  const DiagnosisReport r = diagnose(study::rig_input(sample1(), 52, true));
  for (const auto& c : nuisance_candidates()) {
    const ModelScore* nuisance = nuisance_named(r, std::string(c.id));
    ASSERT_NE(nuisance, nullptr) << c.id;
    EXPECT_FALSE(nuisance->significant) << c.id << ": " << nuisance->note;
  }
  EXPECT_FALSE(r.baseline.params.effects.rubber_amplitude_softening.has_value());
  EXPECT_FALSE(r.baseline.params.effects.test_drift.has_value());
  EXPECT_EQ(r.cause, "none");
}

// kr falls 3 % and the viscosity 10 % from the first dwell of Table 3 to the last: it looked
// like a drive-point mass (frequency rises within each sweep). With the dwells' order the drift
// is the baseline's, measured, and nothing is named.
TEST(Nuisances, ADriftThroughTheTestIsKeptInTheBaselineNotNamed) {
  const MountParams truth = study::with_hidden_effect(sample1(), "test_drift", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 54, true));
  const ModelScore* drift = nuisance_named(r, "test_drift");
  ASSERT_NE(drift, nullptr);
  std::printf("drift: cause %s, kept %d, gain %.2f, baseline %.2f sigma\n", r.cause.c_str(),
              drift->significant, drift->gain, r.baseline.heldout_rms);
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_TRUE(drift->significant);
  ASSERT_TRUE(r.baseline.params.effects.test_drift.has_value());
  EXPECT_NEAR(r.baseline.params.effects.test_drift->stiffness_fall, 0.03, 0.003);
  EXPECT_NEAR(r.baseline.params.effects.test_drift->viscosity_fall, 0.10, 0.02);
  EXPECT_GT(drift->gain, 4);
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.3);
  EXPECT_TRUE(test::contains(r.summary, "with the nuisances the data carry (kr fell 3.0 %") ||
              test::contains(r.summary, "with the nuisances the data carry (kr fell 2.9 %") ||
              test::contains(r.summary, "with the nuisances the data carry (kr fell 3.1 %"))
      << r.summary;
}

// A drive with 4 % second and 2 % third harmonic: the track's quadratic loss carries them into
// the fundamental near fn, which named rubber viscoelasticity (gain 1.2) while the model's
// correction assumed a pure sine. Each dwell's model is now driven as it was.
TEST(Nuisances, ADistortedDriveIsModelledNotNamed) {
  study::RigSetup setup{sample1(), 0, {}};
  setup = study::with_nuisance(setup, "drive_distortion", 2);
  const DiagnosisReport r = diagnose(study::rig_input(setup, 56));
  std::printf("distorted drive: cause %s, baseline %.2f sigma\n", r.cause.c_str(),
              r.baseline.heldout_rms);
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.3);
  EXPECT_TRUE(study::has_note(r, "174 had a distorted drive (THD above 0.1 %), modelled"));
}

// A load cell's 5 N offset creeping 2 N over each dwell: taken out of K* dwell by dwell (it moved
// k' by 0.1 % at 0.05 mm), and the report says how many dwells it touched.
TEST(Nuisances, AForceCreepIsTakenOutAndSaid) {
  study::RigSetup setup{sample1(), 0, {}};
  setup = study::with_nuisance(setup, "force_offset_drift", 1);
  const DiagnosisReport r = diagnose(study::rig_input(setup, 57));
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.3);
  bool said = false;
  for (const auto& note : r.notes) {
    said = said || (test::contains(note, "drifted within the dwell (the force creeping 2 N") &&
                    test::contains(note, "fitted and removed from K*"));
    // A clean drive under 1 % noise is not called distorted.
    EXPECT_FALSE(test::contains(note, "had a distorted drive")) << note;
  }
  EXPECT_TRUE(said);
}

// Entrained air under a drift through the test moves the fixed point Q to 6.5 Hz (fn 13.8): the
// paper's method started the fit with Df 207 and a sixth of Ku, and the fit ended with no fluid
// at all (reduced chi-square 6.6e5), so nothing could be named. A start from the curves (fn
// from the peak of k') takes over where the fit is that far off: the air is named, the drift
// kept in its model.
TEST(Nuisances, AStartTheFixedPointsMisleadIsTakenFromTheCurves) {
  study::RigSetup setup{sample1(), 0, {}};
  setup = study::with_nuisance(setup, "test_drift", 1);
  setup.truth = study::with_hidden_effect(setup.truth, "entrained_air", 1);
  const DiagnosisReport r = diagnose(study::rig_input(setup, 2303));
  std::printf("air under drift: cause %s, baseline fit reduced chi2 %.3g, extended %.2f sigma\n",
              r.cause.c_str(), r.baseline.fit.reduced_chi2, r.extended.heldout_rms);
  EXPECT_EQ(r.cause, "entrained_air") << r.summary;
  EXPECT_EQ(r.causes.size(), 1u);
  EXPECT_LT(r.baseline.fit.reduced_chi2, 2e4);
  ASSERT_TRUE(r.extended.params.effects.test_drift.has_value());
  EXPECT_NEAR(r.extended.params.effects.test_drift->stiffness_fall, 0.03, 0.005);
  EXPECT_NEAR(r.extended.heldout_rms, 1.0, 0.3);
}

TEST(Nuisances, AMassUnderADriftIsStillNamedAndSized) {
  MountParams truth = study::with_hidden_effect(sample1(), "test_drift", 1);
  truth = study::with_hidden_effect(truth, "drive_point_mass", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 55, true));
  std::printf("drift + mass: cause %s, gain %.1f\n", r.cause.c_str(), r.gain);
  EXPECT_EQ(r.cause, "drive_point_mass") << r.summary;
  EXPECT_EQ(r.causes.size(), 1u) << r.summary;
  // The misfit is the mass's: the drift is kept on top of it, in the cause's model.
  EXPECT_FALSE(r.baseline.params.effects.test_drift.has_value());
  ASSERT_TRUE(r.extended.params.effects.test_drift.has_value());
  EXPECT_NEAR(r.extended.params.effects.test_drift->stiffness_fall, 0.03, 0.005);
  EXPECT_NEAR(r.extended.heldout_rms, 1.0, 0.3);
  ASSERT_NE(nuisance_named(r, "test_drift"), nullptr);
  EXPECT_TRUE(nuisance_named(r, "test_drift")->significant);
  EXPECT_TRUE(study::has_note(r, "A nuisance, kept in the cause's model"));
  ASSERT_TRUE(r.extended.magnitude.has_value());
  EXPECT_NEAR(*r.extended.magnitude / study::hidden_magnitude(truth, "drive_point_mass"), 1.0, 0.1);
}

TEST(Nuisances, AnEffectUnderTheNuisanceIsStillNamed) {
  MountParams truth = study::with_hidden_effect(sample1(), "rubber_amplitude_softening", 1);
  truth = study::with_hidden_effect(truth, "drive_point_mass", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 53, true));
  std::printf("softening + mass: cause %s, gain %.1f\n", r.cause.c_str(), r.gain);
  EXPECT_EQ(r.cause, "drive_point_mass") << r.summary;
  EXPECT_EQ(r.causes.size(), 1u) << r.summary;  // no false second cause
  ASSERT_TRUE(r.extended.magnitude.has_value());
  EXPECT_NEAR(*r.extended.magnitude / study::hidden_magnitude(truth, "drive_point_mass"), 1.0, 0.2);
}
#endif

}  // namespace
}  // namespace hem
