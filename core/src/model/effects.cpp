#include "hem/model/effects.hpp"

#include <cmath>

#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"

namespace hem {
namespace {

void require(bool ok, std::string_view effect, std::string_view field, double value,
             std::string_view rule) {
  if (!std::isfinite(value)) {
    throw InvalidInput("effect " + std::string(effect) + ": " + std::string(field) +
                       " must be a finite number");
  }
  if (!ok) {
    throw InvalidInput("effect " + std::string(effect) + ": " + std::string(field) + " must be " +
                       std::string(rule) + ", got " + format_number(value));
  }
}

void positive(std::string_view effect, std::string_view field, double value) {
  require(value > 0, effect, field, value, "positive");
}

void non_negative(std::string_view effect, std::string_view field, double value) {
  require(value >= 0, effect, field, value, "non-negative");
}

}  // namespace

const std::vector<std::string_view>& effect_ids() {
  static const std::vector<std::string_view> ids{
      "rubber_viscoelasticity", "drive_point_mass",     "lower_chamber_compliance",
      "turbulent_track_flow",   "chamber_wall_damping", "decoupler",
      "entrained_air",          "force_sensor_lag"};
  return ids;
}

std::vector<std::string_view> Effects::active_ids() const {
  const bool present[] = {rubber_viscoelasticity.has_value(),
                          drive_point_mass.has_value(),
                          lower_chamber_compliance.has_value(),
                          turbulent_track_flow.has_value(),
                          chamber_wall_damping.has_value(),
                          decoupler.has_value(),
                          entrained_air.has_value(),
                          force_sensor_lag.has_value()};
  std::vector<std::string_view> ids;
  for (std::size_t i = 0; i < effect_ids().size(); ++i) {
    if (present[i]) ids.push_back(effect_ids()[i]);
  }
  return ids;
}

bool Effects::has_nonlinear() const {
  return turbulent_track_flow.has_value() || decoupler.has_value() || entrained_air.has_value();
}

void validate(const Effects& e) {
  if (e.rubber_viscoelasticity) {
    const auto& elements = e.rubber_viscoelasticity->elements;
    if (elements.empty() || elements.size() > 3) {
      throw InvalidInput("effect rubber_viscoelasticity: give 1 to 3 elements, got " +
                         std::to_string(elements.size()));
    }
    for (const auto& element : elements) {
      positive("rubber_viscoelasticity", "k_n_per_m", element.k_n_per_m);
      positive("rubber_viscoelasticity", "tau_s", element.tau_s);
    }
  }
  if (e.drive_point_mass) non_negative("drive_point_mass", "mr_kg", e.drive_point_mass->mr_kg);
  if (e.lower_chamber_compliance) {
    non_negative("lower_chamber_compliance", "Kl_n_per_m5",
                 e.lower_chamber_compliance->Kl_n_per_m5);
  }
  if (e.turbulent_track_flow) {
    non_negative("turbulent_track_flow", "scale", e.turbulent_track_flow->scale);
  }
  if (e.chamber_wall_damping) {
    non_negative("chamber_wall_damping", "cu_pa_s_per_m3", e.chamber_wall_damping->cu_pa_s_per_m3);
  }
  if (e.decoupler) {
    const auto& d = *e.decoupler;
    positive("decoupler", "Ad_m2", d.Ad_m2);
    positive("decoupler", "ld_m", d.ld_m);
    positive("decoupler", "gap_m", d.gap_m);
    non_negative("decoupler", "kd_n_per_m", d.kd_n_per_m);
    non_negative("decoupler", "kc_n_per_m", d.kc_n_per_m);
    non_negative("decoupler", "xi", d.xi);
  }
  if (e.entrained_air) positive("entrained_air", "V0_m3", e.entrained_air->V0_m3);
  if (e.force_sensor_lag) non_negative("force_sensor_lag", "tau_s", e.force_sensor_lag->tau_s);
}

}  // namespace hem
