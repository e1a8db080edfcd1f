// `hem rig`: the virtual sine-dwell test, hem-timeseries v1 on stdout.

#include <array>
#include <cmath>
#include <ostream>

#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/support/error.hpp"
#include "hem/support/finite_output.hpp"
#include "hem/support/step_budget.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_common.hpp"
#include "hem_server/params_json.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 11> kRigOptions{{
    kParamsOption,
    kPresetOption,
    {"protocol", true, "paper-table3 (default), case1, case2, or custom (with the grid below)"},
    {"amplitude-mm", true, "custom protocol: amplitudes in mm, A or A,B,C"},
    {"freq-hz", true, "custom protocol: frequencies in Hz, LO:HI:STEP or F,G,H"},
    {"noise", true, "transducer noise, fraction of each signal's RMS (default 0.01)"},
    {"scatter", true, "sample-to-sample scatter of kr, br, Ap, Ku, Df (default 0)"},
    {"seed", true, "seed of noise and scatter, a whole number (default 1)"},
    {"sample", true, "sample name written to the metadata (default the preset or file)"},
    {"max-steps", true, "refuse a run needing more RK4 steps (default 2e8)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kRigUsage =
    "usage: hem rig (--params P.json | --preset NAME) [--protocol paper-table3|case1|case2]\n"
    "               [--noise REL] [--scatter REL] [--seed N] > run.csv\n"
    "Runs the paper's sine-dwell protocol on the time-domain model (settled, then 32 periods x\n"
    "32 points per dwell) and prints hem-timeseries v1 CSV.\n";

std::uint64_t parse_seed(const std::string& text) {
  const double value = parse_number(text, "--seed");
  if (value < 0 || value != std::floor(value) || value > 9.0e15) {
    throw InvalidInput("--seed must be a whole number from 0 to 9e15, got " + text);
  }
  return static_cast<std::uint64_t>(value);
}

}  // namespace

int rig_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kRigOptions);
  if (args.has("help")) {
    out << kRigUsage << options_help(kRigOptions);
    return kExitOk;
  }
  if (!args.positional().empty()) {
    throw InvalidInput("unexpected argument '" + args.positional().front() + "'");
  }
  const ParamsSource source = load_params_source(args);
  const bool grid = args.has("amplitude-mm") || args.has("freq-hz");
  const std::string protocol_name =
      args.value("protocol").value_or(grid ? "custom" : "paper-table3");
  std::vector<DwellPlan> plan;
  if (protocol_name == "custom") {
    plan = protocol_grid(amplitudes_m_option(args), frequencies_hz_option(args));
  } else {
    if (grid) throw InvalidInput("--amplitude-mm and --freq-hz go with --protocol custom");
    plan = protocol(protocol_name);
  }
  RigOptions options;
  options.noise_rel = parse_number(args.value("noise").value_or("0.01"), "--noise");
  options.scatter_rel = parse_number(args.value("scatter").value_or("0"), "--scatter");
  options.seed = parse_seed(args.value("seed").value_or("1"));
  // The cost budget: the whole protocol estimated before the first dwell, and every dwell
  // charged.
  StepBudget budget(max_steps_option(args), "fewer dwells, or a larger --max-steps");
  double estimate = 0;
  for (const auto& dwell : plan) {
    estimate += estimated_dwell_steps(source.params, dwell.frequency_hz, dwell.amplitude_m,
                                      options.time_domain);
  }
  budget.require_estimate_within(estimate);
  options.time_domain.budget = &budget;
  const RigRun run = run_rig(source.params, plan, options);
  require_finite(run.dwells);

  TimeseriesCsvOptions csv;
  csv.metadata = {{"sample", args.value("sample").value_or(source.name)},
                  {"source", "hem rig (virtual sine-dwell test, time-domain model)"},
                  {"protocol", protocol_name},
                  {"noise_rel", format_number(options.noise_rel)},
                  {"scatter_rel", format_number(options.scatter_rel)},
                  {"seed", std::to_string(options.seed)},
                  {"truth", params_to_json(run.truth).dump()}};
  write_timeseries_csv(out, run.dwells, csv);
  err << "hem rig: " << run.dwells.size() << " dwells, " << run.unsettled_dwells
      << " not settled to the tolerance\n";
  return kExitOk;
}

}  // namespace hem::server
