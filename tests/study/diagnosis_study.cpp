// The full diagnosis study (issue "Model diagnosis", README "Diagnosis: rates"): every effect
// hidden alone at three magnitudes x seeds x presets, null data, pairs of effects, and data made
// by other forms of the same physics; prints the table of rates. The CI test
// (tests/core/diagnosis/test_diagnosis.cpp) runs a few of these cases; this runs all of them:
//
//   build/release/tests/diagnosis_study [--seeds 5] [--null-seeds 20] [--jobs 2]
//                                       [--presets inertia-track-216,orifice-144] [--only pair]
//                                       [--verbose]   (each report's ranking and pairs)
//                                       [--pair-trigger 1.3]  (DiagnosisOptions)
//                                       [--limits]  (also the detection-limit sweeps)

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hidden_effects.hpp"

namespace {

using namespace hem;

struct Case {
  std::string group;  // table row
  std::string preset;
  std::vector<std::string> hidden;  // empty: null data
  int level = 1;
  std::uint64_t seed = 1;
  std::function<DiagnosisInput()> make;
};

struct Outcome {
  std::string cause;
  std::vector<std::string> top_two;
  double gain = 1;
  std::optional<double> fitted_rel_error;  // |fitted / hidden - 1| for single effects
  double seconds = 0;
};

// A single effect at one of the three magnitudes of with_hidden_effect (not another form of its
// physics, not a sweep): the cases the single-effect rate counts.
bool at_study_magnitude(const Case& k) {
  return k.hidden.size() == 1 && k.group.rfind("other form", 0) != 0 &&
         k.group.rfind("limit", 0) != 0;
}

bool flag(int argc, char** argv, const std::string& name) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] == name) return true;
  return false;
}

int argument(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argument(argc, argv, "--seeds", 5);
  const int null_seeds = argument(argc, argv, "--null-seeds", 20);
  const int jobs =
      argument(argc, argv, "--jobs", static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::string> presets{"inertia-track-216", "orifice-144"};
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--presets") presets = study::split_list(argv[i + 1]);
  }
  std::vector<Case> cases;
  for (const auto& name : presets) {
    const MountParams base = preset(name).params;
    for (const auto& c : effect_candidates()) {
      const std::string id(c.id);
      for (int level = 0; level < 3; ++level) {
        for (int s = 0; s < seeds; ++s) {
          Case k{id + " level " + std::to_string(level),          name, {id}, level,
                 static_cast<std::uint64_t>(100 * level + s + 1), {}};
          const MountParams truth = study::with_hidden_effect(base, id, level);
          k.make = [truth, id, seed = k.seed] {
            return study::rig_input(truth, seed, study::needs_rubber(id));
          };
          cases.push_back(std::move(k));
        }
      }
    }
    for (int s = 0; s < null_seeds; ++s) {
      Case k{"none (null data)", name, {}, 0, static_cast<std::uint64_t>(500 + s), {}};
      k.make = [base, seed = k.seed] { return study::rig_input(base, seed, false); };
      cases.push_back(std::move(k));
    }
    const std::vector<std::pair<std::string, std::string>> pairs{
        {"drive_point_mass", "force_sensor_lag"},
        {"rubber_viscoelasticity", "entrained_air"},
        {"turbulent_track_flow", "chamber_wall_damping"}};
    for (const auto& [a, b] : pairs) {
      // Middle magnitudes, but never below an effect's detection limit in the pair: turbulent
      // flow under wall damping in the orifice needs the high end (--limits: the wall's damping
      // lowers the flow; Blasius scale 1.5: 0/3 named, 2: 3/3).
      const int level_a = a == "turbulent_track_flow" && name == "orifice-144" ? 2 : 1;
      for (int s = 0; s < seeds; ++s) {
        Case k{"pair " + a + " + " + b, name, {a, b}, 1, static_cast<std::uint64_t>(700 + s), {}};
        const MountParams truth =
            study::with_hidden_effect(study::with_hidden_effect(base, a, level_a), b, 1);
        k.make = [truth, seed = k.seed] { return study::rig_input(truth, seed, false); };
        cases.push_back(std::move(k));
      }
    }
    // Other forms of the same physics.
    for (int s = 0; s < seeds; ++s) {
      const auto seed = static_cast<std::uint64_t>(900 + s);
      // A fractional-derivative rubber, as its Prony series: three Maxwell elements, corners a
      // decade apart, 0.3 kr in all.
      MountParams fractional = base;
      const double pi = units::kPi;
      fractional.effects.rubber_viscoelasticity =
          RubberViscoelasticity{{{0.08 * base.kr_n_per_m, 1 / (2 * pi * 8)},
                                 {0.1 * base.kr_n_per_m, 1 / (2 * pi * 60)},
                                 {0.12 * base.kr_n_per_m, 1 / (2 * pi * 400)}}};
      cases.push_back({"other form: fractional rubber",
                       name,
                       {"rubber_viscoelasticity"},
                       1,
                       seed,
                       [fractional, seed] { return study::rig_input(fractional, seed, false); }});
      // A smooth contact law: the membrane seats over half its gap.
      const MountParams decoupler = study::with_hidden_effect(base, "decoupler", 1);
      cases.push_back(
          {"other form: smooth contact", name, {"decoupler"}, 1, seed, [decoupler, seed] {
             return study::rig_input(decoupler, seed, false, 0.5);
           }});
      // A first-order low-pass on the force (100 us): not a delay, the channel filter's law
      // (it was the lag's "other form" before that term).
      cases.push_back({"channel: low-pass force", name, {"channel_filter"}, 1, seed, [base, seed] {
                         auto input = study::rig_input(base, seed, false);
                         for (auto& p : input.points) {
                           const std::complex<double> h =
                               1.0 /
                               std::complex<double>(1, 2 * units::kPi * p.frequency_hz * 100e-6);
                           p.stiffness_n_per_m *= h;
                           if (p.k_uncertainty_n_per_m) *p.k_uncertainty_n_per_m *= std::abs(h);
                           if (p.k2_uncertainty_n_per_m) *p.k2_uncertainty_n_per_m *= std::abs(h);
                         }
                         return input;
                       }});
    }
  }

  // --limits: the sweeps behind the README's detection limits. Turbulent flow is the one effect
  // whose low end is below what 1 % noise resolves: its Blasius scale swept alone and under
  // the middle wall damping (which lowers the track's flow and so its Reynolds number).
  const bool limits = flag(argc, argv, "--limits");
  for (const auto& name : presets) {
    if (!limits) break;
    const MountParams base = preset(name).params;
    for (const double scale : {0.5, 0.6, 0.7, 0.8, 1.0, 1.5, 2.0, 3.0}) {
      for (int s = 0; s < 3; ++s) {
        const auto seed = static_cast<std::uint64_t>(1100 + s);
        MountParams alone = base;
        alone.effects.turbulent_track_flow = TurbulentTrackFlow{scale};
        char label[64];
        std::snprintf(label, sizeof label, "limit: turbulent scale %.1f", scale);
        cases.push_back({label, name, {"turbulent_track_flow"}, 1, seed, [alone, seed] {
                           return study::rig_input(alone, seed, false);
                         }});
        const MountParams pair = study::with_hidden_effect(alone, "chamber_wall_damping", 1);
        std::snprintf(label, sizeof label, "limit: turbulent scale %.1f + wall", scale);
        cases.push_back(
            {label, name, {"turbulent_track_flow", "chamber_wall_damping"}, 1, seed, [pair, seed] {
               return study::rig_input(pair, seed, false);
             }});
      }
    }
  }

  // --only TEXT: the cases whose row name contains TEXT (e.g. "pair", "none").
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--only") {
      const std::string only = argv[i + 1];
      std::erase_if(cases, [&](const Case& k) { return k.group.find(only) == std::string::npos; });
    }
  }
  DiagnosisOptions options;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--pair-trigger")
      options.pair_trigger_heldout_rms = std::atof(argv[i + 1]);
  const bool verbose = flag(argc, argv, "--verbose");
  std::vector<Outcome> outcomes(cases.size());
  std::mutex print;
  study::for_each_case(cases.size(), jobs, [&](std::size_t i) {
    const Case& k = cases[i];
    Outcome& o = outcomes[i];
    try {
      const DiagnosisReport r = diagnose(k.make(), options);
      o.cause = r.cause;
      for (std::size_t j = 0; j < std::min<std::size_t>(2, r.ranking.size()); ++j)
        o.top_two.push_back(r.ranking[j].effect);
      o.gain = r.gain;
      o.seconds = r.seconds;
      if (verbose) {
        std::string lines = "  baseline held-out " + std::to_string(r.baseline.heldout_rms) +
                            " sigma, BIC " + std::to_string(r.baseline.bic) + "\n";
        const auto line = [&](const ModelScore& m) {
          lines += "  " + m.effect + ": held-out " + std::to_string(m.heldout_rms) +
                   " sigma, BIC " + std::to_string(m.bic) + ", gain " + std::to_string(m.gain) +
                   (m.magnitude ? ", " + m.magnitude_name + " " + std::to_string(*m.magnitude)
                                : std::string()) +
                   (m.significant ? ", significant" : "") +
                   (m.identifiable ? "" : ", not identifiable") + ", " + std::to_string(m.seconds) +
                   " s" + (m.note.empty() ? std::string() : " (" + m.note + ")") + "\n";
        };
        for (const auto& m : r.ranking)
          line(m);
        for (const auto& m : r.pairs)
          line(m);
        const std::lock_guard lock(print);
        std::fprintf(stderr, "%s %s seed %llu\n%s", k.preset.c_str(), k.group.c_str(),
                     static_cast<unsigned long long>(k.seed), lines.c_str());
      }
      if (at_study_magnitude(k) && r.cause == k.hidden[0] && r.extended.magnitude) {
        const MountParams truth =
            study::with_hidden_effect(preset(k.preset).params, k.hidden[0], k.level);
        o.fitted_rel_error =
            std::abs(*r.extended.magnitude / study::hidden_magnitude(truth, k.hidden[0]) - 1);
      }
    } catch (const std::exception& e) {
      o.cause = std::string("error: ") + e.what();
    }
    const std::lock_guard lock(print);
    std::fprintf(stderr, "[%zu/%zu] %s %s seed %llu: %s (gain %.3g, %.1f s)\n", i + 1, cases.size(),
                 k.preset.c_str(), k.group.c_str(), static_cast<unsigned long long>(k.seed),
                 o.cause.c_str(), o.gain, o.seconds);
  });

  // The table: per group and preset, the rate of a correct answer, the median gain and the
  // median error of the fitted effect size.
  struct Row {
    int n = 0, correct = 0;
    std::vector<double> gains, errors, seconds;
  };
  std::map<std::pair<std::string, std::string>, Row> rows;
  int all_single = 0, all_single_correct = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& k = cases[i];
    const Outcome& o = outcomes[i];
    Row& row = rows[{k.group, k.preset}];
    bool correct = false;
    if (k.hidden.empty()) {
      correct = o.cause == "none";
    } else if (k.hidden.size() == 1) {
      correct = o.cause == k.hidden[0];
    } else {
      correct = std::find(o.top_two.begin(), o.top_two.end(), k.hidden[0]) != o.top_two.end() &&
                std::find(o.top_two.begin(), o.top_two.end(), k.hidden[1]) != o.top_two.end();
    }
    ++row.n;
    row.correct += correct;
    row.gains.push_back(o.gain);
    row.seconds.push_back(o.seconds);
    if (o.fitted_rel_error) row.errors.push_back(*o.fitted_rel_error);
    if (at_study_magnitude(k)) {
      ++all_single;
      all_single_correct += correct;
    }
  }
  std::printf(
      "| case | preset | runs | correct | median gain | median fitted-size error | median s |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& [key, row] : rows) {
    const double err = study::median(row.errors);
    std::printf("| %s | %s | %d | %d (%.0f %%) | %.3g | %s | %.1f |\n", key.first.c_str(),
                key.second.c_str(), row.n, row.correct, 100.0 * row.correct / row.n,
                study::median(row.gains),
                std::isnan(err)
                    ? "-"
                    : (std::to_string(static_cast<int>(std::lround(100 * err))) + " %").c_str(),
                study::median(row.seconds));
  }
  std::printf("\nsingle effects named correctly: %d of %d (%.1f %%)\n", all_single_correct,
              all_single, 100.0 * all_single_correct / std::max(1, all_single));
  return 0;
}
