#pragma once
// The effect catalogue (hem/effect_catalogue.hpp) as JSON: what `hem effects --json` prints and
// GET /api/effects serves, and what the dashboard builds its effect forms and help pages from.

#include <nlohmann/json.hpp>

#include "hem/model/effect_catalogue.hpp"

namespace hem::server {

// {id, label, kind, summary, text, equation, range, shows, parameters: [{key, label, element?,
// optional, unit_si, unit_display, display_scale, typical_si: [low, high], default_si}],
// magnitude: {name, label, unit_si, unit_display, display_scale}}
nlohmann::json effect_info_to_json(const EffectInfo& effect);

// The effect's hem-params object at the catalogue's defaults (optional parameters left out),
// e.g. {"mr_kg": 0.05}: what `effects_from_json` takes under the effect's id.
nlohmann::json effect_example_params(const EffectInfo& effect);

// {"effects": [...] in catalogue order, "quantities": [{key, label, unit_si, unit_display,
// display_scale}]: the base parameters of hem-params and fn_hz, k_inf_n_per_m, li_equivalent_m}.
nlohmann::json effect_catalogue_to_json();

}  // namespace hem::server
