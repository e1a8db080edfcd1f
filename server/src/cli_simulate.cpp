// `hem simulate`: the model's dynamic stiffness as hem-frf v1, by the equivalent-linear model
// (Eqs. 18-24) or the time-domain model (Eqs. 16-17).

#include <algorithm>
#include <array>
#include <optional>
#include <ostream>
#include <vector>

#include "hem/equivalent_linear.hpp"
#include "hem/error.hpp"
#include "hem/finite_output.hpp"
#include "hem/frf_csv.hpp"
#include "hem/presets.hpp"
#include "hem/step_budget.hpp"
#include "hem/thread_pool.hpp"
#include "hem/time_domain.hpp"
#include "hem/units.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/cli_common.hpp"
#include "hem_server/params_json.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 9> kOptions{{
    kParamsOption,
    kPresetOption,
    {"amplitude-mm", true, "excitation amplitude(s) in mm: A or A,B,C"},
    {"freq-hz", true, "frequencies in Hz: LO:HI:STEP (inclusive), a list F,G,H or one value"},
    {"method", true, "equivalent-linear (default) or time-domain"},
    {"steps-per-period", true, "time-domain: minimum RK4 steps per period (default 256)"},
    {"settle-tolerance", true, "time-domain: per-period relative change of K* (default 1e-10)"},
    {"max-steps", true, "time-domain: refuse a run needing more RK4 steps (default 2e8)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kUsage =
    "usage: hem simulate (--params P.json | --preset NAME) --amplitude-mm A[,A...]\n"
    "                    --freq-hz LO:HI:STEP [--method equivalent-linear|time-domain]\n"
    "Prints the model's dynamic stiffness as hem-frf v1 CSV on stdout.\n";

}  // namespace

int simulate_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kOptions);
  if (args.has("help")) {
    out << kUsage << options_help(kOptions);
    return kExitOk;
  }
  if (!args.positional().empty()) {
    throw InvalidInput("unexpected argument '" + args.positional().front() + "'");
  }
  const ParamsSource source = load_params_source(args);
  const auto amplitudes = amplitudes_m_option(args);
  const auto frequencies = frequencies_hz_option(args);
  const std::string method = args.value("method").value_or("equivalent-linear");
  if (method != "equivalent-linear" && method != "time-domain") {
    throw InvalidInput("--method must be equivalent-linear or time-domain, got '" + method + "'");
  }
  TimeDomainOptions td_options;
  if (const auto steps = args.value("steps-per-period")) {
    const double n = parse_number(*steps, "--steps-per-period");
    if (n < td_options.samples_per_period || n > 1e6 || n != std::floor(n)) {
      throw InvalidInput("--steps-per-period must be a whole number from 32 to 1000000");
    }
    td_options.min_steps_per_period = static_cast<int>(n);
  }
  if (const auto tol = args.value("settle-tolerance")) {
    td_options.settle_tolerance_rel = parse_number(*tol, "--settle-tolerance");
    if (!(td_options.settle_tolerance_rel > 0)) {
      throw InvalidInput("--settle-tolerance must be positive");
    }
  }

  // The cost budget: the whole run estimated before the first dwell, and every dwell charged.
  StepBudget budget(max_steps_option(args), "fewer points, or --method equivalent-linear");
  if (method == "time-domain") {
    double estimate = 0;
    for (const double a : amplitudes) {
      for (const double f : frequencies)
        estimate += estimated_dwell_steps(source.params, f, a, td_options);
    }
    budget.require_estimate_within(estimate);
    td_options.budget = &budget;
  }

  // The equivalent-linear model, where it covers the effects present: the method itself, or the
  // reference the time domain is compared to (the describing function's error).
  std::optional<EquivalentLinearModel> linear;
  if (method == "equivalent-linear" || !source.params.effects.has_nonlinear()) {
    linear.emplace(source.params);
  }
  std::vector<FrfPoint> points;
  FrfCsvOptions csv;
  csv.metadata = {{"source", "hem simulate, " + method + " model"},
                  {"params", params_to_json(source.params).dump()}};
  struct Worst {
    double error = -1, frequency_hz = 0, amplitude_mm = 0;
  } worst;
  int unsettled = 0;
  // The dwells are independent: integrated on every core, each into its own slot.
  std::vector<TimeDomainResult> dwells;
  if (method == "time-domain") {
    dwells.resize(amplitudes.size() * frequencies.size());
    parallel_for(dwells.size(), [&](std::size_t i) {
      dwells[i] = simulate_dwell(source.params, frequencies[i % frequencies.size()],
                                 amplitudes[i / frequencies.size()], td_options);
    });
  }
  for (std::size_t ia = 0; ia < amplitudes.size(); ++ia) {
    for (std::size_t jf = 0; jf < frequencies.size(); ++jf) {
      const double a = amplitudes[ia];
      const double f = frequencies[jf];
      FrfPoint point;
      point.amplitude_m = a;
      point.frequency_hz = f;
      if (method == "equivalent-linear") {
        point.stiffness_n_per_m = linear->stiffness(f, a);
      } else {
        const auto& dwell = dwells[ia * frequencies.size() + jf];
        point.stiffness_n_per_m = dwell.stiffness_n_per_m;
        point.extra = {{"thd", dwell.total_harmonic_distortion},
                       {"n_periods", td_options.recorded_periods},
                       {"settle_periods", dwell.summary.settle_periods}};
        if (linear) {
          const auto linear_k = linear->stiffness(f, a);
          const double error = std::abs(dwell.stiffness_n_per_m - linear_k) / std::abs(linear_k);
          point.extra["describing_function_error_rel"] = error;
          if (error > worst.error) worst = {error, f, units::m_to_mm(a)};
        }
        if (!dwell.summary.converged) ++unsettled;
      }
      points.push_back(std::move(point));
    }
  }
  if (method == "time-domain") {
    csv.extra_columns = {"thd", "n_periods", "settle_periods"};
    if (linear) csv.extra_columns.push_back("describing_function_error_rel");
  }
  require_finite(points);
  write_frf_csv(out, points, csv);
  if (method == "time-domain" && linear) {
    err << "hem simulate: largest describing-function error |K*td - K*el|/|K*el| = "
        << format_number(worst.error * 100) << " % at " << format_number(worst.frequency_hz)
        << " Hz, " << format_number(worst.amplitude_mm) << " mm\n";
  }
  if (unsettled > 0) {
    err << "hem simulate: warning: " << unsettled << " dwell(s) did not settle to the tolerance\n";
  }
  return kExitOk;
}

}  // namespace hem::server
