// The paper's PIM step by step (pim.hpp): its printed numbers from its printed inputs, and each
// step inverting the model exactly.

#include "hem/identification/pim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::paper;
using units::mm_to_m;

const nlohmann::json& geometry() {
  return paper()["table1_geometry"];
}
const nlohmann::json& identified() {
  return paper()["identified"];
}

std::vector<FrfPoint> model_points(const MountParams& params, std::vector<double> amplitudes_mm,
                                   double lo_hz, double hi_hz, double step_hz) {
  const EquivalentLinearModel model(params);
  std::vector<FrfPoint> points;
  for (const double a : amplitudes_mm) {
    for (double f = lo_hz; f <= hi_hz + 1e-9; f += step_hz) {
      FrfPoint p;
      p.amplitude_m = mm_to_m(a);
      p.frequency_hz = f;
      p.stiffness_n_per_m = model.stiffness(f, p.amplitude_m);
      points.push_back(p);
    }
  }
  return points;
}

TEST(Pim, ChamberStiffnessPerTrackAsThePaper) {
  const double rho = geometry()["fluid_density_kg_per_m3"];
  const double Ai = units::mm2_to_m2(geometry()["inertia_track_area_Ai_mm2"].get<double>());
  const auto& fq = identified()["fn_from_Q_hz"];
  const auto& ku = identified()["Ku_GN_per_m5"];
  double sum = 0;
  for (const char* track : {"li_216.59", "li_121.29", "li_75.81"}) {
    const double li = mm_to_m(std::stod(std::string(track).substr(3)));
    const double Ku = chamber_stiffness_from_natural_frequency(fq[track], rho, li, Ai);
    EXPECT_NEAR(units::n_per_m5_to_gn_per_m5(Ku), ku[track].get<double>(), 0.05) << track;
    sum += Ku;
  }
  EXPECT_NEAR(units::n_per_m5_to_gn_per_m5(sum / 3), ku["average"].get<double>(), 0.05);
}

TEST(Pim, PistonAreaAsThePaper) {
  const auto& m = paper()["measured"];
  const double kr = units::n_per_mm_to_n_per_m(m["rubber_inphase_kr_n_per_mm"].get<double>());
  const double kinf =
      units::n_per_mm_to_n_per_m(m["type1_high_band_inphase_kinf_n_per_mm"].get<double>());
  const double Ku = units::gn_per_m5_to_n_per_m5(identified()["Ku_GN_per_m5"]["average"]);
  const double Ap = piston_area_from_high_band(kinf, kr, Ku);
  EXPECT_NEAR(units::m2_to_mm2(Ap), identified()["Ap_mm2"].get<double>(), 0.5);
  EXPECT_THROW((void)piston_area_from_high_band(kr, kr, Ku), NumericalFailure);
}

TEST(Pim, OrificeEquivalentLengthsAsThePaper) {
  const double rho = geometry()["fluid_density_kg_per_m3"];
  const double Ku = units::gn_per_m5_to_n_per_m5(identified()["Ku_GN_per_m5"]["average"]);
  const auto& fq = identified()["fn_from_Q_hz"];
  const auto& le = identified()["orifice_equivalent_length_mm"];
  for (const auto& [name, area_mm2] :
       {std::pair{"orifice_144mm2", 144.00}, std::pair{"orifice_785mm2", 785.40}}) {
    const double li = equivalent_track_length(fq[name], units::mm2_to_m2(area_mm2), Ku, rho);
    EXPECT_NEAR(units::m_to_mm(li), le[name].get<double>(), 0.02) << name;
  }
}

// Eq. (47) inverts Eqs. (42)-(44): k'1 of the model at fn gives back its Df.
TEST(Pim, LocalLossCoefficientInvertsTheModel) {
  for (const char* name :
       {"inertia-track-216", "orifice-144", "orifice-785", "orifice-785-plate"}) {
    const MountParams& params = preset(name).params;
    std::vector<ResonanceLoss> losses;
    for (const double a : {0.05, 0.1, 0.4, 1.0}) {
      losses.push_back({mm_to_m(a), stiffness_at_resonance(params, mm_to_m(a)).imag(), 1.0});
    }
    const auto fit = local_loss_coefficient(params, natural_frequency_hz(params), losses);
    EXPECT_TRUE(test::near_rel(fit.Df, params.Df, 1e-9)) << name;
    for (const double d : fit.Df_per_point)
      EXPECT_TRUE(test::near_rel(d, params.Df, 1e-9)) << name;
    EXPECT_GT(fit.Df_uncertainty, 0);
  }
}

TEST(Pim, OutOfPhaseInterpolationIsCubic) {
  std::vector<FrfPoint> curve;
  for (double f = 2; f <= 20; f += 2) {
    FrfPoint p;
    p.frequency_hz = f;
    p.stiffness_n_per_m = {0, 1 + 2 * f - 0.1 * f * f + 0.003 * f * f * f};
    p.k2_uncertainty_n_per_m = 1;
    curve.push_back(p);
  }
  for (const double f : {2.0, 3.3, 16.5, 19.9, 20.0}) {
    const auto v = out_of_phase_stiffness_at(curve, f);
    EXPECT_NEAR(v.value, 1 + 2 * f - 0.1 * f * f + 0.003 * f * f * f, 1e-9) << f;
    EXPECT_GT(v.uncertainty, 0.5);
  }
  EXPECT_THROW((void)out_of_phase_stiffness_at(curve, 21), InvalidInput);
}

TEST(Pim, HighBandMeanAtTheSmallestAmplitude) {
  const MountParams& params = preset("inertia-track-216-avg").params;
  const auto points = model_points(params, {0.1, 0.05}, 20, 200, 5);
  const auto band = high_band_inphase_mean(points);
  EXPECT_DOUBLE_EQ(band.amplitude_m, mm_to_m(0.05));
  EXPECT_EQ(band.k_inf.count, 31);
  const EquivalentLinearModel model(params);
  EXPECT_NEAR(band.k_inf.value, mean_inphase_stiffness_n_per_m(model, mm_to_m(0.05), 50, 200, 5),
              1e-6);
  EXPECT_THROW((void)high_band_inphase_mean(model_points(params, {0.4}, 2, 40, 2)), InvalidInput);
}

// The paper's k_inf (the band mean) sits above kr + Ap^2 Ku; the correction finds the Ap whose
// model band mean is the measured one, i.e. the truth.
TEST(Pim, CorrectedPistonAreaRemovesTheBias) {
  const MountParams& truth = preset("inertia-track-216-avg").params;
  const auto points = model_points(truth, {0.05, 0.1}, 20, 200, 5);
  const auto band = high_band_inphase_mean(points);
  const double paper_Ap =
      piston_area_from_high_band(band.k_inf.value, truth.kr_n_per_m, truth.Ku_n_per_m5);
  EXPECT_GT(paper_Ap / truth.Ap_m2 - 1, 0.01);  // the paper's route is biased by > 1 %
  MountParams start = truth;
  start.Ap_m2 = paper_Ap;
  const auto fixed = piston_area_matching_band_mean(start, band.k_inf.value, band.amplitude_m,
                                                    band.frequencies_hz);
  EXPECT_TRUE(test::near_rel(fixed.Ap_m2, truth.Ap_m2, 1e-9));
  // With the true Ap the model's band mean is 549.35 N/mm against kr + Ap^2 Ku = 540.11.
  const auto at_truth = piston_area_matching_band_mean(truth, band.k_inf.value, band.amplitude_m,
                                                       band.frequencies_hz);
  EXPECT_NEAR(units::n_per_m_to_n_per_mm(at_truth.model_mean_at_paper_Ap_n_per_m), 549.35, 0.05);
  EXPECT_NEAR(units::n_per_m_to_n_per_mm(at_truth.bias_n_per_m), 549.35 - 540.11, 0.05);
}

TEST(Pim, VolumeStiffnessFromPAndQIsExactWithoutDamping) {
  MountParams params = preset("inertia-track-216-avg").params;
  params.br_ns_per_m = 0;
  const auto P = p_point(params);
  const auto Q = q_point(params);
  const auto e = volume_stiffness_from_p_and_q(P.frequency_hz, Q.frequency_hz, Q.value);
  EXPECT_TRUE(test::near_rel(e.A_n_per_m, params.Ap_m2 * params.Ap_m2 * params.Ku_n_per_m5, 1e-9));
  EXPECT_TRUE(test::near_rel(e.kr_n_per_m, params.kr_n_per_m, 1e-9));
  EXPECT_THROW((void)volume_stiffness_from_p_and_q(20, 16.5, 5e5), NumericalFailure);
}

TEST(Pim, RubberPropertiesAndAFluidResonanceRefused) {
  const MountParams& rubber = preset("rubber").params;
  const auto points = model_points(rubber, {0.4, 1.0}, 2, 50, 2);
  const auto r = rubber_properties(points);
  EXPECT_TRUE(test::near_rel(r.kr_n_per_m.value, rubber.kr_n_per_m, 1e-9));
  EXPECT_TRUE(test::near_rel(r.br_ns_per_m.value, rubber.br_ns_per_m, 1e-9));
  const auto track = model_points(preset("inertia-track-216").params, {0.4, 1.0}, 2, 50, 2);
  EXPECT_TRUE(test::contains(test::invalid_input_message([&] { (void)rubber_properties(track); }),
                             "fluid resonance"));
}

}  // namespace
}  // namespace hem
