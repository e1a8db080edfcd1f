// `hem simulate`: the model's dynamic stiffness as hem-frf v1, by the equivalent-linear model
// (Eqs. 18-24) or the time-domain model (Eqs. 16-17).

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <ostream>

#include "hem/io/frf_csv.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/cli_common.hpp"
#include "hem_server/params_json.hpp"
#include "services/simulation_service.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 9> kSimulateOptions{{
    kParamsOption,
    kPresetOption,
    {"amplitude-mm", true, "excitation amplitude(s) in mm: A or A,B,C"},
    {"freq-hz", true, "frequencies in Hz: LO:HI:STEP (inclusive), a list F,G,H or one value"},
    {"method", true,
     "equivalent-linear (default: the frequency-domain model of every term) or time-domain"},
    {"steps-per-period", true, "time-domain: minimum RK4 steps per period (default 256)"},
    {"settle-tolerance", true, "time-domain: per-period relative change of K* (default 1e-10)"},
    {"max-steps", true, "time-domain: refuse a run needing more RK4 steps (default 2e8)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kSimulateUsage =
    "usage: hem simulate (--params P.json | --preset NAME) --amplitude-mm A[,A...]\n"
    "                    --freq-hz LO:HI:STEP [--method equivalent-linear|time-domain]\n"
    "Prints the model's dynamic stiffness as hem-frf v1 CSV on stdout.\n";

}  // namespace

int simulate_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kSimulateOptions);
  if (args.has("help")) {
    out << kSimulateUsage << options_help(kSimulateOptions);
    return kExitOk;
  }
  if (!args.positional().empty()) {
    throw InvalidInput("unexpected argument '" + args.positional().front() + "'");
  }
  const ParamsSource source = load_params_source(args);
  const auto amplitudes = amplitudes_m_option(args);
  const auto frequencies = frequencies_hz_option(args);
  services::SimulationRequest request;
  request.params = source.params;
  request.amplitudes_m = amplitudes;
  request.frequencies_hz = frequencies;
  request.method = args.value("method").value_or("equivalent-linear");
  if (request.method != "equivalent-linear" && request.method != "time-domain") {
    throw InvalidInput("--method must be equivalent-linear or time-domain, got '" + request.method +
                       "'");
  }
  TimeDomainOptions& td_options = request.time_domain;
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
  request.max_steps = max_steps_option(args);
  request.cost_advice = "fewer points, or --method equivalent-linear";

  const services::SimulationOutcome outcome = services::simulate_grid(request);
  FrfCsvOptions csv;
  csv.metadata = {{"source", "hem simulate, " + outcome.method + " model"},
                  {"params", params_to_json(source.params).dump()}};
  csv.extra_columns = outcome.extra_columns;
  write_frf_csv(out, outcome.points, csv);
  if (outcome.worst_describing_function_error >= 0) {
    err << "hem simulate: largest describing-function error |K*td - K*el|/|K*el| = "
        << format_number(outcome.worst_describing_function_error * 100) << " % at "
        << format_number(outcome.worst_frequency_hz) << " Hz, "
        << format_number(units::m_to_mm(outcome.worst_amplitude_m)) << " mm\n";
  }
  for (const auto& warning : outcome.warnings)
    err << "hem simulate: warning: " << warning << '\n';
  return kExitOk;
}

}  // namespace hem::server
