#include "hem/diagnosis/effect_candidates.hpp"

#include <string>
#include <vector>

#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"

namespace hem {

// Each candidate is written with its term (core/src/effects/<id>.cpp).
std::span<const EffectCandidate> effect_candidates() {
  static const std::vector<EffectCandidate> candidates = [] {
    std::vector<EffectCandidate> out;
    for (const auto* term : model_terms()) {
      if (const auto* candidate = term->candidate()) out.push_back(*candidate);
    }
    return out;
  }();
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

}  // namespace hem
