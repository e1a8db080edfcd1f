#pragma once
// Reading a rig's own delimited file with a rig profile (rig_profile.hpp) into what hem's own
// formats give: the time signals of each dwell (as stream_timeseries_csv) or dynamic-stiffness
// points (as read_frf_csv), SI inside, with the same checks and errors naming the line and the
// column (its header name, or the quantity the profile reads there when the file has no header).

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/io/rig_profile.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/measurement.hpp"

namespace hem {

struct RigReadOptions {
  CsvReaderOptions csv;  // max_bytes and max_columns as for hem's formats
  // A dwell must span at least this many periods of its frequency (as hem-timeseries).
  double min_periods = 2;
  // Data rows kept in RigFileRead::first_rows, as read (a preview before anything is stored).
  std::size_t first_rows = 0;
  // Lines (after skip_lines) looked through for the header row: a metadata block is short, and
  // a file that is not the profile's is not read to its end to find out.
  std::size_t header_search_lines = 1000;
};

// One data row as read, in SI, in the order of rig_row_columns(kind).
struct RigRow {
  std::size_t line = 0;
  std::vector<double> values;
};

// Where the file gave a quantity the profile maps.
struct RigColumnFound {
  std::string key;         // the profile's: "time", "force", "loss", ...
  std::string source;      // the header's name, "column 3" (no header row), or the metadata key
  std::size_t column = 0;  // 1-based; 0 when the value is the metadata row's
  std::size_t line = 0;    // the metadata row's line, for a value from metadata
  RigUnit unit = RigUnit::s;
};

struct RigFileRead {
  // format_line "rig profile NAME"; metadata: every row of the header block, renamed as the
  // profile says; columns: the header row's names (none without a header row); line: the
  // header row's (0 without one).
  CsvHeader header;
  std::vector<RigColumnFound> columns;
  std::vector<RigRow> first_rows;  // at most RigReadOptions::first_rows
  std::size_t row_count = 0;       // data rows in the file
};

// The values of a RigRow, SI with the unit in the name: timeseries amplitude_m, frequency_hz,
// time_s, displacement_m, force_n; frf amplitude_m, frequency_hz, k_n_per_m, k2_n_per_m.
std::vector<std::string_view> rig_row_columns(CsvFormat kind);

// Streams a timeseries profile's file: memory is one dwell. Throws InvalidInput naming the line
// and column of the first bad value, as stream_timeseries_csv does (a missing column, a number
// that is not one or not finite, an amplitude or frequency not above zero, a short or long row,
// time not increasing within a dwell, a dwell of fewer than min_periods periods, the size
// limit), and for what a rig file adds: no header row with the profile's names, a metadata row
// the profile reads that the file lacks, a unit (in the units row, a column's name or a
// metadata value) other than the profile's, a number with the other decimal separator, an
// amplitude or frequency that changes within a dwell of the dwell column.
RigFileRead stream_rig_timeseries(std::istream& in, const RigProfile& profile,
                                  const DwellCallback& on_dwell,
                                  const RigReadOptions& options = {});

struct RigFrf {
  RigFileRead file;
  std::vector<FrfPoint> points;  // in file order, SI
};

// An frf profile's file, with read_frf_csv's checks (and a modulus below zero refused).
RigFrf read_rig_frf(std::istream& in, const RigProfile& profile,
                    const RigReadOptions& options = {});

}  // namespace hem
