#include "hem/model/presets.hpp"

#include <array>
#include <string>

#include "hem/model/effects.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

// Identified in the paper: kr and br from the rubber-only samples 7-8 (Section 4.1), Ap from
// k_inf (Section 4.2), Ku per track and their average (Section 4.2), the orifices' equivalent
// lengths (Section 4.3) and Df (Table 4). Geometry from Tables 1 and 2.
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

// The paper's types 2 and 3 (samples 3-6): the sample-1 track with a decoupler in parallel. The
// paper gives no decoupler parameters; these are chosen (tests/core/model/test_decoupler.cpp) so
// that the time-domain model shows the measured small-amplitude dip then peak at 0.05 mm (Section
// 3, type 2: K min 209 N/mm at 132 Hz, peak 789 N/mm at 180 Hz, mean below 160 Hz 260 N/mm; type 3:
// 316 at 132, 402 at 170), with a plausible membrane: free resonance sqrt((kd + Ku Ad^2) / (rho ld
// Ad)) near 213 Hz, gap within 0.2-1 mm, a cage much stiffer than the chamber (kc >> Ku Ad^2) so
// that the membrane bottoms at large amplitude. Gap and loss keep a margin from where the membrane
// starts to rattle on its cage at 0.1 mm (no periodic response): the best fit, xi 37 and gap 0.69
// mm, sat on that edge (10 % less xi or 5 % less gap left Case 2 dwells unsettled); these values
// still settle with 10 % less xi or 5 % less gap. In this model the dip sits near the membrane's
// in-vacuo frequency sqrt(kd / m) and the peak near sqrt((kd + Ku Ad^2) / m), while the level below
// the dip is kr + Ap^2 Ku kd / (kd + Ku Ad^2): the paper's 260 N/mm needs Ku Ad^2 / kd of about 3,
// its 180/132 Hz spacing 0.86. The level is kept and the peak lands above 180 Hz (at the 200 Hz end
// of the Case 2 grid).
constexpr Decoupler kType2Decoupler{
    .Ad_m2 = 5.406e-4,  // a 26 mm membrane
    .ld_m = 16.24e-3,   // equivalent length of the fluid slug through it
    .gap_m = 0.75e-3,
    .kd_n_per_m = 3.691e3,
    .kc_n_per_m = 3.927e5,
    .xi = 40,
};

// The disturbing plate (type 3): more quadratic loss across the membrane (xi 40 -> 64), and a
// smaller free area and stiffer membrane where the plate covers and holds it. Chosen likewise:
// the dip and the mean are the paper's; the flattened peak again lands above its 170 Hz, at
// the end of the grid, and higher (about 500 vs 402 N/mm). Free resonance 250 Hz.
constexpr Decoupler kType3Decoupler{
    .Ad_m2 = 4.768e-4,
    .ld_m = 13.15e-3,
    .gap_m = kType2Decoupler.gap_m,
    .kd_n_per_m = 6.008e3,
    .kc_n_per_m = kType2Decoupler.kc_n_per_m,
    .xi = 63.85,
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
     "samples 3-4: the sample-1 inertia track with a decoupler (membrane parameters chosen to "
     "reproduce the measured dip and peak; not identified in the paper)",
     MountKind::track_decoupler, with_decoupler(type2_3_track(), kType2Decoupler)},
    {"track-decoupler-plate",
     "samples 5-6: track and decoupler with the disturbing plate (more loss across the "
     "membrane; parameters chosen likewise)",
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
