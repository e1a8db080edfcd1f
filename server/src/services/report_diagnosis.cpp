// The report's latest diagnosis, as the sample page's card shows it: the cause named (or why
// none), the gain on held-out data, the summary, what the paper's model gets wrong (the
// findings, F1, F2, ... as on the plots), the notes, and the residual plots of k and k' with the
// findings' bands shaded and the flagged dwells crossed.

#include <cmath>
#include <string>
#include <vector>

#include "hem/support/error.hpp"
#include "hem_server/diagnosis_plot.hpp"
#include "hem_server/svg_plot.hpp"
#include "services/display_numbers.hpp"
#include "services/report_sections.hpp"

namespace hem::server::services::report {
namespace {

using nlohmann::json;

std::string string_at(const json& object, const char* key) {
  if (!object.is_object()) return {};
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

Html headline(const json& r) {
  const std::string cause = string_at(r, "cause");
  if (cause.empty() || cause == "none") {
    const auto within = r.find("within_noise");
    const bool beyond_noise = within != r.end() && *within == false;
    return element("p", "class=\"cause\"",
                   text(beyond_noise ? "No cause named: an unexplained misfit beyond the noise, "
                                       "not attributable to an effect of the catalogue."
                                     : "No cause named: the paper's model explains the data "
                                       "within the measurement noise."));
  }
  std::string line = "Cause: " + effect_label(cause) + " (" + cause + ")";
  if (const auto causes = r.find("causes"); causes != r.end() && causes->is_array()) {
    std::string others;
    for (const auto& c : *causes) {
      if (!c.is_string() || c == cause) continue;
      others += (others.empty() ? "" : ", ") + effect_label(c.get<std::string>()) + " (" +
                c.get<std::string>() + ")";
    }
    if (!others.empty()) line += " together with " + others;
  }
  return element("p", "class=\"cause\"", text(line));
}

Html gain_line(const json& r) {
  const auto rms = [&](const char* model) {
    const auto it = r.find(model);
    return it == r.end() ? std::nan("") : number_at(*it, "heldout_rms");
  };
  return element(
      "p", "",
      text("Gain \u00d7" + significant(number_at(r, "gain"), 3) +
           ": held-out RMS (in units of the measurement's \u03c3) of the paper's model " +
           significant(rms("baseline"), 3) + ", of the extended model " +
           significant(rms("extended"), 3) + "."));
}

Html text_list(const json& items, const char* list_class, bool numbered) {
  Html list;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const json& item = items[i];
    const std::string line = item.is_string() ? item.get<std::string>() : string_at(item, "text");
    list += element("li", "", text((numbered ? finding_label(i) + " \u2014 " : "") + line));
  }
  const std::string attributes = "class=\"" + std::string(list_class) + "\"";
  return element(numbered ? "ol" : "ul", attributes, list);
}

}  // namespace

Html diagnosis_section(const ReportData& data, FigureNumbers& figures) {
  constexpr std::string_view kTitle = "6 Diagnosis";
  if (!data.diagnosis) {
    return section("diagnosis", kTitle,
                   not_available("the sample has not been diagnosed (Diagnose on its page, or "
                                 "POST /api/samples/{id}/diagnose)"));
  }
  const db::Diagnosis& stored = *data.diagnosis;
  json r;
  try {
    r = json::parse(stored.result_json);
  } catch (const json::exception&) {
    return section("diagnosis", kTitle, not_available("the stored diagnosis could not be read"));
  }
  if (!r.is_object()) {
    return section("diagnosis", kTitle, not_available("the stored diagnosis could not be read"));
  }
  Html body =
      element("p", "",
              text("Diagnosis " + id_text(stored.id) + " of " + people_time(stored.created_at) +
                   ": the paper's model and each effect of the catalogue fitted on part "
                   "of the data, scored on the rest (docs/diagnosis.md)."));
  body += headline(r) + gain_line(r);
  if (const std::string summary = string_at(r, "summary"); !summary.empty()) {
    body += element("p", "", text(summary));
  }
  const auto findings = r.find("findings");
  body += element("h3", "", text("What the model gets wrong"));
  if (findings != r.end() && findings->is_array() && !findings->empty()) {
    body += text_list(*findings, "findings", true);
  } else {
    body += element("p", "", text("No finding: nothing beyond the noise in any band."));
  }
  if (const auto notes = r.find("notes");
      notes != r.end() && notes->is_array() && !notes->empty()) {
    body += element("h3", "", text("Notes")) + text_list(*notes, "notes", false);
  }
  for (const std::string property : {"k", "k2"}) {
    try {
      PlotSpec spec = diagnosis_residual_plot_spec(r, property, data.points);
      const FigureNumbers::Number number = figures.take();
      spec.id_prefix = number.id_prefix;
      spec.title = number.caption + ": " + spec.title;
      std::string located;
      for (const auto& span : spec.spans)
        located += (located.empty() ? "" : ", ") + span.label.substr(0, span.label.find(' '));
      body += figure(render_svg(spec),
                     number.caption + ". Residuals of " + (property == "k" ? "k" : "k'") +
                         " over their uncertainty, per amplitude: dashed with dots the paper's "
                         "model, solid the extended one; shaded " +
                         (located.empty() ? std::string("nothing (no finding located in it)")
                                          : "the findings " + located) +
                         "; crosses the dwells with quality flags.");
    } catch (const NotFound&) {
      body += not_available("the diagnosis has no series of " + property);
    } catch (const json::exception&) {
      body += not_available("the stored diagnosis's series of " + property + " could not be read");
    }
  }
  return section("diagnosis", kTitle, body);
}

}  // namespace hem::server::services::report
