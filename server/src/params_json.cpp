#include "hem_server/params_json.hpp"

#include <cmath>
#include <fstream>

#include "hem/error.hpp"
#include "hem_server/effects_json.hpp"

namespace hem::server {
namespace {

constexpr std::string_view kFormat = "hem-params v1";

std::string single_quoted(std::string_view text) {
  return "'" + std::string(text) + "'";
}

}  // namespace

ParamsDocument params_from_json(const nlohmann::json& json, std::string_view source) {
  const std::string where(source);
  if (!json.is_object()) throw InvalidInput(where + ": hem-params must be a JSON object");
  ParamsDocument document;
  for (const auto& [key, value] : json.items()) {
    if (key == "format") {
      if (!value.is_string() || value.get<std::string>() != kFormat) {
        throw InvalidInput(where + ": format must be \"" + std::string(kFormat) + "\", got " +
                           value.dump());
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
      throw InvalidInput(where + ": " + key + " must be a number, got " + value.dump());
    }
    const double number = value.get<double>();
    if (!std::isfinite(number)) {
      throw InvalidInput(where + ": " + key + " must be a finite number");
    }
    *field = number;
  }
  return document;
}

ParamsDocument load_params_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("cannot open params file " + path.string());
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInput(path.string() + ": invalid JSON: " + e.what());
  }
  return params_from_json(json, path.string());
}

nlohmann::json params_to_json(const MountParams& params) {
  nlohmann::json json = {{"format", kFormat}};
  const PartialMountParams partial = to_partial(params);
  for (const auto key : params_keys()) {
    json[std::string(key)] = *field_by_key(partial, key);
  }
  if (!params.effects.empty()) json["effects"] = effects_to_json(params.effects);
  return json;
}

}  // namespace hem::server
