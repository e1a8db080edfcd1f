// `hem frf DATA.csv`: dynamic stiffness from sine-dwell time signals, hem-frf v1 on stdout.

#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <ostream>

#include "hem/io/csv_reader.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/support/error.hpp"
#include "hem/support/finite_output.hpp"
#include "hem/support/units.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 3> kFrfOptions{{
    {"max-bytes", true, "refuse inputs larger than this many bytes (default 4 GiB)"},
    {"harmonics", true, "harmonics fitted with the fundamental (default 10)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kFrfUsage =
    "usage: hem frf DATA.csv > frf.csv      (DATA.csv: hem-timeseries v1; - for stdin)\n"
    "Reduces each dwell to K* = F1/Y1 over whole periods, with standard uncertainties of k and\n"
    "k', the force's THD and quality flags, and prints hem-frf v1 CSV.\n";

}  // namespace

int frf_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kFrfOptions);
  if (args.has("help")) {
    out << kFrfUsage << options_help(kFrfOptions);
    return kExitOk;
  }
  if (args.positional().size() != 1) throw InvalidInput("give one DATA.csv (see hem frf --help)");
  const std::string path = args.positional().front();
  TimeseriesCsvReadOptions read;
  if (const auto limit = args.value("max-bytes")) {
    const double bytes = parse_number(*limit, "--max-bytes");
    if (!(bytes >= 1)) throw InvalidInput("--max-bytes must be at least 1");
    read.csv.max_bytes = static_cast<std::size_t>(bytes);
  }
  DwellEstimationOptions estimation;
  if (const auto h = args.value("harmonics")) {
    const double n = parse_number(*h, "--harmonics");
    if (n < 1 || n > 100 || n != std::floor(n)) {
      throw InvalidInput("--harmonics must be a whole number from 1 to 100");
    }
    estimation.harmonics = static_cast<int>(n);
  }

  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path, std::ios::binary);
    if (!file) throw InvalidInput("cannot open " + path);
    in = &file;
  }
  std::vector<FrfPoint> points;
  int flagged = 0;
  CsvHeader header;
  try {
    header = stream_timeseries_csv(
        *in,
        [&](DwellSignals&& dwell) {
          const DwellEstimate estimate = estimate_dwell(dwell, estimation);
          if (!estimate.point.flags.empty()) {
            ++flagged;
            err << "hem frf: line " << dwell.first_line << " ("
                << format_number(units::m_to_mm(dwell.amplitude_m)) << " mm, "
                << format_number(dwell.frequency_hz) << " Hz):";
            for (const auto& flag : estimate.point.flags)
              err << ' ' << flag;
            err << '\n';
          }
          points.push_back(estimate.point);
        },
        read);
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  }
  if (points.empty()) throw InvalidInput(path + ": no dwells");

  FrfCsvOptions csv;
  csv.metadata = {{"source", "hem frf " + path}};
  if (const auto sample = find_metadata(header.metadata, "sample")) {
    csv.metadata.emplace_back("sample", *sample);
  }
  csv.uncertainty_columns = true;
  csv.thd_column = true;
  csv.n_periods_column = true;
  require_finite(points);
  write_frf_csv(out, points, csv);
  err << "hem frf: " << points.size() << " dwells, " << flagged << " flagged\n";
  return kExitOk;
}

}  // namespace hem::server
