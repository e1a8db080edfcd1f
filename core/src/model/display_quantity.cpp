// Quantities as people read them (display_quantity.hpp): the base parameters' display units,
// and the numbers, uncertainties and ranges in them.
#include "hem/model/display_quantity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hem/support/error.hpp"

namespace hem {
namespace {

// The paper's parameters in the units of its tables (Table 1: N/mm, N·s/mm, mm², GN/m⁵), the
// fluid's in those of a data sheet.
constexpr std::array<KeyedDisplayQuantity, 16> kDisplayBaseQuantities{{
    {"kr_n_per_m", {"kr", "N/m", "N/mm", 1e3}},
    {"br_ns_per_m", {"br", "N·s/m", "N·s/mm", 1e3}},
    {"mr_kg", {"mr", "kg", "g", 1e-3}},
    {"Ap_m2", {"Ap", "m²", "mm²", 1e-6}},
    {"Ku_n_per_m5", {"Ku", "N/m⁵", "GN/m⁵", 1e9}},
    {"Kl_n_per_m5", {"Kl", "N/m⁵", "GN/m⁵", 1e9}},
    {"Ai_m2", {"Ai", "m²", "mm²", 1e-6}},
    {"li_m", {"li", "m", "mm", 1e-3}},
    {"di_m", {"di", "m", "mm", 1e-3}},
    {"rho_kg_per_m3", {"ρ", "kg/m³", "kg/m³", 1}},
    {"mu_pa_s", {"μ", "Pa·s", "mPa·s", 1e-3}},
    {"Df", {"Df", "1", "1", 1}},
    {"xi_d", {"ξd", "1", "1", 1}},
    // What the identification derives (docs/formats.md, identify).
    {"fn_hz", {"fn", "Hz", "Hz", 1}},
    {"k_inf_n_per_m", {"k∞", "N/m", "N/mm", 1e3}},
    {"li_equivalent_m", {"li (equivalent)", "m", "mm", 1e-3}},
}};

// " N/mm", " %", or nothing for a pure number.
std::string display_unit_suffix(const DisplayQuantity& quantity) {
  std::string suffix;
  // Appended, not " " + string: GCC 12 warns (-Wrestrict, falsely) on a literal + a temporary.
  if (!quantity.unit_display.empty() && quantity.unit_display != "1") {
    suffix += ' ';
    suffix += quantity.unit_display;
  }
  return suffix;
}

std::string display_superscript(int exponent) {
  static constexpr std::array<const char*, 10> kDigits{"⁰", "¹", "²", "³", "⁴",
                                                       "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string digits = std::to_string(std::abs(exponent)), out = exponent < 0 ? "⁻" : "";
  for (const char d : digits)
    out += kDigits[static_cast<std::size_t>(d - '0')];
  return out;
}

// The decimal exponent of `value` once rounded to `significant` digits (9.996 to three is 10.0:
// exponent 1), as printf rounds it.
int display_rounded_exponent(double value, int significant) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", significant - 1, value);
  const char* e = std::strchr(buffer, 'e');
  return e ? std::atoi(e + 1) : 0;
}

// printf's %.*f, without the sign of a value that rounds to zero ("-0.00").
std::string display_fixed_decimals(double value, int decimals) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s = buffer;
  if (s.front() == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

std::string display_without_trailing_zeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s;
}

// Ordinary sizes are written out; beyond them a power of ten is factored out. So is a value ±
// a σ that would need more decimals than this.
constexpr int kDisplayLowestPlainExponent = -4, kDisplayFirstFactoredExponent = 9,
              kDisplayMostDecimals = 8;

// "217.84 ± 0.52" of a value and a positive finite σ, both in display units.
std::string display_with_uncertainty(double value, double sigma, bool factored = false) {
  const int sigma_exponent = display_rounded_exponent(sigma, 2);
  const int largest =
      std::max(sigma_exponent, value == 0 ? sigma_exponent : display_rounded_exponent(value, 15));
  if (!factored &&
      (largest < kDisplayLowestPlainExponent || largest >= kDisplayFirstFactoredExponent ||
       1 - sigma_exponent > kDisplayMostDecimals)) {
    const double power = std::pow(10.0, largest);
    std::string factored_text = "(";
    factored_text += display_with_uncertainty(value / power, sigma / power, true);
    factored_text += ") × 10" + display_superscript(largest);
    return factored_text;
  }
  const int place = sigma_exponent - 1;  // of σ's second significant digit
  if (place < 0) {
    return display_fixed_decimals(value, -place) + " ± " + display_fixed_decimals(sigma, -place);
  }
  const double unit = std::pow(10.0, place);
  return display_fixed_decimals(std::round(value / unit) * unit, 0) + " ± " +
         display_fixed_decimals(std::round(sigma / unit) * unit, 0);
}

}  // namespace

std::span<const KeyedDisplayQuantity> base_display_quantities() {
  return kDisplayBaseQuantities;
}

std::optional<DisplayQuantity> find_display_quantity(std::string_view key) {
  for (const auto& base : kDisplayBaseQuantities) {
    if (base.key == key) return base.quantity;
  }
  const auto dot = key.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const auto effect = key.substr(0, dot), parameter = key.substr(dot + 1);
  for (const auto& info : effect_catalogue()) {
    if (info.id != effect) continue;
    for (const auto& p : info.parameters) {
      if (p.key == parameter) return display_quantity(p);
    }
  }
  return std::nullopt;
}

DisplayQuantity display_quantity(std::string_view key) {
  if (const auto quantity = find_display_quantity(key)) return *quantity;
  throw NotFound("no display unit for '" + std::string(key) +
                 "' (a hem-params key, fn_hz, k_inf_n_per_m, li_equivalent_m, or an effect's "
                 "parameter as <effect id>.<key>)");
}

std::string display_number(double value, int significant) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "∞" : "-∞";
  if (value == 0) return "0";
  significant = std::clamp(significant, 1, 15);
  const int exponent = display_rounded_exponent(value, significant);
  if (exponent < kDisplayLowestPlainExponent || exponent >= kDisplayFirstFactoredExponent) {
    return display_without_trailing_zeros(
               display_fixed_decimals(value / std::pow(10.0, exponent), significant - 1)) +
           " × 10" + display_superscript(exponent);
  }
  if (exponent >= significant) {  // the digits past the significant ones are zeros
    const double unit = std::pow(10.0, exponent - significant + 1);
    return display_fixed_decimals(std::round(value / unit) * unit, 0);
  }
  return display_without_trailing_zeros(display_fixed_decimals(value, significant - 1 - exponent));
}

std::string format_value(const DisplayQuantity& quantity, double value, int significant) {
  return display_number(value / quantity.display_scale, significant) +
         display_unit_suffix(quantity);
}

std::string format_value(const DisplayQuantity& quantity, double value, double sigma,
                         int significant) {
  if (!(sigma > 0) || !std::isfinite(sigma) || !std::isfinite(value)) {
    return format_value(quantity, value, significant);
  }
  return display_with_uncertainty(value / quantity.display_scale, sigma / quantity.display_scale) +
         display_unit_suffix(quantity);
}

std::string format_range(const DisplayQuantity& quantity, double a, double b, int significant) {
  const double low = std::min(a, b), high = std::max(a, b);
  const std::string from = display_number(low / quantity.display_scale, significant);
  const std::string to = display_number(high / quantity.display_scale, significant);
  if (from == to) return from + display_unit_suffix(quantity);
  return from + (low < 0 ? " to " : "-") + to + display_unit_suffix(quantity);
}

std::string format_named(const DisplayQuantity& quantity, double value, std::optional<double> sigma,
                         int significant) {
  return std::string(quantity.label) + " = " +
         (sigma ? format_value(quantity, value, *sigma, significant)
                : format_value(quantity, value, significant));
}

}  // namespace hem
