#include "hem/io/rig_profile.hpp"

#include <string>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem {
namespace {

constexpr std::size_t kRigProfileMaxNameLength = 64;
// As CsvReaderOptions::max_columns: a position beyond it cannot be in a file hem reads.
constexpr std::size_t kRigProfileMaxColumnIndex = 1000;

bool rig_profile_name_character(char c, bool first) {
  const bool alphanumeric =
      (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  return alphanumeric || (!first && (c == '.' || c == '_' || c == '-'));
}

std::string rig_profile_describe_column(const RigColumn& column) {
  return column.name.empty() ? "column " + std::to_string(column.index)
                             : "column " + quoted(column.name);
}

bool rig_profile_same_column(const RigColumn& a, const RigColumn& b) {
  return a.name.empty() ? b.name.empty() && a.index == b.index : a.name == b.name;
}

}  // namespace

std::string_view to_string(FieldDelimiter delimiter) {
  switch (delimiter) {
    case FieldDelimiter::comma:
      return ",";
    case FieldDelimiter::semicolon:
      return ";";
    case FieldDelimiter::tab:
      return "\t";
    case FieldDelimiter::pipe:
      return "|";
    case FieldDelimiter::whitespace:
      return "whitespace";
  }
  return ",";
}

std::vector<RigMappedQuantity> mapped_quantities(const RigProfile& profile) {
  return {{"time", &profile.time, RigQuantity::time},
          {"displacement", &profile.displacement, RigQuantity::length},
          {"force", &profile.force, RigQuantity::force},
          {"amplitude", &profile.amplitude, RigQuantity::length},
          {"frequency", &profile.frequency, RigQuantity::frequency},
          {"modulus", &profile.modulus, RigQuantity::stiffness},
          {"loss", &profile.loss, RigQuantity::loss},
          {"k", &profile.k, RigQuantity::stiffness},
          {"k2", &profile.k2, RigQuantity::stiffness}};
}

std::optional<RigValueSource>* mapped_source(RigProfile& profile, std::string_view key) {
  if (key == "time") return &profile.time;
  if (key == "displacement") return &profile.displacement;
  if (key == "force") return &profile.force;
  if (key == "amplitude") return &profile.amplitude;
  if (key == "frequency") return &profile.frequency;
  if (key == "modulus") return &profile.modulus;
  if (key == "loss") return &profile.loss;
  if (key == "k") return &profile.k;
  if (key == "k2") return &profile.k2;
  return nullptr;
}

bool files_are_parts_of_a_run(const RigProfile& profile) {
  const auto from_metadata = [](const std::optional<RigValueSource>& source) {
    return source && !source->column;
  };
  return from_metadata(profile.amplitude) || from_metadata(profile.frequency);
}

void validate_rig_profile(const RigProfile& profile) {
  const std::string where =
      "profile " + (profile.name.empty() ? std::string("(no name)") : quoted(profile.name));
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw InvalidInput(where + ": " + key + ": " + what);
  };

  if (profile.name.empty()) fail("name", "missing");
  if (profile.name.size() > kRigProfileMaxNameLength) {
    fail("name", "at most " + std::to_string(kRigProfileMaxNameLength) + " characters");
  }
  for (std::size_t i = 0; i < profile.name.size(); ++i) {
    if (!rig_profile_name_character(profile.name[i], i == 0)) {
      fail("name",
           "letters, digits and . _ - only, beginning with a letter or digit (it names the "
           "profile in URLs and on the command line)");
    }
  }
  if (profile.name == "hem") fail("name", "'hem' names hem's own formats; choose another name");
  if (profile.decimal_separator != '.' && profile.decimal_separator != ',') {
    fail("decimal_separator", "'.' or ','");
  }
  if (profile.decimal_separator == ',' && profile.delimiter == FieldDelimiter::comma) {
    fail("decimal_separator",
         "a decimal comma needs another delimiter than the comma (';' or a tab, as such files "
         "are written)");
  }
  if (profile.header_line != 0 && profile.header_line <= profile.skip_lines) {
    fail("header_line", "line " + std::to_string(profile.header_line) +
                            " is among the skip_lines (" + std::to_string(profile.skip_lines) +
                            ")");
  }

  const bool timeseries = profile.kind == CsvFormat::timeseries;
  const auto quantities = mapped_quantities(profile);
  bool any_name = false;
  for (const auto& q : quantities) {
    const bool wanted = timeseries
                            ? (q.key == "time" || q.key == "displacement" || q.key == "force" ||
                               q.key == "amplitude" || q.key == "frequency")
                            : !(q.key == "time" || q.key == "displacement" || q.key == "force");
    const std::string key = "mapping." + std::string(q.key);
    if (!*q.source) continue;
    const RigValueSource& source = **q.source;
    if (!wanted) {
      fail(key, timeseries
                    ? "a timeseries profile maps time, displacement, force, amplitude and frequency"
                    : "an frf profile maps amplitude, frequency, and modulus with loss or k "
                      "with k2");
    }
    if (quantity_of(source.unit) != q.quantity) {
      fail(key + ".unit", "'" + std::string(to_string(source.unit)) + "' is a unit of " +
                              std::string(to_string(quantity_of(source.unit))) + "; " +
                              std::string(q.key) + " takes " + units_of(q.quantity));
    }
    if (source.column) {
      if (source.column->name.empty() &&
          (source.column->index < 1 || source.column->index > kRigProfileMaxColumnIndex)) {
        fail(key + ".index",
             "a column's position, 1 to " + std::to_string(kRigProfileMaxColumnIndex));
      }
      any_name = any_name || !source.column->name.empty();
    } else {
      if (q.key != "amplitude" && q.key != "frequency") {
        fail(key, std::string(q.key) + " is read from a column (only amplitude and frequency " +
                      "may come from metadata)");
      }
      if (source.metadata_key.empty()) fail(key + ".metadata", "an empty key");
    }
  }
  const auto require = [&](const std::optional<RigValueSource>& source, std::string_view key,
                           const std::string& why) {
    if (!source) fail("mapping", "missing " + std::string(key) + " (" + why + ")");
  };
  if (timeseries) {
    const std::string why =
        "a timeseries profile maps time, displacement, force, amplitude and "
        "frequency";
    require(profile.time, "time", why);
    require(profile.displacement, "displacement", why);
    require(profile.force, "force", why);
    require(profile.amplitude, "amplitude", why);
    require(profile.frequency, "frequency", why);
  } else {
    const std::string why =
        "an frf profile maps amplitude, frequency, and modulus with loss or k "
        "with k2";
    require(profile.amplitude, "amplitude", why);
    require(profile.frequency, "frequency", why);
    const bool polar = profile.modulus || profile.loss;
    const bool rectangular = profile.k || profile.k2;
    if (polar && rectangular) {
      fail("mapping", "give modulus and loss, or k and k2, not both");
    }
    if (!polar && !rectangular) require(profile.modulus, "modulus and loss, or k and k2", why);
    if (polar) {
      require(profile.modulus, "modulus", "loss needs the modulus |K| it is the angle of");
      require(profile.loss, "loss", "the modulus needs its loss angle or loss factor");
    } else {
      require(profile.k, "k", "k2 needs the in-phase stiffness k");
      require(profile.k2, "k2", "k needs the out-of-phase stiffness k2");
    }
  }
  if (profile.dwell_column) {
    if (!timeseries) fail("dwell_column", "only a timeseries profile splits its rows into dwells");
    if (profile.dwell_column->name.empty() &&
        (profile.dwell_column->index < 1 ||
         profile.dwell_column->index > kRigProfileMaxColumnIndex)) {
      fail("dwell_column.index",
           "a column's position, 1 to " + std::to_string(kRigProfileMaxColumnIndex));
    }
    any_name = any_name || !profile.dwell_column->name.empty();
  }

  // One column, one quantity: a column read twice is a mapping mistake.
  std::vector<std::pair<std::string, const RigColumn*>> columns;
  for (const auto& q : quantities) {
    if (*q.source && (*q.source)->column) {
      columns.emplace_back("mapping." + std::string(q.key), &*(*q.source)->column);
    }
  }
  if (profile.dwell_column) columns.emplace_back("dwell_column", &*profile.dwell_column);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (rig_profile_same_column(*columns[i].second, *columns[j].second)) {
        fail(columns[i].first, rig_profile_describe_column(*columns[i].second) +
                                   " is read already by " + columns[j].first);
      }
    }
  }

  // Without names and without a header line, the file has no header row: there is nothing to
  // find metadata or units in.
  const bool has_header_row = any_name || profile.header_line != 0;
  if (!has_header_row) {
    if (profile.units_row) fail("units_row", "a units row is under a header row: set header_line");
    for (const auto& q : quantities) {
      if (*q.source && !(*q.source)->column) {
        fail("mapping." + std::string(q.key) + ".metadata",
             "metadata rows are before a header row: set header_line");
      }
    }
  }
  for (const auto& [file_key, hem_key] : profile.metadata_keys) {
    if (file_key.empty() || hem_key.empty()) fail("metadata", "an empty key");
  }
}

}  // namespace hem
