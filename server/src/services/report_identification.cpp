// The report's latest identification, as the sample page's table shows it
// (web/js/identification-table.js): the paper's PIM, the PIM corrected for its k-infinity bias,
// the global fit and the values hem reports, each +- one standard deviation, in display units;
// the sentences under it; a decoupler membrane where one was fitted.

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "services/display_numbers.hpp"
#include "services/report_sections.hpp"

namespace hem::server::services::report {
namespace {

using nlohmann::json;

constexpr const char* kParameterRows[] = {"fn_hz",      "Ku_n_per_m5",    "Ap_m2",
                                          "kr_n_per_m", "br_ns_per_m",    "k_inf_n_per_m",
                                          "Df",         "li_equivalent_m"};

struct Estimate {
  double value = std::nan("");
  double sigma = std::nan("");
  bool held = false;                     // held fixed in the fit
  std::optional<std::string> untrusted;  // the PIM's reason, where it gives no number
};
using EstimateColumn = std::map<std::string, Estimate, std::less<>>;

Estimate estimate(double value, double sigma = std::nan("")) {
  Estimate e;
  e.value = value;
  e.sigma = sigma;
  return e;
}

const json& member(const json& object, const char* key) {
  static const json null;
  if (!object.is_object()) return null;
  const auto it = object.find(key);
  return it == object.end() ? null : *it;
}

// kr + Ap^2 Ku (Eq. 30).
double k_infinity(const json& params) {
  return number_at(params, "kr_n_per_m") +
         std::pow(number_at(params, "Ap_m2"), 2) * number_at(params, "Ku_n_per_m5");
}

EstimateColumn pim_column(const json& pim) {
  const json& u = member(pim, "uncertainty");
  const json& params = member(pim, "params");
  EstimateColumn c;
  for (const char* key :
       {"fn_hz", "Ku_n_per_m5", "Ap_m2", "k_inf_n_per_m", "Df", "li_equivalent_m"})
    c[key] = estimate(number_at(pim, key), number_at(u, key));
  c["kr_n_per_m"] = estimate(number_at(params, "kr_n_per_m"));
  c["br_ns_per_m"] = estimate(number_at(params, "br_ns_per_m"));
  if (const json& reason = member(pim, "untrusted_reason"); reason.is_string()) {
    for (const char* key : {"Ap_m2", "Df"}) {
      c[key] = Estimate{};
      c[key].untrusted = reason.get<std::string>();
    }
  }
  return c;
}

EstimateColumn corrected_column(EstimateColumn c, const json& corrected) {
  const json& u = member(corrected, "uncertainty");
  const json& params = member(corrected, "params");
  c["Ap_m2"] = estimate(number_at(corrected, "Ap_m2"), number_at(u, "Ap_m2"));
  c["Df"] = estimate(number_at(corrected, "Df"), number_at(u, "Df"));
  c["kr_n_per_m"] = estimate(number_at(params, "kr_n_per_m"));
  c["br_ns_per_m"] = estimate(number_at(params, "br_ns_per_m"));
  c["k_inf_n_per_m"] = estimate(k_infinity(params));
  return c;
}

EstimateColumn fit_column(const json& fit, const json& pim) {
  json merged = member(pim, "params").is_object() ? member(pim, "params") : json::object();
  const json& params = member(fit, "params");
  if (params.is_object()) merged.update(params);
  const json& u = member(fit, "uncertainty");
  EstimateColumn c;
  c["fn_hz"] = estimate(number_at(fit, "fn_hz"));
  c["k_inf_n_per_m"] = estimate(k_infinity(merged));
  const auto fitted = [&](const char* row, const char* key) {
    if (params.is_object() && params.contains(key)) {
      c[row] = estimate(number_at(params, key), number_at(u, key));
    } else {
      c[row] = estimate(number_at(merged, key));
      c[row].held = true;
    }
  };
  for (const char* key : {"Ku_n_per_m5", "Ap_m2", "kr_n_per_m", "br_ns_per_m", "Df"})
    fitted(key, key);
  fitted("li_equivalent_m", "li_m");
  return c;
}

Html estimate_cell(const EstimateColumn& column, const std::string& key) {
  const auto it = column.find(key);
  if (it == column.end()) return text("\u2013");
  const Estimate& e = it->second;
  if (e.untrusted) return text("not trusted (below)");
  const DisplayUnit u = display_unit(key);
  const std::string value = with_uncertainty(e.value * u.scale, e.sigma * u.scale);
  return text(e.held && std::isfinite(e.value) ? value + " (held)" : value);
}

std::string source_name(const std::string& source) {
  if (source == "pim") return "paper's PIM";
  if (source == "pim_corrected") return "PIM, bias-corrected";
  if (source == "global_fit") return "global fit";
  if (source == "decoupler_fit") return "decoupler fit";
  return source;
}

Html identification_notes(const json& r) {
  std::vector<std::string> lines;
  const json& pim = member(r, "pim");
  if (const json& reason = member(pim, "untrusted_reason"); reason.is_string()) {
    lines.push_back("The paper's PIM is not trusted here: " + reason.get<std::string>() + ".");
  }
  if (const json& q = member(r, "fixed_point_Q"); q.is_object()) {
    lines.push_back(
        "Q at " +
        with_uncertainty(number_at(q, "frequency_hz"), number_at(q, "frequency_uncertainty_hz")) +
        " Hz with k = " + significant(number_at(q, "k_n_per_m") / 1e3, 5) +
        " N/mm gives fn (Eq. 37).");
  }
  if (const double bias = number_at(r, "k_inf_bias_n_per_m"); std::isfinite(bias)) {
    lines.push_back(
        "The PIM's bias: the paper takes k\u221e as the high-band mean of k, which sits " +
        significant(bias / 1e3, 3) +
        " N/mm above kr + Ap\u00b2Ku (Eq. 30); the corrected PIM removes it.");
  }
  const auto source_text = [&](const char* key) {
    const json& s = member(r, key);
    const std::string text_of = s.is_string() ? s.get<std::string>() : "not given";
    return text_of == "rubber" ? std::string("the main-rubber sample") : text_of;
  };
  lines.push_back("kr from " + source_text("kr_source") + ", br from " + source_text("br_source") +
                  ".");
  if (const json& fit = member(r, "global_fit"); fit.is_object()) {
    const json& termination = member(fit, "termination");
    std::string line =
        "Global fit: " + (termination.is_string() ? termination.get<std::string>() : "") +
        ", \u03c7\u00b2/dof = " + significant(number_at(fit, "reduced_chi2"), 3) + " (" +
        significant(number_at(fit, "degrees_of_freedom"), 6) + " degrees of freedom)";
    if (member(fit, "usable") == false) line += "; not usable";
    if (member(fit, "covariance_ok") == false) line += "; no covariance";
    lines.push_back(line + ".");
    if (number_at(fit, "reduced_chi2") > 3) {
      lines.push_back(
          "\u03c7\u00b2/dof well above 1: the equivalent-linear model misses more than the "
          "noise, so the fit's \u03c3 understate the error; the diagnosis says what it misses.");
    }
  }
  Html items;
  for (const auto& line : lines)
    items += element("li", "", text(line));
  return element("ul", "class=\"notes\"", items);
}

// The membrane of a type 2 or 3 sample (the result's decoupler section).
Html decoupler_table(const json& d) {
  struct Row {
    const char* key;
    const char* label;
    const char* unit;
    double scale;
  };
  static constexpr Row kRows[] = {
      {"Ad_m2", "Ad (membrane area)", "mm\u00b2", 1e6},
      {"ld_m", "ld (fluid length)", "mm", 1e3},
      {"gap_m", "h (half-gap)", "mm", 1e3},
      {"kd_n_per_m", "kd (membrane)", "N/mm", 1e-3},
      {"kc_n_per_m", "kc (cage)", "N/mm", 1e-3},
      {"xi", "\u03be (loss)", "\u2013", 1},
      {"cb_m_per_n", "cb (membrane compliance)", "mm/N", 1e3},
      {"mm_kg", "mm (membrane mass)", "g", 1e3},
      {"cf_ns_per_m", "cf (loss in the holes)", "N\u00b7s/m", 1},
      {"cm_ns_per_m", "cm (membrane loss)", "N\u00b7s/m", 1},
  };
  const json& parameters = member(d, "parameters");
  std::vector<std::vector<Html>> rows;
  for (const Row& row : kRows) {
    const json& p = member(parameters, row.key);
    if (!p.is_object()) continue;
    const std::string status = member(p, "fitted") == false      ? "held"
                               : member(p, "determined") == true ? "determined"
                                                                 : "not determined";
    rows.push_back({text(row.label), text(row.unit),
                    text(with_uncertainty(number_at(p, "value") * row.scale,
                                          number_at(p, "uncertainty") * row.scale)),
                    text(status)});
  }
  if (rows.empty()) return {};
  return element("h3", "", text("Decoupler membrane")) +
         table({{"parameter"}, {"unit"}, {"value \u00b1 1\u03c3", true}, {"by the data"}}, rows) +
         element("p", "",
                 text("\u03c7\u00b2/dof " + significant(number_at(d, "reduced_chi2"), 3) +
                      " with the membrane, " + significant(number_at(d, "type1_reduced_chi2"), 3) +
                      " with the type 1 model alone; membrane resonance " +
                      significant(number_at(d, "membrane_resonance_hz"), 4) + " Hz."));
}

}  // namespace

Html identification_section(const ReportData& data) {
  constexpr std::string_view kTitle = "5 Identification";
  if (!data.identification) {
    return section("identification", kTitle,
                   not_available("the sample has not been identified (Identify on its page, or "
                                 "POST /api/samples/{id}/identify)"));
  }
  const db::Identification& stored = *data.identification;
  json r;
  try {
    r = json::parse(stored.result_json);
  } catch (const json::exception&) {
    return section("identification", kTitle,
                   not_available("the stored identification could not be read"));
  }
  const json& pim = member(r, "pim");
  if (!pim.is_object()) {
    return section("identification", kTitle, not_available("the stored identification has no PIM"));
  }
  const EstimateColumn pim_estimates = pim_column(pim);
  const EstimateColumn corrected = corrected_column(pim_estimates, member(r, "pim_corrected"));
  const json& fit = member(r, "global_fit");
  std::optional<EstimateColumn> fitted;
  if (fit.is_object()) fitted = fit_column(fit, pim);
  EstimateColumn reported;
  for (const char* key : kParameterRows)
    reported[key] = estimate(number_at(r, key), number_at(member(r, "uncertainty"), key));

  std::vector<Column> columns{
      {"parameter"}, {"unit"}, {"paper's PIM", true}, {"PIM, bias-corrected", true}};
  if (fitted) columns.push_back({"global fit", true});
  const json& source = member(r, "source");
  columns.push_back(
      {"reported (" + source_name(source.is_string() ? source.get<std::string>() : "") + ")",
       true});
  std::vector<std::vector<Html>> rows;
  for (const char* key : kParameterRows) {
    const DisplayUnit u = display_unit(key);
    std::vector<Html> row{text(u.label), text(u.unit), estimate_cell(pim_estimates, key),
                          estimate_cell(corrected, key)};
    if (fitted) row.push_back(estimate_cell(*fitted, key));
    row.push_back(element("strong", "", estimate_cell(reported, key)));
    rows.push_back(std::move(row));
  }
  Html body =
      element("p", "class=\"lead\"",
              text("Identification " + id_text(stored.id) + " (" + stored.method + ") of " +
                   people_time(stored.created_at) + "; each value \u00b1 one standard deviation."));
  body += table(columns, rows) + identification_notes(r) + decoupler_table(member(r, "decoupler"));
  return section("identification", kTitle, body);
}

}  // namespace hem::server::services::report
