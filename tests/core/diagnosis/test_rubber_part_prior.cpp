// The rubber-only mount is another part: its kr and br are tied to the mount's by part-to-part
// scatter (ModelFitOptions::rubber_part_scatter), not set equal to them. A rubber part 2 %
// softer than the mount's rubber made the diagnosis name lower-chamber compliance (issue 13:
// 6 of 6, gain 4-14); with the prior it names nothing and says how the two rubbers compare.

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"
#include "hidden_effects.hpp"

namespace hem {
namespace {

using test::sample1;

// Sample 1 on the rig and a rubber part whose kr is `kr_scale` times the mount's rubber's.
DiagnosisInput with_rubber_part(double kr_scale, std::uint64_t seed) {
  DiagnosisInput input = study::rig_input(sample1(), seed, false);
  MountParams part = rubber_only(sample1());
  part.kr_n_per_m *= kr_scale;
  RigOptions rig;
  rig.noise_rel = 0.01;
  rig.seed = seed + 1000;
  input.rubber_points = estimate_frf(run_rig(part, protocol("case2"), rig).dwells);
  return input;
}

// The paper's model fitted to the mount and its rubber part with the diagnosis's free
// parameters and its describing-function correction, from the truth (the point is the prior,
// not the start).
ModelFitResult baseline_fit(const DiagnosisInput& input, double scatter) {
  std::vector<FreeParameter> free;
  for (const auto* key : {"kr_n_per_m", "br_ns_per_m", "Ap_m2", "Ku_n_per_m5", "Df"})
    free.push_back(base_parameter(key, sample1()));
  ModelFitOptions options;
  options.rubber_part_scatter = scatter;
  const auto correction = describing_function_correction(sample1(), input.points);
  return fit_model({input.points, correction, input.rubber_points, input.rubber_parts}, sample1(),
                   free, options);
}

TEST(RubberPartPrior, MeasuresHowFarTheRubberPartIsFromTheMountsRubber) {
  const DiagnosisInput input = with_rubber_part(0.98, 41);
  const ModelFitResult tied = baseline_fit(input, 0.03);
  ASSERT_TRUE(tied.rubber_part.has_value());
  const auto& part = *tied.rubber_part;
  std::printf("kr ratio %.4f +- %.4f, br ratio %.4f +- %.4f, reduced chi2 %.3f\n", part.kr_ratio,
              part.kr_ratio_uncertainty, part.br_ratio, part.br_ratio_uncertainty,
              tied.reduced_chi2);
  // The mount's kr over the part's is 1/0.98 = 1.0204; br is the same rubber's.
  EXPECT_NEAR(part.kr_ratio, 1.0 / 0.98, 3 * part.kr_ratio_uncertainty);
  // The two rubbers' kr are each measured to about 0.01 % by 1 % noise on many points: far
  // inside the prior's 3 %.
  EXPECT_GT(part.kr_ratio_uncertainty, 2e-5);
  EXPECT_LT(part.kr_ratio_uncertainty, 0.002);
  EXPECT_NEAR(part.br_ratio, 1.0, 3 * part.br_ratio_uncertainty + 0.01);
  EXPECT_DOUBLE_EQ(part.scatter, 0.03);
  // The mount's own kr comes back, not the part's.
  EXPECT_NEAR(tied.params.kr_n_per_m / sample1().kr_n_per_m, 1.0, 0.01);
  EXPECT_NEAR(tied.reduced_chi2, 1.0, 0.25);
  EXPECT_EQ(tied.residuals,
            2 * static_cast<int>(input.points.size() + input.rubber_points.size()) + 2);

  // Held equal (the paper's assumption), the 2 % lands in the residual.
  const ModelFitResult equal = baseline_fit(input, 0.0);
  EXPECT_FALSE(equal.rubber_part.has_value());
  std::printf("equal rubbers: reduced chi2 %.3f\n", equal.reduced_chi2);
  EXPECT_GT(equal.reduced_chi2, tied.reduced_chi2 + 0.5);
}

TEST(RubberPartPrior, WithoutRubberPointsThePriorIsNotThere) {
  const DiagnosisInput input = study::rig_input(sample1(), 42, false);
  const ModelFitResult fit = baseline_fit(input, 0.03);
  EXPECT_FALSE(fit.rubber_part.has_value());
  EXPECT_EQ(fit.residuals, 2 * static_cast<int>(input.points.size()));
}

TEST(RubberPartPrior, RefusesAScatterThatIsNoNumber) {
  const DiagnosisInput input = with_rubber_part(1.0, 43);
  for (const double bad : {-0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const std::string message = test::invalid_input_message([&] { baseline_fit(input, bad); });
    EXPECT_TRUE(test::contains(message, "part-to-part scatter")) << message;
  }
}

// Two rubber parts, 2 % softer and 2 % stiffer than the mount's rubber: their spread gives
// the scatter (2 %), and each part has kr, br of its own in the fit.
TEST(RubberPartPrior, TwoPartsGiveTheScatterAndEachTheirOwnKr) {
  const DiagnosisInput softer = with_rubber_part(0.98, 45);
  const DiagnosisInput stiffer = with_rubber_part(1.02, 46);
  DiagnosisInput input = softer;
  input.rubber_points.insert(input.rubber_points.end(), stiffer.rubber_points.begin(),
                             stiffer.rubber_points.end());
  input.rubber_parts.assign(softer.rubber_points.size(), 0);
  input.rubber_parts.resize(input.rubber_points.size(), 1);
  const double scatter = estimate_rubber_part_scatter(input.rubber_points, input.rubber_parts);
  std::printf("two parts: estimated scatter %.4f\n", scatter);
  // The logs -0.0202 and +0.0198 of kr, br alike: sqrt((2 x 0.02^2) / 2).
  EXPECT_NEAR(scatter, 0.02, 0.002);

  const ModelFitResult fit = baseline_fit(input, scatter);
  ASSERT_TRUE(fit.rubber_part.has_value());
  EXPECT_EQ(fit.rubber_part->parts, 2);
  // The mount over the parts' geometric mean, sqrt(0.98 x 1.02) = 0.9998.
  EXPECT_NEAR(fit.rubber_part->kr_ratio, 1.0 / std::sqrt(0.98 * 1.02), 0.002);
  EXPECT_NEAR(fit.params.kr_n_per_m / sample1().kr_n_per_m, 1.0, 0.01);
  EXPECT_NEAR(fit.reduced_chi2, 1.0, 0.25);
  // Each part's 2 % is one sigma of the scatter: a tension of about 2 (four ratios).
  EXPECT_NEAR(fit.rubber_part->tension_chi2, 2.0, 0.6);
  EXPECT_EQ(fit.residuals,
            2 * static_cast<int>(input.points.size() + input.rubber_points.size()) + 4);
}

TEST(RubberPartPrior, RefusesPartIndicesThatDoNotMatchThePoints) {
  const DiagnosisInput input = with_rubber_part(1.0, 47);
  std::vector<std::size_t> short_list(3, 0);
  EXPECT_TRUE(test::contains(test::invalid_input_message([&] {
                               (void)rubber_part_count(input.rubber_points.size(), short_list);
                             }),
                             "rubber part indices"));
  std::vector<std::size_t> gap(input.rubber_points.size(), 2);
  EXPECT_TRUE(test::contains(test::invalid_input_message(
                                 [&] { (void)rubber_part_count(input.rubber_points.size(), gap); }),
                             "rubber part 0 has no points"));
  std::vector<std::size_t> one(input.rubber_points.size(), 0);
  EXPECT_TRUE(test::contains(test::invalid_input_message([&] {
                               (void)estimate_rubber_part_scatter(input.rubber_points, one);
                             }),
                             "two or more rubber parts"));
}

#if !HEM_TESTS_SANITIZED
TEST(RubberPartPrior, ARubberPartTwoPercentSofterNamesNothing) {
  const DiagnosisInput input = with_rubber_part(0.98, 44);
  const DiagnosisReport r = diagnose(input);
  std::printf("2 %% softer part: cause %s, gain %.2f, held-out RMS %.2f, %.1f s\n", r.cause.c_str(),
              r.gain, r.baseline.heldout_rms, r.seconds);
  EXPECT_EQ(r.cause, "none") << r.summary;
  EXPECT_NEAR(r.baseline.heldout_rms, 1.0, 0.3);
  bool said = false;
  for (const auto& note : r.notes) {
    said = said || (test::contains(note, "kr of this mount is 2.") &&
                    test::contains(note, "above the rubber part's") &&
                    test::contains(note, "within the 3 % part-to-part scatter"));
  }
  EXPECT_TRUE(said) << r.summary;

  // The paper's assumption on the same data: the mismatch is named as a cause.
  DiagnosisOptions equal;
  equal.fit.rubber_part_scatter = 0;
  const DiagnosisReport forced = diagnose(input, equal);
  std::printf("the same rubber assumed: cause %s, gain %.2f\n", forced.cause.c_str(), forced.gain);
  EXPECT_NE(forced.cause, "none");
}
#endif

}  // namespace
}  // namespace hem
