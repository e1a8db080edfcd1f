// The decoupler presets' calibration (core/src/model/presets.cpp kType2Decoupler, kType3Decoupler),
// run once offline: a Nelder-Mead fit of the membrane's parameters to the numbers the paper
// prints for its types 2 and 3 (tests/data/fan-lu-2007.json, `measured`), each number computed
// as tests/support/decoupler_case2.hpp does (the time-domain model at the two Case 2 amplitudes,
// their mean). Not a test: it takes minutes; tests/core/model/test_decoupler.cpp checks its result.
//
//   calibrate_decoupler type2|type3 [--model hb|td] [--start Ad,ld,gap,kd,kc,xi] [--free LIST]
//                                   [--iterations N] [--search N]
//
// --model hb fits with the one-harmonic balance (seconds; a start for td), td with the
// time-domain model (the default; what the presets hold). --free names the parameters the fit
// moves (default Ad,ld,gap,kd,xi; kc, the cage, stays at its start: the Case 2 numbers do not
// see it once the membrane is seated). It prints every improvement and, at the end, the
// parameters as a C++ initialiser and the targets met.

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fstream>
#include <nlohmann/json.hpp>
#include "decoupler_case2.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/model/presets.hpp"

namespace {

using hem::Decoupler;
using hem::MountParams;
using hem::test::DecouplerCase2;

// The paper's printed numbers (tests/data/fan-lu-2007.json).
const nlohmann::json& paper() {
  static const nlohmann::json json = [] {
    std::ifstream in(std::string(HEM_SOURCE_DIR) + "/tests/data/fan-lu-2007.json");
    if (!in) throw std::runtime_error("cannot open tests/data/fan-lu-2007.json");
    return nlohmann::json::parse(in);
  }();
  return json;
}

constexpr std::array<const char*, 6> kNames{"Ad", "ld", "gap", "kd", "kc", "xi"};

std::array<double, 6> to_array(const Decoupler& d) {
  return {d.Ad_m2, d.ld_m, d.gap_m, d.kd_n_per_m, d.kc_n_per_m, d.xi};
}
Decoupler to_decoupler(const std::array<double, 6>& v) {
  return {.Ad_m2 = v[0],
          .ld_m = v[1],
          .gap_m = v[2],
          .kd_n_per_m = v[3],
          .kc_n_per_m = v[4],
          .xi = v[5]};
}

struct Target {
  std::string name;
  double model = 0, paper = 0, tolerance = 0;  // met when |model - paper| <= tolerance
};

// The targets of one type, from the paper's file; the loss angle only for type 2 (the paper
// prints it for type 2 alone).
std::vector<Target> targets(bool type2, const DecouplerCase2& c, double peak_loss_angle_deg,
                            double loss_angle_tolerance) {
  const auto& m = paper()["measured"];
  const std::string t = type2 ? "type2" : "type3";
  const auto& min = m[t + "_second_min_modulus"];
  const auto& peak = m[t + "_second_peak_modulus"];
  const double min_k = min["value_n_per_mm"], peak_k = peak["value_n_per_mm"];
  std::vector<Target> out{
      {"second min K", c.second_min.value, min_k, 0.04 * min_k},
      {"second min f", c.second_min.f_hz, min["frequency_hz"].get<double>(), 6},
      {"second peak K", c.second_peak.value, peak_k, 0.04 * peak_k},
      {"second peak f", c.second_peak.f_hz, peak["frequency_hz"].get<double>(), 6},
  };
  if (type2) {
    const double mean = m["type2_mean_modulus_below_160hz_n_per_mm"];
    out.push_back({"mean K below 160 Hz", c.mean_below_160_n_per_mm, mean, 0.04 * mean});
    if (peak_loss_angle_deg > 0)
      out.push_back({"Case 1 peak loss angle", peak_loss_angle_deg,
                     m["type2_peak_loss_angle_deg"].get<double>(), loss_angle_tolerance});
  } else {
    const double mean = m["type3_mean_modulus_n_per_mm"];
    out.push_back({"mean K", c.mean_n_per_mm, mean, 0.04 * mean});
  }
  return out;
}

struct Evaluation {
  double cost = 1e300;
  std::vector<Target> targets;
};

MountParams with(const Decoupler& d) {
  MountParams p = hem::preset("inertia-track-216").params;
  p.effects.decoupler = d;
  return p;
}

// The time-domain model's K* at every (frequency, amplitude) the targets read, computed on two
// threads first (a dwell takes 0.1-0.5 s) and then looked up.
// Periods a dwell may take to settle in the fit (a membrane that rattles on its cage never
// settles: it is refused after this many instead of 20000; --max-settle).
int g_max_settle_periods = 20000;

hem::test::StiffnessModel time_domain_table(const MountParams& p, bool with_loss_angle) {
  std::vector<std::pair<double, double>> dwells;
  for (int f = 20; f <= 205; f += 5)
    for (const double a : {0.05e-3, 0.1e-3})
      dwells.emplace_back(f, a);
  if (with_loss_angle) {
    for (int f = 5; f <= 30; ++f)
      for (const double a : {0.4e-3, 0.6e-3, 0.8e-3, 1.0e-3})
        dwells.emplace_back(f, a);
  }
  auto table = std::make_shared<
      std::map<std::pair<double, double>, std::pair<std::complex<double>, bool>>>();
  std::vector<std::pair<std::complex<double>, bool>> results(dwells.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < 2; ++w) {
    workers.emplace_back([&] {
      for (std::size_t i; (i = next++) < dwells.size();) {
        hem::TimeDomainOptions options;
        options.max_settle_periods = g_max_settle_periods;
        const auto r = hem::simulate_dwell(p, dwells[i].first, dwells[i].second, options);
        results[i] = {r.stiffness_n_per_m, r.summary.converged};
      }
    });
  }
  for (auto& w : workers)
    w.join();
  for (std::size_t i = 0; i < dwells.size(); ++i)
    (*table)[dwells[i]] = results[i];
  return [table](double f, double a, bool& settled) {
    const auto& [k, ok] = table->at({f, a});
    settled = ok;
    return k;
  };
}

enum class Model { harmonic_balance, time_domain };

// The targets of one type met by the model at d. `offsets` are added to the model's numbers
// (the time-domain model's difference from the harmonic balance, in the defect correction).
Evaluation evaluate(bool type2, Model kind, const Decoupler& d, bool with_loss_angle,
                    double loss_angle_tolerance, const std::vector<double>& offsets = {}) {
  Evaluation e;
  try {
    const MountParams p = with(d);
    hem::test::StiffnessModel model;
    if (kind == Model::harmonic_balance) {
      auto hb = std::make_shared<hem::HarmonicBalanceModel>(p);
      model = [hb](double f, double a, bool& settled) {
        settled = true;
        return hb->stiffness(f, a);
      };
    } else {
      model = time_domain_table(p, type2 && with_loss_angle);
    }
    const auto c = hem::test::decoupler_case2(model);
    const double phi =
        type2 && with_loss_angle ? hem::test::case1_peak_loss_angle(model).value : 0.0;
    e.targets = targets(type2, c, phi, loss_angle_tolerance);
    // Squared misses in units of the tolerance, and a wall beyond it: the fit meets every
    // target before it trades one against another.
    e.cost = (c.converged ? 0.0 : 100.0) + (c.peak_inside ? 0.0 : 50.0);
    for (std::size_t i = 0; i < e.targets.size(); ++i) {
      auto& t = e.targets[i];
      if (i < offsets.size()) t.model += offsets[i];
      const double miss = (t.model - t.paper) / t.tolerance;
      e.cost += miss * miss + (std::abs(miss) > 1 ? 10 * (std::abs(miss) - 1) : 0.0);
    }
  } catch (const std::exception& error) {
    std::cerr << "  (" << error.what() << ")\n";
  }
  return e;
}

void print(const Decoupler& d, const Evaluation& e) {
  const auto v = to_array(d);
  std::printf("cost %.4g |", e.cost);
  for (std::size_t i = 0; i < v.size(); ++i)
    std::printf(" %s %.5g", kNames[i], v[i]);
  std::printf("\n");
  for (const auto& t : e.targets) {
    std::printf("    %-24s model %8.2f paper %8.2f (%s)\n", t.name.c_str(), t.model, t.paper,
                std::abs(t.model - t.paper) <= t.tolerance ? "met" : "MISSED");
  }
  std::fflush(stdout);
}

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    out.push_back(std::stod(item));
  return out;
}

}  // namespace

// Nelder-Mead in the logarithms of the free parameters (all positive, of different scales),
// from a simplex of `step` (in the logarithm) along each; the best point.
template <typename Cost>
std::array<double, 6> nelder_mead(std::array<double, 6> start, const std::vector<std::size_t>& free,
                                  int iterations, double step, Cost&& cost_of) {
  const std::size_t n = free.size();
  if (iterations == 0 || n == 0) return start;
  auto at = [&](const std::vector<double>& x) {
    auto v = start;
    for (std::size_t i = 0; i < n; ++i)
      v[free[i]] = std::exp(x[i]);
    return v;
  };
  std::vector<std::vector<double>> simplex(n + 1, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i)
    simplex[0][i] = std::log(start[free[i]]);
  for (std::size_t j = 1; j <= n; ++j) {
    simplex[j] = simplex[0];
    simplex[j][j - 1] += step;
  }
  std::vector<double> cost(n + 1);
  auto evaluate = [&](const std::vector<double>& x) { return cost_of(at(x)); };
  for (std::size_t j = 0; j <= n; ++j)
    cost[j] = evaluate(simplex[j]);
  for (int it = 0; it < iterations; ++it) {
    std::vector<std::size_t> order(n + 1);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cost[a] < cost[b]; });
    const auto worst = order[n], second = order[n - 1], first = order[0];
    if (cost[worst] - cost[first] < 1e-8) break;
    std::vector<double> centroid(n, 0.0);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        centroid[i] += simplex[order[j]][i] / static_cast<double>(n);
    auto along = [&](double t) {
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i)
        x[i] = centroid[i] + t * (simplex[worst][i] - centroid[i]);
      return x;
    };
    const auto reflected = along(-1);
    const double c_r = evaluate(reflected);
    if (c_r < cost[first]) {
      const auto expanded = along(-2);
      const double c_e = evaluate(expanded);
      simplex[worst] = c_e < c_r ? expanded : reflected;
      cost[worst] = std::min(c_e, c_r);
    } else if (c_r < cost[second]) {
      simplex[worst] = reflected;
      cost[worst] = c_r;
    } else {
      const auto contracted = along(c_r < cost[worst] ? -0.5 : 0.5);
      const double c_c = evaluate(contracted);
      if (c_c < std::min(c_r, cost[worst])) {
        simplex[worst] = contracted;
        cost[worst] = c_c;
      } else {
        for (std::size_t j = 0; j <= n; ++j) {
          if (j == first) continue;
          for (std::size_t i = 0; i < n; ++i)
            simplex[j][i] = simplex[first][i] + 0.5 * (simplex[j][i] - simplex[first][i]);
          cost[j] = evaluate(simplex[j]);
        }
      }
    }
  }
  const auto best = std::min_element(cost.begin(), cost.end()) - cost.begin();
  return at(simplex[static_cast<std::size_t>(best)]);
}

// The `keep` best of `draws` log-uniform draws of the free parameters within physical bounds
// (a membrane of 10-50 mm, a slug of 2-100 mm, a half-gap of 0.05-2 mm), best first.
std::vector<std::array<double, 6>> search_starts(
    const std::array<double, 6>& start, const std::vector<std::size_t>& free, int draws,
    std::size_t keep, const std::function<double(const Decoupler&)>& cost) {
  constexpr std::array<std::pair<double, double>, 6> kBounds{
      {{1e-4, 2e-3}, {2e-3, 0.1}, {0.05e-3, 2e-3}, {1e2, 1e5}, {1e4, 1e7}, {0.5, 300}}};
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::pair<double, std::array<double, 6>>> ranked{{cost(to_decoupler(start)), start}};
  for (int k = 0; k < draws; ++k) {
    auto v = start;
    for (const auto i : free) {
      const auto [lo, hi] = kBounds[i];
      v[i] = lo * std::pow(hi / lo, unit(random));
    }
    ranked.emplace_back(cost(to_decoupler(v)), v);
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::array<double, 6>> out;
  for (std::size_t i = 0; i < std::min(keep, ranked.size()); ++i)
    out.push_back(ranked[i].second);
  return out;
}

int main(int argc, char** argv) {
  if (argc < 2 || (std::string(argv[1]) != "type2" && std::string(argv[1]) != "type3")) {
    std::cerr << "usage: calibrate_decoupler type2|type3 [--model hb|td] [--start "
                 "Ad,ld,gap,kd,kc,xi] [--free Ad,ld,...] [--iterations N] [--search N] "
                 "[--restarts N] [--loss-angle off|TOLERANCE_DEG] [--passes N] [--direct "
                 "ITERATIONS] [--direct-step LOG_STEP]\n";
    return 2;
  }
  const bool type2 = std::string(argv[1]) == "type2";
  Model model = Model::time_domain;
  int iterations = 1500, search = 0, passes = 4;
  std::size_t restarts = 1;
  int direct = 0;
  double direct_step = 0.05;
  bool with_loss_angle = true;
  double loss_angle_tolerance = 2;
  auto start = to_array(hem::preset(type2 ? "track-decoupler" : "track-decoupler-plate")
                            .params.effects.decoupler.value());
  std::vector<std::size_t> free{0, 1, 2, 3, 5};
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string option = argv[i], value = argv[i + 1];
    if (option == "--loss-angle") {
      with_loss_angle = value != "off";
      if (with_loss_angle) loss_angle_tolerance = std::stod(value);
    } else if (option == "--model") {
      model = value == "hb" ? Model::harmonic_balance : Model::time_domain;
    } else if (option == "--search") {
      search = std::stoi(value);
    } else if (option == "--iterations") {
      iterations = std::stoi(value);
    } else if (option == "--direct") {
      direct = std::stoi(value);
    } else if (option == "--direct-step") {
      direct_step = std::stod(value);
    } else if (option == "--restarts") {
      restarts = static_cast<std::size_t>(std::stoi(value));
    } else if (option == "--max-settle") {
      g_max_settle_periods = std::stoi(value);
    } else if (option == "--passes") {
      passes = std::stoi(value);
    } else if (option == "--start") {
      const auto v = parse_list(value);
      if (v.size() != 6) throw std::runtime_error("--start takes six numbers");
      std::copy(v.begin(), v.end(), start.begin());
    } else if (option == "--free") {
      free.clear();
      std::stringstream in(value);
      for (std::string name; std::getline(in, name, ',');) {
        for (std::size_t k = 0; k < kNames.size(); ++k)
          if (name == kNames[k]) free.push_back(k);
      }
    } else {
      std::cerr << "unknown option " << option << "\n";
      return 2;
    }
  }
  std::vector<double> offsets;
  const auto hb_cost = [&](const Decoupler& d) {
    return evaluate(type2, Model::harmonic_balance, d, with_loss_angle, loss_angle_tolerance,
                    offsets)
        .cost;
  };
  const auto fit_hb = [&](std::array<double, 6> from) {
    return nelder_mead(from, free, iterations, 0.15,
                       [&](const std::array<double, 6>& v) { return hb_cost(to_decoupler(v)); });
  };
  // The harmonic balance fitted from the start and from the best draws of a search: the best.
  std::vector<std::array<double, 6>> starts{start};
  if (search > 0) starts = search_starts(start, free, search, restarts, hb_cost);
  auto x = start;
  double x_cost = 1e300;
  for (const auto& from : starts) {
    const auto fitted = fit_hb(from);
    if (const double c = hb_cost(to_decoupler(fitted)); c < x_cost) {
      x = fitted;
      x_cost = c;
    }
  }
  std::printf("harmonic balance fit:\n");
  print(to_decoupler(x), evaluate(type2, Model::harmonic_balance, to_decoupler(x), with_loss_angle,
                                  loss_angle_tolerance));
  if (direct) {
    // Nelder-Mead on the time-domain model itself, from x (slow: ~15 s an evaluation).
    x = nelder_mead(x, free, direct, direct_step, [&](const std::array<double, 6>& v) {
      const auto e = evaluate(type2, Model::time_domain, to_decoupler(v), with_loss_angle,
                              loss_angle_tolerance);
      std::printf("td: ");
      print(to_decoupler(v), e);
      return e.cost;
    });
  } else if (model == Model::time_domain) {
    // Defect correction: the time-domain model's numbers at x, the harmonic balance refitted to
    // the paper's numbers shifted by the difference of the two models there; repeated.
    for (int pass = 0; pass < passes; ++pass) {
      const auto td = evaluate(type2, Model::time_domain, to_decoupler(x), with_loss_angle,
                               loss_angle_tolerance);
      std::printf("time domain, pass %d:\n", pass);
      print(to_decoupler(x), td);
      if (td.targets.empty()) break;
      offsets.clear();
      const auto hb = evaluate(type2, Model::harmonic_balance, to_decoupler(x), with_loss_angle,
                               loss_angle_tolerance);
      for (std::size_t i = 0; i < td.targets.size(); ++i)
        offsets.push_back(td.targets[i].model - hb.targets[i].model);
      x = fit_hb(x);
    }
  }
  std::printf(
      "{.Ad_m2 = %.4g, .ld_m = %.4g, .gap_m = %.4g, .kd_n_per_m = %.4g, .kc_n_per_m = "
      "%.4g, .xi = %.4g}\n",
      x[0], x[1], x[2], x[3], x[4], x[5]);
  return 0;
}
