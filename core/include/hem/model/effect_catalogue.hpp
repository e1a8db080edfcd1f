#pragma once
// The catalogue of effects as data: what each effect of effects.hpp is, in words a test engineer
// reads, and each of its parameters with its SI unit, the unit engineers type, and a typical
// range. Each entry is written with its term (core/src/effects/<id>.cpp, model_term.hpp). One
// source for `hem effects`, GET /api/effects, the dashboard's forms and help, and
// docs/effects.md (a test checks that page against it), so that none of them can drift.

#include <span>
#include <string_view>

namespace hem {

// What a term is: a physical effect in the mount that the paper's model leaves out, an artefact
// the rig adds to the measurement, or a nuisance of real data (part scatter, drift) that the
// baseline may carry and that is never named as a cause.
enum class EffectKind { physical_effect, rig_artefact, nuisance };

std::string_view to_string(EffectKind kind);

struct EffectParameterInfo {
  std::string_view key;           // its key in the effect's hem-params object
  std::string_view label;         // the symbol engineers write, e.g. "mr"
  std::string_view unit_si;       // unit of the hem-params value, e.g. "N/m"
  std::string_view unit_display;  // unit engineers type, e.g. "N/mm"
  double display_scale = 1;       // SI value of one display unit: SI = display * scale
  double typical_low_si = 0;      // a typical range for the paper's mounts, SI
  double typical_high_si = 0;
  double default_si = 0;  // where a form starts
  // Rubber viscoelasticity takes a list of Maxwell elements: the element's index in that list
  // (the parameter's key is then a key of the element), or -1 for a plain key.
  int element = -1;
  bool optional = false;  // may be left out (a second Maxwell element)
};

struct EffectInfo {
  std::string_view id;  // the hem-params `effects` key, and a diagnosis's `cause`
  std::string_view label;
  EffectKind kind = EffectKind::physical_effect;
  std::string_view summary;   // one line: where it shows
  std::string_view text;      // one paragraph: the physics added and what it does to K*
  std::string_view equation;  // the law added to the time-domain model, plain text
  std::string_view range;     // the realistic range in the words of the physics
  std::string_view shows;     // where it shows in measured data
  std::span<const EffectParameterInfo> parameters;
};

// Every effect, in the order of effect_ids().
std::span<const EffectInfo> effect_catalogue();

// The entry of one effect; throws NotFound naming the known ids.
const EffectInfo& effect_info(std::string_view id);

}  // namespace hem
