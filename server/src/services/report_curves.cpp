// The report's curves, as the sample page plots them (the five properties, a curve per
// amplitude, the fixed points ringed, the latest model dashed, a logarithmic frequency axis),
// and the fixed points P Q R S T with their uncertainties.

#include <string>
#include <utility>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/support/error.hpp"
#include "hem_server/core_json.hpp"
#include "hem_server/property_plot.hpp"
#include "hem_server/svg_plot.hpp"
#include "services/display_numbers.hpp"
#include "services/report_sections.hpp"
#include "services/sample_plot.hpp"

namespace hem::server::services::report {
namespace {

// The page's order of the tabs (web/js/format.js), and the paper's order of the fixed points.
constexpr Property kPlotOrder[] = {Property::modulus, Property::inphase, Property::quadrature,
                                   Property::loss_angle, Property::damping};
constexpr Property kFixedPointOrder[] = {Property::modulus, Property::inphase, Property::loss_angle,
                                         Property::quadrature, Property::damping};

std::string display_unit_of(Property property) {
  switch (property) {
    case Property::loss_angle:
      return "deg";
    case Property::damping:
      return "N\u00b7s/mm";
    default:
      return "N/mm";
  }
}

std::string property_symbol(Property property) {
  switch (property) {
    case Property::modulus:
      return "K";
    case Property::inphase:
      return "k";
    case Property::quadrature:
      return "k'";
    case Property::loss_angle:
      return "\u03c6";
    case Property::damping:
      return "b";
  }
  return "?";
}

Html model_line(const ReportData& data, const SamplePlots& plots) {
  std::string line;
  if (data.model && !plots.model_curve.empty()) {
    line = "Dashed: model " + id_text(data.model->id) + " (" + data.model->label + ", " +
           people_time(data.model->created_at) +
           "), the latest identified or adopted, as the sample page overlays it.";
  } else if (data.model) {
    line = "No model overlaid: the latest model (" + id_text(data.model->id) +
           ") could not be drawn over these curves.";
  } else if (!plots.model_curve.empty()) {
    line =
        "Dashed: the model of the sample's stored parameters (no model identified or adopted "
        "yet).";
  } else {
    line =
        "No model overlaid: none identified or adopted yet, and the stored geometry is not a "
        "whole model.";
  }
  return element("p", "class=\"lead\"", text(line));
}

Html fixed_points_table(const FixedPointReport& report) {
  std::vector<std::vector<Html>> rows;
  for (const Property property : kFixedPointOrder) {
    for (const auto& fp : report.of(property)) {
      rows.push_back({text(std::string(1, fixed_point_label(property))),
                      text(property_symbol(property)),
                      text(with_uncertainty(fp.frequency_hz, fp.frequency_uncertainty_hz)),
                      text(with_uncertainty(to_display_units(property, fp.value),
                                            to_display_units(property, fp.value_uncertainty))),
                      text(display_unit_of(property)), text(significant(fp.spread_hz, 2)),
                      text(std::to_string(fp.crossings))});
    }
  }
  if (rows.empty()) {
    return not_available(
        "no fixed point: the curves of different amplitudes do not cross (a main rubber, or a "
        "single amplitude)");
  }
  return table({{"point"},
                {"property"},
                {"f (Hz) \u00b1 1\u03c3", true},
                {"value \u00b1 1\u03c3", true},
                {"unit"},
                {"spread (Hz)", true},
                {"crossings", true}},
               rows);
}

}  // namespace

Html curve_sections(const ReportData& data, FigureNumbers& figures) {
  if (data.points.empty()) {
    return section("curves", "3 Curves", not_available("the sample has no dwells yet")) +
           section("fixed-points", "4 Fixed points", not_available("the sample has no dwells yet"));
  }
  SamplePlots plots;
  std::string fixed_points_error;
  try {
    plots = sample_plots(data.sample, data.points, data.model);
  } catch (const InvalidInput& e) {
    // Curves that have no fixed points to find are still curves.
    fixed_points_error = e.what();
    plots.sample = data.sample;
    plots.points = data.points;
    plots.model = data.model;
    plots.model_curve =
        model_curves(data.sample, data.model ? data.model->params_json : "", data.points);
  }
  Html curves = model_line(data, plots);
  for (const Property property : kPlotOrder) {
    PlotSpec spec = property_plot_spec(property_plot_input(plots, property, true));
    const FigureNumbers::Number number = figures.take();
    spec.id_prefix = number.id_prefix;
    spec.title = number.caption + ": " + spec.title;  // numbered at its top as at its foot
    curves += figure(render_svg(spec),
                     number.caption + ". " + property_axis_label(property) +
                         " against frequency (logarithmic axis): one colour per amplitude, "
                         "markers measured, dashed the model, rings the fixed points.");
  }
  Html fixed;
  if (!fixed_points_error.empty()) {
    fixed = not_available(fixed_points_error);
  } else {
    const FixedPointReport& report = plots.fixed_points;
    std::string amplitudes;
    for (const double a : report.amplitudes_m)
      amplitudes += (amplitudes.empty() ? "" : ", ") + significant(a * 1e3, 3);
    fixed = element("p", "class=\"lead\"",
                    text("Where the curves of all amplitudes (" + amplitudes + " mm) cross, in " +
                         significant(report.lo_hz, 3) + "\u2013" + significant(report.hi_hz, 3) +
                         " Hz (Fan & Lu 2007, Section 2.3); 1\u03c3 from the data's noise.")) +
            fixed_points_table(report) + element("p", "class=\"na\"", text(report.message));
  }
  return section("curves", "3 Curves", curves) + section("fixed-points", "4 Fixed points", fixed);
}

}  // namespace hem::server::services::report
