#include "hem/diagnosis/effect_candidates.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"

namespace hem {

CandidateContext candidate_context(std::span<const FrfPoint> points) {
  CandidateContext context;
  for (const auto& p : points) {
    context.largest_amplitude_m = std::max(context.largest_amplitude_m, p.amplitude_m);
    context.highest_frequency_hz = std::max(context.highest_frequency_hz, p.frequency_hz);
  }
  return context;
}

// Each candidate is written with its term (core/src/effects/<id>.cpp).
namespace {

std::vector<EffectCandidate> candidates_of(bool nuisances) {
  std::vector<EffectCandidate> out;
  for (const auto* term : model_terms()) {
    const auto* candidate = term->candidate();
    if (candidate && (term->kind() == EffectKind::nuisance) == nuisances) out.push_back(*candidate);
  }
  return out;
}

}  // namespace

std::span<const EffectCandidate> effect_candidates() {
  static const std::vector<EffectCandidate> candidates = candidates_of(false);
  return candidates;
}

std::span<const EffectCandidate> nuisance_candidates() {
  static const std::vector<EffectCandidate> candidates = candidates_of(true);
  return candidates;
}

const EffectCandidate& effect_candidate(std::string_view id) {
  std::string ids;
  for (const auto& c : effect_candidates()) {
    if (c.id == id) return c;
    ids += (ids.empty() ? "" : ", ") + std::string(c.id);
  }
  throw InvalidInput("unknown effect '" + std::string(id) + "'; the effects are " + ids);
}

const EffectCandidate& candidate_or_nuisance(std::string_view id) {
  for (const auto& c : nuisance_candidates())
    if (c.id == id) return c;
  return effect_candidate(id);
}

}  // namespace hem
