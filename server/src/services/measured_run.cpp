#include "services/measured_run.hpp"

#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/support/error.hpp"

namespace hem::server::services {

std::string MeasuredRun::format_name() const {
  return format == CsvFormat::timeseries ? "hem-timeseries v1" : "hem-frf v1";
}

std::vector<FrfPoint> MeasuredRun::points() const {
  std::vector<FrfPoint> out;
  out.reserve(dwells.size());
  for (const auto& d : dwells)
    out.push_back(d.point);
  return out;
}

MeasuredRun read_measured_run(const TextSource& open, const MeasuredRunOptions& options) {
  MeasuredRun run;
  {
    const auto head = open();
    CsvReader reader(*head, options.csv);
    const CsvHeader& header = reader.header();
    const auto format = detect_csv_format(header);
    if (!format) {
      std::string columns;
      for (const auto& c : header.columns)
        columns += (columns.empty() ? "" : ",") + c;
      throw InvalidInput("neither hem-frf v1 nor hem-timeseries v1 (header: " +
                         excerpt(columns, 200) + "; see docs/formats.md)");
    }
    run.format = *format;
  }
  const auto body = open();
  if (run.format == CsvFormat::frf) {
    FrfCsvReadOptions frf_options;
    frf_options.csv = options.csv;
    FrfCsv frf = read_frf_csv(*body, frf_options);
    run.header = std::move(frf.header);
    for (auto& point : frf.points)
      run.dwells.push_back({std::move(point), std::nullopt});
    return run;
  }
  TimeseriesCsvReadOptions timeseries_options;
  timeseries_options.csv = options.csv;
  run.header = stream_timeseries_csv(
      *body,
      [&](DwellSignals&& dwell) {
        MeasuredDwell measured{estimate_dwell(dwell).point, std::nullopt};
        if (!measured.point.flags.empty()) ++run.flagged;
        if (options.keep_signals) measured.signals = std::move(dwell);
        run.dwells.push_back(std::move(measured));
      },
      timeseries_options);
  return run;
}

}  // namespace hem::server::services
