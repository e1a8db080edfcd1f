#include "hem_server/diagnosis_json.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "hem/model/display_quantity.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

// A number that may be undefined (an undetermined uncertainty) as null, not as a made-up value.
json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json model_json(const ModelScore& m, bool with_params) {
  json j{{"effect", m.effect},
         {"heldout_rms", m.heldout_rms},
         {"heldout_chi2", m.heldout_chi2},
         {"heldout_residuals", m.heldout_residuals},
         {"gain", m.gain},
         {"significant", m.significant},
         {"scored", m.scored},
         {"identifiable", m.identifiable},
         {"bic", m.bic},
         {"reduced_chi2", m.fit.reduced_chi2},
         {"seconds", m.seconds}};
  if (with_params) j["params"] = params_to_json(m.params);
  json fitted = json::object();
  for (std::size_t i = 0; i < m.fit.keys.size(); ++i) {
    json entry{{"value", m.fit.values[i]}, {"uncertainty", number_or_null(m.fit.uncertainties[i])}};
    // SI as it is, the unit named, and the value as a person reads it (docs/api.md).
    if (const auto q = find_display_quantity(m.fit.keys[i])) {
      entry["unit"] = std::string(q->unit_si);
      entry["text"] = format_named(*q, m.fit.values[i], m.fit.uncertainties[i]);
    }
    fitted[m.fit.keys[i]] = std::move(entry);
  }
  j["fitted"] = fitted;
  if (const auto& part = m.fit.rubber_part) {
    j["rubber_part"] = {{"part_scatter", part->scatter},
                        {"kr_ratio", part->kr_ratio},
                        {"kr_ratio_uncertainty", number_or_null(part->kr_ratio_uncertainty)},
                        {"br_ratio", part->br_ratio},
                        {"br_ratio_uncertainty", number_or_null(part->br_ratio_uncertainty)}};
  }
  if (m.magnitude) {
    j["magnitude"] = {{"name", m.magnitude_name},
                      {"value", *m.magnitude},
                      {"unit", std::string(m.magnitude_quantity.unit_si)},
                      {"text", magnitude_text(m)}};
  }
  if (!m.note.empty()) j["note"] = m.note;
  json folds = json::array();
  for (const double c : m.fold_chi2)
    folds.push_back(number_or_null(c));
  j["fold_chi2"] = folds;
  return j;
}

}  // namespace

json diagnosis_json(const DiagnosisReport& r) {
  json ranking = json::array();
  for (const auto& m : r.ranking)
    ranking.push_back(model_json(m, true));
  json pairs = json::array();
  for (const auto& m : r.pairs)
    pairs.push_back(model_json(m, true));
  json findings = json::array();
  for (const auto& f : r.findings) {
    json j{{"property", f.property}, {"amplitude_mm", units::m_to_mm(f.amplitude_m)},
           {"lo_hz", f.lo_hz},       {"hi_hz", f.hi_hz},
           {"max_rel", f.max_rel},   {"rms_normalised", f.rms_normalised},
           {"text", f.text}};
    if (f.growth_exponent) j["growth_exponent"] = *f.growth_exponent;
    findings.push_back(j);
  }
  json excluded = json::array();
  for (const auto& d : r.excluded_dwells) {
    excluded.push_back({{"amplitude_mm", units::m_to_mm(d.amplitude_m)},
                        {"frequency_hz", d.frequency_hz},
                        {"modulus_rel", d.modulus_rel},
                        {"loss_angle_deg", d.loss_angle_deg},
                        {"sigmas", d.sigmas},
                        {"neighbours_sigmas", d.neighbours_sigmas},
                        {"text", d.text}});
  }
  json series = json::array();
  for (const auto& s : r.series) {
    const auto mm = [](const std::vector<double>& v) {
      json a = json::array();
      for (const double x : v)
        a.push_back(units::n_per_m_to_n_per_mm(x));
      return a;
    };
    series.push_back({{"property", s.property},
                      {"amplitude_mm", units::m_to_mm(s.amplitude_m)},
                      {"frequency_hz", s.frequency_hz},
                      {"measured", mm(s.measured)},
                      {"baseline", mm(s.baseline)},
                      {"extended", mm(s.extended)},
                      {"uncertainty", mm(s.uncertainty)}});
  }
  json nuisances = json::array();
  for (const auto& m : r.nuisances) {
    json j = model_json(m, false);
    j["kept"] = m.significant;
    nuisances.push_back(j);
  }
  // The limits in the candidate's own units (`unit`); null where the data cannot see the effect (or
  // give no limit), with the text saying which.
  json limits = json::array();
  for (const auto& d : r.detection_limits) {
    const auto finite_or_null = [](double v) { return std::isfinite(v) ? json(v) : json(); };
    limits.push_back({{"effect", d.effect},
                      {"magnitude_name", d.magnitude_name},
                      {"unit", std::string(d.magnitude_quantity.unit_si)},
                      {"limit", finite_or_null(d.limit)},
                      {"realistic", {d.realistic_low, d.realistic_high}},
                      {"decreasing", d.decreasing},
                      {"named_at_every_realistic_size", d.named_at_every_realistic_size},
                      {"text", d.text}});
  }
  return {{"cause", r.cause},
          {"nuisances", nuisances},
          {"detection_limits", limits},
          {"plan_advice", r.plan_advice},
          {"causes", r.causes},
          {"ranking", ranking},
          {"pairs", pairs},
          {"baseline", model_json(r.baseline, true)},
          {"extended", model_json(r.extended, true)},
          {"gain", r.gain},
          {"summary", r.summary},
          {"within_noise", r.within_noise},
          {"reduced_chi2_band", {r.reduced_chi2_band_lo, r.reduced_chi2_band_hi}},
          {"findings", findings},
          {"excluded_dwells", excluded},
          {"notes", r.notes},
          {"describing_function",
           {{"max_rel", r.describing_function.max_rel},
            {"rms_rel", r.describing_function.rms_rel},
            {"at_frequency_hz", r.describing_function.at_frequency_hz},
            {"at_amplitude_mm", units::m_to_mm(r.describing_function.at_amplitude_m)}}},
          {"folds", r.fold_names},
          {"series", series},
          {"seconds", r.seconds}};
}

}  // namespace hem::server
