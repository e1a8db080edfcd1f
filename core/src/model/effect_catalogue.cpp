#include "hem/model/effect_catalogue.hpp"

#include <array>
#include <string>

#include "hem/support/error.hpp"

namespace hem {
namespace {

// Typical ranges are those of the diagnosis study (README), worked out for the paper's sample 1
// (kr 217.84 N/mm, Ku 40.1 GN/m^5, Ap 2889 mm^2) where the physics gives them relative to it.
// The limits are not enforced: validate() takes any physical value.
constexpr double kPi = 3.14159265358979323846;
constexpr double kKr = 217.84e3;
constexpr double kKu = 40.1e9;
constexpr double kAp = 2.88947e-3;
// eta_u = w cu / Ku at 100 Hz.
constexpr double wall_damping(double eta) {
  return eta * kKu / (2 * kPi * 100);
}
// The piston's volume swing at 1 mm over the describing function's softening 8/(3 pi) a.
constexpr double air_volume(double softening) {
  return kAp * 1e-3 / (softening * 3 * kPi / 8);
}
// A Maxwell element's tau for its corner frequency.
constexpr double tau_for(double corner_hz) {
  return 1 / (2 * kPi * corner_hz);
}

constexpr std::array kRubber{
    EffectParameterInfo{"k_n_per_m", "k₁", "N/m", "N/mm", 1e3, 0.1 * kKr, 0.4 * kKr, 40e3, 0},
    EffectParameterInfo{"tau_s", "τ₁", "s", "ms", 1e-3, tau_for(150), tau_for(10), 2e-3, 0},
    EffectParameterInfo{"k_n_per_m", "k₂", "N/m", "N/mm", 1e3, 0.1 * kKr, 0.4 * kKr, 0, 1, true},
    EffectParameterInfo{"tau_s", "τ₂", "s", "ms", 1e-3, tau_for(150), tau_for(10), 0, 1, true},
};
constexpr std::array kMass{
    EffectParameterInfo{"mr_kg", "mr", "kg", "kg", 1, 0.01, 0.1, 0.05},
};
constexpr std::array kLowerChamber{
    EffectParameterInfo{"Kl_n_per_m5", "Kl", "N/m⁵", "GN/m⁵", 1e9, 0.02 * kKu, 0.1 * kKu, 2e9},
};
constexpr std::array kTurbulent{
    EffectParameterInfo{"scale", "scale on Blasius", "1", "1", 1, 0.5, 3, 1},
};
constexpr std::array kWall{
    EffectParameterInfo{"cu_pa_s_per_m3", "cu", "Pa·s/m³", "MPa·s/m³", 1e6, wall_damping(0.03),
                        wall_damping(0.2), 6e6},
};
constexpr std::array kDecoupler{
    EffectParameterInfo{"Ad_m2", "Ad", "m²", "mm²", 1e-6, 300e-6, 900e-6, 540.6e-6},
    EffectParameterInfo{"ld_m", "ld", "m", "mm", 1e-3, 10e-3, 25e-3, 16.24e-3},
    EffectParameterInfo{"gap_m", "half-gap h", "m", "mm", 1e-3, 0.2e-3, 1e-3, 0.75e-3},
    EffectParameterInfo{"kd_n_per_m", "kd", "N/m", "N/mm", 1e3, 2e3, 10e3, 3.691e3},
    EffectParameterInfo{"kc_n_per_m", "kc", "N/m", "N/mm", 1e3, 100e3, 1000e3, 392.7e3},
    EffectParameterInfo{"xi", "ξ", "1", "1", 1, 20, 80, 40},
};
constexpr std::array kAir{
    EffectParameterInfo{"V0_m3", "V0", "m³", "cm³", 1e-6, air_volume(0.25), air_volume(0.05),
                        30e-6},
};
constexpr std::array kLag{
    EffectParameterInfo{"tau_s", "τ", "s", "µs", 1e-6, 20e-6, 300e-6, 100e-6},
};

const std::array kCatalogue{
    EffectInfo{
        "rubber_viscoelasticity",
        "rubber viscoelasticity",
        EffectKind::mount,
        "Maxwell elements in the main rubber: k keeps rising across the high band",
        "The paper takes the main rubber as a spring kr and a dashpot br. Filled rubber relaxes: "
        "its stiffness rises with frequency and its loss is not proportional to it. Each Maxwell "
        "element, a spring ki in series with a dashpot of time constant τi, adds "
        "ki jωτi/(1 + jωτi) to the rubber's K*: nothing well below its corner 1/(2πτi), ki well "
        "above it, most loss near it. Left out, it biases Ap, which the paper's method takes "
        "from the high-band plateau of k.",
        "F_r = kr y1 + br y1' + Σ ki zi,  zi' = y1' − zi/τi",
        "one or two elements, Σ ki = 0.1-0.4 kr, corners 1/(2πτi) in 10-150 Hz",
        "in-phase k keeps rising across 50-200 Hz instead of a plateau; the rubber's loss is not "
        "proportional to ω",
        kRubber,
    },
    EffectInfo{
        "drive_point_mass",
        "drive-point mass",
        EffectKind::measurement,
        "an uncancelled mass at the top: high-band k falls ∝ f²",
        "The force is measured through whatever moves with the top of the mount: the rubber's "
        "own top, the fixture, the load cell's moving half. A rig that does not cancel that mass "
        "measures F + mr y1'', so k falls by mr ω², invisible at 20 Hz and tens of N/mm at "
        "200 Hz.",
        "F_meas = F + mr y1''",
        "0.01-0.1 kg",
        "high-band k falls like f²; k' and the loss angle are untouched",
        kMass,
    },
    EffectInfo{
        "lower_chamber_compliance",
        "lower-chamber compliance",
        EffectKind::mount,
        "a stiff bellow, Kl > 0: low-band k above kr (visible only with the main rubber known)",
        "The paper takes the lower bellow as free (Kl = 0). A bellow with some stiffness resists "
        "the fluid that the track pushes into it, which raises the track's resonance and lifts "
        "the low-band stiffness above kr. From one mount's dynamic stiffness alone it is a blind "
        "spot: kr + Ap²Ku·Kl/(Ku+Kl), Ku + Kl and Ap·Ku/(Ku+Kl) with Kl = 0 give exactly the "
        "same K*. It shows only when kr is measured on its own, on the main-rubber-only mount "
        "(--rubber, rubber_sample_id).",
        "p2 = −Kl (Ai ŷ2 + Ad xd)",
        "Kl = 0.02-0.1 Ku",
        "low-band k above kr by about Ap²Ku·Kl/(Ku+Kl); fn higher than the Ku from k∞ predicts",
        kLowerChamber,
    },
    EffectInfo{
        "turbulent_track_flow",
        "turbulent track flow",
        EffectKind::mount,
        "friction beyond laminar: extra damping near fn at large amplitude",
        "The paper's track friction is laminar (64/Re) for a smooth wall. At large amplitude the "
        "flow in the track turns turbulent near resonance; the Darcy factor then follows "
        "Blasius, 0.3164 Re^−¼, times a scale for a rough wall. The turbulent law exceeds the "
        "laminar one only above Re = (202/scale)^(4/3), so at small scales the flow stays "
        "laminar nearly all the cycle and there is nothing to see.",
        "Δp = f (li/di) ½ρ|v|v,  f = max(64/Re, scale · 0.3164 Re^−¼)",
        "Re at resonance 2000-20000; scale 0.5-3 (1 = Blasius)",
        "extra, amplitude-dependent damping near fn at large amplitude; k'1 against Y1 departs "
        "from the paper's Eq. 46",
        kTurbulent,
    },
    EffectInfo{
        "chamber_wall_damping",
        "chamber-wall damping",
        EffectKind::mount,
        "lossy chamber walls: high-band loss angle grows with f",
        "The upper chamber's rubber walls are not a lossless volume stiffness: their pressure "
        "has a part in phase with the rate of volume change. That adds loss Ap²·ω·cu to k' "
        "above the track's resonance, where the paper's model has only the rubber's ω br.",
        "p1 = Ku V + cu V',  V = Ai ŷ2 − Ap y1",
        "ηu = ω cu/Ku of 0.03-0.2 at 100 Hz",
        "the high-band loss angle above the rubber's, growing with f",
        kWall,
    },
    EffectInfo{
        "decoupler",
        "decoupler",
        EffectKind::mount,
        "a free membrane in a cage: dip and peak at 100-200 Hz at small amplitude",
        "A second fluid path, parallel to the track: a membrane of area Ad moving freely in a "
        "cage of half-gap h, with the fluid inertance ρ ld/Ad, a membrane stiffness kd inside "
        "the gap, the cage's contact stiffness kc outside it, and a local loss ξ across it. At "
        "small amplitude it short-circuits the upper chamber: the stiffness dips, then peaks at "
        "the membrane's resonance. At large amplitude the membrane bottoms on its cage and the "
        "mount acts like one without it. The paper's types 2 and 3 are decoupler mounts.",
        "ρ ld xd'' = p2 − p1 − Fm(xd)/Ad − ½ρξ|xd'|xd',  Fm = kd xd, plus kc (|xd| − h) "
        "beyond the gap",
        "membrane resonance 100-250 Hz; half-gap 0.2-1 mm",
        "at small amplitude a stiffness dip then a peak at 100-200 Hz (the paper's type 2: K min "
        "209 N/mm at 132 Hz, peak 789 N/mm at 180 Hz); at large amplitude none",
        kDecoupler,
    },
    EffectInfo{
        "entrained_air",
        "entrained air",
        EffectKind::mount,
        "air in the upper chamber: fn and k∞ fall with amplitude, Q is no longer fixed",
        "A little air dissolved or trapped in the fluid makes the upper chamber softer the larger "
        "its volume swing: the effective Ku falls with amplitude. The paper's fixed point Q then "
        "moves (fn falls with amplitude), k∞ falls, and the force carries odd harmonics.",
        "p1 = Ku V / (1 + |V|/V0)",
        "the effective Ku at the largest test amplitude 5-25 % below Ku",
        "fn and k∞ fall with amplitude: the in-phase curves no longer cross at one point",
        kAir,
    },
    EffectInfo{
        "force_sensor_lag",
        "force-sensor lag",
        EffectKind::measurement,
        "the force channel lags: loss angle lower by 360 f τ degrees",
        "A filter or amplifier in the force channel delays it against the displacement. K* is "
        "rotated by −ωτ: the loss angle falls by 360 f τ degrees, an error growing with "
        "frequency; in the high band k' can fall below ω br, an apparently negative damping of "
        "the fluid.",
        "F_meas(t) = F(t − τ)",
        "20-300 µs",
        "the loss angle lower by 360 f τ degrees, growing with f; k' below ω br at high band",
        kLag,
    },
};

}  // namespace

std::string_view to_string(EffectKind kind) {
  return kind == EffectKind::mount ? "mount" : "measurement";
}

std::span<const EffectInfo> effect_catalogue() {
  return kCatalogue;
}

const EffectInfo& effect_info(std::string_view id) {
  std::string known;
  for (const auto& effect : kCatalogue) {
    if (effect.id == id) return effect;
    known += (known.empty() ? "" : ", ") + std::string(effect.id);
  }
  throw NotFound("no effect '" + std::string(id) + "' (known: " + known + ")");
}

}  // namespace hem
