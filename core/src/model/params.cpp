#include "hem/model/params.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem {
namespace {

enum class Range { positive, non_negative };

struct FieldInfo {
  std::string_view key;
  double MountParams::*full;
  std::optional<double> PartialMountParams::*partial;
  Range range;
  std::optional<double> default_value;  // nullopt: must be given
};

// One table drives validation, completion and key lookup, so they cannot disagree.
constexpr std::array<FieldInfo, 13> kFields{{
    {"kr_n_per_m", &MountParams::kr_n_per_m, &PartialMountParams::kr_n_per_m, Range::positive,
     std::nullopt},
    {"br_ns_per_m", &MountParams::br_ns_per_m, &PartialMountParams::br_ns_per_m,
     Range::non_negative, std::nullopt},
    {"mr_kg", &MountParams::mr_kg, &PartialMountParams::mr_kg, Range::non_negative, 0.0},
    {"Ap_m2", &MountParams::Ap_m2, &PartialMountParams::Ap_m2, Range::non_negative, std::nullopt},
    {"Ku_n_per_m5", &MountParams::Ku_n_per_m5, &PartialMountParams::Ku_n_per_m5, Range::positive,
     std::nullopt},
    {"Kl_n_per_m5", &MountParams::Kl_n_per_m5, &PartialMountParams::Kl_n_per_m5,
     Range::non_negative, 0.0},
    {"Ai_m2", &MountParams::Ai_m2, &PartialMountParams::Ai_m2, Range::positive, std::nullopt},
    {"li_m", &MountParams::li_m, &PartialMountParams::li_m, Range::positive, std::nullopt},
    {"di_m", &MountParams::di_m, &PartialMountParams::di_m, Range::positive, std::nullopt},
    {"rho_kg_per_m3", &MountParams::rho_kg_per_m3, &PartialMountParams::rho_kg_per_m3,
     Range::positive, std::nullopt},
    {"mu_pa_s", &MountParams::mu_pa_s, &PartialMountParams::mu_pa_s, Range::non_negative,
     std::nullopt},
    {"Df", &MountParams::Df, &PartialMountParams::Df, Range::non_negative, std::nullopt},
    {"xi_d", &MountParams::xi_d, &PartialMountParams::xi_d, Range::non_negative, 1.5},
}};

void check_value(const FieldInfo& field, double value) {
  if (!std::isfinite(value)) {
    throw InvalidInput(std::string(field.key) + " must be a finite number, got " +
                       format_number(value));
  }
  if (field.range == Range::positive && !(value > 0)) {
    throw InvalidInput(std::string(field.key) + " must be > 0, got " + format_number(value));
  }
  if (field.range == Range::non_negative && value < 0) {
    throw InvalidInput(std::string(field.key) + " must be >= 0, got " + format_number(value));
  }
}

const FieldInfo& field_info(std::string_view key) {
  for (const auto& field : kFields) {
    if (field.key == key) return field;
  }
  throw InvalidInput("unknown parameter key '" + excerpt(key, 60) + "'");
}

}  // namespace

void validate_field(std::string_view key, double value) {
  check_value(field_info(key), value);
}

void validate(const MountParams& params) {
  for (const auto& field : kFields)
    check_value(field, params.*field.full);
  validate(params.effects);
}

std::vector<std::string> PartialMountParams::missing_keys() const {
  std::vector<std::string> missing;
  for (const auto& field : kFields) {
    if (!(this->*field.partial) && !field.default_value) missing.emplace_back(field.key);
  }
  return missing;
}

MountParams PartialMountParams::complete() const {
  if (const auto missing = missing_keys(); !missing.empty()) {
    std::ostringstream message;
    message << "missing parameter" << (missing.size() > 1 ? "s " : " ");
    for (std::size_t i = 0; i < missing.size(); ++i)
      message << (i ? ", " : "") << missing[i];
    throw InvalidInput(message.str());
  }
  MountParams params;
  for (const auto& field : kFields) {
    params.*field.full = (this->*field.partial).value_or(field.default_value.value_or(0.0));
  }
  params.effects = effects;
  validate(params);
  return params;
}

PartialMountParams PartialMountParams::merged_with(const PartialMountParams& overrides) const {
  PartialMountParams merged = *this;
  for (const auto& field : kFields) {
    if (overrides.*field.partial) merged.*field.partial = overrides.*field.partial;
  }
  if (!overrides.effects.empty()) merged.effects = overrides.effects;
  return merged;
}

PartialMountParams to_partial(const MountParams& params) {
  PartialMountParams partial;
  for (const auto& field : kFields)
    partial.*field.partial = params.*field.full;
  partial.effects = params.effects;
  return partial;
}

const std::vector<std::string_view>& params_keys() {
  static const std::vector<std::string_view> keys = [] {
    std::vector<std::string_view> k;
    for (const auto& field : kFields)
      k.push_back(field.key);
    return k;
  }();
  return keys;
}

std::optional<double>& field_by_key(PartialMountParams& params, std::string_view key) {
  return params.*field_info(key).partial;
}

const std::optional<double>& field_by_key(const PartialMountParams& params, std::string_view key) {
  return params.*field_info(key).partial;
}

}  // namespace hem
