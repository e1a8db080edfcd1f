#include "hem/io/rig_units.hpp"

#include <array>
#include <cctype>

namespace hem {
namespace {

struct RigUnitSpelling {
  RigUnit unit;
  std::string_view spelling;
};

struct RigUnitFacts {
  RigUnit unit;
  std::string_view name;
  RigQuantity quantity;
  int decimal_exponent;
};

// In the order of the enumeration: units_of() lists them so.
constexpr std::array<RigUnitFacts, 14> kRigUnitFacts{{
    {RigUnit::s, "s", RigQuantity::time, 0},
    {RigUnit::ms, "ms", RigQuantity::time, -3},
    {RigUnit::m, "m", RigQuantity::length, 0},
    {RigUnit::mm, "mm", RigQuantity::length, -3},
    {RigUnit::um, "um", RigQuantity::length, -6},
    {RigUnit::n, "N", RigQuantity::force, 0},
    {RigUnit::kn, "kN", RigQuantity::force, 3},
    {RigUnit::hz, "Hz", RigQuantity::frequency, 0},
    {RigUnit::n_per_m, "N/m", RigQuantity::stiffness, 0},
    {RigUnit::n_per_mm, "N/mm", RigQuantity::stiffness, 3},
    {RigUnit::kn_per_mm, "kN/mm", RigQuantity::stiffness, 6},
    {RigUnit::deg, "deg", RigQuantity::loss, 0},
    {RigUnit::rad, "rad", RigQuantity::loss, 0},
    {RigUnit::tan_delta, "tan_delta", RigQuantity::loss, 0},
}};

// Besides the names: how the programs of test labs spell these units in their exports.
constexpr std::array<RigUnitSpelling, 18> kRigUnitSpellings{{
    {RigUnit::s, "sec"},
    {RigUnit::s, "secs"},
    {RigUnit::s, "second"},
    {RigUnit::s, "seconds"},
    {RigUnit::ms, "msec"},
    {RigUnit::um, "\xC2\xB5m"},  // U+00B5 micro sign
    {RigUnit::um, "\xCE\xBCm"},  // U+03BC Greek small letter mu
    {RigUnit::um, "micron"},
    {RigUnit::deg, "\xC2\xB0"},  // U+00B0 degree sign
    {RigUnit::deg, "degree"},
    {RigUnit::deg, "degrees"},
    {RigUnit::rad, "radian"},
    {RigUnit::rad, "radians"},
    {RigUnit::tan_delta, "tan \xCE\xB4"},  // tan δ
    {RigUnit::tan_delta, "tan\xCE\xB4"},
    {RigUnit::tan_delta, "tan delta"},
    {RigUnit::tan_delta, "loss factor"},
    {RigUnit::tan_delta, "tand"},
}};

const RigUnitFacts& rig_unit_facts(RigUnit unit) {
  return kRigUnitFacts[static_cast<std::size_t>(unit)];
}

bool rig_unit_same_text(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string_view rig_unit_trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
    text.remove_suffix(1);
  return text;
}

}  // namespace

std::string_view to_string(RigUnit unit) {
  return rig_unit_facts(unit).name;
}

std::string_view to_string(RigQuantity quantity) {
  switch (quantity) {
    case RigQuantity::time:
      return "time";
    case RigQuantity::length:
      return "length";
    case RigQuantity::force:
      return "force";
    case RigQuantity::frequency:
      return "frequency";
    case RigQuantity::stiffness:
      return "stiffness";
    case RigQuantity::loss:
      return "loss";
  }
  return "unknown";
}

std::optional<RigUnit> parse_rig_unit(std::string_view text) {
  text = rig_unit_trim(text);
  if (text.size() >= 2 && ((text.front() == '(' && text.back() == ')') ||
                           (text.front() == '[' && text.back() == ']'))) {
    text = rig_unit_trim(text.substr(1, text.size() - 2));
  }
  if (text.empty()) return std::nullopt;
  for (const auto& unit : kRigUnitFacts) {
    if (rig_unit_same_text(text, unit.name)) return unit.unit;
  }
  for (const auto& spelling : kRigUnitSpellings) {
    if (rig_unit_same_text(text, spelling.spelling)) return spelling.unit;
  }
  return std::nullopt;
}

RigQuantity quantity_of(RigUnit unit) {
  return rig_unit_facts(unit).quantity;
}

int decimal_exponent(RigUnit unit) {
  return rig_unit_facts(unit).decimal_exponent;
}

std::string units_of(RigQuantity quantity) {
  std::string names;
  for (const auto& unit : kRigUnitFacts) {
    if (unit.quantity != quantity) continue;
    if (!names.empty()) names += ", ";
    names += unit.name;
  }
  return names;
}

}  // namespace hem
