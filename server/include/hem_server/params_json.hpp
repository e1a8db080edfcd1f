#pragma once
// hem-params v1 (interfaces.md section 2): a flat JSON object, SI units, the unit in every key.
// Strict: unknown keys, wrong types and non-finite numbers are errors naming the key.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "hem/model/params.hpp"

namespace hem::server {

struct ParamsDocument {
  PartialMountParams params;  // effects included (PartialMountParams::effects)
};

// `source` names the document in messages (a file name, "request body").
ParamsDocument params_from_json(const nlohmann::json& json, std::string_view source);
ParamsDocument load_params_file(const std::filesystem::path& path);

nlohmann::json params_to_json(const MountParams& params);

}  // namespace hem::server
