#pragma once
// A stored sample's plots as its page shows them, for GET /api/samples/{id}/plots/... and the
// sample's report alike: the measured curves, their fixed points, and the model overlaid (the
// sample's latest model, identified or adopted, else its geometry where that is complete).

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem_db/records.hpp"
#include "hem_server/property_plot.hpp"

namespace hem::server::services {

// Model curves for a sample's plots: its latest model (hem-params JSON text) if it has one, else
// its geometry where that is complete; empty when neither is a usable model.
std::vector<FrfPoint> model_curves(const db::Sample& sample, const std::string& latest_model_json,
                                   std::span<const FrfPoint> measured);

// What every plot of one sample draws, read and computed once.
struct SamplePlots {
  db::Sample sample;
  std::vector<FrfPoint> points;       // every dwell, by run then position
  std::optional<db::Model> model;     // the latest model, if any
  std::vector<FrfPoint> model_curve;  // model_curves() of it
  FixedPointReport fixed_points;
};

// `points`: the sample's (not empty). The fixed points as find_fixed_points finds them (which
// throws InvalidInput for curves it cannot take, as the plot route answers).
SamplePlots sample_plots(db::Sample sample, std::vector<FrfPoint> points,
                         std::optional<db::Model> latest_model);

// The plot of one property, titled with the sample's name.
PropertyPlotInput property_plot_input(const SamplePlots& plots, Property property, bool log_x);

}  // namespace hem::server::services
