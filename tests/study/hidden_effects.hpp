#pragma once
// The study of issue "Model diagnosis": every effect of docs/effects.md hidden in virtual-rig data
// of the paper's presets at three magnitudes across its realistic range (docs/effects.md), 1 %
// noise, Table 3's protocol. Shared by the CI test (tests/core/diagnosis/test_diagnosis.cpp, a few
// cases) and the full study (tests/study/diagnosis_study.cpp, every case and seed, a table of
// rates).

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/model/model_term.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/units.hpp"

namespace hem::study {

// Magnitude levels 0, 1, 2: low, middle and high end of docs/effects.md's realistic range, as
// each term defines it (ModelTerm::add_example).
inline MountParams with_hidden_effect(MountParams p, const std::string& id, int level) {
  model_term(id).add_example(p, level);
  return p;
}

// The hidden effect's size as its candidate measures it (EffectCandidate::magnitude).
inline double hidden_magnitude(const MountParams& truth, const std::string& id) {
  return effect_candidate(id).magnitude(truth);
}

// The geometry and fluid a test engineer knows: what the diagnosis is given.
inline PartialMountParams known_geometry(const MountParams& p) {
  PartialMountParams known;
  known.Ai_m2 = p.Ai_m2;
  known.li_m = p.li_m;
  known.di_m = p.di_m;
  known.rho_kg_per_m3 = p.rho_kg_per_m3;
  known.mu_pa_s = p.mu_pa_s;
  return known;
}

// Table 3 on the rig at 1 % noise, reduced to FRF points; with the main-rubber-only mount of the
// same rig (the rig's artefacts and the rubber's own effects included) when asked.
inline DiagnosisInput rig_input(const MountParams& truth, std::uint64_t seed, bool with_rubber,
                                double contact_smoothing = 0.1) {
  RigOptions rig;
  rig.noise_rel = 0.01;
  rig.seed = seed;
  rig.time_domain.decoupler_contact_smoothing = contact_smoothing;
  const auto plan = protocol("paper-table3");
  DiagnosisInput input;
  input.points = estimate_frf(run_rig(truth, plan, rig).dwells);
  input.known = known_geometry(truth);
  if (with_rubber) {
    rig.seed = seed + 1000;
    input.rubber_points = estimate_frf(run_rig(rubber_only(truth), protocol("case2"), rig).dwells);
  }
  return input;
}

// The lower chamber is invisible without the rubber-only mount (docs/effects.md); the study adds it
// for that effect, as the paper's method does.
inline bool needs_rubber(const std::string& id) {
  return id == "lower_chamber_compliance";
}

// Whether one of the report's notes contains `text`.
inline bool has_note(const DiagnosisReport& r, std::string_view text) {
  return std::any_of(r.notes.begin(), r.notes.end(),
                     [&](const std::string& note) { return note.find(text) != std::string::npos; });
}

// Rank (0 = first) of an effect in the report's ranking, or the ranking's size if absent.
inline std::size_t rank_of(const DiagnosisReport& r, const std::string& id) {
  for (std::size_t i = 0; i < r.ranking.size(); ++i)
    if (r.ranking[i].effect == id) return i;
  return r.ranking.size();
}

// "a,b,c" as {"a", "b", "c"} (a study's --presets, --mounts).
inline std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> items;
  for (std::size_t start = 0; start <= list.size();) {
    const auto comma = list.find(',', start);
    items.push_back(list.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

// work(i) for every i in [0, count), on `jobs` threads that take the next case as they finish.
inline void for_each_case(std::size_t count, int jobs,
                          const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < std::max(1, jobs); ++w) {
    workers.emplace_back([&] {
      for (std::size_t i = next++; i < count; i = next++)
        work(i);
    });
  }
  for (auto& w : workers)
    w.join();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace hem::study
