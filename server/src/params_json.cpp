#include "hem_server/params_json.hpp"

#include <fstream>
#include <sstream>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem_server/effects_json.hpp"
#include "hem_server/json_text.hpp"

namespace hem::server {
namespace {

constexpr std::string_view kFormat = "hem-params v1";

// A key from the document, bounded and valid UTF-8 for the message.
std::string single_quoted(std::string_view text) {
  return "'" + excerpt(text, 60) + "'";
}

}  // namespace

ParamsDocument params_from_json(const nlohmann::json& document_json, std::string_view source) {
  const std::string where(source);
  if (!document_json.is_object()) throw InvalidInput(where + ": hem-params must be a JSON object");
  ParamsDocument document;
  for (const auto& [key, value] : document_json.items()) {
    if (key == "format") {
      if (!value.is_string() || value.get<std::string>() != kFormat) {
        throw InvalidInput(where + ": format must be \"" + std::string(kFormat) + "\", got " +
                           json_excerpt(value));
      }
      continue;
    }
    if (key == "effects") {
      document.params.effects = effects_from_json(value, where);
      continue;
    }
    std::optional<double>* field = nullptr;
    try {
      field = &field_by_key(document.params, key);
    } catch (const InvalidInput&) {
      throw InvalidInput(where + ": unknown key " + single_quoted(key) +
                         " (hem-params v1 keys end in their unit, e.g. Ku_n_per_m5)");
    }
    if (!value.is_number()) {
      throw InvalidInput(where + ": " + key + " must be a number, got " + json_excerpt(value));
    }
    // Each value is checked here, not only when the set is completed: a partial set (a stored
    // sample's geometry, the known fields of hem identify) is kept or used as it is. A literal
    // beyond the double range (1e400) arrives as inf and is refused here by its key too.
    const double number = value.get<double>();
    try {
      validate_field(key, number);
    } catch (const InvalidInput& e) {
      throw InvalidInput(where + ": " + e.what());
    }
    *field = number;
  }
  return document;
}

ParamsDocument load_params_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("cannot open params file " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  // Depth-limited: a deeply nested file would otherwise overflow the stack in the parser.
  return params_from_json(parse_json(text.str(), path.string()), path.string());
}

nlohmann::json params_to_json(const MountParams& params) {
  nlohmann::json document_json = {{"format", kFormat}};
  const PartialMountParams partial = to_partial(params);
  for (const auto key : params_keys()) {
    document_json[std::string(key)] = *field_by_key(partial, key);
  }
  if (!params.effects.empty()) document_json["effects"] = effects_to_json(params.effects);
  return document_json;
}

}  // namespace hem::server
