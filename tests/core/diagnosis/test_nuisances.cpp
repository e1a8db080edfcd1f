// Nuisances are not causes (issue 13): rubber that softens with amplitude (Payne) is fitted on
// the baseline, kept in it where the data support it and reported apart; before, the same data
// named rubber viscoelasticity as the cause (6 of 6).

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem_test.hpp"
#include "hidden_effects.hpp"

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
  ASSERT_EQ(nuisance_candidates().size(), 1u);
  EXPECT_EQ(nuisance_candidates().front().id, "rubber_amplitude_softening");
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
  bool reported = false;
  for (const auto& note : r.notes)
    reported = reported || test::contains(note, "A nuisance, kept in the baseline and not a cause");
  EXPECT_TRUE(reported);
}

TEST(Nuisances, NullDataKeepNone) {
  const DiagnosisReport r = diagnose(study::rig_input(sample1(), 52, true));
  const ModelScore* softening = nuisance_named(r, "rubber_amplitude_softening");
  ASSERT_NE(softening, nullptr);
  EXPECT_FALSE(softening->significant) << softening->note;
  EXPECT_FALSE(r.baseline.params.effects.rubber_amplitude_softening.has_value());
  EXPECT_EQ(r.cause, "none");
}

TEST(Nuisances, AnEffectUnderTheNuisanceIsStillNamed) {
  MountParams truth = study::with_hidden_effect(sample1(), "rubber_amplitude_softening", 1);
  truth = study::with_hidden_effect(truth, "drive_point_mass", 1);
  const DiagnosisReport r = diagnose(study::rig_input(truth, 53, true));
  std::printf("softening + mass: cause %s, gain %.1f\n", r.cause.c_str(), r.gain);
  EXPECT_EQ(r.cause, "drive_point_mass") << r.summary;
  ASSERT_TRUE(r.extended.magnitude.has_value());
  EXPECT_NEAR(*r.extended.magnitude / study::hidden_magnitude(truth, "drive_point_mass"), 1.0, 0.2);
}
#endif

}  // namespace
}  // namespace hem
