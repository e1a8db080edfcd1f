#include "hem_server/rig_profile_json.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/json_text.hpp"
#include "hem_server/text_fields.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

constexpr TextFieldLimit kRigProfileDescriptionLimit{1000};
// A lab's header block has a dozen rows worth renaming, not thousands.
constexpr std::size_t kRigProfileMaxMetadataKeys = 100;
// Lines of a header block: far more than any rig software writes.
constexpr long long kRigProfileMaxLines = 100'000;

struct RigProfileDelimiterName {
  std::string_view name;
  FieldDelimiter delimiter;
};
constexpr std::array<RigProfileDelimiterName, 6> kRigProfileDelimiters{{
    {",", FieldDelimiter::comma},
    {";", FieldDelimiter::semicolon},
    {"\t", FieldDelimiter::tab},
    {"tab", FieldDelimiter::tab},
    {"|", FieldDelimiter::pipe},
    {"whitespace", FieldDelimiter::whitespace},
}};

std::string rig_profile_unit_names() {
  std::string names;
  for (const auto quantity : {RigQuantity::time, RigQuantity::length, RigQuantity::force,
                              RigQuantity::frequency, RigQuantity::stiffness, RigQuantity::loss}) {
    names += (names.empty() ? "" : ", ") + units_of(quantity);
  }
  return names;
}

std::size_t rig_profile_count(JsonObjectReader& reader, const std::string& key,
                              const std::string& where, long long high) {
  const auto value = reader.optional_integer(key);
  if (!value) return 0;
  if (*value < 0 || *value > high) {
    throw InvalidInput(where + ": " + key + " must be a whole number from 0 to " +
                       std::to_string(high));
  }
  return static_cast<std::size_t>(*value);
}

// {"column": NAME} or {"index": N}, and what else the caller reads from the same object.
std::optional<RigColumn> rig_profile_column(JsonObjectReader& reader, const std::string& where) {
  const auto name = reader.optional_string("column");
  const auto index = reader.optional_integer("index");
  if (name && index) throw InvalidInput(where + ": give column or index, not both");
  if (name) {
    if (name->empty()) throw InvalidInput(where + ".column: an empty name");
    check_text_field(*name, where, "column", kNameLimit);
    return RigColumn{*name, 0};
  }
  if (index) {
    if (*index < 1 || *index > 1000) {
      throw InvalidInput(where + ".index: a column's position, 1 to 1000");
    }
    return RigColumn{"", static_cast<std::size_t>(*index)};
  }
  return std::nullopt;
}

RigValueSource rig_profile_source(const json& value, const std::string& where) {
  JsonObjectReader reader(value, where);
  RigValueSource source;
  source.column = rig_profile_column(reader, where);
  const auto metadata = reader.optional_string("metadata");
  if (metadata) {
    if (source.column) throw InvalidInput(where + ": give column, index or metadata, not two");
    check_text_field(*metadata, where, "metadata", kNameLimit);
    source.metadata_key = *metadata;
  }
  if (!source.column && !metadata) {
    throw InvalidInput(where + ": missing column, index or metadata (where the value is read)");
  }
  const auto unit_text = reader.optional_string("unit");
  if (!unit_text) throw InvalidInput(where + ": missing unit");
  const auto unit = parse_rig_unit(*unit_text);
  if (!unit) {
    throw InvalidInput(where + ".unit: " + hem::quoted(*unit_text) + " is not a unit hem reads (" +
                       rig_profile_unit_names() + ")");
  }
  source.unit = *unit;
  reader.finish();
  return source;
}

json rig_profile_column_json(const RigColumn& column) {
  return column.name.empty() ? json{{"index", column.index}} : json{{"column", column.name}};
}

}  // namespace

RigProfile rig_profile_from_json(const json& document, std::string_view where_view) {
  const std::string where(where_view);
  JsonObjectReader reader(document, where);
  RigProfile profile;
  profile.name = reader.string("name");
  check_text_field(profile.name, where, "name", kNameLimit);
  profile.description = reader.optional_string("description").value_or("");
  check_text_field(profile.description, where, "description", kRigProfileDescriptionLimit);

  const std::string kind = reader.string("kind");
  if (kind == "timeseries") {
    profile.kind = CsvFormat::timeseries;
  } else if (kind == "frf") {
    profile.kind = CsvFormat::frf;
  } else {
    throw InvalidInput(where + ": kind must be timeseries or frf, got " + hem::quoted(kind));
  }
  if (const auto delimiter = reader.optional_string("delimiter")) {
    const auto known = std::find_if(kRigProfileDelimiters.begin(), kRigProfileDelimiters.end(),
                                    [&](const auto& d) { return d.name == *delimiter; });
    if (known == kRigProfileDelimiters.end()) {
      throw InvalidInput(where + ": delimiter must be \",\", \";\", \"\\t\" (or \"tab\"), \"|\" " +
                         "or \"whitespace\", got " + hem::quoted(*delimiter));
    }
    profile.delimiter = known->delimiter;
  }
  if (const auto decimal = reader.optional_string("decimal_separator")) {
    if (*decimal != "." && *decimal != ",") {
      throw InvalidInput(where + ": decimal_separator must be \".\" or \",\", got " +
                         hem::quoted(*decimal));
    }
    profile.decimal_separator = decimal->front();
  }
  profile.skip_lines = rig_profile_count(reader, "skip_lines", where, kRigProfileMaxLines);
  if (const auto* header = reader.raw("header_line"); header != nullptr && !header->is_null()) {
    profile.header_line = rig_profile_count(reader, "header_line", where, kRigProfileMaxLines);
  }
  profile.units_row = reader.optional_boolean("units_row").value_or(false);

  const json* mapping = reader.raw("mapping");
  if (mapping == nullptr) throw InvalidInput(where + ": missing mapping");
  if (!mapping->is_object()) throw InvalidInput(where + ": mapping must be a JSON object");
  for (const auto& [key, value] : mapping->items()) {
    std::optional<RigValueSource>* field = mapped_source(profile, key);
    if (field == nullptr) {
      throw InvalidInput(where + ": mapping: unknown quantity '" + excerpt(key, 60) +
                         "' (time, displacement, force, amplitude, frequency, modulus, loss, k, "
                         "k2)");
    }
    *field = rig_profile_source(value, where + ": mapping." + key);
  }
  if (const json* dwell = reader.raw("dwell_column"); dwell != nullptr && !dwell->is_null()) {
    JsonObjectReader dwell_reader(*dwell, where + ": dwell_column");
    profile.dwell_column = rig_profile_column(dwell_reader, where + ": dwell_column");
    if (!profile.dwell_column) {
      throw InvalidInput(where + ": dwell_column: missing column or index");
    }
    dwell_reader.finish();
  }
  if (const json* metadata = reader.raw("metadata"); metadata != nullptr) {
    if (!metadata->is_object()) {
      throw InvalidInput(where + ": metadata must be an object of file keys to hem keys");
    }
    if (metadata->size() > kRigProfileMaxMetadataKeys) {
      throw InvalidInput(where + ": metadata renames at most " +
                         std::to_string(kRigProfileMaxMetadataKeys) + " keys");
    }
    for (const auto& [file_key, hem_key] : metadata->items()) {
      if (!hem_key.is_string()) {
        throw InvalidInput(where + ": metadata." + excerpt(file_key, 60) +
                           " must be a string (hem's key), got " + json_excerpt(hem_key));
      }
      check_text_field(file_key, where, "metadata key", kNameLimit);
      check_text_field(hem_key.get_ref<const std::string&>(), where, "metadata." + file_key,
                       kNameLimit);
      profile.metadata_keys.emplace_back(file_key, hem_key.get<std::string>());
    }
  }
  reader.finish();
  validate_rig_profile(profile);
  return profile;
}

json rig_profile_to_json(const RigProfile& profile) {
  json mapping = json::object();
  for (const auto& q : mapped_quantities(profile)) {
    if (!*q.source) continue;
    const RigValueSource& source = **q.source;
    json entry = source.column ? rig_profile_column_json(*source.column)
                               : json{{"metadata", source.metadata_key}};
    entry["unit"] = std::string(to_string(source.unit));
    mapping[std::string(q.key)] = std::move(entry);
  }
  json metadata = json::object();
  for (const auto& [file_key, hem_key] : profile.metadata_keys)
    metadata[file_key] = hem_key;
  return {{"name", profile.name},
          {"description", profile.description},
          {"kind", profile.kind == CsvFormat::timeseries ? "timeseries" : "frf"},
          {"delimiter", std::string(to_string(profile.delimiter))},
          {"decimal_separator", std::string(1, profile.decimal_separator)},
          {"skip_lines", profile.skip_lines},
          {"header_line", profile.header_line},
          {"units_row", profile.units_row},
          {"mapping", std::move(mapping)},
          {"dwell_column",
           profile.dwell_column ? rig_profile_column_json(*profile.dwell_column) : json(nullptr)},
          {"metadata", std::move(metadata)}};
}

}  // namespace hem::server
