#include "hem_server/diagnosis_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

// Amplitude (mm) and frequency (Hz) to a micro-unit grid: the series of a diagnosis average
// repeated dwells of one commanded amplitude and frequency, so a stored dwell and its plotted
// point agree far closer than that.
using PointKey = std::pair<long long, long long>;
PointKey point_key(double amplitude_mm, double frequency_hz) {
  return {std::llround(amplitude_mm * 1e6), std::llround(frequency_hz * 1e6)};
}

std::string amplitude_text(double amplitude_mm) {
  std::string text = format_number(std::round(amplitude_mm * 1e4) / 1e4);
  return text.append(" mm");
}

// The quality flags of the stored dwells at each amplitude and frequency, for those with any.
std::map<PointKey, std::set<std::string>> flags_by_point(std::span<const FrfPoint> points) {
  std::map<PointKey, std::set<std::string>> flags;
  for (const auto& p : points) {
    if (p.flags.empty()) continue;
    auto& set = flags[point_key(units::m_to_mm(p.amplitude_m), p.frequency_hz)];
    set.insert(p.flags.begin(), p.flags.end());
  }
  return flags;
}

double number_of(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : std::nan("");
}

}  // namespace

std::string finding_label(std::size_t index) {
  // Printed, not "F" + to_string(): GCC 12 warns (-Wstringop-overflow, falsely) on that.
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "F%zu", index + 1);
  return buffer;
}

std::vector<PlotSpan> finding_spans(const json& findings, std::string_view property,
                                    std::span<const double> amplitudes_mm) {
  std::vector<PlotSpan> spans;
  if (!findings.is_array()) return spans;
  const auto& palette = plot_palette();
  for (std::size_t i = 0; i < findings.size(); ++i) {
    const json& f = findings[i];
    if (!f.is_object()) continue;
    const auto of = f.find("property");
    if (of != f.end() && !(of->is_string() && of->get_ref<const std::string&>() == property)) {
      continue;
    }
    PlotSpan span;
    span.x_lo = number_of(f, "lo_hz");
    span.x_hi = number_of(f, "hi_hz");
    if (!std::isfinite(span.x_lo) || !std::isfinite(span.x_hi)) continue;
    span.label = finding_label(i);
    const double amplitude = number_of(f, "amplitude_mm");
    if (std::isfinite(amplitude)) {
      span.label.append(1, ' ').append(amplitude_text(amplitude));
      for (std::size_t k = 0; k < amplitudes_mm.size(); ++k) {
        if (point_key(amplitudes_mm[k], 0) == point_key(amplitude, 0)) {
          span.color = palette[k % palette.size()];
          break;
        }
      }
    }
    const auto text = f.find("text");
    span.note = span.label + (text != f.end() && text->is_string() ? ": " + text->get<std::string>()
                                                                   : std::string());
    spans.push_back(std::move(span));
  }
  return spans;
}

PlotSpec diagnosis_residual_plot_spec(const json& result, std::string_view property,
                                      std::span<const FrfPoint> points) {
  PlotSpec spec;
  // Short enough for the plot's width with the longest effect id.
  const std::string cause = result.value("cause", "none");
  spec.title = std::string("Residuals of ") + (property == "k" ? "k" : "k'") +
               ": the paper's model (dashed), " +
               (cause == "none" ? std::string("no cause named") : "with " + cause);
  spec.x_label = "frequency (Hz)";
  spec.y_label = "(model - measured) / uncertainty";
  const auto& palette = plot_palette();
  const auto flags = flags_by_point(points);
  std::vector<double> amplitudes_mm;
  for (const auto& s : result.at("series")) {
    if (s.at("property").get<std::string>() != property) continue;
    const auto& f = s.at("frequency_hz");
    const auto& measured = s.at("measured");
    const auto& sigma = s.at("uncertainty");
    const double amplitude_mm = s.at("amplitude_mm").get<double>();
    PlotSeries before, after;
    const std::string amplitude = format_number(amplitude_mm) + " mm";
    before.label = amplitude + " before";
    after.label = amplitude + " after";
    before.color = after.color = palette[amplitudes_mm.size() % palette.size()];
    amplitudes_mm.push_back(amplitude_mm);
    before.dashed = true;
    before.markers = true;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double frequency = f[i].get<double>();
      const double u = sigma[i].get<double>();
      const double residual_before =
          (s.at("baseline")[i].get<double>() - measured[i].get<double>()) / u;
      before.points.emplace_back(frequency, residual_before);
      after.points.emplace_back(
          frequency, (s.at("extended")[i].get<double>() - measured[i].get<double>()) / u);
      // A flagged dwell: crossed where its point sits before the extension (the dots).
      if (const auto it = flags.find(point_key(amplitude_mm, frequency)); it != flags.end()) {
        std::string note = amplitude + ", " + format_number(frequency) + " Hz:";
        for (const auto& flag : it->second)
          note += (note.back() == ':' ? " " : ", ") + flag;
        spec.marks.push_back({frequency, residual_before, std::move(note)});
      }
    }
    spec.series.push_back(std::move(before));
    spec.series.push_back(std::move(after));
  }
  if (spec.series.empty())
    throw NotFound("the diagnosis has no series of " + std::string(property));
  // A logarithmic frequency axis where the band spans more than a decade and a bit (Table 3:
  // 2-200 Hz), as the dashboard's own charts of the diagnosis have it.
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& s : spec.series) {
    for (const auto& [f, r] : s.points) {
      if (f > 0) lo = std::min(lo, f), hi = std::max(hi, f);
    }
  }
  spec.log_x = hi / lo > 20;
  if (const auto findings = result.find("findings"); findings != result.end()) {
    spec.spans = finding_spans(*findings, property, amplitudes_mm);
  }
  spec.spans_label = "finding (band)";
  spec.marks_label = "flagged dwell";
  return spec;
}

}  // namespace hem::server
