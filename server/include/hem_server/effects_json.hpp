#pragma once
// The `effects` object of hem-params v1: model extensions by the ids of docs/effects.md, each with
// its own parameters. Strict: unknown ids, unknown fields and wrong types are errors.

#include <nlohmann/json.hpp>
#include <string_view>

#include "hem/model/effects.hpp"

namespace hem::server {

// `where` names the document in messages.
Effects effects_from_json(const nlohmann::json& json, std::string_view where);
nlohmann::json effects_to_json(const Effects& effects);

}  // namespace hem::server
