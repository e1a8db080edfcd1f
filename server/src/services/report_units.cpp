// How the report writes what it reads: times, hem-params values in engineers' units, numbers
// of stored JSON, effects by their labels.

#include <cmath>
#include <cstdio>
#include <map>

#include "hem/model/effect_catalogue.hpp"
#include "hem/support/error.hpp"
#include "services/report_sections.hpp"
#include "services/stored_json.hpp"

namespace hem::server::services::report {

// Printed, not "#" + to_string(): GCC 12 warns (-Wstringop-overflow, falsely) on that at -O3.
std::string id_text(std::int64_t id) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "#%lld", static_cast<long long>(id));
  return buffer;
}

FigureNumbers::Number FigureNumbers::take() {
  const int n = next++;
  char caption[32], prefix[32];
  std::snprintf(caption, sizeof caption, "Fig. %d", n);
  std::snprintf(prefix, sizeof prefix, "fig%d-", n);
  return {caption, prefix};
}

std::string people_time(db::Timestamp t) {
  std::string iso = iso_time(t);  // 2026-12-20T11:57:03.123Z
  iso[10] = ' ';
  return iso.substr(0, 16) + " UTC";
}

DisplayUnit display_unit(std::string_view key) {
  // As the dashboard shows them (web/js/identification-table.js, sample-view.js).
  static const std::map<std::string, DisplayUnit, std::less<>> units{
      {"fn_hz", {"fn", "Hz", 1}},
      {"Ku_n_per_m5", {"Ku", "GN/m\u2075", 1e-9}},
      {"Kl_n_per_m5", {"Kl", "GN/m\u2075", 1e-9}},
      {"Ap_m2", {"Ap", "mm\u00b2", 1e6}},
      {"Ai_m2", {"Ai", "mm\u00b2", 1e6}},
      {"kr_n_per_m", {"kr", "N/mm", 1e-3}},
      {"br_ns_per_m", {"br", "N\u00b7s/mm", 1e-3}},
      {"k_inf_n_per_m", {"k\u221e", "N/mm", 1e-3}},
      {"mr_kg", {"mr", "g", 1e3}},
      {"li_m", {"li", "mm", 1e3}},
      {"li_equivalent_m", {"li (equivalent)", "mm", 1e3}},
      {"di_m", {"di", "mm", 1e3}},
      {"rho_kg_per_m3", {"\u03c1", "kg/m\u00b3", 1}},
      {"mu_pa_s", {"\u03bc", "Pa\u00b7s", 1}},
      {"Df", {"Df", "\u2013", 1}},
      {"xi_d", {"\u03bed", "\u2013", 1}},
  };
  if (const auto it = units.find(key); it != units.end()) return it->second;
  return {std::string(key), "SI", 1};
}

double number_at(const nlohmann::json& object, std::string_view key) {
  if (!object.is_object()) return std::nan("");
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string effect_label(std::string_view id) {
  try {
    return std::string(effect_info(id).label);
  } catch (const NotFound&) {
    return std::string(id);
  }
}

}  // namespace hem::server::services::report
