#include "hem/diagnosis/effect_candidates.hpp"

#include <array>
#include <cmath>

#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

using units::kPi;

FreeParameter log_parameter(std::string key, std::function<double&(MountParams&)> field,
                            double lower, double upper) {
  return FreeParameter{std::move(key), std::move(field), true, 1, lower, upper};
}
FreeParameter linear_parameter(std::string key, std::function<double&(MountParams&)> field,
                               double typical, double upper) {
  return FreeParameter{std::move(key), std::move(field), false, typical, 0.0, upper};
}

// The fluid resonance of a decoupler membrane alone against the upper chamber, Hz.
double decoupler_resonance_hz(const MountParams& p) {
  const auto& d = *p.effects.decoupler;
  return std::sqrt((p.Ku_n_per_m5 * d.Ad_m2 * d.Ad_m2 + d.kd_n_per_m) /
                   (p.rho_kg_per_m3 * d.ld_m * d.Ad_m2)) /
         (2 * kPi);
}

// The membrane's fluid length for a resonance at `hz`, at its area and stiffness.
double decoupler_length_for(const MountParams& p, const Decoupler& d, double hz) {
  const double w = 2 * kPi * hz;
  return (p.Ku_n_per_m5 * d.Ad_m2 * d.Ad_m2 + d.kd_n_per_m) / (p.rho_kg_per_m3 * d.Ad_m2 * w * w);
}

// eta_u = w cu / Ku at 100 Hz -> cu.
double wall_damping_for(const MountParams& p, double eta) {
  return eta * p.Ku_n_per_m5 / (2 * kPi * 100);
}

std::vector<EffectCandidate> make_candidates() {
  std::vector<EffectCandidate> c;

  EffectCandidate rubber;
  rubber.id = "rubber_viscoelasticity";
  rubber.what = "the main rubber is viscoelastic (its stiffness rises with frequency)";
  rubber.starts = 3;
  rubber.add = [](MountParams& p, const CandidateContext&, int variant) {
    // One Maxwell element of 0.2 kr with its corner at 20, 60 or 150 Hz.
    constexpr std::array corners_hz{20.0, 60.0, 150.0};
    const double tau = 1.0 / (2 * kPi * corners_hz[static_cast<std::size_t>(variant)]);
    p.effects.rubber_viscoelasticity = RubberViscoelasticity{{{0.2 * p.kr_n_per_m, tau}}};
  };
  rubber.parameters = [](const MountParams& p) {
    using E = MaxwellElement;
    const auto field = [](double E::*member) {
      return [member](MountParams& q) -> double& {
        return q.effects.rubber_viscoelasticity->elements[0].*member;
      };
    };
    // Corners within 5-500 Hz: outside, an element is only more br or more kr.
    return std::vector{log_parameter("rubber_viscoelasticity.k_n_per_m", field(&E::k_n_per_m),
                                     0.002 * p.kr_n_per_m, 2 * p.kr_n_per_m),
                       log_parameter("rubber_viscoelasticity.tau_s", field(&E::tau_s),
                                     1 / (2 * kPi * 500), 1 / (2 * kPi * 5))};
  };
  rubber.magnitude = [](const MountParams& p) {
    double sum = 0;
    for (const auto& e : p.effects.rubber_viscoelasticity->elements)
      sum += e.k_n_per_m;
    return sum / p.kr_n_per_m;
  };
  rubber.magnitude_name = "sum of the Maxwell stiffnesses over kr";
  c.push_back(rubber);

  EffectCandidate mass;
  mass.id = "drive_point_mass";
  mass.what = "a mass at the top of the mount is not cancelled (k falls like f^2)";
  mass.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.drive_point_mass = DrivePointMass{0.0};
  };
  mass.parameters = [](const MountParams&) {
    return std::vector{linear_parameter(
        "drive_point_mass.mr_kg",
        [](MountParams& p) -> double& { return p.effects.drive_point_mass->mr_kg; }, 0.05, 1.0)};
  };
  mass.magnitude = [](const MountParams& p) { return p.effects.drive_point_mass->mr_kg; };
  mass.magnitude_name = "mr_kg";
  c.push_back(mass);

  EffectCandidate lower;
  lower.id = "lower_chamber_compliance";
  lower.what = "the lower chamber's bellow is not free (it stiffens the fluid path)";
  lower.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.lower_chamber_compliance = LowerChamberCompliance{0.02 * p.Ku_n_per_m5};
  };
  lower.parameters = [](const MountParams& p) {
    return std::vector{linear_parameter(
        "lower_chamber_compliance.Kl_n_per_m5",
        [](MountParams& q) -> double& { return q.effects.lower_chamber_compliance->Kl_n_per_m5; },
        0.05 * p.Ku_n_per_m5, p.Ku_n_per_m5)};
  };
  lower.magnitude = [](const MountParams& p) {
    return p.effects.lower_chamber_compliance->Kl_n_per_m5;
  };
  lower.magnitude_name = "Kl_n_per_m5";
  c.push_back(lower);

  EffectCandidate turbulent;
  turbulent.id = "turbulent_track_flow";
  turbulent.what = "the flow in the track is turbulent at large amplitude (extra damping near fn)";
  turbulent.starts = 2;
  turbulent.add = [](MountParams& p, const CandidateContext&, int variant) {
    p.effects.turbulent_track_flow = TurbulentTrackFlow{variant == 0 ? 1.0 : 3.0};
  };
  turbulent.parameters = [](const MountParams&) {
    return std::vector{log_parameter(
        "turbulent_track_flow.scale",
        [](MountParams& p) -> double& { return p.effects.turbulent_track_flow->scale; }, 0.02, 50)};
  };
  turbulent.magnitude = [](const MountParams& p) { return p.effects.turbulent_track_flow->scale; };
  turbulent.magnitude_name = "scale on the Blasius factor";
  c.push_back(turbulent);

  EffectCandidate wall;
  wall.id = "chamber_wall_damping";
  wall.what = "the upper chamber's walls are lossy (the loss angle grows with f)";
  wall.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.chamber_wall_damping = ChamberWallDamping{wall_damping_for(p, 0.02)};
  };
  wall.parameters = [](const MountParams& p) {
    return std::vector{linear_parameter(
        "chamber_wall_damping.cu_pa_s_per_m3",
        [](MountParams& q) -> double& { return q.effects.chamber_wall_damping->cu_pa_s_per_m3; },
        wall_damping_for(p, 0.1), wall_damping_for(p, 2.0))};
  };
  wall.magnitude = [](const MountParams& p) {
    return p.effects.chamber_wall_damping->cu_pa_s_per_m3;
  };
  wall.magnitude_name = "cu_pa_s_per_m3";
  c.push_back(wall);

  EffectCandidate decoupler;
  decoupler.id = "decoupler";
  decoupler.what = "a decoupler membrane opens a second fluid path (dip and peak at 100-200 Hz)";
  decoupler.starts = 2;
  decoupler.add = [](MountParams& p, const CandidateContext&, int variant) {
    // The type-2 membrane of the presets, its fluid length set for a resonance of 120 or 200 Hz.
    Decoupler d = *preset("track-decoupler").params.effects.decoupler;
    d.ld_m = decoupler_length_for(p, d, variant == 0 ? 120.0 : 200.0);
    p.effects.decoupler = d;
  };
  decoupler.parameters = [](const MountParams& p) {
    const auto field = [](double Decoupler::*member) {
      return [member](MountParams& q) -> double& { return (*q.effects.decoupler).*member; };
    };
    const Decoupler& d = *p.effects.decoupler;
    return std::vector{
        log_parameter("decoupler.Ad_m2", field(&Decoupler::Ad_m2), 1e-3 * d.Ad_m2, 5 * d.Ad_m2),
        log_parameter("decoupler.ld_m", field(&Decoupler::ld_m), decoupler_length_for(p, d, 400),
                      decoupler_length_for(p, d, 50)),
        log_parameter("decoupler.gap_m", field(&Decoupler::gap_m), 0.05e-3, 3e-3),
        log_parameter("decoupler.xi", field(&Decoupler::xi), 0.05, 50)};
  };
  decoupler.magnitude = decoupler_resonance_hz;
  decoupler.magnitude_name = "membrane resonance, Hz";
  c.push_back(decoupler);

  EffectCandidate air;
  air.id = "entrained_air";
  air.what = "air in the upper chamber softens it at large amplitude (fn and Q move)";
  air.starts = 2;
  air.add = [](MountParams& p, const CandidateContext& context, int variant) {
    // Softening of 5 % or 15 % at the piston's volume swing of the largest amplitude:
    // N(a) ~ 1 - (8 / 3 pi) a.
    const double softening = variant == 0 ? 0.05 : 0.15;
    p.effects.entrained_air =
        EntrainedAir{p.Ap_m2 * context.largest_amplitude_m / (softening * 3 * kPi / 8)};
  };
  air.parameters = [](const MountParams&) {
    return std::vector{log_parameter(
        "entrained_air.V0_m3",
        [](MountParams& p) -> double& { return p.effects.entrained_air->V0_m3; }, 1e-12, 1.0)};
  };
  air.magnitude = [](const MountParams& p) { return p.effects.entrained_air->V0_m3; };
  air.magnitude_name = "V0_m3";
  c.push_back(air);

  EffectCandidate lag;
  lag.id = "force_sensor_lag";
  lag.what = "the force channel lags (the loss angle falls in proportion to f)";
  lag.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.force_sensor_lag = ForceSensorLag{0.0};
  };
  lag.parameters = [](const MountParams&) {
    return std::vector{linear_parameter(
        "force_sensor_lag.tau_s",
        [](MountParams& p) -> double& { return p.effects.force_sensor_lag->tau_s; }, 100e-6, 2e-3)};
  };
  lag.magnitude = [](const MountParams& p) { return p.effects.force_sensor_lag->tau_s; };
  lag.magnitude_name = "tau_s";
  c.push_back(lag);
  return c;
}

}  // namespace

std::span<const EffectCandidate> effect_candidates() {
  static const std::vector<EffectCandidate> candidates = make_candidates();
  return candidates;
}

const EffectCandidate& effect_candidate(std::string_view id) {
  std::string ids;
  for (const auto& c : effect_candidates()) {
    if (c.id == id) return c;
    ids += (ids.empty() ? "" : ", ") + std::string(c.id);
  }
  throw InvalidInput("unknown effect '" + std::string(id) + "'; the effects are " + ids);
}

}  // namespace hem
