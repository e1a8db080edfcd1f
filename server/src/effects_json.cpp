#include "hem_server/effects_json.hpp"

#include <cmath>
#include <set>
#include <string>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem_server/json_text.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

// Reads the fields of one effect's object, refusing any it does not know.
class FieldReader {
 public:
  FieldReader(const json& object, std::string where) : object_(object), where_(std::move(where)) {
    if (!object_.is_object()) throw InvalidInput(where_ + " must be a JSON object");
  }

  double number(const std::string& key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end()) throw InvalidInput(where_ + ": missing " + key);
    if (!it->is_number())
      throw InvalidInput(where_ + ": " + key + " must be a number, got " + json_excerpt(*it));
    return it->get<double>();
  }

  double number_or(const std::string& key, double fallback) {
    return object_.contains(key) ? number(key) : (seen_.insert(key), fallback);
  }

  const json& array(const std::string& key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end() || !it->is_array())
      throw InvalidInput(where_ + ": " + key + " must be a list");
    return *it;
  }

  void finish() const {
    for (const auto& [key, value] : object_.items()) {
      if (!seen_.contains(key))
        throw InvalidInput(where_ + ": unknown field '" + excerpt(key, 60) + "'");
    }
  }

 private:
  const json& object_;
  std::string where_;
  std::set<std::string> seen_;
};

}  // namespace

Effects effects_from_json(const json& object, std::string_view where_view) {
  const std::string where(where_view);
  if (!object.is_object()) throw InvalidInput(where + ": effects must be a JSON object");
  Effects effects;
  for (const auto& [id, value] : object.items()) {
    const std::string here = where + ": effect " + excerpt(id, 60);
    FieldReader r(value, here);
    if (id == "rubber_viscoelasticity") {
      RubberViscoelasticity v;
      int index = 0;
      for (const auto& element : r.array("elements")) {
        FieldReader e(element, here + " element " + std::to_string(++index));
        v.elements.push_back({e.number("k_n_per_m"), e.number("tau_s")});
        e.finish();
      }
      effects.rubber_viscoelasticity = v;
    } else if (id == "drive_point_mass") {
      effects.drive_point_mass = DrivePointMass{r.number("mr_kg")};
    } else if (id == "lower_chamber_compliance") {
      effects.lower_chamber_compliance = LowerChamberCompliance{r.number("Kl_n_per_m5")};
    } else if (id == "turbulent_track_flow") {
      effects.turbulent_track_flow = TurbulentTrackFlow{r.number_or("scale", 1.0)};
    } else if (id == "chamber_wall_damping") {
      effects.chamber_wall_damping = ChamberWallDamping{r.number("cu_pa_s_per_m3")};
    } else if (id == "decoupler") {
      effects.decoupler =
          Decoupler{r.number("Ad_m2"),      r.number("ld_m"),       r.number("gap_m"),
                    r.number("kd_n_per_m"), r.number("kc_n_per_m"), r.number("xi")};
    } else if (id == "entrained_air") {
      effects.entrained_air = EntrainedAir{r.number("V0_m3")};
    } else if (id == "force_sensor_lag") {
      effects.force_sensor_lag = ForceSensorLag{r.number("tau_s")};
    } else {
      std::string known;
      for (const auto k : effect_ids())
        known += (known.empty() ? "" : ", ") + std::string(k);
      throw InvalidInput(where + ": unknown effect '" + excerpt(id, 60) + "' (known: " + known +
                         ")");
    }
    r.finish();
  }
  try {
    validate(effects);
  } catch (const InvalidInput& e) {
    throw InvalidInput(where + ": " + e.what());
  }
  return effects;
}

json effects_to_json(const Effects& e) {
  json out = json::object();
  if (e.rubber_viscoelasticity) {
    json elements = json::array();
    for (const auto& element : e.rubber_viscoelasticity->elements) {
      elements.push_back({{"k_n_per_m", element.k_n_per_m}, {"tau_s", element.tau_s}});
    }
    out["rubber_viscoelasticity"] = {{"elements", elements}};
  }
  if (e.drive_point_mass) out["drive_point_mass"] = {{"mr_kg", e.drive_point_mass->mr_kg}};
  if (e.lower_chamber_compliance) {
    out["lower_chamber_compliance"] = {{"Kl_n_per_m5", e.lower_chamber_compliance->Kl_n_per_m5}};
  }
  if (e.turbulent_track_flow)
    out["turbulent_track_flow"] = {{"scale", e.turbulent_track_flow->scale}};
  if (e.chamber_wall_damping) {
    out["chamber_wall_damping"] = {{"cu_pa_s_per_m3", e.chamber_wall_damping->cu_pa_s_per_m3}};
  }
  if (e.decoupler) {
    const auto& d = *e.decoupler;
    out["decoupler"] = {{"Ad_m2", d.Ad_m2},           {"ld_m", d.ld_m},
                        {"gap_m", d.gap_m},           {"kd_n_per_m", d.kd_n_per_m},
                        {"kc_n_per_m", d.kc_n_per_m}, {"xi", d.xi}};
  }
  if (e.entrained_air) out["entrained_air"] = {{"V0_m3", e.entrained_air->V0_m3}};
  if (e.force_sensor_lag) out["force_sensor_lag"] = {{"tau_s", e.force_sensor_lag->tau_s}};
  return out;
}

}  // namespace hem::server
