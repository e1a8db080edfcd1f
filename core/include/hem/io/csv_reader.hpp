#pragma once
// A strict, streaming reader of the comma-separated files of interfaces.md section 1: `#`
// comment lines (with `# key: value` metadata) before one header row, then rows of numbers.
// The stream is read chunk-wise, so memory is one chunk plus the current row whatever the file
// size. Every error is an InvalidInput naming the line (1-based) and the column (its name and
// 1-based index), so a person can find the bad value in an editor.

#include <cstddef>
#include <istream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hem {

// SI value = display value × 10^exponent. The readers and writers shift the decimal text by
// these exponents (exact) instead of multiplying by the factors of units.hpp (a second
// rounding), so that write -> read gives the same double.
inline constexpr int kMmToM = -3;         // mm -> m
inline constexpr int kNPerMmToNPerM = 3;  // N/mm -> N/m, and N·s/mm -> N·s/m

// `# key: value` comment lines in file order (the same type FrfCsvOptions writes).
using CsvMetadata = std::vector<std::pair<std::string, std::string>>;

struct CsvReaderOptions {
  // Inputs larger than this many bytes are refused (the server's upload limit; the CLI reads
  // files of hundreds of MB, hence the generous default).
  std::size_t max_bytes = std::size_t{4} << 30;
  // Bytes read from the stream at a time; rows longer than this still work (the buffer grows).
  std::size_t chunk_bytes = std::size_t{1} << 18;
  // Header rows with more columns than this are refused: hem's formats have about ten, and a
  // limit keeps a hostile header (a megabyte of commas) from costing time and memory per row.
  std::size_t max_columns = 1000;
};

// What precedes the data rows.
struct CsvHeader {
  std::string format_line;           // text of the first comment line, e.g. "hem-timeseries v1"
  CsvMetadata metadata;              // `# key: value` lines, keys and values trimmed
  std::vector<std::string> columns;  // names of the header row, in file order
  std::size_t line = 0;              // 1-based line of the header row
};

// The value of metadata `key`, if the file gives it (the first, if given twice).
std::optional<std::string> find_metadata(const CsvMetadata& metadata, std::string_view key);

class CsvReader {
 public:
  // Reads the comments and the header row; throws InvalidInput on an empty input, a missing
  // header, an empty or a duplicate column name, more than max_columns columns. `in` must
  // outlive the reader.
  explicit CsvReader(std::istream& in, CsvReaderOptions options = {});

  [[nodiscard]] const CsvHeader& header() const { return header_; }

  // Index of the column called `name`, if the header has it.
  [[nodiscard]] std::optional<std::size_t> find_column(std::string_view name) const;
  // Index of the column called `name`; throws InvalidInput naming the header line if absent.
  [[nodiscard]] std::size_t require_column(std::string_view name) const;

  // Moves to the next data row (blank lines are skipped); false at the end of the input.
  // Throws InvalidInput if the row has fewer or more fields than the header has columns.
  bool next_row();

  // 1-based line of the current row (of the header before the first next_row()).
  [[nodiscard]] std::size_t line() const { return line_; }

  // Text of `column` in the current row, surrounding blanks removed; valid until next_row().
  [[nodiscard]] std::string_view field(std::size_t column) const { return fields_[column]; }

  // The number in `column` of the current row times 10^decimal_exponent, correctly rounded.
  // The exponent is applied to the decimal text, not to the parsed double, so that a unit
  // conversion by a power of ten (mm -> m) rounds once and round-trips exactly with
  // format_number_scaled(). Throws InvalidInput for text that is not a finite C-locale number.
  [[nodiscard]] double number(std::size_t column, int decimal_exponent = 0) const;
  // As number(), and throws InvalidInput unless the number is greater than zero.
  [[nodiscard]] double positive_number(std::size_t column, int decimal_exponent = 0) const;

  // Throws InvalidInput "line L, column C (name): what".
  [[noreturn]] void fail(std::size_t column, std::string_view what) const;
  // Throws InvalidInput "line L, column C (name): what" for an earlier line (a whole dwell).
  [[noreturn]] void fail_at(std::size_t line, std::size_t column, std::string_view what) const;
  // Throws InvalidInput "line L: what", for errors of a whole row.
  [[noreturn]] void fail_line(std::string_view what) const;

 private:
  // Next line of the input without its line ending; nullopt at the end of the input.
  std::optional<std::string_view> next_line();
  // Reads another chunk, or notes the end of the stream or the size limit.
  void refill();
  void split_fields(std::string_view line);
  // The header row's fields (split already) as column names, checked.
  void read_column_names();
  [[noreturn]] void fail_size_limit(std::string_view partial_line) const;

  std::istream& in_;
  CsvReaderOptions options_;
  CsvHeader header_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;         // first unconsumed byte of buffer_
  std::size_t end_ = 0;           // one past the last valid byte of buffer_
  std::size_t bytes_read_ = 0;    // total bytes taken from the stream
  bool stream_ended_ = false;     // the stream has no more bytes
  bool over_size_limit_ = false;  // the stream has more bytes than options_.max_bytes
  std::size_t line_ = 0;
  std::vector<std::string_view> fields_;
};

// The two measured-data formats of interfaces.md section 1.
enum class CsvFormat { timeseries, frf };

// Which format a file with these header columns is: the columns decide (hem-timeseries needs
// time_s, displacement_mm and force_n; hem-frf needs k_n_per_mm and k2_n_per_mm, or
// modulus_n_per_mm and loss_angle_deg); where they do not, the first comment line
// ("hem-timeseries v1", "hem-frf v1"). nullopt if neither tells.
std::optional<CsvFormat> detect_csv_format(std::span<const std::string> columns,
                                           std::string_view format_line = {});
std::optional<CsvFormat> detect_csv_format(const CsvHeader& header);

}  // namespace hem
