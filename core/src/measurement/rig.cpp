#include "hem/measurement/rig.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "hem/model/test_drift.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

// Independent streams per purpose and dwell (SplitMix64 of the seed and the stream index).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t kScatterStream = 0;
constexpr std::uint64_t kFirstDwellStream = 1;

double rms(const std::vector<double>& x) {
  double sum = 0;
  for (const double v : x)
    sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

void check_options(const RigOptions& o) {
  if (!(o.noise_rel >= 0) || !std::isfinite(o.noise_rel) || o.noise_rel > 1) {
    throw InvalidInput("rig noise must be a fraction from 0 to 1, got " +
                       std::to_string(o.noise_rel));
  }
  if (!(o.scatter_rel >= 0) || !std::isfinite(o.scatter_rel) || o.scatter_rel > 0.3) {
    throw InvalidInput("rig scatter must be a fraction from 0 to 0.3, got " +
                       std::to_string(o.scatter_rel));
  }
  if (!(o.noise_ar1 >= 0) || !(o.noise_ar1 < 1)) {
    throw InvalidInput("rig noise correlation (AR(1) coefficient) must be in [0, 1), got " +
                       std::to_string(o.noise_ar1));
  }
  if (!std::isfinite(o.force_offset_n) || !std::isfinite(o.force_drift_n)) {
    throw InvalidInput("rig force offset and drift must be finite");
  }
}

}  // namespace

std::vector<DwellPlan> protocol_grid(std::span<const double> amplitudes_m,
                                     std::span<const double> frequencies_hz) {
  std::vector<DwellPlan> plan;
  for (const double a : amplitudes_m) {
    for (const double f : frequencies_hz)
      plan.push_back({a, f});
  }
  return plan;
}

std::vector<DwellPlan> protocol(std::string_view name) {
  // Table 3 of the paper (tests/data/fan-lu-2007.json, table3_protocol).
  const auto case1 = [] {
    std::vector<double> f;
    for (int hz = 2; hz <= 50; hz += 2)
      f.push_back(hz);
    const double a[] = {units::mm_to_m(0.4), units::mm_to_m(0.6), units::mm_to_m(0.8),
                        units::mm_to_m(1.0)};
    return protocol_grid(a, f);
  };
  const auto case2 = [] {
    std::vector<double> f;
    for (int hz = 20; hz <= 200; hz += 5)
      f.push_back(hz);
    const double a[] = {units::mm_to_m(0.05), units::mm_to_m(0.10)};
    return protocol_grid(a, f);
  };
  if (name == "case1") return case1();
  if (name == "case2") return case2();
  if (name == "paper-table3") {
    auto plan = case1();
    const auto second = case2();
    plan.insert(plan.end(), second.begin(), second.end());
    return plan;
  }
  throw InvalidInput("unknown protocol '" + std::string(name) +
                     "' (paper-table3, case1, case2, or a custom grid)");
}

MountParams scattered(const MountParams& params, double scatter_rel, std::uint64_t seed) {
  MountParams p = params;
  if (scatter_rel == 0) return p;
  std::mt19937_64 rng(stream_seed(seed, kScatterStream));
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double* value : {&p.kr_n_per_m, &p.br_ns_per_m, &p.Ap_m2, &p.Ku_n_per_m5, &p.Df}) {
    // Clamped at 3 sigma so that a draw never flips a sign.
    *value *= 1.0 + scatter_rel * std::clamp(normal(rng), -3.0, 3.0);
  }
  return p;
}

RigRun run_rig(const MountParams& params, std::span<const DwellPlan> plan,
               const RigOptions& options) {
  check_options(options);
  validate(params);
  if (plan.empty()) throw InvalidInput("the rig protocol has no dwells");
  RigRun run;
  run.truth = scattered(params, options.scatter_rel, options.seed);
  TimeDomainOptions td = options.time_domain;
  td.keep_signals = true;
  // The dwells are independent (each has its own noise stream): run on every core, each into its
  // own slot, so the run is the same for any number of threads.
  run.dwells.resize(plan.size());
  run.settling.resize(plan.size());
  parallel_for(plan.size(), [&](std::size_t i) {
    const auto& dwell_plan = plan[i];
    // The mount as it is at this dwell of the test (a drift through the test, if the parameters
    // carry one).
    const double position =
        plan.size() > 1 ? static_cast<double>(i) / static_cast<double>(plan.size() - 1) - 0.5 : 0;
    auto result = simulate_dwell(drifted_to(run.truth, position), dwell_plan.frequency_hz,
                                 dwell_plan.amplitude_m, td);
    DwellSignals& dwell = run.dwells[i];
    dwell.amplitude_m = dwell_plan.amplitude_m;
    dwell.frequency_hz = dwell_plan.frequency_hz;
    dwell.time_s = std::move(result.signals.time_s);
    dwell.displacement_m = std::move(result.signals.displacement_m);
    dwell.force_n = std::move(result.signals.force_n);
    if (options.noise_rel > 0) {
      std::mt19937_64 rng(stream_seed(options.seed, kFirstDwellStream + i));
      std::normal_distribution<double> normal(0.0, 1.0);
      const double sigma_y = options.noise_rel * rms(dwell.displacement_m);
      const double sigma_f = options.noise_rel * rms(dwell.force_n);
      // AR(1): e_k = phi e_{k-1} + sqrt(1 - phi^2) w_k keeps the variance; started in its
      // stationary distribution.
      const double phi = options.noise_ar1, innovation = std::sqrt(1 - phi * phi);
      double ey = normal(rng), ef = normal(rng);
      for (std::size_t k = 0; k < dwell.time_s.size(); ++k) {
        dwell.displacement_m[k] += sigma_y * ey;
        dwell.force_n[k] += sigma_f * ef;
        ey = phi * ey + innovation * normal(rng);
        ef = phi * ef + innovation * normal(rng);
      }
    }
    if (options.force_offset_n != 0 || options.force_drift_n != 0) {
      const std::size_t n = dwell.time_s.size();
      for (std::size_t k = 0; k < n; ++k) {
        dwell.force_n[k] +=
            options.force_offset_n + options.force_drift_n * static_cast<double>(k) /
                                         static_cast<double>(std::max<std::size_t>(n - 1, 1));
      }
    }
    run.settling[i] = result.summary;
  });
  for (const auto& summary : run.settling) {
    if (!summary.converged) ++run.unsettled_dwells;
  }
  return run;
}

}  // namespace hem
