#include "hem/fixed_points/fixed_points.hpp"

#include <sstream>

#include "fixed_point_stages.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/units.hpp"

namespace hem::fixed_point_stages {

void check_options(const FixedPointOptions& o) {
  if (!(o.significance_sigma >= 0) || !std::isfinite(o.significance_sigma)) {
    throw InvalidInput("fixed points: significance_sigma must be finite and non-negative");
  }
  if (o.max_coincident_points < 0 || o.min_points_per_side < 1 ||
      !(o.max_frequency_uncertainty_per_step > 0)) {
    throw InvalidInput(
        "fixed points: max_coincident_points must be non-negative, min_points_per_side and "
        "max_frequency_uncertainty_per_step positive");
  }
  if (o.fit_points_per_side < 1 || o.fit_degree < 1) {
    throw InvalidInput("fixed points: fit_points_per_side and fit_degree must be at least 1");
  }
  if (!(o.same_value_rel >= 0) || !(o.cluster_gap_rel > 0) || !(o.model_grid_step_hz > 0)) {
    throw InvalidInput(
        "fixed points: same_value_rel must be non-negative, cluster_gap_rel and "
        "model_grid_step_hz positive");
  }
}

void check_amplitude_count(std::size_t amplitudes, const FixedPointOptions& o,
                           std::string_view what) {
  if (amplitudes <= o.max_amplitudes) return;
  throw TooCostly(std::string(what) + ": " + std::to_string(amplitudes) +
                  " distinct amplitudes, more than the " + std::to_string(o.max_amplitudes) +
                  " fixed points are computed for (every pair of curves is compared: " +
                  std::to_string(amplitudes * (amplitudes - 1) / 2) +
                  " pairs); give fewer amplitudes");
}

std::string format_short(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string amplitudes_text(std::span<const double> amplitudes_m) {
  std::string text;
  for (const double a : amplitudes_m)
    text += (text.empty() ? "" : ", ") + format_short(units::m_to_mm(a));
  return text + " mm";
}

std::string counts_text(const FixedPointReport& report) {
  std::string text;
  for (const Property property : kProperties) {
    const auto& points = report.of(property);
    int crossings = 0;
    for (const auto& p : points)
      crossings += p.crossings;
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on long chains of +.
    std::ostringstream part;
    part << (text.empty() ? "" : "; ") << fixed_point_label(property) << " (" << to_string(property)
         << "): " << points.size() << (points.size() == 1 ? " point" : " points") << " from "
         << crossings << (crossings == 1 ? " crossing" : " crossings");
    if (!points.empty()) {
      part << " at";
      for (const auto& p : points)
        part << ' ' << format_short(p.frequency_hz);
      part << " Hz";
    }
    text += part.str();
  }
  return text;
}

}  // namespace hem::fixed_point_stages

namespace hem {

using namespace fixed_point_stages;

// ---- Names ----

std::string_view to_string(Property property) {
  switch (property) {
    case Property::modulus:
      return "K";
    case Property::inphase:
      return "k";
    case Property::quadrature:
      return "k2";
    case Property::loss_angle:
      return "phi";
    case Property::damping:
      return "b";
  }
  return "?";
}

Property property_from_string(std::string_view name) {
  for (const Property p : kProperties) {
    if (to_string(p) == name) return p;
  }
  throw InvalidInput("unknown property '" + std::string(name) + "' (K, k, k2, phi or b)");
}

char fixed_point_label(Property property) {
  switch (property) {
    case Property::modulus:
      return 'P';
    case Property::inphase:
      return 'Q';
    case Property::loss_angle:
      return 'R';
    case Property::quadrature:
      return 'S';
    case Property::damping:
      return 'T';
  }
  return '?';
}

double property_value(Property property, std::complex<double> K, double frequency_hz) {
  switch (property) {
    case Property::modulus:
      return std::abs(K);
    case Property::inphase:
      return K.real();
    case Property::quadrature:
      return K.imag();
    case Property::loss_angle:
      return std::arg(K);
    case Property::damping:
      return K.imag() / units::hz_to_rad_per_s(frequency_hz);  // b = k' / w (Eq. 1)
  }
  return kNaN;
}

const std::vector<FixedPoint>& FixedPointReport::of(Property property) const {
  return slot(*this, property);
}

// ---- Measured curves ----

FixedPointReport find_fixed_points(std::span<const FrfPoint> points,
                                   const FixedPointOptions& options) {
  check_options(options);
  for (std::size_t i = 0; i < points.size(); ++i)
    check_point(points[i], i);
  FixedPointReport report;
  const auto curves = group_into_curves(points, options.same_value_rel);
  check_amplitude_count(curves.size(), options, "fixed points");
  for (const auto& c : curves)
    report.amplitudes_m.push_back(c.amplitude_m);
  if (!points.empty()) {
    const auto [lo, hi] = std::minmax_element(
        points.begin(), points.end(),
        [](const FrfPoint& a, const FrfPoint& b) { return a.frequency_hz < b.frequency_hz; });
    report.lo_hz = lo->frequency_hz;
    report.hi_hz = hi->frequency_hz;
  }
  if (curves.size() < 2) {
    report.message =
        points.empty()
            ? "no points: fixed points need curves of at least two amplitudes"
            : "one amplitude only (" + amplitudes_text(report.amplitudes_m) +
                  "): fixed points are crossings of the curves of different amplitudes, so "
                  "there are none to find; measure at least two amplitudes";
    return report;
  }
  int pairs_without_common = 0;
  bool all_stated = true;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    all_stated = all_stated && !curves[i].k_sigma.empty();
    for (std::size_t j = i + 1; j < curves.size(); ++j) {
      bool common = true;
      for (const Property property : kProperties) {
        const auto series = pair_series(curves[i], curves[j], property, options.same_value_rel);
        common = series.frequency_hz.size() >= 2;
        auto found = crossings_of_series(series, property, curves[i], curves[j], options);
        report.coincident_stretches += found.coincident_stretches;
        report.shallow_crossings += found.shallow_crossings;
        report.crossings.insert(report.crossings.end(), found.crossings.begin(),
                                found.crossings.end());
      }
      if (!common) ++pairs_without_common;
    }
  }
  for (const Property property : kProperties) {
    std::vector<Crossing> of_property;
    for (const auto& c : report.crossings) {
      if (c.property == property) of_property.push_back(c);
    }
    slot(report, property) = cluster(std::move(of_property), options.cluster_gap_rel);
  }
  const std::size_t pairs = curves.size() * (curves.size() - 1) / 2;
  std::string message = std::to_string(curves.size()) + " amplitudes (" +
                        amplitudes_text(report.amplitudes_m) + "), " + std::to_string(pairs) +
                        " pairs of curves over " + format_short(report.lo_hz) + "-" +
                        format_short(report.hi_hz) + " Hz; " + counts_text(report) + ". ";
  if (report.coincident_stretches > 0) {
    message += std::to_string(report.coincident_stretches) +
               " change(s) of sign through more than " +
               std::to_string(options.max_coincident_points) +
               " points where two curves coincide within " +
               format_short(options.significance_sigma) + " sigma were not counted as crossings. ";
  }
  if (report.shallow_crossings > 0) {
    message += std::to_string(report.shallow_crossings) +
               " crossing(s) too shallow to place (frequency uncertainty over " +
               format_short(options.max_frequency_uncertainty_per_step) +
               " of the grid step: the curves run within noise of each other) were left out. ";
  }
  if (pairs_without_common > 0) {
    message += std::to_string(pairs_without_common) +
               " pair(s) of curves share fewer than two frequencies and were not compared. ";
  }
  message += all_stated ? "Uncertainties from the points' k and k' uncertainties."
                        : "Uncertainties from the scatter of local fits (the points state no "
                          "k and k' uncertainties).";
  report.message = std::move(message);
  return report;
}

}  // namespace hem
