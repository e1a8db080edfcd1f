#pragma once
// A quantity as a person reads it: its symbol, its value in the unit engineers use (the
// catalogue's unit_display for an effect's parameter; here for the paper's base parameters),
// with sensible significant digits and no exponent for ordinary sizes, "± σ" with σ rounded to
// two significant digits and the value to the same place, and a range always low to high. SI
// stays inside and in JSON and hem-params (docs/development.md); every text hem writes for
// people (the diagnosis's findings, notes, summary, detection limits and plan advice, the
// identification's messages, `hem identify`) goes through these, so that the CLI, the REST
// API and the dashboard read the same.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hem/model/effect_catalogue.hpp"

namespace hem {

struct DisplayQuantity {
  std::string_view label;         // the symbol engineers write: "kr", "V0"
  std::string_view unit_si;       // unit of the value hem holds: "N/m"; "1" for a pure number
  std::string_view unit_display;  // unit shown: "N/mm"; "1": a pure number, shown without one
  double display_scale = 1;       // the held value of one display unit: held = shown * scale
};

// An effect's parameter of the catalogue as it is shown.
constexpr DisplayQuantity display_quantity(const EffectParameterInfo& parameter) {
  return {parameter.label, parameter.unit_si, parameter.unit_display, parameter.display_scale};
}

struct KeyedDisplayQuantity {
  std::string_view key;
  DisplayQuantity quantity;
};

// Every base parameter of hem-params (params_keys(), in that order), then the quantities the
// identification derives from them: fn_hz, k_inf_n_per_m, li_equivalent_m (docs/formats.md).
std::span<const KeyedDisplayQuantity> base_display_quantities();

// The quantity of a key: a base key ("kr_n_per_m"), a derived one ("fn_hz"), or an effect's
// parameter as the fits name it, "<effect id>.<key>" ("entrained_air.V0_m3"; a Maxwell
// element's key is its first element's). nullopt for any other key.
std::optional<DisplayQuantity> find_display_quantity(std::string_view key);
// The same; throws NotFound naming the key.
DisplayQuantity display_quantity(std::string_view key);

// A number with `significant` digits, trailing zeros dropped, without an exponent from 1e-4 to
// below 1e9 and as "2.9 × 10⁻⁵" beyond; "n/a" for NaN, "∞" for an infinity.
std::string display_number(double value, int significant = 3);

// The held value `value` in the quantity's display unit: "0.26 GN/m⁵", "4 %", "40".
std::string format_value(const DisplayQuantity& quantity, double value, int significant = 3);
// "0.26 ± 0.78 GN/m⁵": σ to two significant digits, the value to the same place; where σ is
// not a positive finite number (held, undetermined), the value alone to `significant` digits.
std::string format_value(const DisplayQuantity& quantity, double value, double sigma,
                         int significant = 3);
// "9.8-49 cm³": the two ends in either order, the lower first ("-3 to 5 %" where one is
// negative).
std::string format_range(const DisplayQuantity& quantity, double a, double b, int significant = 2);
// "Kl = 0.26 ± 0.78 GN/m⁵" (or without σ): the label, then format_value.
std::string format_named(const DisplayQuantity& quantity, double value,
                         std::optional<double> sigma = std::nullopt, int significant = 3);

}  // namespace hem
