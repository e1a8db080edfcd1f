#include "hem/model/multi_harmonic_balance.hpp"

#include <iostream>
#include <thread>

#include "hem/measurement/rig.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"
#include "hidden_effects.hpp"

namespace hem {
namespace {

using test::near_rel;
using units::mm_to_m;

// The time-domain shooting on a grid twice as fine as its default and settled ten times
// tighter: K* to well below 1e-6 relative (TimeDomain.HalvingTheStepChangesKStarBelowOnePpm).
TimeDomainOptions tight() {
  TimeDomainOptions o;
  o.min_steps_per_period = 512;
  o.min_steps_per_natural_period = 256;
  o.min_steps_per_contact_period = 64;
  o.settle_tolerance_rel = 1e-11;
  o.harmonics = 5;
  return o;
}

// Table 3's dwells (both cases, 174), every `stride`-th; under the sanitizers (10x slower) a
// fifth of those.
std::vector<DwellPlan> table3(std::size_t stride = 1) {
  const auto all = protocol("paper-table3");
  if (HEM_TESTS_SANITIZED) stride *= 5;
  std::vector<DwellPlan> some;
  for (std::size_t i = 0; i < all.size(); i += stride)
    some.push_back(all[i]);
  return some;
}

// Worst relative K* difference against the time domain over Table 3; every dwell must settle
// in the time domain and converge in H here. With a decoupler the membrane strikes its cage:
// K* changes by up to 3e-3 from H = 63 to 127 and by 2e-5 from 127 to 255 (the harmonics
// reach the contact's frequency, ~2 kHz), so the change test is not met at many dwells by the
// cap H = 255; what is asserted there is the agreement with the time domain.
double worst_against_time_domain(const MountParams& params, const std::string& what,
                                 std::size_t stride = 1) {
  const MultiHarmonicBalanceModel model(params);
  double worst = 0;
  int highest = 0, converged = 0, unsettled = 0;
  const auto dwells = table3(stride);
  for (const auto& dwell : dwells) {
    SCOPED_TRACE(what + " at " + std::to_string(dwell.frequency_hz) + " Hz, " +
                 std::to_string(dwell.amplitude_m) + " m");
    const auto td = simulate_dwell(params, dwell.frequency_hz, dwell.amplitude_m, tight());
    if (!td.summary.converged) {
      // No stable periodic state to compare with: the time domain finds the orbit unstable and
      // marching does not settle (the membrane of a small gap chatters at 130-190 Hz, 0.1 mm).
      ++unsettled;
      continue;
    }
    const auto mhb = model.solve(dwell.frequency_hz, dwell.amplitude_m);
    if (!params.effects.decoupler) {
      EXPECT_TRUE(mhb.converged) << "change " << mhb.change_rel << " at H = " << mhb.harmonics;
    }
    converged += mhb.converged ? 1 : 0;
    const double error =
        std::abs(mhb.stiffness_n_per_m - td.stiffness_n_per_m) / std::abs(td.stiffness_n_per_m);
    EXPECT_LT(error, 1e-4);
    worst = std::max(worst, error);
    highest = std::max(highest, mhb.harmonics);
  }
  std::cout << "[ " << what << " ] K* within " << worst << " of the time domain over "
            << dwells.size() << " dwells, H up to " << highest << ", the change test met at "
            << converged << "; " << unsettled << " without a stable periodic state\n";
  EXPECT_LE(unsettled * 10, static_cast<int>(dwells.size()));
  if (!params.effects.decoupler) {
    EXPECT_EQ(unsettled, 0);
  }
  return worst;
}

TEST(MultiHarmonicBalance, MatchesTheTimeDomainOnSample1OverTable3) {
  worst_against_time_domain(preset("inertia-track-216").params, "inertia-track-216");
}

TEST(MultiHarmonicBalance, MatchesTheTimeDomainOnTheDecouplerPresets) {
  // Whatever the presets hold (their numbers are read, not copied).
  // Every third dwell: up to ~0.1 s each at H = 255 (and the time domain's ~20 ms).
  for (const char* name : {"track-decoupler", "track-decoupler-plate"})
    worst_against_time_domain(preset(name).params, name, 3);
}

TEST(MultiHarmonicBalance, MatchesTheTimeDomainForEachEffectAtMidSize) {
  const MountParams& sample1 = preset("inertia-track-216").params;
  // Under the sanitizers every third dwell of each (every dwell took 15 s there).
  const std::size_t stride = HEM_TESTS_SANITIZED ? 3 : 1;
  for (const auto id : effect_ids()) {
    const std::string name(id);
    worst_against_time_domain(study::with_hidden_effect(sample1, name, 1), name,
                              name == "decoupler" ? std::size_t{3} : stride);
  }
}

// The harmonics beyond the fundamental too: the third harmonic of the force, which the
// one-harmonic balance does not have, agrees with the time domain's.
TEST(MultiHarmonicBalance, ThirdHarmonicOfTheForceMatchesTheTimeDomain) {
  const MountParams& p = preset("track-decoupler").params;
  const MultiHarmonicBalanceModel model(p);
  for (const auto& [f, a] : {std::pair{4.0, 1.0e-3}, {9.0, 0.8e-3}, {30.0, 0.8e-3}}) {
    SCOPED_TRACE(std::to_string(f) + " Hz");
    const auto td = simulate_dwell(p, f, a, tight());
    const auto mhb = model.solve(f, a);
    ASSERT_GE(mhb.force_harmonics.size(), 3u);
    EXPECT_EQ(mhb.force_harmonics[1], std::complex<double>(0.0));  // half-wave symmetry
    EXPECT_GT(std::abs(td.force_harmonics[2]), 1e-3 * std::abs(td.force_harmonics[0]));
    EXPECT_LT(std::abs(mhb.force_harmonics[2] - td.force_harmonics[2]),
              3e-4 * std::abs(td.force_harmonics[0]));
    EXPECT_TRUE(near_rel(mhb.force_harmonics[0], td.force_harmonics[0], 1e-4));
  }
}

// Without any amplitude-dependent term (no local loss, no nonlinear effect) the model is
// linear: one harmonic is exact, and the balance is the equivalent-linear model's K*.
TEST(MultiHarmonicBalance, IsTheEquivalentLinearModelWhenTheModelIsLinear) {
  MountParams p = preset("inertia-track-216").params;
  p.Df = 0;
  const MultiHarmonicBalanceModel model(p);
  const EquivalentLinearModel linear(p);
  for (const double f : {2.0, 16.0, 120.0}) {
    const auto s = model.solve(f, mm_to_m(1.0));
    EXPECT_TRUE(near_rel(s.stiffness_n_per_m, linear.stiffness(f, mm_to_m(1.0)), 1e-12));
    EXPECT_LT(s.total_harmonic_distortion, 1e-12);
    EXPECT_EQ(s.harmonics, 15);  // the first step of the continuation already agrees
  }
}

// The convergence test is what it says: the accepted K* is within convergence_rel of the
// next truncation's, and a tighter test takes more harmonics.
TEST(MultiHarmonicBalance, StopsWhenKStarChangesLessThanTheTolerance) {
  const MountParams& p = preset("inertia-track-216").params;
  const double f = 12, a = mm_to_m(1.0);
  MultiHarmonicBalanceOptions loose;
  loose.convergence_rel = 1e-4;
  MultiHarmonicBalanceOptions strict;
  strict.convergence_rel = 1e-7;
  const auto coarse = MultiHarmonicBalanceModel(p, loose).solve(f, a);
  const auto fine = MultiHarmonicBalanceModel(p, strict).solve(f, a);
  ASSERT_TRUE(coarse.converged);
  ASSERT_TRUE(fine.converged);
  EXPECT_LT(coarse.change_rel, 1e-4);
  EXPECT_LT(fine.change_rel, 1e-7);
  EXPECT_GT(fine.harmonics, coarse.harmonics);
  EXPECT_TRUE(near_rel(coarse.stiffness_n_per_m, fine.stiffness_n_per_m, 2e-4));
  // Capped below what the strict test needs: reported as not converged, with its K*.
  strict.max_harmonics = coarse.harmonics;
  const auto capped = MultiHarmonicBalanceModel(p, strict).solve(f, a);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.harmonics, coarse.harmonics);
}

// Re-entrant: two threads on one model give the same numbers, bit for bit, as one thread.
// Under the sanitizers (10x slower: 126 s there, the longest of the sanitizer tests) every
// fifth of Case 1's dwells, still every amplitude and the whole frequency range.
TEST(MultiHarmonicBalance, IsTheSameFromTwoThreads) {
  const MultiHarmonicBalanceModel model(preset("track-decoupler").params);
  std::vector<DwellPlan> dwells;
  const auto case1 = protocol("case1");
  for (std::size_t i = 0; i < case1.size(); i += HEM_TESTS_SANITIZED ? 5 : 1)
    dwells.push_back(case1[i]);
  std::vector<std::complex<double>> serial, a(dwells.size()), b(dwells.size());
  for (const auto& d : dwells)
    serial.push_back(model.stiffness(d.frequency_hz, d.amplitude_m));
  const auto run = [&](std::vector<std::complex<double>>& out) {
    for (std::size_t i = 0; i < dwells.size(); ++i)
      out[i] = model.stiffness(dwells[i].frequency_hz, dwells[i].amplitude_m);
  };
  std::thread first(run, std::ref(a)), second(run, std::ref(b));
  first.join();
  second.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

TEST(MultiHarmonicBalance, RejectsBadInput) {
  const MountParams& p = preset("inertia-track-216").params;
  const auto with = [&](auto change) {
    MultiHarmonicBalanceOptions o;
    change(o);
    return MultiHarmonicBalanceModel(p, o);
  };
  EXPECT_THROW(with([](auto& o) { o.first_harmonics = 4; }), InvalidInput);
  EXPECT_THROW(with([](auto& o) { o.max_harmonics = 3; }), InvalidInput);
  EXPECT_THROW(with([](auto& o) { o.convergence_rel = 0; }), InvalidInput);
  EXPECT_THROW(with([](auto& o) { o.samples_per_harmonic = 2; }), InvalidInput);
  EXPECT_THROW(with([](auto& o) { o.decoupler_contact_smoothing = 2; }), InvalidInput);
  const MultiHarmonicBalanceModel model(p);
  EXPECT_THROW(model.solve(0, 1e-3), InvalidInput);
  EXPECT_THROW(model.solve(10, -1e-3), InvalidInput);
  MountParams bad = p;
  bad.Ai_m2 = -1;
  EXPECT_THROW(MultiHarmonicBalanceModel{bad}, InvalidInput);
}

}  // namespace
}  // namespace hem
