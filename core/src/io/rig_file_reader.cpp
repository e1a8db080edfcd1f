#include "rig_file_reader.hpp"

#include <algorithm>
#include <string>

#include "decimal_text.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem::rig_reading {
namespace {

bool rig_is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view rig_trim(std::string_view text) {
  while (!text.empty() && rig_is_blank(text.front()))
    text.remove_prefix(1);
  while (!text.empty() && rig_is_blank(text.back()))
    text.remove_suffix(1);
  return text;
}

bool rig_is_blank_line(std::string_view line) {
  return rig_trim(line).empty();
}

// A metadata key as it is compared: blanks and one trailing ':' off ("Specimen Name:").
std::string_view rig_metadata_key(std::string_view key) {
  key = rig_trim(key);
  if (!key.empty() && key.back() == ':') key = rig_trim(key.substr(0, key.size() - 1));
  return key;
}

// The unit a name gives in its last brackets, "Force (kN)" or "Loss angle [deg]", if any.
std::optional<RigUnit> rig_unit_in_name(std::string_view name) {
  name = rig_trim(name);
  if (name.empty() || (name.back() != ')' && name.back() != ']')) return std::nullopt;
  const char open = name.back() == ')' ? '(' : '[';
  const auto at = name.rfind(open);
  if (at == std::string_view::npos) return std::nullopt;
  return parse_rig_unit(name.substr(at));
}

std::string rig_location(std::size_t line, std::size_t column, std::string_view label) {
  std::string text =
      "line " + std::to_string(line) + ", column " + std::to_string(column + 1) + " (";
  text += excerpt(label, 40);
  text += "): ";
  return text;
}

std::string rig_profile_label(const RigProfile& profile) {
  return "profile " + quoted(profile.name);
}

}  // namespace

RigFileReader::RigFileReader(std::istream& in, const RigProfile& profile,
                             const RigReadOptions& options, bool* header_found)
    : in_(in), profile_(profile), options_(options) {
  read_.header.format_line = "rig profile " + profile.name;
  read_header();
  if (header_found != nullptr) *header_found = true;
  resolve_columns();
  if (profile_.units_row) check_units_row();
  resolve_metadata_values();
  for (const auto& row : metadata_rows_) {
    std::string key = row.key;
    for (const auto& [file_key, hem_key] : profile_.metadata_keys) {
      if (rig_metadata_key(file_key) == key) key = hem_key;
    }
    read_.header.metadata.emplace_back(std::move(key), row.value);
  }
}

std::optional<std::string_view> RigFileReader::next_line() {
  if (!std::getline(in_, buffer_)) {
    if (in_.bad()) throw Error("cannot read the input stream");
    return std::nullopt;
  }
  bytes_read_ += buffer_.size() + (in_.eof() ? 0 : 1);
  if (bytes_read_ > options_.csv.max_bytes) fail_size_limit();
  ++line_;
  std::string_view line(buffer_);
  if (line_ == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 BOM
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  // Metadata and names end up in JSON answers and the database, which hold UTF-8 only.
  require_utf8(line, "line " + std::to_string(line_));
  return line;
}

void RigFileReader::split(std::string_view line) {
  field_count_ = 0;
  const auto next_field = [this]() -> std::string& {
    if (field_count_ == fields_.size()) fields_.emplace_back();
    std::string& field = fields_[field_count_++];
    field.clear();
    return field;
  };
  const bool whitespace = profile_.delimiter == FieldDelimiter::whitespace;
  const char delimiter = whitespace ? ' ' : to_string(profile_.delimiter).front();
  const auto is_delimiter = [&](char c) { return whitespace ? rig_is_blank(c) : c == delimiter; };
  std::size_t i = 0;
  const std::size_t n = line.size();
  if (whitespace) {
    while (i < n && rig_is_blank(line[i]))
      ++i;
    if (i == n) return;
  }
  for (;;) {
    // A hostile line of a million delimiters costs a bounded number of fields.
    if (field_count_ == options_.csv.max_columns + 1) {
      fail_line("more than " + std::to_string(options_.csv.max_columns) + " fields");
    }
    std::string& field = next_field();
    std::size_t start = i;
    while (start < n && rig_is_blank(line[start]) && !is_delimiter(line[start]))
      ++start;
    if (start < n && line[start] == '"') {
      // A quoted field (RFC 4180): "" is a quote; it ends on its own line.
      i = start + 1;
      for (;;) {
        const auto quote = line.find('"', i);
        if (quote == std::string_view::npos) {
          fail_line("a quoted field is not closed on its line (column " +
                    std::to_string(field_count_) + ")");
        }
        field.append(line.substr(i, quote - i));
        i = quote + 1;
        if (i < n && line[i] == '"') {
          field.push_back('"');
          ++i;
          continue;
        }
        break;
      }
      while (i < n && rig_is_blank(line[i]) && !is_delimiter(line[i]))
        ++i;
      if (i < n && !is_delimiter(line[i])) {
        fail_line("text after the closing quote of column " + std::to_string(field_count_));
      }
      const std::string_view trimmed = rig_trim(field);
      if (trimmed.size() != field.size()) field = std::string(trimmed);
    } else {
      i = start;
      while (i < n && !is_delimiter(line[i]))
        ++i;
      field.assign(rig_trim(line.substr(start, i - start)));
    }
    if (i >= n) return;
    if (whitespace) {
      while (i < n && rig_is_blank(line[i]))
        ++i;
      if (i == n) return;  // blanks at the end of the line
    } else {
      ++i;  // past the delimiter; a delimiter at the end leaves an empty last field
    }
  }
}

void RigFileReader::read_header() {
  std::vector<std::string_view> names;
  for (const auto& q : mapped_quantities(profile_)) {
    if (*q.source && (*q.source)->column && !(*q.source)->column->name.empty())
      names.push_back((*q.source)->column->name);
  }
  if (profile_.dwell_column && !profile_.dwell_column->name.empty())
    names.push_back(profile_.dwell_column->name);
  const bool search = profile_.header_line == 0 && !names.empty();
  has_header_ = profile_.header_line != 0 || !names.empty();

  const auto take_metadata = [this] {
    if (field_count_ < 2 || fields_[0].empty()) return;
    std::string value = fields_[1];
    for (std::size_t i = 2; i < field_count_; ++i) {
      if (fields_[i].empty()) continue;
      if (!value.empty()) value += ' ';
      value += fields_[i];
    }
    metadata_rows_.push_back({std::string(rig_metadata_key(fields_[0])), std::move(value), line_});
  };

  while (const auto line = next_line()) {
    if (line_ <= profile_.skip_lines) continue;
    if (!has_header_) {  // no header row: this is the first data row
      if (rig_is_blank_line(*line)) continue;
      split(*line);
      pending_row_ = true;
      expected_fields_ = field_count_;
      return;
    }
    if (profile_.header_line != 0 && line_ < profile_.header_line) {
      if (!rig_is_blank_line(*line)) {
        split(*line);
        take_metadata();
      }
      continue;
    }
    if (search && line_ - profile_.skip_lines > options_.header_search_lines) {
      fail_header_not_found(line_ - 1);
    }
    if (rig_is_blank_line(*line)) {
      if (search) continue;
      fail_line("the header row the profile names (line " + std::to_string(profile_.header_line) +
                ") is blank");
    }
    split(*line);
    if (search) {
      std::size_t matches = 0;
      for (const auto name : names) {
        const auto end = fields_.begin() + static_cast<std::ptrdiff_t>(field_count_);
        if (std::find(fields_.begin(), end, name) != end) ++matches;
      }
      if (matches < names.size()) {
        if (matches > closest_matches_) {
          closest_matches_ = matches;
          closest_line_ = line_;
          closest_fields_.assign(fields_.begin(),
                                 fields_.begin() + static_cast<std::ptrdiff_t>(field_count_));
        }
        take_metadata();
        continue;
      }
    }
    read_.header.line = line_;
    read_.header.columns.assign(fields_.begin(),
                                fields_.begin() + static_cast<std::ptrdiff_t>(field_count_));
    expected_fields_ = field_count_;
    return;
  }
  if (!has_header_) {
    throw InvalidInput("line " + std::to_string(line_ + 1) + ": the file has no data rows");
  }
  if (search) fail_header_not_found(line_);
  throw InvalidInput(
      "line " + std::to_string(line_ + 1) + ": the file ends before the header row (line " +
      std::to_string(profile_.header_line) + ") that " + rig_profile_label(profile_) + " names");
}

void RigFileReader::fail_header_not_found(std::size_t last_line) const {
  std::string names;
  for (const auto& q : mapped_quantities(profile_)) {
    if (*q.source && (*q.source)->column && !(*q.source)->column->name.empty())
      names += (names.empty() ? "" : ", ") + quoted((*q.source)->column->name);
  }
  if (profile_.dwell_column && !profile_.dwell_column->name.empty())
    names += (names.empty() ? "" : ", ") + quoted(profile_.dwell_column->name);
  std::string message = "no header row with the columns of " + rig_profile_label(profile_) + " (" +
                        names + ") in lines " + std::to_string(profile_.skip_lines + 1) + "-" +
                        std::to_string(last_line);
  if (closest_line_ != 0) {
    std::string missing, present;
    for (const auto& q : mapped_quantities(profile_)) {
      if (!*q.source || !(*q.source)->column || (*q.source)->column->name.empty()) continue;
      const std::string& name = (*q.source)->column->name;
      if (std::find(closest_fields_.begin(), closest_fields_.end(), name) == closest_fields_.end())
        missing +=
            (missing.empty() ? "" : ", ") + quoted(name) + " (mapping." + std::string(q.key) + ")";
    }
    if (profile_.dwell_column && !profile_.dwell_column->name.empty() &&
        std::find(closest_fields_.begin(), closest_fields_.end(), profile_.dwell_column->name) ==
            closest_fields_.end()) {
      missing +=
          (missing.empty() ? "" : ", ") + quoted(profile_.dwell_column->name) + " (dwell_column)";
    }
    for (const auto& field : closest_fields_)
      present += (present.empty() ? "" : ", ") + field;
    message = "line " + std::to_string(closest_line_) +
              " (the closest to a header row): missing column " + missing +
              "; the row has: " + excerpt(present, 300) + " (" + message + ")";
  }
  throw InvalidInput(message);
}

void RigFileReader::resolve_columns() {
  const auto& columns = read_.header.columns;
  const auto resolve = [&](const RigColumn& column, const std::string& key) -> std::size_t {
    if (column.name.empty()) {
      const std::size_t index = column.index - 1;
      if (has_header_ && index >= columns.size()) {
        throw InvalidInput("line " + std::to_string(read_.header.line) + " (header row): " + key +
                           " reads column " + std::to_string(column.index) + " of " +
                           rig_profile_label(profile_) + "; the header has " +
                           std::to_string(columns.size()) + " columns");
      }
      return index;
    }
    const auto first = std::find(columns.begin(), columns.end(), column.name);
    if (first == columns.end()) {
      std::string present;
      for (const auto& name : columns)
        present += (present.empty() ? "" : ", ") + name;
      throw InvalidInput("line " + std::to_string(read_.header.line) +
                         " (header row): missing column " + quoted(column.name) + " (" + key +
                         " of " + rig_profile_label(profile_) +
                         "; the header has: " + excerpt(present, 300) + ")");
    }
    const auto index = static_cast<std::size_t>(first - columns.begin());
    const auto again = std::find(first + 1, columns.end(), column.name);
    if (again != columns.end()) {
      fail_at(read_.header.line, static_cast<std::size_t>(again - columns.begin()),
              "the header names " + quoted(column.name) + " twice (also column " +
                  std::to_string(index + 1) + "): " + key + " cannot tell which to read");
    }
    return index;
  };

  labels_ = columns;
  const auto label = [&](std::size_t index, std::string_view key) {
    if (labels_.size() <= index) labels_.resize(index + 1);
    if (labels_[index].empty()) labels_[index] = key;
  };
  for (const auto& q : mapped_quantities(profile_)) {
    if (!*q.source) continue;
    const RigValueSource& source = **q.source;
    ResolvedValue resolved;
    resolved.unit = source.unit;
    if (source.column) {
      const std::string key = "mapping." + std::string(q.key);
      const std::size_t index = resolve(*source.column, key);
      resolved.column = index;
      label(index, q.key);
      RigColumnFound found{std::string(q.key),
                           has_header_ && index < columns.size() && !columns[index].empty()
                               ? columns[index]
                               : "column " + std::to_string(index + 1),
                           index + 1, 0, source.unit};
      read_.columns.push_back(std::move(found));
      // A name that says its unit ("Load (N)") must say the profile's.
      if (has_header_ && index < columns.size()) {
        if (const auto named = rig_unit_in_name(columns[index]);
            named && quantity_of(*named) == quantity_of(source.unit) && *named != source.unit) {
          fail_at(read_.header.line, index,
                  "the column's name gives its unit as " + std::string(to_string(*named)) + "; " +
                      rig_profile_label(profile_) + " reads " + std::string(q.key) + " in " +
                      std::string(to_string(source.unit)));
        }
      }
    }
    values_.emplace_back(std::string(q.key), resolved);
  }
  if (profile_.dwell_column) {
    dwell_column_ = resolve(*profile_.dwell_column, "dwell_column");
    label(*dwell_column_, "dwell");
  }
}

void RigFileReader::check_units_row() {
  std::optional<std::string_view> line;
  while ((line = next_line()) && rig_is_blank_line(*line)) {
  }
  if (!line) {
    throw InvalidInput("line " + std::to_string(line_ + 1) +
                       ": the file ends before the units row under its header row (" +
                       rig_profile_label(profile_) + " has units_row)");
  }
  split(*line);
  for (const auto& [key, value] : values_) {
    if (!value.column) continue;
    const std::size_t column = *value.column;
    const std::string_view text = column < field_count_ ? std::string_view(fields_[column]) : "";
    const auto unit = parse_rig_unit(text);
    const std::string expected(to_string(value.unit));
    if (text.empty()) {
      fail(column, "no unit in the units row; " + rig_profile_label(profile_) + " reads " + key +
                       " in " + expected);
    }
    if (!unit || *unit != value.unit) {
      fail(column, "the units row gives " + quoted(text) + "; " + rig_profile_label(profile_) +
                       " reads " + key + " in " + expected +
                       (unit && quantity_of(*unit) == quantity_of(value.unit)
                            ? " (the file is in " + std::string(to_string(*unit)) +
                                  ": choose or make a profile that reads " + key + " in it)"
                            : ""));
    }
  }
}

void RigFileReader::resolve_metadata_values() {
  for (auto& [key, value] : values_) {
    const RigValueSource* source = nullptr;
    for (const auto& q : mapped_quantities(profile_)) {
      if (q.key == key) source = &**q.source;
    }
    if (source == nullptr || source->column) continue;
    const std::string_view wanted = rig_metadata_key(source->metadata_key);
    const auto row = std::find_if(metadata_rows_.begin(), metadata_rows_.end(),
                                  [&](const MetadataRow& r) { return r.key == wanted; });
    if (row == metadata_rows_.end()) {
      std::string present;
      for (const auto& r : metadata_rows_)
        present += (present.empty() ? "" : ", ") + r.key;
      throw InvalidInput("line " + std::to_string(has_header_ ? read_.header.line : line_) +
                         " (header row): no metadata row " + quoted(wanted) +
                         " before the header (" + rig_profile_label(profile_) + " reads the " +
                         key + " there; the file has " +
                         (present.empty() ? std::string("none") : excerpt(present, 300)) + ")");
    }
    // The value: a number, perhaps followed by its unit ("0.1 mm", "20Hz").
    const std::string_view text = rig_trim(row->value);
    std::size_t end = 0;
    while (end < text.size() &&
           std::string_view("0123456789+-.,eE").find(text[end]) != std::string_view::npos)
      ++end;
    // An exponent's letter with no digits after it belongs to the unit ("5 e" is no number).
    while (end > 0 && (text[end - 1] == 'e' || text[end - 1] == 'E'))
      --end;
    const std::string_view number_text = rig_trim(text.substr(0, end));
    const std::string_view unit_text = rig_trim(text.substr(end));
    const std::string label = row->key;
    const auto fail_value = [&](const std::string& what) {
      throw InvalidInput(rig_location(row->line, 1, label) + what);
    };
    if (!unit_text.empty()) {
      const auto unit = parse_rig_unit(unit_text);
      if (!unit || *unit != source->unit) {
        fail_value(quoted(text) + " is in " + quoted(unit_text) + "; " +
                   rig_profile_label(profile_) + " reads the " + key + " in " +
                   std::string(to_string(source->unit)));
      }
    }
    if (const auto named = rig_unit_in_name(row->key);
        named && quantity_of(*named) == quantity_of(source->unit) && *named != source->unit) {
      throw InvalidInput(rig_location(row->line, 0, label) + "the key gives its unit as " +
                         std::string(to_string(*named)) + "; " + rig_profile_label(profile_) +
                         " reads the " + key + " in " + std::string(to_string(source->unit)));
    }
    std::string number(number_text);
    if (profile_.decimal_separator == ',') {
      if (number.find('.') != std::string::npos) {
        fail_value(quoted(text) + " has a point; the numbers of " + rig_profile_label(profile_) +
                   " have a decimal comma");
      }
      std::replace(number.begin(), number.end(), ',', '.');
    } else if (number.find(',') != std::string::npos) {
      fail_value(quoted(text) + " has a comma; the numbers of " + rig_profile_label(profile_) +
                 " have a decimal point");
    }
    double parsed = 0;
    const int exponent = source->unit == RigUnit::deg || source->unit == RigUnit::tan_delta
                             ? 0
                             : decimal_exponent(source->unit);
    if (number.empty() ||
        decimal_text::parse_decimal(number, exponent, parsed) != decimal_text::DecimalParse::ok) {
      fail_value(quoted(text) + " is not a finite number");
    }
    if (!(parsed > 0)) fail_value(quoted(text) + " is not greater than zero");
    value.metadata_value = parsed;
    read_.columns.push_back({key, row->key, 0, row->line, source->unit});
  }
}

const ResolvedValue& RigFileReader::value_of(std::string_view key) const {
  for (const auto& [name, value] : values_) {
    if (name == key) return value;
  }
  throw std::logic_error("the profile maps no " + std::string(key));
}

bool RigFileReader::next_row() {
  if (pending_row_) {
    pending_row_ = false;
  } else {
    std::optional<std::string_view> line;
    while ((line = next_line()) && rig_is_blank_line(*line)) {
    }
    if (!line) return false;
    split(*line);
  }
  if (field_count_ < expected_fields_) {
    fail(field_count_, "missing value: the row has " + std::to_string(field_count_) +
                           " fields, the " + (has_header_ ? "header " : "first row ") +
                           std::to_string(expected_fields_));
  }
  if (field_count_ > expected_fields_) {
    fail(expected_fields_, "extra field " + quoted(fields_[expected_fields_]) + ": the row has " +
                               std::to_string(field_count_) + " fields, the " +
                               (has_header_ ? "header " : "first row ") +
                               std::to_string(expected_fields_));
  }
  ++read_.row_count;
  return true;
}

double RigFileReader::number(std::size_t column, int exponent) const {
  if (column >= field_count_) fail(column, "no such field in this row");
  const std::string_view text = fields_[column];
  if (text.empty()) fail(column, "empty field, expected a number");
  std::string_view digits = text;
  char buffer[64];
  std::string long_buffer;
  if (profile_.decimal_separator == ',') {
    if (text.find('.') != std::string_view::npos) {
      fail(column, quoted(text) + " has a point; the numbers of " + rig_profile_label(profile_) +
                       " have a decimal comma (and no thousands separators)");
    }
    if (text.find(',') != std::string_view::npos) {
      char* out = buffer;
      if (text.size() > sizeof buffer) {
        long_buffer.resize(text.size());
        out = long_buffer.data();
      }
      std::replace_copy(text.begin(), text.end(), out, ',', '.');
      digits = std::string_view(out, text.size());
    }
  } else if (text.find(',') != std::string_view::npos) {
    fail(column, quoted(text) + " has a comma; the numbers of " + rig_profile_label(profile_) +
                     " have a decimal point");
  }
  double value = 0;
  switch (decimal_text::parse_decimal(digits, exponent, value)) {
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

double RigFileReader::value(const ResolvedValue& value) const {
  if (!value.column) return value.metadata_value;
  const bool linear = value.unit != RigUnit::deg && value.unit != RigUnit::tan_delta;
  return number(*value.column, linear ? decimal_exponent(value.unit) : 0);
}

double RigFileReader::positive_value(const ResolvedValue& value) const {
  const double v = this->value(value);
  if (!(v > 0)) fail(*value.column, quoted(field(*value.column)) + " is not greater than zero");
  return v;
}

std::string RigFileReader::column_label(std::size_t column) const {
  if (column < labels_.size() && !labels_[column].empty()) return labels_[column];
  return "no column";
}

void RigFileReader::fail(std::size_t column, std::string_view what) const {
  fail_at(line_, column, what);
}

void RigFileReader::fail_at(std::size_t line, std::size_t column, std::string_view what) const {
  throw InvalidInput(rig_location(line, column, column_label(column)) + std::string(what));
}

void RigFileReader::fail_line(std::string_view what) const {
  throw InvalidInput("line " + std::to_string(line_) + ": " + std::string(what));
}

void RigFileReader::fail_size_limit() const {
  throw InvalidInput("line " + std::to_string(line_ + 1) +
                     ": the input is larger than the limit of " +
                     std::to_string(options_.csv.max_bytes) + " bytes");
}

}  // namespace hem::rig_reading
