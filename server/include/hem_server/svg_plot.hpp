#pragma once
// A small, deterministic SVG plot: curves and markers against a linear or logarithmic x axis,
// nice tick values, a legend, axis labels with units, labelled annotations (the fixed points).
// The same inputs give the same bytes, so plots can be cached, diffed and tested.

#include <string>
#include <utility>
#include <vector>

namespace hem::server {

struct PlotSeries {
  std::string label;                              // legend text
  std::string color;                              // CSS colour; empty: the next of the palette
  std::vector<std::pair<double, double>> points;  // (x, y), sorted by x for lines
  bool line = true;                               // join the points
  bool markers = false;                           // draw a marker at each point
  bool dashed = false;                            // a dashed line (model curves over data)
};

struct PlotAnnotation {
  std::string label;  // e.g. "Q"
  double x = 0, y = 0;
  std::string note;  // tooltip text (e.g. "Q 16.50 Hz, 540.1 N/mm")
};

struct PlotSpec {
  std::string title;
  std::string x_label;  // with unit, e.g. "frequency (Hz)"
  std::string y_label;  // with unit
  bool log_x = false;
  int width = 800, height = 500;
  std::vector<PlotSeries> series;
  std::vector<PlotAnnotation> annotations;
};

// Throws InvalidInput for a spec that cannot be drawn (no finite point, log axis with x <= 0).
std::string render_svg(const PlotSpec& spec);

// Tick values covering [lo, hi] at 1, 2 or 5 times a power of ten, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// Decades and their 2 and 5 multiples within [lo, hi] (lo > 0).
std::vector<double> log_ticks(double lo, double hi);

// The palette used for series without a colour (Okabe-Ito, readable by colour-blind people and
// when printed in grey by lightness).
const std::vector<std::string>& plot_palette();

}  // namespace hem::server
