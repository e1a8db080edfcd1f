#pragma once
// Reading a measurement file, for the command line (`hem identify DATA.csv`, a file of
// hundreds of MB streamed) and for an upload (POST /api/samples/{id}/runs, a body in memory)
// alike: the header decides the format once, here, and either format gives the same points.

#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/measurement/measurement.hpp"

namespace hem::server::services {

struct MeasuredDwell {
  FrfPoint point;                       // K* and its uncertainties (of the signals, or as given)
  std::optional<DwellSignals> signals;  // hem-timeseries, when the signals are kept
};

struct MeasuredRun {
  CsvFormat format = CsvFormat::frf;
  CsvHeader header;
  std::vector<MeasuredDwell> dwells;
  int flagged = 0;  // dwells the reduction flagged (drift, distortion, too few periods)

  std::string format_name() const;  // "hem-timeseries v1" or "hem-frf v1"
  std::vector<FrfPoint> points() const;
};

struct MeasuredRunOptions {
  CsvReaderOptions csv;
  bool keep_signals = false;  // an upload stores them; the command line reduces and drops them
};

// Opens the text anew at each call: once for the header, once to read it through.
using TextSource = std::function<std::unique_ptr<std::istream>()>;

// Throws InvalidInput when the text is neither format (naming what its header holds) or a row
// is bad (line and column).
MeasuredRun read_measured_run(const TextSource& open, const MeasuredRunOptions& options = {});

}  // namespace hem::server::services
