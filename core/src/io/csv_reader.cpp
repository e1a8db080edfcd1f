#include "hem/io/csv_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <system_error>
#include <unordered_map>

#include "decimal_text.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem {
namespace {

constexpr std::string_view kBlanks = " \t";

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(kBlanks);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(kBlanks);
  return text.substr(first, last - first + 1);
}

// No byte above 0x7F: the test for the common case, cheaper than validating UTF-8.
bool is_ascii(std::string_view text) {
  unsigned char any_high = 0;
  for (const char c : text)
    any_high |= static_cast<unsigned char>(c);
  return any_high < 0x80;
}

bool is_blank(std::string_view line) {
  return line.empty() || line.find_first_not_of(kBlanks) == std::string_view::npos;
}

// "line 17, column 4 (displacement_mm): "
std::string location(std::size_t line, std::size_t column_index, std::string_view column_name) {
  std::string text =
      "line " + std::to_string(line) + ", column " + std::to_string(column_index + 1) + " (";
  text += excerpt(column_name, 40);  // a header of hostile names must not fill the message
  text += "): ";
  return text;
}

}  // namespace

std::optional<std::string> find_metadata(const CsvMetadata& metadata, std::string_view key) {
  for (const auto& [name, value] : metadata) {
    if (name == key) return value;
  }
  return std::nullopt;
}

CsvReader::CsvReader(std::istream& in, CsvReaderOptions options)
    : in_(in), options_(options), buffer_(std::max<std::size_t>(options.chunk_bytes, 64)) {
  bool first_comment = true;
  while (auto line = next_line()) {
    if (line_ == 1 && line->starts_with("\xEF\xBB\xBF")) line->remove_prefix(3);  // UTF-8 BOM
    if (is_blank(*line)) continue;
    if (line->front() == '#') {
      const std::string_view body = trim(line->substr(1));
      const auto colon = body.find(':');
      if (colon != std::string_view::npos && colon > 0) {
        header_.metadata.emplace_back(trim(body.substr(0, colon)), trim(body.substr(colon + 1)));
      } else if (first_comment) {
        header_.format_line = body;
      }
      first_comment = false;
      continue;
    }
    split_fields(*line);
    header_.line = line_;
    read_column_names();
    fields_.clear();
    return;
  }
  const std::string what = line_ == 0 ? "the input is empty; expected a header row"
                                      : "no header row (only comments or blank lines)";
  throw InvalidInput(location(line_ + 1, 0, "") + what);
}

void CsvReader::read_column_names() {
  if (fields_.size() > options_.max_columns) {
    throw InvalidInput("line " + std::to_string(line_) +
                       " (header row): " + std::to_string(fields_.size()) + " columns; at most " +
                       std::to_string(options_.max_columns) + " are allowed");
  }
  // One hash lookup per name: comparing each name with all before it took 50 s of CPU for a
  // header of 160k columns.
  std::unordered_map<std::string_view, std::size_t> seen;
  seen.reserve(fields_.size());
  header_.columns.reserve(fields_.size());
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i].empty()) {
      throw InvalidInput(location(line_, i, "") + "empty column name in the header row");
    }
    const auto [earlier, inserted] = seen.emplace(fields_[i], i);
    if (!inserted) {
      throw InvalidInput(location(line_, i, fields_[i]) + "duplicate column name (also column " +
                         std::to_string(earlier->second + 1) + ")");
    }
    header_.columns.emplace_back(fields_[i]);
  }
}

std::optional<std::size_t> CsvReader::find_column(std::string_view name) const {
  const auto it = std::find(header_.columns.begin(), header_.columns.end(), name);
  if (it == header_.columns.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header_.columns.begin());
}

std::size_t CsvReader::require_column(std::string_view name) const {
  if (const auto index = find_column(name)) return *index;
  std::string present;
  for (const auto& column : header_.columns)
    present += (present.empty() ? "" : ", ") + column;
  throw InvalidInput("line " + std::to_string(header_.line) + " (header row): missing column '" +
                     std::string(name) + "' (the header has: " + excerpt(present, 300) + ")");
}

bool CsvReader::next_row() {
  while (const auto line = next_line()) {
    if (is_blank(*line)) continue;
    if (line->front() == '#') {
      fail_line("a comment line after the header row (comments go before the header)");
    }
    split_fields(*line);
    const std::size_t expected = header_.columns.size();
    if (fields_.size() < expected) {
      fail(fields_.size(), "missing value: the row has " + std::to_string(fields_.size()) +
                               " fields, the header " + std::to_string(expected) + " columns");
    }
    if (fields_.size() > expected) {
      fail(expected, "extra field " + quoted(fields_[expected]) + ": the row has " +
                         std::to_string(fields_.size()) + " fields, the header " +
                         std::to_string(expected) + " columns");
    }
    return true;
  }
  fields_.clear();
  return false;
}

double CsvReader::number(std::size_t column, int decimal_exponent) const {
  const std::string_view text = fields_[column];
  // Before any parsing: a blank field trimmed to nothing may have no data pointer at all, and
  // the parser copies the text it is given.
  if (text.empty()) fail(column, "empty field, expected a number");
  double value = 0;
  switch (decimal_text::parse_decimal(text, decimal_exponent, value)) {
    case decimal_text::DecimalParse::ok:
      return value;
    case decimal_text::DecimalParse::not_a_number:
      fail(column, quoted(text) + " is not a number");
    case decimal_text::DecimalParse::not_finite:
      fail(column, quoted(text) + " is not a finite number");
    case decimal_text::DecimalParse::out_of_range:
      fail(column, quoted(text) + " is out of the range of a double");
  }
  fail(column, "unparsable number");
}

double CsvReader::positive_number(std::size_t column, int decimal_exponent) const {
  const double value = number(column, decimal_exponent);
  if (!(value > 0)) fail(column, quoted(field(column)) + " is not greater than zero");
  return value;
}

void CsvReader::fail(std::size_t column, std::string_view what) const {
  fail_at(line_, column, what);
}

void CsvReader::fail_at(std::size_t line, std::size_t column, std::string_view what) const {
  const std::string_view name =
      column < header_.columns.size() ? std::string_view(header_.columns[column]) : "no column";
  throw InvalidInput(location(line, column, name) + std::string(what));
}

void CsvReader::fail_line(std::string_view what) const {
  throw InvalidInput("line " + std::to_string(line_) + ": " + std::string(what));
}

std::optional<std::string_view> CsvReader::next_line() {
  for (;;) {
    const char* const first = buffer_.data() + begin_;
    const auto* newline = static_cast<const char*>(std::memchr(first, '\n', end_ - begin_));
    std::string_view line;
    if (newline != nullptr) {
      line = {first, static_cast<std::size_t>(newline - first)};
      begin_ += line.size() + 1;
    } else if (over_size_limit_) {
      fail_size_limit({first, end_ - begin_});
    } else if (!stream_ended_) {
      refill();
      continue;
    } else if (begin_ == end_) {
      return std::nullopt;
    } else {  // a last line without a line ending
      line = {first, end_ - begin_};
      begin_ = end_;
    }
    ++line_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    // Every line, comments and ignored columns too: metadata and fields end up in JSON answers
    // and in the database, which must hold UTF-8 only (a latin-1 operator name is not).
    if (!is_ascii(line)) require_utf8(line, "line " + std::to_string(line_));
    return line;
  }
}

void CsvReader::refill() {
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());  // a row longer than a chunk
  // One byte beyond the limit tells a file of exactly max_bytes from a longer one.
  const std::size_t allowed = options_.max_bytes + 1 - bytes_read_;
  const std::size_t wanted = std::min(buffer_.size() - end_, allowed);
  in_.read(buffer_.data() + end_, static_cast<std::streamsize>(wanted));
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (in_.bad()) throw Error("cannot read the input stream");
  bytes_read_ += got;
  end_ += got;
  if (bytes_read_ > options_.max_bytes) {
    over_size_limit_ = true;
    end_ -= bytes_read_ - options_.max_bytes;  // the rows within the limit are still read
  } else if (got == 0) {
    stream_ended_ = true;
  }
}

void CsvReader::split_fields(std::string_view line) {
  fields_.clear();
  const char* cursor = line.data();
  const char* const end = cursor + line.size();
  for (;;) {
    const auto* comma = static_cast<const char*>(std::memchr(cursor, ',', end - cursor));
    const char* const field_end = comma != nullptr ? comma : end;
    std::string_view field(cursor, static_cast<std::size_t>(field_end - cursor));
    // Most fields have no blanks: test the ends before calling trim.
    if (!field.empty() && (field.front() == ' ' || field.front() == '\t' || field.back() == ' ' ||
                           field.back() == '\t')) {
      field = trim(field);
    }
    fields_.push_back(field);
    if (comma == nullptr) break;
    cursor = comma + 1;
  }
}

void CsvReader::fail_size_limit(std::string_view partial_line) const {
  const auto column =
      static_cast<std::size_t>(std::count(partial_line.begin(), partial_line.end(), ','));
  const std::string_view name = header_.line != 0 && column < header_.columns.size()
                                    ? std::string_view(header_.columns[column])
                                    : std::string_view("no column");
  throw InvalidInput(location(line_ + 1, column, name) + "the input is larger than the limit of " +
                     std::to_string(options_.max_bytes) + " bytes");
}

std::optional<CsvFormat> detect_csv_format(std::span<const std::string> columns,
                                           std::string_view format_line) {
  const auto has = [&](std::string_view name) {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  };
  const bool timeseries = has("time_s") && has("displacement_mm") && has("force_n");
  const bool frf = (has("k_n_per_mm") && has("k2_n_per_mm")) ||
                   (has("modulus_n_per_mm") && has("loss_angle_deg"));
  if (timeseries && !frf) return CsvFormat::timeseries;
  if (frf && !timeseries) return CsvFormat::frf;
  if (format_line.starts_with("hem-timeseries")) return CsvFormat::timeseries;
  if (format_line.starts_with("hem-frf")) return CsvFormat::frf;
  return std::nullopt;
}

std::optional<CsvFormat> detect_csv_format(const CsvHeader& header) {
  return detect_csv_format(header.columns, header.format_line);
}

}  // namespace hem
