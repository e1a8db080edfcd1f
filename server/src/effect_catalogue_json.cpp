#include "hem_server/effect_catalogue_json.hpp"

#include <string>

namespace hem::server {

using nlohmann::json;

json effect_info_to_json(const EffectInfo& effect) {
  json parameters = json::array();
  for (const auto& p : effect.parameters) {
    json entry = {{"key", std::string(p.key)},
                  {"label", std::string(p.label)},
                  {"optional", p.optional},
                  {"unit_si", std::string(p.unit_si)},
                  {"unit_display", std::string(p.unit_display)},
                  {"display_scale", p.display_scale},
                  {"typical_si", {p.typical_low_si, p.typical_high_si}},
                  {"default_si", p.default_si}};
    // Only the Maxwell elements of rubber_viscoelasticity sit in a list.
    if (p.element >= 0) entry["element"] = p.element;
    parameters.push_back(std::move(entry));
  }
  return {{"id", std::string(effect.id)},
          {"label", std::string(effect.label)},
          {"kind", std::string(to_string(effect.kind))},
          {"summary", std::string(effect.summary)},
          {"text", std::string(effect.text)},
          {"equation", std::string(effect.equation)},
          {"range", std::string(effect.range)},
          {"shows", std::string(effect.shows)},
          {"parameters", std::move(parameters)}};
}

json effect_example_params(const EffectInfo& effect) {
  json object = json::object();
  for (const auto& p : effect.parameters) {
    if (p.optional) continue;
    if (p.element < 0) {
      object[std::string(p.key)] = p.default_si;
    } else {
      auto& elements = object["elements"];
      while (elements.size() <= static_cast<std::size_t>(p.element))
        elements.push_back(json::object());
      elements[static_cast<std::size_t>(p.element)][std::string(p.key)] = p.default_si;
    }
  }
  return object;
}

json effect_catalogue_to_json() {
  json effects = json::array();
  for (const auto& effect : effect_catalogue())
    effects.push_back(effect_info_to_json(effect));
  return {{"effects", std::move(effects)}};
}

}  // namespace hem::server
