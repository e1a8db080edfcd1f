// The nuisance study (issue "Diagnosis on real-world data", README "Diagnosis on data with
// nuisances"): every nuisance of a real test (real_test_nuisances.hpp) hidden alone at three
// sizes, and at its middle size under a middle-size effect, on the paper's two presets and a
// third mount unlike them, with the rubber-only part measured, 1 % noise, Table 3; prints the
// table of rates. The CI test (tests/core/diagnosis/test_nuisances.cpp) runs a few of these cases.
//
//   build/release/tests/nuisance_study [--seeds 5] [--jobs 1] [--only TEXT] [--verbose]
//       [--mounts inertia-track-216,orifice-144,third-mount]

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "real_test_nuisances.hpp"

namespace {

using namespace hem;

// The effects hidden under a nuisance, one a seed: each named in the effects study at its
// middle size without a rubber part's help.
const std::vector<std::string> kEffects{"drive_point_mass", "rubber_viscoelasticity",
                                        "chamber_wall_damping", "entrained_air",
                                        "force_sensor_lag"};

struct Case {
  std::string nuisance;  // empty: none
  int level = 1;
  std::string effect;  // empty: none
  std::string mount;
  std::uint64_t seed = 1;
};

struct Outcome {
  std::vector<std::string> causes;
  bool nuisance_reported = false;
  std::string detail;  // what the report said of the nuisance
  double gain = 1, seconds = 0;
  std::string error;
};

std::string row_name(const Case& k) {
  if (k.nuisance.empty()) return k.effect.empty() ? "no nuisance" : "no nuisance + effect";
  return k.nuisance + (k.effect.empty() ? " level " + std::to_string(k.level) : " + effect");
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Whether the report (or the FRF estimate it was given) states the nuisance: the model's
// nuisances kept, the rubber part's ratio within 3 of its uncertainties and 1 % of the truth,
// the drive's THD and the force's creep measured within 20 %, the noise's colour applied.
bool reported(const Case& k, const study::RigSetup& setup, const DiagnosisInput& input,
              const std::vector<DwellEstimationSummary>& summaries, const DiagnosisReport& r,
              std::string& detail) {
  char text[160];
  if (k.nuisance == "rubber_amplitude_softening" || k.nuisance == "test_drift") {
    for (const auto& n : r.nuisances) {
      if (n.effect != k.nuisance) continue;
      std::snprintf(text, sizeof text, "kept %d, %s %.3g", n.significant, n.magnitude_name.c_str(),
                    n.magnitude.value_or(std::nan("")));
      detail = text;
      return n.significant;
    }
    return false;
  }
  if (k.nuisance == "rubber_part_softer" || k.nuisance == "rubber_part_stiffer") {
    const auto& part = r.extended.fit.rubber_part;
    if (!part) return false;
    const double truth = 1 / (1 + setup.rubber_part_rel);
    std::snprintf(text, sizeof text, "kr ratio %.4f +- %.4f (truth %.4f)", part->kr_ratio,
                  part->kr_ratio_uncertainty, truth);
    detail = text;
    return std::abs(part->kr_ratio - truth) < std::max(3 * part->kr_ratio_uncertainty, 0.002) &&
           std::abs(part->kr_ratio - truth) < 0.01;
  }
  std::vector<double> values;
  for (const auto& p : input.points) {
    if (k.nuisance == "drive_distortion") values.push_back(p.displacement_thd.value_or(0));
    if (k.nuisance == "force_offset_drift") values.push_back(p.force_drift_n.value_or(0));
  }
  if (k.nuisance == "drive_distortion") {
    const auto& h = setup.rig.time_domain.drive_harmonics;
    const double truth = std::hypot(std::abs(h[0].relative), std::abs(h[1].relative));
    std::snprintf(text, sizeof text, "median THD %.4f (truth %.4f)", median(values), truth);
    detail = text;
    return std::abs(median(values) / truth - 1) < 0.2;
  }
  if (k.nuisance == "force_offset_drift") {
    std::snprintf(text, sizeof text, "median force drift %.3f N (truth %.3f)", median(values),
                  setup.rig.force_drift_n);
    detail = text;
    return std::abs(median(values) / setup.rig.force_drift_n - 1) < 0.2;
  }
  if (k.nuisance == "coloured_noise") {
    int coloured = 0;
    for (const auto& summary : summaries) {
      coloured += summary.colour_applied;
      values.push_back(summary.force_noise_colour);
    }
    std::snprintf(text, sizeof text, "colour applied in %d of %zu dwells, median %.2f", coloured,
                  summaries.size(), median(values));
    detail = text;
    return coloured >= static_cast<int>(0.9 * static_cast<double>(summaries.size()));
  }
  return false;
}

int argument(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  return fallback;
}

std::string text_argument(int argc, char** argv, const std::string& name) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argument(argc, argv, "--seeds", 5);
  // One diagnosis at a time by default: each spreads its folds over every core.
  const int jobs = argument(argc, argv, "--jobs", 1);
  const bool verbose = std::find_if(argv, argv + argc, [](const char* a) {
                         return std::string(a) == "--verbose";
                       }) != argv + argc;
  std::vector<std::string> mounts{"inertia-track-216", "orifice-144", "third-mount"};
  if (const auto list = text_argument(argc, argv, "--mounts"); !list.empty())
    mounts = study::split_list(list);
  std::vector<Case> cases;
  for (const auto& mount : mounts) {
    for (int s = 0; s < seeds; ++s) {
      const auto seed = static_cast<std::uint64_t>(2000 + s);
      cases.push_back({"", 1, "", mount, seed});
      cases.push_back({"", 1, kEffects[s % kEffects.size()], mount, seed});
      for (const auto& id : study::nuisance_ids()) {
        for (int level = 0; level < 3; ++level)
          cases.push_back({id, level, "", mount, seed + 100 * static_cast<std::uint64_t>(level)});
        cases.push_back({id, 1, kEffects[s % kEffects.size()], mount, seed + 300});
      }
    }
  }
  if (const auto only = text_argument(argc, argv, "--only"); !only.empty()) {
    std::erase_if(cases, [&](const Case& k) {
      return (row_name(k) + " " + k.mount).find(only) == std::string::npos;
    });
  }

  std::vector<Outcome> outcomes(cases.size());
  std::mutex print;
  study::for_each_case(cases.size(), jobs, [&](std::size_t i) {
    const Case& k = cases[i];
    Outcome& o = outcomes[i];
    try {
      study::RigSetup setup{study::study_mount(k.mount), 0, {}};
      setup = study::with_nuisance(setup, k.nuisance, k.level);
      if (!k.effect.empty()) setup.truth = study::with_hidden_effect(setup.truth, k.effect, 1);
      std::vector<DwellEstimationSummary> summaries;
      const DiagnosisInput input = study::rig_input(setup, k.seed, &summaries);
      const DiagnosisReport r = diagnose(input);
      o.causes = r.causes;
      o.gain = r.gain;
      o.seconds = r.seconds;
      o.nuisance_reported = reported(k, setup, input, summaries, r, o.detail);
      if (verbose) {
        const std::lock_guard lock(print);
        std::fprintf(stderr, "  %s\n", r.summary.c_str());
      }
    } catch (const std::exception& e) {
      o.error = e.what();
    }
    std::string causes;
    for (const auto& c : o.causes)
      causes += (causes.empty() ? "" : "+") + c;
    const std::lock_guard lock(print);
    std::fprintf(stderr, "[%zu/%zu] %s %s seed %llu: %s (gain %.3g, %.1f s) %s%s\n", i + 1,
                 cases.size(), k.mount.c_str(), (row_name(k) + " " + k.effect).c_str(),
                 static_cast<unsigned long long>(k.seed),
                 o.error.empty() ? (causes.empty() ? "none" : causes.c_str())
                                 : ("error: " + o.error).c_str(),
                 o.gain, o.seconds, o.detail.c_str(), o.nuisance_reported ? " [reported]" : "");
  });

  // Per row and mount: the right answer (none without an effect; the effect alone, no second
  // cause, with one), the nuisance reported, the median time.
  struct Row {
    int n = 0, right = 0, false_cause = 0, reported = 0, errors = 0;
    std::vector<double> seconds;
  };
  std::map<std::pair<std::string, std::string>, Row> rows;
  int alone = 0, alone_false = 0, with_effect = 0, with_effect_named = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& k = cases[i];
    const Outcome& o = outcomes[i];
    Row& row = rows[{row_name(k), k.mount}];
    ++row.n;
    row.seconds.push_back(o.seconds);
    if (!o.error.empty()) {
      ++row.errors;
      continue;
    }
    const bool named_alone = o.causes.size() == 1 && o.causes.front() == k.effect;
    const bool right = k.effect.empty() ? o.causes.empty() : named_alone;
    row.right += right;
    row.false_cause += k.effect.empty() ? !o.causes.empty() : !right;
    row.reported += o.nuisance_reported;
    if (k.effect.empty() && !k.nuisance.empty()) {
      ++alone;
      alone_false += !o.causes.empty();
    }
    if (!k.effect.empty()) {
      ++with_effect;
      with_effect_named += std::find(o.causes.begin(), o.causes.end(), k.effect) != o.causes.end();
    }
  }
  std::printf("| case | mount | runs | right answer | nuisance reported | median s |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const auto& [key, row] : rows) {
    std::printf("| %s | %s | %d | %d (%.0f %%)%s | %s | %.1f |\n", key.first.c_str(),
                key.second.c_str(), row.n, row.right, 100.0 * row.right / row.n,
                row.errors ? (" " + std::to_string(row.errors) + " failed").c_str() : "",
                key.first.rfind("no nuisance", 0) == 0 ? "-" : std::to_string(row.reported).c_str(),
                median(row.seconds));
  }
  std::printf("\nnuisance alone: an effect named in %d of %d (%.1f %%)\n", alone_false, alone,
              100.0 * alone_false / std::max(1, alone));
  std::printf("effect under a nuisance (or none): named in %d of %d (%.1f %%)\n", with_effect_named,
              with_effect, 100.0 * with_effect_named / std::max(1, with_effect));
  return 0;
}
