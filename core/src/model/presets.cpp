#include "hem/model/presets.hpp"

#include <array>
#include <string>

#include "hem/model/effects.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

// Identified in the paper: kr and br from the rubber-only samples 7-8 (Section 2.2.1), Ap from
// k_inf (Section 2.3), Ku per track and their average (Section 2.3), the orifices' equivalent
// lengths (Section 2.4) and Df (Table 4). Geometry from Tables 1 and 2.
constexpr double kKr = 217.84e3;
constexpr double kBr = 0.0804e3;
constexpr double kAp = 2889.47e-6;
constexpr double kRho = 980.0;
constexpr double kMu = 0.02;
constexpr double kKuAverage = 38.6e9;
constexpr double kTrackArea = 56.90e-6;
constexpr double kTrackDiameter = 7.98e-3;

constexpr MountParams make(double Ku, double Ai, double li, double di, double Df, double Ap = kAp) {
  MountParams p;
  p.kr_n_per_m = kKr;
  p.br_ns_per_m = kBr;
  p.Ap_m2 = Ap;
  p.Ku_n_per_m5 = Ku;
  p.Ai_m2 = Ai;
  p.li_m = li;
  p.di_m = di;
  p.rho_kg_per_m3 = kRho;
  p.mu_pa_s = kMu;
  p.Df = Df;
  return p;
}

// The paper's types 2 and 3 (samples 3-6): the sample-1 track, chamber and rubber with a
// decoupler in parallel. The paper gives no decoupler parameters; these are identified from the
// numbers it prints (docs/decoupler.md, tests/calibration/search_compliant_membrane.py, checked by
// tests/core/model/test_decoupler.cpp on the time-domain model). The membrane is compliant
// (effects.hpp): a one-mass membrane cannot put the peak 48 Hz above the dip at the paper's
// level below it. What fixes what:
//  - the five Case 2 numbers (second minimum and peak of K, each value and frequency, and the
//    mean) fix five of the path's six linear coordinates (Zs, Kc, M1, Mm, R1, Rm per volume);
//    the sixth is free along a family of solutions; the member taken for type 2 sweeps 570 mm^3
//    at 0.1 mm (the family's least, of those found, is 543), so that a cage of 1.5 cm^3 leaves
//    Case 2 free;
//  - the Case 1 peak loss angle (38 degrees, type 2) fixes the cage's free volume Ad h: the
//    membrane seats for part of each cycle at 0.4-1 mm, more the smaller the gap (52.3 degrees
//    at h 1.2 mm, 40.3 at 2.0, 35.5 at 2.3);
//  - free: Ad (with no quadratic loss the model sees Ad h, M1 = rho ld / Ad and the others per
//    Ad^2, not Ad itself), taken as a 30 mm membrane, and the cage's kc (it trades with the gap
//    once the membrane is seated), taken 5 times as stiff as the chamber per volume (kc / Ad^2):
//    a cage of 392.7 N/mm (20 times) made the membrane slam into it at 1 mm and 46-52 Hz, with a
//    THD of 11 % and orbits without half-wave symmetry.
constexpr Decoupler kType2Decoupler{
    .Ad_m2 = 7.0e-4,   // a 30 mm membrane
    .ld_m = 11.48e-3,  // the fluid in the cage's holes: M1 = rho ld / Ad, resonance 251 Hz on Ku
    .gap_m = 2.15e-3,  // free volume Ad h 1.5 cm^3: the 38 degree loss angle of Case 1
    .kd_n_per_m = 10.01e3,  // Zs = kd / Ad^2 = 0.51 Ku
    .kc_n_per_m = 1.0e5,
    .xi = 0,
    .cb_m_per_n = 0.08368e-3,  // Kc = 1 / (cb Ad^2) = 0.61 Ku
    .mm_kg = 12.83e-3,         // the membrane on Zs alone at 141 Hz
    .cf_ns_per_m = 1.755,      // damping ratios 0.07 (holes' fluid) and 0.11 (membrane)
    .cm_ns_per_m = 2.569,
};

// The disturbing plate (type 3) covers and holds part of the membrane: a stiffer (Zs 2.76 Ku)
// and more damped membrane, next to no fluid in the holes (M1's resonance 578 Hz). Identified
// likewise from the five numbers the paper prints for it (the mean over 20-200 Hz), on type 2's
// area and cage (the paper prints no loss angle for type 3; the model sees no area of its own,
// and with the same Ad and kc the cage is the same per volume, so that a fit started from either
// preset can reach the other).
constexpr Decoupler kType3Decoupler{
    .Ad_m2 = kType2Decoupler.Ad_m2,
    .ld_m = 2.174e-3,
    .gap_m = kType2Decoupler.gap_m,
    .kd_n_per_m = 54.29e3,
    .kc_n_per_m = kType2Decoupler.kc_n_per_m,
    .xi = 0,
    .cb_m_per_n = 0.08904e-3,  // Kc 0.57 Ku
    .mm_kg = 59.63e-3,         // the membrane on Zs alone at 152 Hz
    .cf_ns_per_m = 2.213,      // damping ratios 0.20 and 0.10
    .cm_ns_per_m = 11.55,
};

MountParams with_decoupler(MountParams p, const Decoupler& d) {
  p.effects.decoupler = d;
  return p;
}

MountParams type2_3_track() {
  return make(40.1e9, kTrackArea, 216.59e-3, kTrackDiameter, 2.74);
}

const std::array<Preset, 12> kPresets{{
    {"inertia-track-216", "samples 1-2: inertia track li 216.59 mm, Ku 40.1 GN/m^5 of this track",
     MountKind::inertia_track, make(40.1e9, kTrackArea, 216.59e-3, kTrackDiameter, 2.74)},
    {"inertia-track-121", "samples 9-10: inertia track li 121.29 mm, Ku 38.1 GN/m^5 of this track",
     MountKind::inertia_track, make(38.1e9, kTrackArea, 121.29e-3, kTrackDiameter, 2.74)},
    {"inertia-track-76", "samples 11-12: inertia track li 75.81 mm, Ku 37.6 GN/m^5 of this track",
     MountKind::inertia_track, make(37.6e9, kTrackArea, 75.81e-3, kTrackDiameter, 2.74)},
    {"inertia-track-216-avg", "samples 1-2 with the average Ku 38.6 GN/m^5",
     MountKind::inertia_track, make(kKuAverage, kTrackArea, 216.59e-3, kTrackDiameter, 2.74)},
    {"inertia-track-121-avg", "samples 9-10 with the average Ku 38.6 GN/m^5",
     MountKind::inertia_track, make(kKuAverage, kTrackArea, 121.29e-3, kTrackDiameter, 2.74)},
    {"inertia-track-76-avg", "samples 11-12 with the average Ku 38.6 GN/m^5",
     MountKind::inertia_track, make(kKuAverage, kTrackArea, 75.81e-3, kTrackDiameter, 2.74)},
    {"orifice-144", "samples 13-14: orifice Ai 144 mm^2, equivalent length 44.22 mm",
     MountKind::orifice, make(kKuAverage, 144.00e-6, 44.22e-3, 10.67e-3, 10.62)},
    {"orifice-785", "samples 15-16: orifice Ai 785.4 mm^2, equivalent length 32.61 mm",
     MountKind::orifice, make(kKuAverage, 785.40e-6, 32.61e-3, 31.62e-3, 46.50)},
    {"orifice-785-plate", "samples 17-18: orifice Ai 785.4 mm^2 with disturbing plate",
     MountKind::orifice_plate, make(kKuAverage, 785.40e-6, 32.61e-3, 31.62e-3, 95.91)},
    {"rubber", "samples 7-8: main rubber only, no fluid (Ap = 0)", MountKind::rubber,
     make(kKuAverage, kTrackArea, 216.59e-3, kTrackDiameter, 2.74, 0.0)},
    {"track-decoupler",
     "samples 3-4: the sample-1 inertia track with a decoupler (a compliant membrane identified "
     "from the paper's measured dip, peak, mean and loss angle; docs/decoupler.md)",
     MountKind::track_decoupler, with_decoupler(type2_3_track(), kType2Decoupler)},
    {"track-decoupler-plate",
     "samples 5-6: track and decoupler with the disturbing plate (a smaller, stiffer, more damped "
     "membrane identified likewise)",
     MountKind::track_decoupler_plate, with_decoupler(type2_3_track(), kType3Decoupler)},
}};

constexpr std::array<std::pair<std::string_view, std::string_view>, 2> kAliases{{
    {"sample1", "inertia-track-216"},
    {"paper-sample1", "inertia-track-216"},
}};

constexpr std::array<std::pair<MountKind, std::string_view>, 6> kKindNames{{
    {MountKind::rubber, "rubber"},
    {MountKind::inertia_track, "inertia_track"},
    {MountKind::orifice, "orifice"},
    {MountKind::orifice_plate, "orifice_plate"},
    {MountKind::track_decoupler, "track_decoupler"},
    {MountKind::track_decoupler_plate, "track_decoupler_plate"},
}};

}  // namespace

std::string_view to_string(MountKind kind) {
  for (const auto& [k, name] : kKindNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

MountKind mount_kind_from_string(std::string_view id) {
  std::string valid;
  for (const auto& [kind, name] : kKindNames) {
    if (name == id) return kind;
    valid += (valid.empty() ? "" : ", ") + std::string(name);
  }
  throw InvalidInput("unknown sample kind '" + std::string(id) + "' (one of " + valid + ")");
}

std::span<const Preset> presets() {
  return kPresets;
}

const Preset& preset(std::string_view name) {
  for (const auto& [alias, target] : kAliases) {
    if (alias == name) name = target;
  }
  for (const auto& p : kPresets) {
    if (p.name == name) return p;
  }
  std::string valid;
  for (const auto& p : kPresets)
    valid += (valid.empty() ? "" : ", ") + std::string(p.name);
  throw NotFound("no preset named '" + std::string(name) + "' (presets: " + valid +
                 "; alias sample1)");
}

}  // namespace hem
