#pragma once
// A small, deterministic SVG plot: curves and markers against a linear or logarithmic x axis,
// nice tick values, a legend, axis labels with units, labelled annotations (the fixed points),
// shaded bands of x (where a diagnosis locates a finding) and marked points (flagged dwells).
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

// A band of x marked across the frame, under the curves: shaded, its label at the top of the
// frame. A band of one x (x_lo == x_hi: a finding at one frequency) is a vertical line.
struct PlotSpan {
  std::string label;  // short, drawn (e.g. "F1 0.1 mm")
  double x_lo = 0, x_hi = 0;
  std::string color;  // CSS colour; empty: grey
  std::string note;   // tooltip text (e.g. the finding's sentence)
};

// A point marked apart from the curves, over them (a dwell with quality flags): a cross.
struct PlotMark {
  double x = 0, y = 0;
  std::string note;  // tooltip text (e.g. "0.4 mm, 12 Hz: drift")
};

struct PlotSpec {
  std::string title;
  std::string x_label;  // with unit, e.g. "frequency (Hz)"
  std::string y_label;  // with unit
  bool log_x = false;
  int width = 800, height = 500;
  std::vector<PlotSeries> series;
  std::vector<PlotAnnotation> annotations;
  std::vector<PlotSpan> spans;
  std::string spans_label = "finding (band)";  // the spans' legend entry
  std::vector<PlotMark> marks;
  std::string marks_label = "flagged dwell";  // the marks' legend entry
  // Put before the document's ids (its clip path), so that several plots can be inlined in one
  // HTML page without sharing an id.
  std::string id_prefix;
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
