#include "hem_server/effect_catalogue_json.hpp"

#include <string>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/model_term.hpp"

namespace hem::server {

using nlohmann::json;

namespace {

json quantity_json(const DisplayQuantity& q) {
  return {{"label", std::string(q.label)},
          {"unit_si", std::string(q.unit_si)},
          {"unit_display", std::string(q.unit_display)},
          {"display_scale", q.display_scale}};
}

}  // namespace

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
  json out = {{"id", std::string(effect.id)},
              {"label", std::string(effect.label)},
              {"kind", std::string(to_string(effect.kind))},
              {"summary", std::string(effect.summary)},
              {"text", std::string(effect.text)},
              {"equation", std::string(effect.equation)},
              {"range", std::string(effect.range)},
              {"shows", std::string(effect.shows)},
              {"parameters", std::move(parameters)}};
  // The size a diagnosis reports of it (its `magnitude` and detection limit), and how it reads.
  if (const auto* candidate = model_term(effect.id).candidate()) {
    json magnitude = quantity_json(candidate->magnitude_quantity);
    magnitude["name"] = std::string(candidate->magnitude_name);
    out["magnitude"] = std::move(magnitude);
  }
  return out;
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
  // The paper's parameters and what the identification derives from them, in display units,
  // for the dashboard's tables of fitted values.
  json quantities = json::array();
  for (const auto& [key, q] : base_display_quantities()) {
    json entry = quantity_json(q);
    entry["key"] = std::string(key);
    quantities.push_back(std::move(entry));
  }
  return {{"effects", std::move(effects)}, {"quantities", std::move(quantities)}};
}

}  // namespace hem::server
