// The decoupler membrane's fit (decoupler_fit.hpp) where it must not claim a result: a membrane
// that rattles on its cage (the rig and the model find its periodic state on different
// branches) leaves a misfit far beyond the noise, and then no parameter is called determined,
// however small its formal uncertainty; bad input is refused. The fit that recovers a membrane
// is tested end to end (tests/server/test_decoupler_identify.cpp).

#include "hem/identification/decoupler_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/model_term.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

#if !HEM_TESTS_SANITIZED
// Each fitted membrane parameter of `fit` determined, and what the model sees of the membrane
// within 10 % and 2.5 of its sigma of `truth`'s (printed with `tag`). A rigid membrane's model
// sees its parameters themselves; a compliant one's only Ad h, rho ld / Ad and the others per
// Ad^2 (decoupler_fit.cpp holds its Ad at a start's), so those are compared, each with the
// relative sigma of the one fitted parameter in it.
void expect_membrane(const DecouplerIdentification& fit, const Decoupler& truth, const char* tag) {
  const Decoupler& fitted = *fit.params.effects.decoupler;
  ASSERT_EQ(fitted.compliant(), truth.compliant()) << tag << ": the membrane's form";
  struct Seen {
    const char* key;  // the fitted parameter
    double (*of)(const Decoupler&);
  };
  std::vector<Seen> seen;
  if (!truth.compliant()) {
    seen = {{"Ad_m2", [](const Decoupler& d) { return d.Ad_m2; }},
            {"ld_m", [](const Decoupler& d) { return d.ld_m; }},
            {"gap_m", [](const Decoupler& d) { return d.gap_m; }},
            {"kd_n_per_m", [](const Decoupler& d) { return d.kd_n_per_m; }},
            {"xi", [](const Decoupler& d) { return d.xi; }}};
  } else {
    seen = {
        {"gap_m", [](const Decoupler& d) { return d.gap_m * d.Ad_m2; }},
        {"ld_m", [](const Decoupler& d) { return d.ld_m / d.Ad_m2; }},
        {"kd_n_per_m", [](const Decoupler& d) { return d.kd_n_per_m / (d.Ad_m2 * d.Ad_m2); }},
        {"cb_m_per_n", [](const Decoupler& d) { return d.cb_m_per_n * d.Ad_m2 * d.Ad_m2; }},
        {"mm_kg", [](const Decoupler& d) { return d.mm_kg / (d.Ad_m2 * d.Ad_m2); }},
        {"cf_ns_per_m", [](const Decoupler& d) { return d.cf_ns_per_m / (d.Ad_m2 * d.Ad_m2); }},
        {"cm_ns_per_m", [](const Decoupler& d) { return d.cm_ns_per_m / (d.Ad_m2 * d.Ad_m2); }}};
  }
  for (const auto& [key, of] : seen) {
    SCOPED_TRACE(key);
    const auto& p = *std::find_if(fit.parameters.begin(), fit.parameters.end(),
                                  [&](const DecouplerParameter& q) { return q.key == key; });
    const double value = of(fitted), expected = of(truth);
    const double sigma = std::abs(value) * p.uncertainty / std::abs(p.value);
    std::cout << "[ " << tag << " ] " << key
              << (truth.compliant() ? " (as the model sees it) " : " ") << value << " +- " << sigma
              << " (true " << expected << ")\n";
    EXPECT_TRUE(p.determined) << p.note;
    EXPECT_TRUE(test::near_rel(value, expected, 0.10));
    EXPECT_LT(std::abs(value - expected), 2.5 * sigma);
  }
}

// The membrane fitted on the exact type 1 mount from a Table 3 rig run of `truth` (1 % noise, 2 %
// scatter of kr, br, Ap, Ku and Df), trying the forms `form` (the end-to-end tests,
// test_decoupler_identify.cpp, try both on compliant data).
DecouplerIdentification fit_on_type1(const MountParams& truth, std::uint64_t seed,
                                     MembraneForm form = MembraneForm::any) {
  RigOptions options;
  options.noise_rel = 0.01;
  options.scatter_rel = 0.02;
  options.seed = seed;
  const auto points = estimate_frf(run_rig(truth, protocol("paper-table3"), options).dwells);
  DecouplerFitOptions fit;
  fit.form = form;
  return identify_decoupler(points, preset("inertia-track-216").params, fit);
}

// Numerical claims, checked in the release build (each a rig run and a fit: 20-56 s under the
// sanitizers); the sanitizer run keeps the refusals below and the server test's fit.
TEST(DecouplerFit, ARattlingMembraneIsNotCalledDetermined) {
  // A wider membrane than the presets', lightly damped: at 0.1 mm it strikes its cage near
  // its 199 Hz resonance.
  MountParams truth = preset("track-decoupler").params;
  truth.effects.decoupler = Decoupler{.Ad_m2 = 650e-6,
                                      .ld_m = 20e-3,
                                      .gap_m = 0.9e-3,
                                      .kd_n_per_m = 3000,
                                      .kc_n_per_m = 3.927e5,
                                      .xi = 30,
                                      .cb_m_per_n = 0,
                                      .mm_kg = 0,
                                      .cf_ns_per_m = 0,
                                      .cm_ns_per_m = 0};
  RigOptions options;
  options.noise_rel = 0.01;
  options.seed = 4;
  const auto points = estimate_frf(run_rig(truth, protocol("paper-table3"), options).dwells);
  const auto fit = identify_decoupler(points, preset("inertia-track-216").params);
  // Measured: chi2/dof 471 (the presets' membranes: 9-11), the resonance right (199.1 Hz).
  EXPECT_GT(fit.reduced_chi2, 100);
  EXPECT_GT(fit.type1_reduced_chi2, 1e5);
  EXPECT_NEAR(fit.membrane_resonance_hz, 199.1, 2.0);
  ASSERT_EQ(fit.parameters.size(), 11u);
  for (const auto& p : fit.parameters) {
    SCOPED_TRACE(p.key);
    EXPECT_FALSE(p.determined);
    if (p.fitted) {
      EXPECT_TRUE(test::contains(p.note, "misses these data")) << p.note;
    }
  }
}

// The disturbing plate's membrane (type 3) on a sample 2 % apart from the type 1 mount in kr,
// br, Ap, Ku and Df: each membrane parameter within 10 % and 2.5 of its sigma of the truth (the
// sigma scaled by the misfit: chi2/dof 4-6 here).
TEST(DecouplerFit, TheTypeThreeMembraneWithinItsUncertainty) {
  const MountParams truth = preset("track-decoupler-plate").params;
  const auto fit = fit_on_type1(truth, 5, MembraneForm::compliant);
  std::cout << "[ type 3 ] chi2/dof " << fit.reduced_chi2 << "\n";
  EXPECT_LT(fit.reduced_chi2, 30);
  expect_membrane(fit, *truth.effects.decoupler, "type 3");
  // Clean data: neither nuisance explains the misfit the correction leaves.
  ASSERT_EQ(fit.nuisances.size(), 2u);
  for (const auto& n : fit.nuisances) {
    std::cout << "[ type 3 ] " << n.id << " chi2/dof " << n.reduced_chi2 << " against "
              << n.chi2_without << ": " << n.note << "\n";
    EXPECT_FALSE(n.kept) << n.id << ": " << n.note;
  }
}

// Real data's nuisances under a type 2 membrane: kr falling 3 % and the viscosity 10 % through
// the test (the mount warms), and a rubber that softens 4 % with amplitude (corner 0.2 mm). With
// neither fitted the membrane came out 12-50 % off (docs/decoupler.md); fitted with it, each is
// found and the membrane is within 10 % and 2.5 sigma.
TEST(DecouplerFit, TheTypeTwoMembraneUnderADriftAndASofteningRubber) {
  MountParams truth = preset("track-decoupler").params;
  model_term("test_drift").add_example(truth, 1);
  model_term("rubber_amplitude_softening").add_example(truth, 1);
  const auto fit = fit_on_type1(truth, 6, MembraneForm::compliant);
  std::cout << "[ type 2, nuisances ] chi2/dof " << fit.reduced_chi2 << "\n";
  ASSERT_EQ(fit.nuisances.size(), 2u);
  for (const auto& n : fit.nuisances) {
    std::cout << "[ type 2, nuisances ] " << n.id << " " << n.magnitude << " chi2/dof "
              << n.reduced_chi2 << " against " << n.chi2_without << ": " << n.note << "\n";
    EXPECT_TRUE(n.kept) << n.id << ": " << n.note;
  }
  ASSERT_TRUE(fit.params.effects.test_drift.has_value());
  EXPECT_NEAR(fit.params.effects.test_drift->stiffness_fall, 0.03, 0.01);
  ASSERT_TRUE(fit.params.effects.rubber_amplitude_softening.has_value());
  EXPECT_LT(fit.reduced_chi2, 30);
  expect_membrane(fit, *truth.effects.decoupler, "type 2, nuisances");
  EXPECT_EQ(fit.correlation_keys.size(), fit.correlation.size());
}

#endif  // !HEM_TESTS_SANITIZED

TEST(DecouplerFit, TheMembranesFormIsNamedOrRefused) {
  for (const auto form : {MembraneForm::any, MembraneForm::rigid, MembraneForm::compliant})
    EXPECT_EQ(parse_membrane_form(membrane_form_name(form)), form);
  EXPECT_EQ(test::invalid_input_message([] { (void)parse_membrane_form("soft"); }),
            "the membrane's form must be any, rigid or compliant, got 'soft'");
}

TEST(DecouplerFit, RefusesATypeOneWithADecouplerAndTooFewPoints) {
  const MountParams type2 = preset("track-decoupler").params;
  FrfPoint point;
  point.amplitude_m = 0.05e-3;
  point.frequency_hz = 150;
  point.stiffness_n_per_m = {3e5, 1e5};
  const std::vector<FrfPoint> one{point};
  EXPECT_TRUE(
      test::contains(test::invalid_input_message([&] { (void)identify_decoupler(one, type2); }),
                     "already hold a decoupler"));
  EXPECT_TRUE(test::contains(test::invalid_input_message([&] {
                               (void)identify_decoupler(one, preset("inertia-track-216").params);
                             }),
                             "cannot determine"));
}

}  // namespace
}  // namespace hem
