#pragma once
// Every effect of docs/effects.md as a candidate extension of the paper's model for the diagnosis:
// how it is added to fitted base parameters (start values, several where the fit has more than
// one basin), which of its parameters are fitted and how they are scaled, and its size as one
// number for reports and for tests that hide the effect.

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/identification/model_fit.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/params.hpp"

namespace hem {

// What a candidate's start values may depend on.
struct CandidateContext {
  double largest_amplitude_m = 0;  // of the data
  double highest_frequency_hz = 0;
};

// The context of `points` (a mount's measured dynamic stiffness): their largest amplitude and
// highest frequency.
CandidateContext candidate_context(std::span<const FrfPoint> points);

struct EffectCandidate {
  std::string_view id;
  std::string_view what;  // the physics in a few words, for a report
  int starts = 1;         // start variants tried on all data (the best is kept)
  // Its fits contain a contact (a harmonic balance with many harmonics): fitted first, so that
  // the cores stay busy to the end (only the order of work).
  bool dear = false;
  // Why it cannot be told apart without the main-rubber-only mount's data (empty: it can).
  std::string_view needs_rubber_part;
  // Adds the effect to `params` (the fitted base model) with the values of start `variant`.
  std::function<void(MountParams& params, const CandidateContext& context, int variant)> add;
  // The effect's fitted parameters (the effect must be present in `params`).
  std::function<std::vector<FreeParameter>(const MountParams& params)> parameters;
  // The effect's size as one number (the effect must be present), and what it is.
  std::function<double(const MountParams& params)> magnitude;
  std::string_view magnitude_name;
  // How that size reads: its label and units (unit_si is the unit of magnitude's value, "%"
  // where the name says so), for the report's texts and the JSON's "unit".
  DisplayQuantity magnitude_quantity;
  // What the fitted effect amounts to, in a phrase for a report ("kr fell 3.0 % over the test");
  // empty: the report says magnitude_name = magnitude.
  std::function<std::string(const MountParams& params)> describe;
};

// Every candidate cause (effects and rig artefacts), in catalogue order.
std::span<const EffectCandidate> effect_candidates();
// Every nuisance the baseline may carry (kind nuisance: fitted and kept where the data support
// it, reported apart, never named as the cause), in catalogue order.
std::span<const EffectCandidate> nuisance_candidates();
// Throws InvalidInput naming the valid ids.
const EffectCandidate& effect_candidate(std::string_view id);
// A cause's or a nuisance's candidate; throws like effect_candidate.
const EffectCandidate& candidate_or_nuisance(std::string_view id);

}  // namespace hem
