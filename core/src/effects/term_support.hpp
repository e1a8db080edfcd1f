#pragma once
// What the term files of core/src/effects share (internal to hem_core): the storage of a term as
// an optional member of Effects, the checks of its values, reading its values by key, and the
// fitted parameters of its diagnosis candidate.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/model/model_term.hpp"
#include "hem/model/params.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem::effects {

using units::kPi;

// The paper's sample 1 (kr 217.84 N/mm, Ku 40.1 GN/m^5, Ap 2889 mm^2): the catalogue's typical
// ranges are worked out for it where the physics gives them relative to the mount. The ranges
// are those of the diagnosis study (README); validate() takes any physical value.
inline constexpr double kSampleKr = 217.84e3;
inline constexpr double kSampleKu = 40.1e9;
inline constexpr double kSampleAp = 2.88947e-3;

// eta_u = w cu / Ku at 100 Hz -> cu.
constexpr double wall_damping_for(double Ku, double eta) {
  return eta * Ku / (2 * kPi * 100);
}
// V0 for a softening of the effective Ku at the piston's volume swing Ap Y1, from the describing
// function N(a) ~ 1 - (8 / 3 pi) a.
constexpr double air_volume_for(double Ap, double amplitude_m, double softening) {
  return Ap * amplitude_m / (softening * 3 * kPi / 8);
}
// A Maxwell element's tau for its corner frequency.
constexpr double tau_for(double corner_hz) {
  return 1 / (2 * kPi * corner_hz);
}
// One of three values by level 0, 1, 2 (low, middle, high end of a range).
constexpr double pick(int level, double low, double middle, double high) {
  return level <= 0 ? low : level == 1 ? middle : high;
}

// A term stored as the optional member `Member` of Effects.
template <auto Member>
class StoredTerm : public ModelTerm {
 public:
  bool present(const Effects& effects) const final { return (effects.*Member).has_value(); }
  void remove(Effects& effects) const final { (effects.*Member).reset(); }
  void copy(const Effects& from, Effects& into) const final {
    if (from.*Member) into.*Member = from.*Member;
  }

 protected:
  static const auto& stored(const Effects& effects) { return *(effects.*Member); }
  static auto& stored(Effects& effects) { return effects.*Member; }
};

inline void require(bool ok, std::string_view term, std::string_view field, double value,
                    std::string_view rule) {
  if (!std::isfinite(value)) {
    throw InvalidInput("effect " + std::string(term) + ": " + std::string(field) +
                       " must be a finite number");
  }
  if (!ok) {
    throw InvalidInput("effect " + std::string(term) + ": " + std::string(field) + " must be " +
                       std::string(rule) + ", got " + format_number(value));
  }
}
inline void positive(std::string_view term, std::string_view field, double value) {
  require(value > 0, term, field, value, "positive");
}
inline void non_negative(std::string_view term, std::string_view field, double value) {
  require(value >= 0, term, field, value, "non-negative");
}

// The value of `key` (of list element `element`) among `values`; the parameter's default where it
// is optional and not given; else throws InvalidInput naming the term and key.
inline double value_of(const ModelTerm& term, std::span<const TermValue> values,
                       std::string_view key, int element = -1) {
  for (const auto& v : values) {
    if (v.key == key && v.element == element) return v.value;
  }
  for (const auto& p : term.info().parameters) {
    if (p.key == key && p.element == element && p.optional) return p.default_si;
  }
  throw InvalidInput("effect " + std::string(term.id()) +
                     (element >= 0 ? " element " + std::to_string(element + 1) : "") +
                     ": missing " + std::string(key));
}

// A fraction as a percentage with one decimal: 0.0381 -> "3.8 %".
inline std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100 * fraction);
  return buffer;
}

inline FreeParameter log_parameter(std::string key, std::function<double&(MountParams&)> field,
                                   double lower, double upper) {
  return FreeParameter{std::move(key), std::move(field), true, 1, lower, upper};
}
inline FreeParameter linear_parameter(std::string key, std::function<double&(MountParams&)> field,
                                      double typical, double upper) {
  return FreeParameter{std::move(key), std::move(field), false, typical, 0.0, upper};
}

}  // namespace hem::effects
