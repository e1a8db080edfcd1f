#pragma once
// The units a rig profile reads its columns in (docs/formats.md, "Rig profiles"). Each unit is
// of one quantity and comes to SI either by a power of ten, applied to the decimal text as hem's
// own formats read mm (exact: 0.0116 kN is 11.6 N, not 11.600000000000001), or, for a loss, as
// degrees, radians or the loss factor tan δ.

#include <optional>
#include <string>
#include <string_view>

namespace hem {

enum class RigQuantity { time, length, force, frequency, stiffness, loss };

enum class RigUnit {
  s,
  ms,
  m,
  mm,
  um,
  n,
  kn,
  hz,
  n_per_m,
  n_per_mm,
  kn_per_mm,
  deg,
  rad,
  tan_delta,
};

// The unit's name as profiles write it: "s", "ms", "m", "mm", "um", "N", "kN", "Hz", "N/m",
// "N/mm", "kN/mm", "deg", "rad", "tan_delta".
std::string_view to_string(RigUnit unit);
// "time", "length", "force", "frequency", "stiffness", "loss".
std::string_view to_string(RigQuantity quantity);

// The unit a name stands for: the names above and the spellings rig software writes ("sec",
// "µm" with either mu, "°", "tan δ", "loss factor"), ASCII letters in any case; surrounding
// blanks and one pair of brackets, "(mm)" or "[mm]", are taken off. nullopt for anything else.
std::optional<RigUnit> parse_rig_unit(std::string_view text);

RigQuantity quantity_of(RigUnit unit);

// SI value = value in `unit` × 10^exponent, for the units that are a power of ten from SI (all
// but deg and tan_delta, which are not linear in radians' terms, and rad, whose exponent is 0).
int decimal_exponent(RigUnit unit);

// The units of a quantity, for messages: "N, kN".
std::string units_of(RigQuantity quantity);

}  // namespace hem
