#pragma once
// What the paper's model leaves out (docs/effects.md): each effect by its id, with
// the parameters of the form the virtual rig uses. SI units; the unit is in every name.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hem {

// F_r = kr y1 + br y1' + sum k_i z_i,  z_i' = y1' - z_i / tau_i (Maxwell elements), so that
// K_r*(w) = kr + j w br + sum k_i j w tau_i / (1 + j w tau_i).
struct MaxwellElement {
  double k_n_per_m = 0;
  double tau_s = 0;
};
struct RubberViscoelasticity {
  std::vector<MaxwellElement> elements;
};

// A mass at the top not cancelled by the rig: F_meas = F + mr y1''.
struct DrivePointMass {
  double mr_kg = 0;
};

// The bellow is not free: p2 = -Kl (Ai y2 + Ad xd).
struct LowerChamberCompliance {
  double Kl_n_per_m5 = 0;
};

// Track friction beyond laminar: Darcy factor max(64/Re, scale 0.3164 Re^-1/4) in
// dp = f (li/di) rho |v| v / 2.
struct TurbulentTrackFlow {
  double scale = 1;  // 1 = Blasius
};

// Lossy upper-chamber walls: p1 = Ku V + cu V'.
struct ChamberWallDamping {
  double cu_pa_s_per_m3 = 0;
};

// A second, parallel fluid path through a free membrane of area Ad in a cage of half-gap h:
// fluid inertance rho ld / Ad, membrane stiffness kd inside the gap and kd + kc outside it,
// local loss xi (rho xi |u| u / 2 across the membrane).
//
// Rigid (cb = 0, the form of before): the fluid in the cage's holes and the membrane move as one,
// xd, of mass rho ld Ad + mm and viscous loss cf + cm. Compliant (cb > 0, docs/decoupler.md): a
// compliance cb (m/N: the membrane's bulging) couples the holes' fluid xd, which the membrane's
// surface sweeps, to the membrane's rigid motion xm, of mass mm, loss cm and suspension kd; the
// cage stops the surface, so its contact acts on xd:
//   rho ld Ad xd'' = Ad (p2 - p1) - (xd - xm) / cb - cf xd' - contact(xd) - rho xi Ad |xd'| xd' / 2
//   mm xm''        = (xd - xm) / cb - kd xm - cm xm'.
// In volumes the path then needs the pressure per volume
//   Zd = -M1 w^2 + j w R1 + Kc Zm / (Kc + Zm),  Zm = Zs - Mm w^2 + j w Rm,
// M1 = rho ld / Ad, R1 = cf / Ad^2, Kc = 1 / (cb Ad^2), Zs = kd / Ad^2, Mm = mm / Ad^2,
// Rm = cm / Ad^2, which falls faster than w^2 below its second resonance: what the paper's
// types 2 and 3 need (their dip and peak 132 and 170-180 Hz apart at their level).
struct Decoupler {
  double Ad_m2 = 0;
  double ld_m = 0;
  double gap_m = 0;
  double kd_n_per_m = 0;
  double kc_n_per_m = 0;
  double xi = 0;
  double cb_m_per_n = 0;   // the membrane's series compliance; 0: rigid
  double mm_kg = 0;        // the membrane's mass (with the fluid that moves with it)
  double cf_ns_per_m = 0;  // viscous loss of the fluid in the holes
  double cm_ns_per_m = 0;  // viscous loss of the membrane

  bool compliant() const { return cb_m_per_n > 0; }
};

// Air in the upper chamber softens it as the pressure swings grow: p1 = Ku V / (1 + |V|/V0).
struct EntrainedAir {
  double V0_m3 = 0;
};

// Measurement artefact: the force channel lags, F_meas(t) = F(t - tau); tau < 0: the
// displacement channel lags by |tau|.
struct ForceSensorLag {
  double tau_s = 0;
};

// Measurement artefact: a first-order low-pass on one channel, not compensated: tau > 0 on the
// force, F_meas = F / (1 + j w tau); tau < 0 on the displacement, y_meas = y / (1 + j w |tau|).
struct ChannelFilter {
  double tau_s = 0;
};

// A nuisance of real data: filled rubber softens with the amplitude of its strain (the Payne
// effect) and its loss grows with it. Kraus' form with exponent 1/2: kr and br at the dwell's
// amplitude Y1 are kr (1 - softening g) and br (1 + damping_rise g), g = Y1 / (Y1 + corner).
struct RubberAmplitudeSoftening {
  double softening = 0;
  double damping_rise = 0;
  double corner_m = 0;
};

// A nuisance of real data: kr and the fluid's viscosity fall through the test (the mount
// warms), linearly in the dwell's position t in the test (-1/2 first, 1/2 last):
// kr (1 - stiffness_fall t), mu (1 - viscosity_fall t) (hem/model/test_drift.hpp).
struct TestDrift {
  double stiffness_fall = 0;
  double viscosity_fall = 0;
};

struct Effects {
  std::optional<RubberViscoelasticity> rubber_viscoelasticity;
  std::optional<DrivePointMass> drive_point_mass;
  std::optional<LowerChamberCompliance> lower_chamber_compliance;
  std::optional<TurbulentTrackFlow> turbulent_track_flow;
  std::optional<ChamberWallDamping> chamber_wall_damping;
  std::optional<Decoupler> decoupler;
  std::optional<EntrainedAir> entrained_air;
  std::optional<ForceSensorLag> force_sensor_lag;
  std::optional<ChannelFilter> channel_filter;
  std::optional<RubberAmplitudeSoftening> rubber_amplitude_softening;
  std::optional<TestDrift> test_drift;

  bool empty() const { return active_ids().empty(); }
  // Ids of the effects present, in catalogue order.
  std::vector<std::string_view> active_ids() const;
  // Present effects that make the model nonlinear in the amplitude beyond the paper's quadratic
  // track loss (turbulent_track_flow, decoupler, entrained_air).
  bool has_nonlinear() const;
};

// Every effect id of docs/effects.md, in catalogue order.
const std::vector<std::string_view>& effect_ids();

// Throws InvalidInput naming the effect and field of the first value that is not finite or
// outside its physical range.
void validate(const Effects& effects);

}  // namespace hem
