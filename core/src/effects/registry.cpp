// The one list of model terms; everything that lists effects loops over it.
#include <array>
#include <string>

#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "terms.hpp"

namespace hem {

std::span<const ModelTerm* const> model_terms() {
  static const std::array terms{
      &effects::rubber_viscoelasticity_term(),
      &effects::drive_point_mass_term(),
      &effects::lower_chamber_compliance_term(),
      &effects::turbulent_track_flow_term(),
      &effects::chamber_wall_damping_term(),
      &effects::decoupler_term(),
      &effects::entrained_air_term(),
      &effects::force_sensor_lag_term(),
      &effects::channel_filter_term(),
      &effects::rubber_amplitude_softening_term(),
      &effects::test_drift_term(),
  };
  return terms;
}

const ModelTerm& model_term(std::string_view id) {
  std::string known;
  for (const auto* term : model_terms()) {
    if (term->id() == id) return *term;
    known += (known.empty() ? "" : ", ") + std::string(term->id());
  }
  throw NotFound("no effect '" + std::string(id) + "' (known: " + known + ")");
}

TermContributions contributions(const Effects& effects) {
  TermContributions c;
  for (const auto* term : model_terms()) {
    if (term->present(effects)) term->contribute(effects, c);
  }
  return c;
}

// The catalogue and the lists of effects.hpp, from the terms.

std::span<const EffectInfo> effect_catalogue() {
  static const std::vector<EffectInfo> catalogue = [] {
    std::vector<EffectInfo> infos;
    for (const auto* term : model_terms())
      infos.push_back(term->info());
    return infos;
  }();
  return catalogue;
}

const EffectInfo& effect_info(std::string_view id) {
  return model_term(id).info();
}

std::string_view to_string(EffectKind kind) {
  switch (kind) {
    case EffectKind::physical_effect:
      return "physical_effect";
    case EffectKind::rig_artefact:
      return "rig_artefact";
    case EffectKind::nuisance:
      return "nuisance";
  }
  return "physical_effect";
}

const std::vector<std::string_view>& effect_ids() {
  static const std::vector<std::string_view> ids = [] {
    std::vector<std::string_view> out;
    for (const auto* term : model_terms())
      out.push_back(term->id());
    return out;
  }();
  return ids;
}

std::vector<std::string_view> Effects::active_ids() const {
  std::vector<std::string_view> ids;
  for (const auto* term : model_terms()) {
    if (term->present(*this)) ids.push_back(term->id());
  }
  return ids;
}

bool Effects::has_nonlinear() const {
  return contributions(*this).nonlinear();
}

void validate(const Effects& effects) {
  for (const auto* term : model_terms()) {
    if (term->present(effects)) term->validate(effects);
  }
}

}  // namespace hem
