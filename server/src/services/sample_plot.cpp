#include "services/sample_plot.hpp"

#include <nlohmann/json.hpp>
#include <utility>

#include "hem/support/error.hpp"
#include "hem_server/effects_json.hpp"
#include "hem_server/params_json.hpp"

namespace hem::server::services {

// model_overlay: every measured amplitude on a dense grid over the measured band.
std::vector<FrfPoint> model_curves(const db::Sample& sample, const std::string& latest_model_json,
                                   std::span<const FrfPoint> measured) {
  std::optional<MountParams> params;
  try {
    if (!latest_model_json.empty()) {
      params =
          params_from_json(nlohmann::json::parse(latest_model_json), "model").params.complete();
    }
    PartialMountParams geometry = sample.geometry;
    if (!sample.effects_json.empty()) {
      geometry.effects = effects_from_json(nlohmann::json::parse(sample.effects_json), "effects");
    }
    if (!params && geometry.missing_keys().empty()) params = geometry.complete();
  } catch (const InvalidInput&) {
    return {};
  }
  if (!params) return {};
  return model_overlay(*params, measured);
}

SamplePlots sample_plots(db::Sample sample, std::vector<FrfPoint> points,
                         std::optional<db::Model> latest_model) {
  SamplePlots plots;
  plots.fixed_points = find_fixed_points(points);
  plots.model_curve = model_curves(sample, latest_model ? latest_model->params_json : "", points);
  plots.sample = std::move(sample);
  plots.points = std::move(points);
  plots.model = std::move(latest_model);
  return plots;
}

PropertyPlotInput property_plot_input(const SamplePlots& plots, Property property, bool log_x) {
  PropertyPlotInput input;
  input.property = property;
  input.title = plots.sample.name;
  input.measured = plots.points;
  input.model = plots.model_curve;
  input.fixed_points = &plots.fixed_points;
  input.log_x = log_x;
  return input;
}

}  // namespace hem::server::services
