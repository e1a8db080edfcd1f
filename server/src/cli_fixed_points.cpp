// `hem fixed-points DATA.csv`: the fixed points P, Q, R, S, T of measured curves (Fan & Lu 2007,
// Section 2.3), optionally beside the model's for the same amplitudes and band.

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/io/csv_reader.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/cli_common.hpp"
#include "hem_server/core_json.hpp"
#include "hem_server/text_table.hpp"
#include "services/fixed_points_service.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 6> kFixedPointsOptions{{
    {"json", false, "print JSON (docs/formats.md) instead of a table"},
    kParamsOption,
    kPresetOption,
    {"max-bytes", true, "refuse inputs larger than this many bytes (default 4 GiB)"},
    {"sigma", true, "significance of a crossing's sides, in standard uncertainties (default 2)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kFixedPointsUsage =
    "usage: hem fixed-points DATA.csv [--json] [--params P.json | --preset NAME]\n"
    "DATA.csv: hem-frf v1, or hem-timeseries v1 (each dwell reduced to K* first); - for stdin.\n"
    "Finds every crossing of the curves of two amplitudes for K, k, k', phi and b and clusters\n"
    "them into the fixed points P, Q, R, S, T. With --params or --preset, also prints the\n"
    "model's fixed points for the same amplitudes and band.\n";

std::string_view display_unit(Property property) {
  switch (property) {
    case Property::loss_angle:
      return "deg";
    case Property::damping:
      return "N s/mm";
    default:
      return "N/mm";
  }
}

std::string number(double value, int precision) {
  if (!std::isfinite(value)) return "-";
  std::ostringstream text;
  text << std::fixed << std::setprecision(precision) << value;
  return text.str();
}

void print_table(std::ostream& out, const FixedPointReport& report, std::string_view title) {
  out << title << '\n';
  using Align = TextTable::Align;
  TextTable table({Align::left, Align::left, Align::right, Align::right, Align::right, Align::right,
                   Align::left, Align::right, Align::right, Align::left});
  table.row({"", "prop", "f_hz", "+-", "value", "+-", "unit", "spread_hz", "crossings"});
  for (const Property property : kProperties) {
    for (const auto& fp : report.of(property)) {
      table.row({std::string(1, fixed_point_label(property)), std::string(to_string(property)),
                 number(fp.frequency_hz, 3), number(fp.frequency_uncertainty_hz, 3),
                 number(to_display_units(property, fp.value), 3),
                 number(to_display_units(property, fp.value_uncertainty), 3),
                 std::string(display_unit(property)), number(fp.spread_hz, 3),
                 std::to_string(fp.crossings), fp.closed_form ? "closed form" : ""});
    }
  }
  table.print(out);
  out << report.message << '\n';
}

}  // namespace

int fixed_points_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kFixedPointsOptions);
  if (args.has("help")) {
    out << kFixedPointsUsage << options_help(kFixedPointsOptions);
    return kExitOk;
  }
  if (args.positional().size() != 1) {
    throw InvalidInput("give one DATA.csv (see hem fixed-points --help)");
  }
  const std::string path = args.positional().front();
  CsvReaderOptions csv;
  if (const auto limit = args.value("max-bytes")) {
    const double bytes = parse_number(*limit, "--max-bytes");
    if (!(bytes >= 1)) throw InvalidInput("--max-bytes must be at least 1");
    csv.max_bytes = static_cast<std::size_t>(bytes);
  }
  FixedPointOptions options;
  if (const auto sigma = args.value("sigma")) {
    options.significance_sigma = parse_number(*sigma, "--sigma");
    if (!(options.significance_sigma >= 0)) throw InvalidInput("--sigma must be non-negative");
  }
  std::optional<ParamsSource> source;
  if (args.has("params") || args.has("preset")) source = load_params_source(args);

  const std::vector<FrfPoint> points = read_frf_points(path, csv, err, "fixed-points");
  if (points.empty()) throw InvalidInput(path + ": no points");
  services::FixedPointsOutcome found;
  try {
    found = services::find_fixed_points_of(points, options);
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  }
  const FixedPointReport& report = found.report;

  // The model's fixed points for the same amplitudes and band; a model that cannot give them
  // (nonlinear effects, one frequency) says so in place of the numbers.
  std::optional<FixedPointReport> predicted;
  std::string predicted_error;
  if (source) {
    try {
      predicted =
          predicted_fixed_points(source->params, report.amplitudes_m, report.lo_hz, report.hi_hz);
    } catch (const InvalidInput& e) {
      predicted_error = e.what();
    }
  }

  if (args.has("json")) {
    nlohmann::json report_json = found.json;
    report_json["source"] = path;
    if (source) {
      report_json["predicted"] = predicted ? services::fixed_points_json(*predicted)
                                           : nlohmann::json{{"message", predicted_error}};
      report_json["predicted"]["params_source"] = source->name;
    }
    out << report_json.dump(2) << '\n';
    return kExitOk;
  }
  print_table(out, report, "fixed points of " + path + ":");
  if (source) {
    out << '\n';
    if (predicted) {
      print_table(out, *predicted, "the model's (" + source->name + "):");
    } else {
      out << "the model's (" << source->name << "): " << predicted_error << '\n';
    }
  }
  return kExitOk;
}

}  // namespace hem::server
