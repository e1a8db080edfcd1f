#pragma once
// The plots of a sample: one dynamic property against frequency, one curve per amplitude
// (measured points as markers joined by thin lines, the model as dashed lines), the fixed
// points marked and labelled P, Q, R, S, T; and the same series as JSON for the page.

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem_server/svg_plot.hpp"

namespace hem::server {

struct PropertyPlotInput {
  Property property = Property::modulus;
  std::string title;                               // e.g. the sample's name
  std::span<const FrfPoint> measured;              // any number of amplitudes
  std::span<const FrfPoint> model;                 // model curves on a dense grid (may be empty)
  const FixedPointReport* fixed_points = nullptr;  // measured fixed points (may be null)
  bool log_x = false;
};

// Axis label with unit of a property, e.g. "in-phase stiffness k (N/mm)".
std::string property_axis_label(Property property);
// A property's value in display units (N/mm, degrees, N s/mm).
double property_display_value(Property property, const FrfPoint& point);

// The model's curves to overlay on measured data: at every measured amplitude, the
// equivalent-linear model on a dense grid (241 frequencies) over the band measured at that
// amplitude. Empty if the params carry nonlinear effects, which that model does not describe.
std::vector<FrfPoint> model_overlay(const MountParams& params, std::span<const FrfPoint> measured);

PlotSpec property_plot_spec(const PropertyPlotInput& input);
// {"property", "x_label", "y_label", "series": [{"label", "kind", "points": [[f, v], ...]}],
//  "fixed_points": [{"label", "frequency_hz", "value"}]}
nlohmann::json property_plot_json(const PropertyPlotInput& input);

}  // namespace hem::server
