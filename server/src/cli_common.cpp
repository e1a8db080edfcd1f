#include "hem_server/cli_common.hpp"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "hem/io/csv_reader.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"
#include "services/measured_run.hpp"

namespace hem::server {

ParamsSource load_params_source(const Arguments& args) {
  const auto file = args.value("params");
  const auto name = args.value("preset");
  if (file && name) throw InvalidInput("give either --params or --preset, not both");
  if (!file && !name) throw InvalidInput("missing --params P.json or --preset NAME");
  if (name) return {preset(*name).params, *name};
  const ParamsDocument document = load_params_file(*file);
  try {
    return {document.params.complete(), *file};
  } catch (const InvalidInput& e) {
    throw InvalidInput(*file + ": " + e.what());
  }
}

std::vector<double> amplitudes_m_option(const Arguments& args) {
  std::vector<double> amplitudes;
  for (const double a : parse_number_list(args.required("amplitude-mm"), "--amplitude-mm")) {
    if (!(a > 0)) {
      throw InvalidInput("--amplitude-mm: amplitudes must be positive, got " + format_number(a));
    }
    amplitudes.push_back(units::mm_to_m(a));
  }
  return amplitudes;
}

std::vector<double> frequencies_hz_option(const Arguments& args) {
  const auto frequencies = parse_range(args.required("freq-hz"), "--freq-hz");
  for (const double f : frequencies) {
    if (!(f > 0)) {
      throw InvalidInput("--freq-hz: frequencies must be positive, got " + format_number(f));
    }
  }
  return frequencies;
}

double max_steps_option(const Arguments& args) {
  const auto text = args.value("max-steps");
  if (!text) return StepBudget::kDefaultLimitSteps;
  const double steps = parse_number(*text, "--max-steps");
  if (!(steps >= 1)) throw InvalidInput("--max-steps must be at least 1, got " + *text);
  return steps;
}

namespace {

// The dynamic-stiffness points of either CSV format (services/measured_run.hpp, as an upload is
// read). A file is opened twice (its header tells the format, then it is streamed: a
// time-series file may be hundreds of MB); stdin is kept.
std::vector<FrfPoint> read_frf_points_unprefixed(const std::string& path,
                                                 const CsvReaderOptions& csv, std::ostream& err,
                                                 std::string_view command) {
  std::string stdin_text;
  if (path == "-") {
    stdin_text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  const auto open = [&]() -> std::unique_ptr<std::istream> {
    if (path == "-") return std::make_unique<std::istringstream>(stdin_text);
    auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*file) throw InvalidInput("cannot open " + path);
    return file;
  };
  services::MeasuredRunOptions options;
  options.csv = csv;
  const services::MeasuredRun run = services::read_measured_run(open, options);
  if (run.format == CsvFormat::timeseries) {
    err << "hem " << command << ": " << path << ": " << run.dwells.size()
        << " dwells reduced to K*, " << run.flagged << " flagged (see hem frf)\n";
  }
  return run.points();
}

}  // namespace

std::vector<FrfPoint> read_frf_points(const std::string& path, const CsvReaderOptions& csv,
                                      std::ostream& err, std::string_view command) {
  try {
    return read_frf_points_unprefixed(path, csv, err, command);
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    // Header errors of CsvReader name no file; the readers' own errors already do.
    throw InvalidInput(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
}

std::vector<FrfPoint> read_nonempty_frf_points(const std::string& path, std::ostream& err,
                                               std::string_view command) {
  auto points = read_frf_points(path, {}, err, command);
  if (points.empty()) throw InvalidInput(path + ": no data points");
  return points;
}

}  // namespace hem::server
