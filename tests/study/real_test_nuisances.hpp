#pragma once
// The nuisances of a real test, hidden in virtual-rig data for the nuisance study
// (tests/study/nuisance_study.cpp, README "Diagnosis on data with nuisances") and its CI cases
// (tests/core/diagnosis/test_nuisances.cpp): each at three sizes, on the paper's two presets and
// on a third mount unlike them. None of them is a cause; a diagnosis must name none.

#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "hem/support/error.hpp"
#include "hidden_effects.hpp"

namespace hem::study {

// A mount unlike the paper's: a larger, stiffer truck mount with a short wide track and a thin
// fluid (a water-glycol at 60 C), fn about 22 Hz instead of 10-14.
inline MountParams third_mount() {
  MountParams p = preset("inertia-track-216").params;
  p.kr_n_per_m = 400e3;
  p.br_ns_per_m = 150;
  p.Ap_m2 = 4.0e-3;
  p.Ku_n_per_m5 = 30e9;
  p.Ai_m2 = 7.85e-5;  // 10 mm round
  p.di_m = 10e-3;
  p.li_m = 0.12;
  p.rho_kg_per_m3 = 1050;
  p.mu_pa_s = 0.008;
  p.Df = 2.0;
  return p;
}

inline MountParams study_mount(const std::string& name) {
  return name == "third-mount" ? third_mount() : preset(name).params;
}

// Every nuisance of the study, by id: the model's nuisances (kind nuisance) and those of the
// rig and the part.
inline const std::vector<std::string>& nuisance_ids() {
  static const std::vector<std::string> ids{
      "rubber_part_softer",   // the rubber-only mount is another part: kr, br 1 / 2 / 4 % lower
      "rubber_part_stiffer",  // ... 1 / 2 / 4 % higher
      "rubber_amplitude_softening",  // Payne: kr falls 1.3 / 2.5 / 5 % from 0.05 to 1 mm
      "test_drift",                  // kr falls 1.5 / 3 / 6 %, viscosity 5 / 10 / 20 %
      "drive_distortion",            // 2nd + 3rd harmonic 1 + 0.5 / 2 + 1 / 4 + 2 %
      "force_offset_drift",          // 5 N offset, creeping 0.5 / 2 / 5 N a dwell
      "coloured_noise",              // AR(1) 0.5 / 0.8 / 0.9
  };
  return ids;
}

// A rig run's set-up: the mount, the rubber part's own deviation, the rig's options.
struct RigSetup {
  MountParams truth;
  double rubber_part_rel = 0;  // the rubber-only part's kr and br over the mount's rubber's - 1
  RigOptions rig;
};

inline RigSetup with_nuisance(RigSetup s, const std::string& id, int level) {
  const auto size = [&](double low, double middle, double high) {
    return level == 0 ? low : level == 1 ? middle : high;
  };
  if (id == "rubber_part_softer") {
    s.rubber_part_rel = -size(0.01, 0.02, 0.04);
  } else if (id == "rubber_part_stiffer") {
    s.rubber_part_rel = size(0.01, 0.02, 0.04);
  } else if (id == "rubber_amplitude_softening" || id == "test_drift") {
    s.truth = with_hidden_effect(s.truth, id, level);
  } else if (id == "drive_distortion") {
    const double h2 = size(0.01, 0.02, 0.04);
    s.rig.time_domain.drive_harmonics = {{2, h2}, {3, std::complex<double>(0, h2 / 2)}};
  } else if (id == "force_offset_drift") {
    s.rig.force_offset_n = 5;
    s.rig.force_drift_n = size(0.5, 2, 5);
  } else if (id == "coloured_noise") {
    s.rig.noise_ar1 = size(0.5, 0.8, 0.9);
  } else if (!id.empty()) {
    throw InvalidInput("no nuisance '" + id + "'");
  }
  return s;
}

// Table 3 at 1 % noise on the mount, and case 2 on its rubber-only part (another part: its
// deviation applied), both through the FRF estimate a user's data go through; the mount's
// dwells' estimate summaries into `summaries` when given.
inline DiagnosisInput rig_input(const RigSetup& s, std::uint64_t seed,
                                std::vector<DwellEstimationSummary>* summaries = nullptr) {
  RigOptions rig = s.rig;
  rig.noise_rel = 0.01;
  rig.seed = seed;
  DiagnosisInput input;
  for (const auto& dwell : run_rig(s.truth, protocol("paper-table3"), rig).dwells) {
    DwellEstimate e = estimate_dwell(dwell);
    input.points.push_back(std::move(e.point));
    if (summaries) summaries->push_back(std::move(e.summary));
  }
  input.known = known_geometry(s.truth);
  MountParams part = rubber_only(s.truth);
  part.kr_n_per_m *= 1 + s.rubber_part_rel;
  part.br_ns_per_m *= 1 + s.rubber_part_rel;
  rig.seed = seed + 1000;
  input.rubber_points = estimate_frf(run_rig(part, protocol("case2"), rig).dwells);
  return input;
}

}  // namespace hem::study
