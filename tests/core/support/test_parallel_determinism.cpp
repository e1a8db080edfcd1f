// The work spread over the thread pool gives bitwise the same numbers on one thread and on two:
// the rig's sweep of dwells, the describing-function correction, and a diagnosis (its folds,
// candidates and starts), compared with memcmp / bit_cast, not within a tolerance.

#include <bit>
#include <cstdint>
#include <cstring>

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem_test.hpp"
#include "hidden_effects.hpp"

namespace hem {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(const std::vector<std::complex<double>>& a,
               const std::vector<std::complex<double>>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(std::complex<double>)) == 0;
}
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Runs `f` with the process's pool at 1 and then 2 threads, and restores the default.
template <class F>
auto on_one_and_two_threads(F f) {
  set_thread_count(1);
  auto one = f();
  set_thread_count(2);
  auto two = f();
  set_thread_count(default_thread_count());
  return std::pair(std::move(one), std::move(two));
}

TEST(ParallelDeterminism, RigSweepAndCorrection) {
  const MountParams truth = preset("inertia-track-216").params;
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 3;
  const auto plan = protocol("case2");
  const auto [one, two] = on_one_and_two_threads([&] {
    const RigRun run = run_rig(truth, plan, options);
    const auto points = estimate_frf(run.dwells);
    return std::pair(run, describing_function_correction(truth, points));
  });
  ASSERT_EQ(one.first.dwells.size(), plan.size());
  ASSERT_EQ(two.first.dwells.size(), plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& a = one.first.dwells[i];
    const auto& b = two.first.dwells[i];
    EXPECT_EQ(a.frequency_hz, plan[i].frequency_hz);
    EXPECT_TRUE(same_bits(a.time_s, b.time_s)) << "dwell " << i;
    EXPECT_TRUE(same_bits(a.displacement_m, b.displacement_m)) << "dwell " << i;
    EXPECT_TRUE(same_bits(a.force_n, b.force_n)) << "dwell " << i;
    EXPECT_EQ(one.first.settling[i].settle_periods, two.first.settling[i].settle_periods);
  }
  EXPECT_EQ(one.first.unsettled_dwells, two.first.unsettled_dwells);
  EXPECT_TRUE(same_bits(one.second, two.second));
  // The correction is a real one, not all ones: at Case 2's small amplitudes the describing
  // function is off by 4e-4 at most (2 % at 1 mm).
  double largest = 0;
  for (const auto& c : one.second)
    largest = std::max(largest, std::abs(c - 1.0));
  EXPECT_GT(largest, 1e-4);
}

void expect_same(const ModelScore& a, const ModelScore& b) {
  SCOPED_TRACE(a.effect);
  EXPECT_EQ(a.effect, b.effect);
  EXPECT_TRUE(same_bits(a.fit.values, b.fit.values));
  EXPECT_TRUE(same_bits(a.fit.uncertainties, b.fit.uncertainties));
  EXPECT_TRUE(same_bits(a.fit.chi2, b.fit.chi2));
  EXPECT_TRUE(same_bits(a.heldout_chi2, b.heldout_chi2));
  EXPECT_TRUE(same_bits(a.heldout_rms, b.heldout_rms));
  EXPECT_TRUE(same_bits(a.fold_chi2, b.fold_chi2));
  EXPECT_TRUE(same_bits(a.bic, b.bic));
  EXPECT_TRUE(same_bits(a.gain, b.gain));
  EXPECT_TRUE(same_bits(a.correction, b.correction));
  EXPECT_EQ(a.significant, b.significant);
  EXPECT_EQ(a.identifiable, b.identifiable);
  EXPECT_EQ(a.note, b.note);
}

TEST(ParallelDeterminism, Diagnosis) {
  MountParams truth = preset("inertia-track-216").params;
  truth.effects.drive_point_mass = {0.04};
  const DiagnosisInput input = study::rig_input(truth, 21, false);
  DiagnosisOptions options;
  // Under the sanitizers one candidate (35 s there with three): the order of the pool's work is
  // the same, and the numbers' bits do not depend on the build.
  options.candidates = {"drive_point_mass"};
  if (!HEM_TESTS_SANITIZED)
    options.candidates = {"drive_point_mass", "force_sensor_lag", "entrained_air"};
  const auto [one, two] = on_one_and_two_threads([&] { return diagnose(input, options); });
  EXPECT_EQ(one.cause, "drive_point_mass") << one.summary;
  EXPECT_EQ(one.cause, two.cause);
  EXPECT_EQ(one.summary, two.summary);
  EXPECT_EQ(one.notes, two.notes);
  EXPECT_EQ(one.fold_names, two.fold_names);
  expect_same(one.baseline, two.baseline);
  ASSERT_EQ(one.ranking.size(), two.ranking.size());
  for (std::size_t i = 0; i < one.ranking.size(); ++i)
    expect_same(one.ranking[i], two.ranking[i]);
  ASSERT_EQ(one.pairs.size(), two.pairs.size());
  for (std::size_t i = 0; i < one.pairs.size(); ++i)
    expect_same(one.pairs[i], two.pairs[i]);
  expect_same(one.extended, two.extended);
  EXPECT_TRUE(same_bits(one.gain, two.gain));
}

}  // namespace
}  // namespace hem
