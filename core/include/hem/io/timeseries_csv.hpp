#pragma once
// Reading and writing hem-timeseries v1 (interfaces.md): sine-dwell time signals, one row per
// sample; consecutive rows with the same (amplitude_mm, frequency_hz) form one dwell. SI units
// inside, mm in the file.

#include <functional>
#include <istream>
#include <ostream>
#include <span>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/measurement/measurement.hpp"

namespace hem {

struct TimeseriesCsvReadOptions {
  CsvReaderOptions csv;  // size limit and chunk size
  // A dwell must span at least this many periods of its frequency (interfaces.md: 2).
  double min_periods = 2;
};

// Called once per completed dwell, in file order; the reader then reuses nothing of it, so the
// callee may move the signals away.
using DwellCallback = std::function<void(DwellSignals&&)>;

// Streams a hem-timeseries v1 file: memory is one dwell, whatever the file size. Returns the
// header (metadata, columns). Throws InvalidInput naming the line and column of the first bad
// value: a missing column, a value that is not a finite number, an amplitude or frequency not
// greater than zero, a short or long row, time not strictly increasing within a dwell, a dwell
// spanning fewer than min_periods periods, the input over the size limit. Uneven sampling,
// clipping and partial periods are not errors here (signal.hpp flags them).
CsvHeader stream_timeseries_csv(std::istream& in, const DwellCallback& on_dwell,
                                const TimeseriesCsvReadOptions& options = {});

// A whole hem-timeseries v1 file in memory.
struct TimeseriesCsv {
  CsvHeader header;
  std::vector<DwellSignals> dwells;
};

// As stream_timeseries_csv, keeping every dwell.
TimeseriesCsv read_timeseries_csv(std::istream& in, const TimeseriesCsvReadOptions& options = {});

struct TimeseriesCsvOptions {
  // `# key: value` metadata lines written after `# hem-timeseries v1`.
  CsvMetadata metadata;
};

// Writes `# hem-timeseries v1`, the metadata and the header row; then call
// write_timeseries_csv_dwell once per dwell (a rig can write dwells as it produces them).
void write_timeseries_csv_header(std::ostream& out, const TimeseriesCsvOptions& options = {});
// Writes the rows of one dwell, numbers in the shortest text that reads back to the same double.
// Throws InvalidInput if its signals differ in length.
void write_timeseries_csv_dwell(std::ostream& out, const DwellSignals& dwell);

// The header and every dwell. Throws InvalidInput if two consecutive dwells have the same
// amplitude and frequency (a reader would join them into one).
void write_timeseries_csv(std::ostream& out, std::span<const DwellSignals> dwells,
                          const TimeseriesCsvOptions& options = {});

}  // namespace hem
