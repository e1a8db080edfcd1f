#pragma once
// Reading and writing hem-frf v1 (interfaces.md): dynamic-stiffness points in display units,
// numbers in the shortest form that reads back to the same double.

#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/measurement/measurement.hpp"

namespace hem {

struct FrfCsvOptions {
  // `# key: value` metadata lines written after `# hem-frf v1`.
  std::vector<std::pair<std::string, std::string>> metadata;
  // Also write modulus_n_per_mm, loss_angle_deg and damping_ns_per_mm.
  bool derived_properties = true;
  // Also write k_uncertainty_n_per_mm and k2_uncertainty_n_per_mm (every point must have both).
  bool uncertainty_columns = false;
  // Also write thd (every point must have it).
  bool thd_column = false;
  // Also write n_periods (every point must have it).
  bool n_periods_column = false;
  // Extra columns from FrfPoint::extra, in this order (each point must have them all).
  std::vector<std::string> extra_columns;
};

void write_frf_csv(std::ostream& out, const std::vector<FrfPoint>& points,
                   const FrfCsvOptions& options = {});

// Shortest decimal text that parses back to exactly `value` (C locale).
std::string format_number(double value);

// Shortest decimal text of value × 10^-decimal_exponent that CsvReader::number(column,
// decimal_exponent) reads back to exactly `value`: the SI value 0.0015 m written in mm with
// decimal_exponent -3 is "1.5". Shifting the decimal point of the text is exact, where
// multiplying by 1e3 and then by 1e-3 may not give the same double back.
std::string format_number_scaled(double value, int decimal_exponent);

struct FrfCsvReadOptions {
  CsvReaderOptions csv;  // size limit and chunk size
  // Columns read into FrfPoint::extra, by name (each must be in the file; unit in the name).
  std::vector<std::string> extra_columns;
};

// A hem-frf v1 file: its metadata and its points, in file order, SI units.
struct FrfCsv {
  CsvHeader header;
  std::vector<FrfPoint> points;
};

// Reads amplitude_mm, frequency_hz and either k_n_per_mm and k2_n_per_mm (preferred when both
// pairs are there) or modulus_n_per_mm and loss_angle_deg; optionally thd, n_periods,
// k_uncertainty_n_per_mm, k2_uncertainty_n_per_mm. Throws InvalidInput naming the line and
// column of the first bad value (missing column, not a finite number, amplitude or frequency
// not positive, n_periods below 2, negative thd, uncertainty or modulus, a short or long row,
// the input over the size limit).
FrfCsv read_frf_csv(std::istream& in, const FrfCsvReadOptions& options = {});

}  // namespace hem
