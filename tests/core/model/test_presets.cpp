// The presets carry the paper's printed numbers; this checks them against
// tests/data/fan-lu-2007.json and checks the fixed point Q of each against the paper.

#include "hem/model/presets.hpp"

#include <iostream>

#include "hem/model/equivalent_linear.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::near_rel;
using test::paper;

TEST(Presets, EveryPresetValidates) {
  EXPECT_EQ(presets().size(), 12u);
  for (const auto& p : presets())
    EXPECT_NO_THROW(validate(p.params)) << p.name;
}

TEST(Presets, RubberAndFluidValuesAreThePapers) {
  const auto& measured = paper()["measured"];
  const auto& identified = paper()["identified"];
  const auto& geometry = paper()["table1_geometry"];
  for (const auto& p : presets()) {
    SCOPED_TRACE(std::string(p.name));
    EXPECT_DOUBLE_EQ(
        p.params.kr_n_per_m,
        units::n_per_mm_to_n_per_m(measured["rubber_inphase_kr_n_per_mm"].get<double>()));
    EXPECT_DOUBLE_EQ(
        p.params.br_ns_per_m,
        units::ns_per_mm_to_ns_per_m(measured["rubber_damping_br_ns_per_mm"].get<double>()));
    EXPECT_DOUBLE_EQ(p.params.rho_kg_per_m3, geometry["fluid_density_kg_per_m3"].get<double>());
    EXPECT_DOUBLE_EQ(p.params.mu_pa_s, geometry["fluid_viscosity_pa_s"].get<double>());
    EXPECT_DOUBLE_EQ(p.params.xi_d, identified["local_loss_factor_xi_d"].get<double>());
    if (p.kind != MountKind::rubber) {
      EXPECT_DOUBLE_EQ(p.params.Ap_m2, units::mm2_to_m2(identified["Ap_mm2"].get<double>()));
    }
  }
  EXPECT_EQ(preset("rubber").params.Ap_m2, 0.0);
}

TEST(Presets, TracksAndOrificesAreThePapers) {
  const auto& identified = paper()["identified"];
  const auto& ku = identified["Ku_GN_per_m5"];
  const auto& df = identified["table4_Df"];
  const auto& equivalent = identified["orifice_equivalent_length_mm"];
  const auto& table2 = paper()["table2_samples"];
  struct Expect {
    const char* name;
    double li_mm, Ai_mm2, di_mm, Ku_gn, Df;
  };
  const double track_li[] = {table2[0]["li_mm"], table2[4]["li_mm"], table2[5]["li_mm"]};
  const double Ai = table2[0]["Ai_mm2"], di = table2[0]["di_mm"];
  const Expect expected[] = {
      {"inertia-track-216", track_li[0], Ai, di, ku["li_216.59"], df["inertia_track"]["Df"]},
      {"inertia-track-121", track_li[1], Ai, di, ku["li_121.29"], df["inertia_track"]["Df"]},
      {"inertia-track-76", track_li[2], Ai, di, ku["li_75.81"], df["inertia_track"]["Df"]},
      {"inertia-track-216-avg", track_li[0], Ai, di, ku["average"], df["inertia_track"]["Df"]},
      {"inertia-track-121-avg", track_li[1], Ai, di, ku["average"], df["inertia_track"]["Df"]},
      {"inertia-track-76-avg", track_li[2], Ai, di, ku["average"], df["inertia_track"]["Df"]},
      {"orifice-144", equivalent["orifice_144mm2"], table2[6]["Ai_mm2"], table2[6]["di_mm"],
       ku["average"], df["smaller_orifice"]["Df"]},
      {"orifice-785", equivalent["orifice_785mm2"], table2[7]["Ai_mm2"], table2[7]["di_mm"],
       ku["average"], df["larger_orifice"]["Df"]},
      {"orifice-785-plate", equivalent["orifice_785mm2"], table2[8]["Ai_mm2"], table2[8]["di_mm"],
       ku["average"], df["larger_orifice_plate"]["Df"]},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.name);
    const auto& p = preset(e.name).params;
    EXPECT_DOUBLE_EQ(p.li_m, units::mm_to_m(e.li_mm));
    EXPECT_DOUBLE_EQ(p.Ai_m2, units::mm2_to_m2(e.Ai_mm2));
    EXPECT_DOUBLE_EQ(p.di_m, units::mm_to_m(e.di_mm));
    EXPECT_DOUBLE_EQ(p.Ku_n_per_m5, units::gn_per_m5_to_n_per_m5(e.Ku_gn));
    EXPECT_DOUBLE_EQ(p.Df, e.Df);
  }
}

TEST(Presets, NaturalFrequenciesAreThePapersFixedPointQ) {
  const auto& fq = paper()["identified"]["fn_from_Q_hz"];
  // Per-track Ku reproduces each track's Q (Section 2.3, +-0.05 Hz).
  EXPECT_NEAR(natural_frequency_hz(preset("inertia-track-216").params), fq["li_216.59"], 0.05);
  EXPECT_NEAR(natural_frequency_hz(preset("inertia-track-121").params), fq["li_121.29"], 0.05);
  EXPECT_NEAR(natural_frequency_hz(preset("inertia-track-76").params), fq["li_75.81"], 0.05);
  // The orifices' equivalent lengths were identified with the average Ku (Section 2.4).
  EXPECT_NEAR(natural_frequency_hz(preset("orifice-144").params), fq["orifice_144mm2"], 0.05);
  EXPECT_NEAR(natural_frequency_hz(preset("orifice-785").params), fq["orifice_785mm2"], 0.05);
  EXPECT_DOUBLE_EQ(q_point(preset("sample1").params).frequency_hz,
                   natural_frequency_hz(preset("inertia-track-216").params));
}

TEST(Presets, HighBandLimitWithAverageKuIsThePapersKinf) {
  const auto& p = preset("inertia-track-216-avg").params;
  const double k_inf = units::n_per_m_to_n_per_mm(high_band_inphase_limit_n_per_m(p));
  const double measured = paper()["measured"]["type1_high_band_inphase_kinf_n_per_mm"];
  EXPECT_NEAR(k_inf, measured, 0.1);
  // The paper's k_inf is the mean of k over 50-200 Hz (Case 2 grid, small amplitude). The
  // model's own mean over that band sits above the limit: a bias of the paper's method.
  const EquivalentLinearModel model(p);
  const double mean = units::n_per_m_to_n_per_mm(
      mean_inphase_stiffness_n_per_m(model, units::mm_to_m(0.05), 50, 200, 5));
  std::cout << "[ k_inf ] kr + Ap^2 Ku = " << k_inf << " N/mm; paper's measured 50-200 Hz mean "
            << measured << " N/mm; the model's own 50-200 Hz mean at 0.05 mm = " << mean
            << " N/mm (bias " << mean - k_inf << " N/mm)\n";
  EXPECT_GT(mean - k_inf, 5.0);
  EXPECT_LT(mean - k_inf, 60.0);
}

TEST(Presets, AliasesAndUnknownNames) {
  EXPECT_EQ(&preset("sample1"), &preset("inertia-track-216"));
  try {
    (void)preset("track-9");
    FAIL();
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("orifice-785-plate"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mount_kind_from_string("orifice_plate"), MountKind::orifice_plate);
  EXPECT_EQ(to_string(MountKind::track_decoupler), "track_decoupler");
  EXPECT_THROW((void)mount_kind_from_string("hydro"), InvalidInput);
}

}  // namespace
}  // namespace hem
