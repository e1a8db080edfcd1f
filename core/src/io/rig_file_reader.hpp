#pragma once
// Internal to io/: the lines, fields and numbers of a rig's delimited file, read with a rig
// profile (rig_import.cpp reads the rows into dwells or points, rig_profile_detection.cpp tries
// a file's start with every profile). The constructor reads up to the first data row: skipped
// lines, the metadata block, the header row and the units row; it finds every column the profile
// maps and reads the values it takes from metadata.

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hem/io/rig_import.hpp"
#include "hem/io/rig_profile.hpp"

namespace hem::rig_reading {

// A mapped quantity as found in this file: its column (0-based), or its one value from metadata
// (SI where the unit is a power of ten from it; a loss in its own unit).
struct ResolvedValue {
  std::optional<std::size_t> column;
  double metadata_value = 0;
  RigUnit unit = RigUnit::s;
};

class RigFileReader {
 public:
  // Throws InvalidInput (line, column) for a header that is not the profile's; `header_found`,
  // if given, says whether it got as far as the header row (the error is then after it).
  RigFileReader(std::istream& in, const RigProfile& profile, const RigReadOptions& options,
                bool* header_found = nullptr);

  [[nodiscard]] const RigProfile& profile() const { return profile_; }
  [[nodiscard]] RigFileRead& read() { return read_; }
  // The quantity of `key` ("time", "loss", ...) as found; the profile must map it.
  [[nodiscard]] const ResolvedValue& value_of(std::string_view key) const;
  [[nodiscard]] std::optional<std::size_t> dwell_column() const { return dwell_column_; }

  // Moves to the next data row (blank lines skipped); false at the end of the file. Throws
  // InvalidInput for a row with fewer or more fields than the header (or the first row, without
  // a header row) has.
  bool next_row();
  [[nodiscard]] std::size_t line() const { return line_; }
  [[nodiscard]] std::string_view field(std::size_t column) const { return fields_[column]; }

  // The quantity's value in this row: its column's number × 10^decimal_exponent(unit), or its
  // metadata value. Throws InvalidInput for text that is not a finite number in the profile's
  // decimal separator.
  [[nodiscard]] double value(const ResolvedValue& value) const;
  // As value(), greater than zero.
  [[nodiscard]] double positive_value(const ResolvedValue& value) const;
  // The number in `column` × 10^decimal_exponent.
  [[nodiscard]] double number(std::size_t column, int decimal_exponent) const;

  // Throws InvalidInput "line L, column C (name): what" for the current row, or an earlier line.
  [[noreturn]] void fail(std::size_t column, std::string_view what) const;
  [[noreturn]] void fail_at(std::size_t line, std::size_t column, std::string_view what) const;
  [[noreturn]] void fail_line(std::string_view what) const;
  // The name of a column in messages: the header's, or the quantity read there.
  [[nodiscard]] std::string column_label(std::size_t column) const;

 private:
  struct MetadataRow {
    std::string key, value;
    std::size_t line = 0;
  };

  std::optional<std::string_view> next_line();
  void split(std::string_view line);
  void read_header();
  void resolve_columns();
  void check_units_row();
  void resolve_metadata_values();
  [[noreturn]] void fail_header_not_found(std::size_t last_line) const;
  [[noreturn]] void fail_size_limit() const;

  std::istream& in_;
  const RigProfile& profile_;
  RigReadOptions options_;
  RigFileRead read_;
  std::string buffer_;
  std::size_t bytes_read_ = 0;
  std::size_t line_ = 0;
  std::vector<std::string> fields_;  // of the current line; strings reused from row to row
  std::size_t field_count_ = 0;      // fields_ beyond this are left over from longer lines
  std::size_t expected_fields_ = 0;  // of every data row
  bool has_header_ = false;
  bool pending_row_ = false;  // the first data row is split already (a file without a header)
  std::vector<MetadataRow> metadata_rows_;
  std::vector<std::pair<std::string, ResolvedValue>> values_;
  std::optional<std::size_t> dwell_column_;
  std::vector<std::string> labels_;  // a name for every column, for messages
  // The closest line to a header row while searching: most of the profile's names.
  std::size_t closest_line_ = 0, closest_matches_ = 0;
  std::vector<std::string> closest_fields_;
};

}  // namespace hem::rig_reading
