#include "hem_server/identify_json.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "hem/model/display_quantity.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/support/units.hpp"
#include "hem_server/params_json.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

json residuals_json(const std::vector<BandResidual>& residuals) {
  json out = json::array();
  for (const auto& r : residuals) {
    out.push_back({{"property", r.property},
                   {"band", r.band},
                   {"points", r.points},
                   {"rms_n_per_m", r.rms_n_per_m},
                   {"mean_n_per_m", r.mean_n_per_m},
                   {"rms_normalised", r.rms_normalised}});
  }
  return out;
}

json global_fit_json(const GlobalFitResult& fit) {
  json params = json::object(), sigma = json::object(), keys = json::array();
  for (std::size_t i = 0; i < fit.free.size(); ++i) {
    const std::string key(params_key(fit.free[i]));
    params[key] = fit.values[i];
    sigma[key] = fit.uncertainties[i];
    keys.push_back(key);
  }
  return {{"termination", fit.summary.termination},
          {"message", fit.summary.message},
          {"usable", fit.summary.usable},
          {"covariance_ok", fit.summary.covariance_ok},
          {"iterations", fit.summary.iterations},
          {"fn_hz", natural_frequency_hz(fit.params)},
          {"params", params},
          {"uncertainty", sigma},
          {"correlation", {{"keys", keys}, {"matrix", fit.correlation}}},
          {"chi2", fit.chi2},
          {"degrees_of_freedom", fit.degrees_of_freedom},
          {"reduced_chi2", fit.reduced_chi2},
          {"residuals", residuals_json(fit.residuals)}};
}

// The stable fields (docs/formats.md): values and one-sigma uncertainties of the best estimate.
void add_best(json& out, const SampleIdentification& s) {
  const MountParams& b = s.best;
  const bool from_fit = s.best_source == "global_fit";
  const auto sigma = [&](FitParameter parameter, double pim_sigma) {
    return from_fit ? s.global_fit->uncertainty(parameter) : pim_sigma;
  };
  const auto rubber_sigma = [&](FitParameter parameter) {
    // kr, br fitted to this sample: the fit's sigma; from the rubber: that of its mean.
    const bool kr = parameter == FitParameter::kr;
    const std::string& source = kr ? s.kr_source : s.br_source;
    if (source == "global_fit" && s.global_fit) return s.global_fit->uncertainty(parameter);
    if (source == "rubber") return kr ? s.kr_uncertainty_n_per_m : s.br_uncertainty_ns_per_m;
    return 0.0;
  };
  const double A = b.Ap_m2 * b.Ap_m2 * b.Ku_n_per_m5;
  const double u_kr = sigma(FitParameter::kr, rubber_sigma(FitParameter::kr));
  const double u_Ap = sigma(FitParameter::Ap, s.pim_corrected.Ap_m2.uncertainty);
  const double u_Ku = sigma(FitParameter::Ku, s.pim.Ku_n_per_m5.uncertainty);
  const double u_li = sigma(FitParameter::li, s.pim.li_equivalent_m.uncertainty);
  double u_fn = s.fq_uncertainty_hz;
  if (from_fit) {  // fn^2 = Ai (Ku + Kl) / (rho li), Eq. (18)
    u_fn = 0.5 * natural_frequency_hz(b) *
           std::hypot(u_Ku / b.Ku_n_per_m5, b.li_m > 0 ? u_li / b.li_m : 0.0);
  }
  out["fn_hz"] = natural_frequency_hz(b);
  out["Ku_n_per_m5"] = b.Ku_n_per_m5;
  out["Ap_m2"] = b.Ap_m2;
  out["kr_n_per_m"] = b.kr_n_per_m;
  out["br_ns_per_m"] = b.br_ns_per_m;
  out["k_inf_n_per_m"] = b.kr_n_per_m + A;  // Eq. (30)
  out["Df"] = b.Df;
  out["li_equivalent_m"] = b.li_m;
  out["uncertainty"] = {
      {"fn_hz", u_fn},
      {"Ku_n_per_m5", u_Ku},
      {"Ap_m2", u_Ap},
      {"kr_n_per_m", u_kr},
      {"br_ns_per_m", sigma(FitParameter::br, rubber_sigma(FitParameter::br))},
      {"k_inf_n_per_m", std::sqrt(u_kr * u_kr + std::pow(2 * b.Ap_m2 * b.Ku_n_per_m5 * u_Ap, 2) +
                                  std::pow(b.Ap_m2 * b.Ap_m2 * u_Ku, 2))},
      {"Df", sigma(FitParameter::Df, s.pim_corrected.Df.Df_uncertainty)},
      {"li_equivalent_m", u_li},
  };
  add_units_and_display(out);
}

}  // namespace

void add_units_and_display(json& out) {
  json units = json::object(), display = json::object();
  for (const auto& [key, sigma] : out["uncertainty"].items()) {
    const DisplayQuantity q = display_quantity(key);
    units[key] = std::string(q.unit_si);
    // A value without σ (held, given) to four digits: it is the given one.
    display[key] = format_named(q, out[key].get<double>(), sigma.get<double>(), 4);
  }
  out["units"] = std::move(units);
  out["display"] = std::move(display);
}

json identification_json(const SampleIdentification& s, const IdentificationReport& report) {
  json out;
  out["format"] = "hem-identify v1";
  out["sample"] = s.name;
  out["route"] = s.route == IdentificationRoute::inertia_track ? "inertia_track" : "orifice";
  out["source"] = s.best_source;
  out["describing_function_max_rel"] = s.describing_function_max_rel;
  add_best(out, s);
  out["kr_source"] = s.kr_source;
  out["br_source"] = s.br_source;
  out["fixed_point_Q"] = {{"frequency_hz", s.fq_hz},
                          {"frequency_uncertainty_hz", s.fq_uncertainty_hz},
                          {"k_n_per_m", s.kq_n_per_m}};
  const auto& c = s.pim_corrected;
  out["Ap_m2_from_PQ"] = c.Ap_m2_from_p_and_q ? json(*c.Ap_m2_from_p_and_q) : json(nullptr);
  out["fixed_point_P_hz"] = c.fp_hz ? json(*c.fp_hz) : json(nullptr);
  out["k_inf_bias_n_per_m"] = c.k_inf_bias_n_per_m;

  const auto& p = s.pim;
  json df_points = json::array();
  for (std::size_t i = 0; i < p.Df.Df_per_point.size(); ++i) {
    df_points.push_back({{"amplitude_m", p.Df.amplitudes_m[i]}, {"Df", p.Df.Df_per_point[i]}});
  }
  // An untrusted PIM (fn in its k_inf band) gives no Ap or Df, only the reason: a number
  // several times off would be read as a result.
  const bool trusted = p.untrusted_reason.empty();
  const auto trusted_value = [&](double v) { return trusted ? json(v) : json(nullptr); };
  out["pim"] = {
      {"fn_hz", p.fn_hz.value},
      {"Ku_n_per_m5", p.Ku_n_per_m5.value},
      {"k_inf_n_per_m", p.k_inf_n_per_m.value},
      {"k_inf_amplitude_m", p.k_inf_amplitude_m},
      {"Ap_m2", trusted_value(p.Ap_m2.value)},
      {"li_equivalent_m", p.li_equivalent_m.value},
      {"Df", trusted_value(p.Df.Df)},
      {"Df_per_amplitude", trusted ? df_points : json::array()},
      {"untrusted_reason", trusted ? json(nullptr) : json(p.untrusted_reason)},
      {"uncertainty",
       {{"fn_hz", p.fn_hz.uncertainty},
        {"Ku_n_per_m5", p.Ku_n_per_m5.uncertainty},
        {"k_inf_n_per_m", p.k_inf_n_per_m.uncertainty},
        {"Ap_m2", trusted_value(p.Ap_m2.uncertainty)},
        {"li_equivalent_m", p.li_equivalent_m.uncertainty},
        {"Df", trusted_value(p.Df.Df_uncertainty)}}},
      {"params", params_to_json(p.params)},
  };
  out["pim_corrected"] = {
      {"Ap_m2", c.Ap_m2.value},
      {"Df", c.Df.Df},
      {"k_inf_bias_n_per_m", c.k_inf_bias_n_per_m},
      {"Ap_m2_from_PQ", out["Ap_m2_from_PQ"]},
      {"uncertainty", {{"Ap_m2", c.Ap_m2.uncertainty}, {"Df", c.Df.Df_uncertainty}}},
      {"params", params_to_json(c.params)},
  };
  out["global_fit"] = s.global_fit ? global_fit_json(*s.global_fit) : json(nullptr);
  if (report.rubber) {
    const auto& r = *report.rubber;
    out["rubber"] = {{"kr_n_per_m", r.kr_n_per_m.value},
                     {"kr_sd_n_per_m", r.kr_n_per_m.sd},
                     {"br_ns_per_m", r.br_ns_per_m.value},
                     {"br_sd_ns_per_m", r.br_ns_per_m.sd},
                     {"points", r.kr_n_per_m.count}};
  }
  return out;
}

json decoupler_json(const DecouplerIdentification& fit, const std::string& type1_source) {
  // NaN (held, or at a bound) has no JSON form: null.
  const auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json parameters = json::object();
  for (const auto& p : fit.parameters) {
    // The membrane's keys are the decoupler's; the sample's own are the base parameters'.
    const auto base = find_display_quantity(p.key);
    const DisplayQuantity q = base ? *base : display_quantity("decoupler." + p.key);
    parameters[p.key] = {{"value", p.value},
                         {"uncertainty", number(p.uncertainty)},
                         {"unit", std::string(q.unit_si)},
                         {"text", format_named(q, p.value, p.uncertainty, 4)},
                         {"fitted", p.fitted},
                         {"determined", p.determined},
                         {"note", p.note.empty() ? json(nullptr) : json(p.note)}};
  }
  json nuisances = json::array();
  for (const auto& n : fit.nuisances) {
    nuisances.push_back({{"id", n.id},
                         {"kept", n.kept},
                         {"magnitude", n.magnitude},
                         {"magnitude_name", n.magnitude_name},
                         {"magnitude_unit", n.magnitude_unit},
                         {"reduced_chi2", n.reduced_chi2},
                         {"reduced_chi2_without", n.chi2_without},
                         {"note", n.note}});
  }
  return {{"parameters", parameters},
          {"nuisances", nuisances},
          {"membrane_resonance_hz", fit.membrane_resonance_hz},
          {"reduced_chi2", fit.reduced_chi2},
          {"type1_reduced_chi2", fit.type1_reduced_chi2},
          {"points", fit.points},
          {"correction_passes", fit.correction_passes},
          {"type1_source", type1_source},
          {"termination", fit.summary.termination},
          {"usable", fit.summary.usable},
          {"covariance_ok", fit.summary.covariance_ok},
          {"correlation", {{"keys", fit.correlation_keys}, {"matrix", fit.correlation}}},
          {"params", params_to_json(fit.params)}};
}

}  // namespace hem::server
