#include "hem_server/property_plot.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "hem/io/frf_csv.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/core_json.hpp"

namespace hem::server {
namespace {

// Curves by amplitude, each sorted by frequency.
std::map<double, std::vector<std::pair<double, double>>> curves(std::span<const FrfPoint> points,
                                                                Property property) {
  std::map<double, std::vector<std::pair<double, double>>> by_amplitude;
  for (const auto& p : points) {
    by_amplitude[p.amplitude_m].emplace_back(p.frequency_hz, property_display_value(property, p));
  }
  for (auto& [amplitude, curve] : by_amplitude)
    std::sort(curve.begin(), curve.end());
  return by_amplitude;
}

std::string amplitude_label(double amplitude_m) {
  return format_number(std::round(units::m_to_mm(amplitude_m) * 1e4) / 1e4) + " mm";
}

std::string short_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

}  // namespace

std::string property_axis_label(Property property) {
  switch (property) {
    case Property::modulus:
      return "dynamic stiffness modulus K (N/mm)";
    case Property::inphase:
      return "in-phase stiffness k (N/mm)";
    case Property::quadrature:
      return "out-of-phase stiffness k' (N/mm)";
    case Property::loss_angle:
      return "loss angle \u03c6 (deg)";
    case Property::damping:
      return "equivalent damping b (N\u00b7s/mm)";
  }
  return "";
}

double property_display_value(Property property, const FrfPoint& point) {
  return to_display_units(property,
                          property_value(property, point.stiffness_n_per_m, point.frequency_hz));
}

std::vector<FrfPoint> model_overlay(const MountParams& params, std::span<const FrfPoint> measured) {
  if (measured.empty()) return {};
  // The harmonic balance: the equivalent-linear model itself without nonlinear effects, and an
  // extended model's curves (a decoupler, entrained air) with them.
  const HarmonicBalanceModel model(params);
  // Each amplitude's own band, in the order the amplitudes first appear.
  std::vector<std::pair<double, std::pair<double, double>>> bands;
  for (const auto& p : measured) {
    const auto it = std::find_if(bands.begin(), bands.end(),
                                 [&](const auto& band) { return band.first == p.amplitude_m; });
    if (it == bands.end()) {
      bands.push_back({p.amplitude_m, {p.frequency_hz, p.frequency_hz}});
    } else {
      it->second.first = std::min(it->second.first, p.frequency_hz);
      it->second.second = std::max(it->second.second, p.frequency_hz);
    }
  }
  constexpr int kSteps = 240;
  std::vector<FrfPoint> curves;
  curves.reserve(bands.size() * (kSteps + 1));
  for (const auto& [a, band] : bands) {
    const auto [lo, hi] = band;
    for (int i = 0; i <= kSteps; ++i) {
      FrfPoint point;
      point.amplitude_m = a;
      point.frequency_hz = lo + (hi - lo) * i / kSteps;
      try {
        point.stiffness_n_per_m = model.stiffness(point.frequency_hz, a);
      } catch (const NumericalFailure&) {
        continue;  // a point where the amplitudes do not converge is left out of the curve
      }
      curves.push_back(std::move(point));
    }
  }
  return curves;
}

PlotSpec property_plot_spec(const PropertyPlotInput& input) {
  PlotSpec spec;
  spec.title = input.title;
  spec.x_label = "frequency (Hz)";
  spec.y_label = property_axis_label(input.property);
  spec.log_x = input.log_x;
  // One colour per amplitude, shared by its measured and model curves.
  std::map<double, std::string> colour_of;
  const auto measured = curves(input.measured, input.property);
  const auto model = curves(input.model, input.property);
  for (const auto& [amplitude, curve] : measured) {
    colour_of.emplace(amplitude, plot_palette()[colour_of.size() % plot_palette().size()]);
  }
  for (const auto& [amplitude, curve] : model) {
    colour_of.emplace(amplitude, plot_palette()[colour_of.size() % plot_palette().size()]);
  }
  for (const auto& [amplitude, curve] : measured) {
    PlotSeries s;
    s.label = amplitude_label(amplitude);
    s.color = colour_of[amplitude];
    s.points = curve;
    s.markers = true;
    spec.series.push_back(std::move(s));
  }
  for (const auto& [amplitude, curve] : model) {
    PlotSeries s;
    s.label = "model " + amplitude_label(amplitude);
    s.color = colour_of[amplitude];
    s.points = curve;
    s.dashed = true;
    spec.series.push_back(std::move(s));
  }
  if (input.fixed_points != nullptr) {
    const std::string label(1, fixed_point_label(input.property));
    for (const auto& fp : input.fixed_points->of(input.property)) {
      const double value = to_display_units(input.property, fp.value);
      spec.annotations.push_back({label, fp.frequency_hz, value,
                                  label + ": " + short_number(fp.frequency_hz) + " Hz, " +
                                      short_number(value) + ", " + std::to_string(fp.crossings) +
                                      " crossings, spread " + short_number(fp.spread_hz) + " Hz"});
    }
  }
  return spec;
}

nlohmann::json property_plot_json(const PropertyPlotInput& input) {
  const PlotSpec spec = property_plot_spec(input);
  nlohmann::json series = nlohmann::json::array();
  for (const auto& s : spec.series) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& [x, y] : s.points)
      points.push_back({x, y});
    series.push_back({{"label", s.label},
                      {"kind", s.dashed ? "model" : "measured"},
                      {"color", s.color},
                      {"points", points}});
  }
  nlohmann::json fixed = nlohmann::json::array();
  for (const auto& a : spec.annotations) {
    fixed.push_back({{"label", a.label}, {"frequency_hz", a.x}, {"value", a.y}, {"note", a.note}});
  }
  return {{"property", to_string(input.property)},
          {"x_label", spec.x_label},
          {"y_label", spec.y_label},
          {"series", series},
          {"fixed_points", fixed}};
}

}  // namespace hem::server
