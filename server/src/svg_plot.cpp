#include "hem_server/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem_server/markup_text.hpp"

namespace hem::server {
namespace {

// Stored text in the plot (titles, labels, tooltips): markup_text.hpp.
std::string escape(std::string_view raw) {
  return escape_markup(raw);
}

// The SVG text in one string. A plot of a Table 3 sample with its model has about 3,300
// numbers: through an ostringstream (locale, sentries) with snprintf for each it took 0.63 ms to
// draw, with to_chars here 0.20 ms, with the same bytes.
class SvgText {
 public:
  SvgText& operator<<(std::string_view text) {
    out_.append(text);
    return *this;
  }
  SvgText& operator<<(char c) {
    out_.push_back(c);
    return *this;
  }
  SvgText& operator<<(int v) {
    char buffer[16];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    out_.append(buffer, end);
    return *this;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// Coordinates at 0.01 px: deterministic and small ("%.2f", which to_chars matches exactly).
struct Px {
  double v;
};
Px px(double v) {
  return {v};
}
SvgText& operator<<(SvgText& svg, Px p) {
  char buffer[400];  // the widest double in fixed notation has 309 digits before the point
  const auto end =
      std::to_chars(buffer, buffer + sizeof buffer, p.v, std::chars_format::fixed, 2).ptr;
  return svg << std::string_view(buffer, static_cast<std::size_t>(end - buffer));
}

// A tick label with the fewest digits that tell neighbouring ticks apart.
std::string tick_label(double v, double step) {
  if (v == 0) return "0";
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  char buffer[32];
  if (std::abs(v) >= 1e5 || std::abs(v) < 1e-3) {
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  }
  return buffer;
}

struct Axis {
  double lo, hi;
  bool log;
  double pixel_lo, pixel_hi;
  double map(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return pixel_lo + t * (pixel_hi - pixel_lo);
  }
};

// The spans' shade: light enough that the curves over it stay legible, printed in grey too.
constexpr std::string_view kSpanGrey = "#888888";
constexpr std::string_view kSpanOpacity = "0.16";

// A cross of 6 px arms, black: apart from every series' dots and the fixed points' rings.
void cross(SvgText& svg, double x, double y) {
  svg << "<path class=\"mark\" d=\"M" << px(x - 6) << ',' << px(y - 6) << 'L' << px(x + 6) << ','
      << px(y + 6) << 'M' << px(x - 6) << ',' << px(y + 6) << 'L' << px(x + 6) << ',' << px(y - 6)
      << "\" stroke=\"#000000\" stroke-width=\"2\" fill=\"none\"/>";
}

// Where each span's label goes: the first of four rows at the top of the frame in which it
// overlaps no label placed before it (its width estimated at 6.5 px a character of 11 px
// text), else row i % 4. Neighbouring bands of several amplitudes keep their labels apart.
class SpanLabelRows {
 public:
  int place(double left, double right, std::size_t index) {
    for (int row = 0; row < kRows; ++row) {
      auto& taken = rows_[static_cast<std::size_t>(row)];
      const bool free = std::none_of(taken.begin(), taken.end(), [&](const auto& extent) {
        return left < extent.second + 4 && extent.first < right + 4;
      });
      if (free) {
        taken.emplace_back(left, right);
        return row;
      }
    }
    return static_cast<int>(index % kRows);
  }

 private:
  static constexpr int kRows = 4;
  std::array<std::vector<std::pair<double, double>>, kRows> rows_;
};

// Each span shaded over its band (a line where the band is one x), clipped to the frame, its
// label at the top of the frame.
void draw_spans(SvgText& svg, const PlotSpec& spec, const Axis& ax, const Axis& ay,
                const std::string& clip) {
  SpanLabelRows rows;
  for (std::size_t i = 0; i < spec.spans.size(); ++i) {
    const PlotSpan& s = spec.spans[i];
    if (!std::isfinite(s.x_lo) || !std::isfinite(s.x_hi)) continue;
    if (spec.log_x && (s.x_lo <= 0 || s.x_hi <= 0)) continue;
    const double x0 = ax.map(std::min(s.x_lo, s.x_hi)), x1 = ax.map(std::max(s.x_lo, s.x_hi));
    const std::string colour = escape(s.color.empty() ? std::string(kSpanGrey) : s.color);
    svg << "<g class=\"span\" " << clip << "><title>" << escape(s.note.empty() ? s.label : s.note)
        << "</title>";
    if (x1 > x0) {
      svg << "<rect x=\"" << px(x0) << "\" y=\"" << px(ay.pixel_hi) << "\" width=\"" << px(x1 - x0)
          << "\" height=\"" << px(ay.pixel_lo - ay.pixel_hi) << "\" fill=\"" << colour
          << "\" fill-opacity=\"" << kSpanOpacity << "\"/>";
    } else {
      svg << "<line x1=\"" << px(x0) << "\" y1=\"" << px(ay.pixel_hi) << "\" x2=\"" << px(x0)
          << "\" y2=\"" << px(ay.pixel_lo) << "\" stroke=\"" << colour
          << "\" stroke-width=\"2\" stroke-dasharray=\"2 3\"/>";
    }
    // The label inside the frame: from the band's left edge, or ending at its right one when
    // the band is in the right half (it would run into the legend).
    const bool right_half = x0 > (ax.pixel_lo + ax.pixel_hi) / 2;
    const double anchor = right_half ? x1 - 3 : x0 + 3;
    const double width = 6.5 * static_cast<double>(utf8_length(s.label));
    const int row =
        right_half ? rows.place(anchor - width, anchor, i) : rows.place(anchor, anchor + width, i);
    svg << "<text x=\"" << px(anchor) << "\" y=\"" << px(ay.pixel_hi + 14 + 14 * row)
        << "\" font-size=\"11\"" << (right_half ? " text-anchor=\"end\"" : "")
        << " fill=\"#222222\">" << escape(s.label) << "</text></g>\n";
  }
}

// The marks over everything but the legend, each with its note as tooltip.
void draw_marks(SvgText& svg, const PlotSpec& spec, const Axis& ax, const Axis& ay) {
  for (const auto& m : spec.marks) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y) || (spec.log_x && m.x <= 0)) continue;
    svg << "<g class=\"flagged\"><title>" << escape(m.note) << "</title>";
    cross(svg, ax.map(m.x), ay.map(m.y));
    svg << "</g>\n";
  }
}

}  // namespace

const std::vector<std::string>& plot_palette() {
  static const std::vector<std::string> palette{"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return palette;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(target, 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi; decade *= 10) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double t = m * decade;
      if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
    }
  }
  return ticks;
}

std::string render_svg(const PlotSpec& spec) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  const auto include = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y) || (spec.log_x && x <= 0)) return;
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  };
  for (const auto& s : spec.series) {
    for (const auto& [x, y] : s.points)
      include(x, y);
  }
  for (const auto& a : spec.annotations)
    include(a.x, a.y);
  for (const auto& m : spec.marks)
    include(m.x, m.y);
  if (!std::isfinite(x_lo)) throw InvalidInput("nothing to plot: no finite point");
  if (x_hi == x_lo) x_hi = x_lo + 1, x_lo -= 1;
  if (y_hi == y_lo) y_hi = y_lo + 1, y_lo -= 1;
  const double margin = 0.05 * (y_hi - y_lo);
  y_lo -= margin;
  y_hi += margin;
  std::vector<double> x_ticks = spec.log_x ? log_ticks(x_lo, x_hi) : nice_ticks(x_lo, x_hi, 8);
  std::vector<double> y_ticks = nice_ticks(y_lo, y_hi, 6);
  if (!spec.log_x) {
    x_lo = std::min(x_lo, x_ticks.front());
    x_hi = std::max(x_hi, x_ticks.back());
  }
  y_lo = std::min(y_lo, y_ticks.front());
  y_hi = std::max(y_hi, y_ticks.back());

  const double left = 78, right = 170, top = 44, bottom = 62;
  const Axis ax{x_lo, x_hi, spec.log_x, left, spec.width - right};
  const Axis ay{y_lo, y_hi, false, spec.height - bottom, top};
  SvgText svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width << "\" height=\""
      << spec.height << "\" viewBox=\"0 0 " << spec.width << ' ' << spec.height
      << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg << "<title>" << escape(spec.title) << "</title>\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  svg << "<text x=\"" << px(spec.width / 2.0) << "\" y=\"24\" text-anchor=\"middle\" "
      << "font-size=\"16\" font-weight=\"bold\">" << escape(spec.title) << "</text>\n";
  // Grid and ticks.
  svg << "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (const double t : x_ticks) {
    svg << "<line x1=\"" << px(ax.map(t)) << "\" y1=\"" << px(ay.pixel_hi) << "\" x2=\""
        << px(ax.map(t)) << "\" y2=\"" << px(ay.pixel_lo) << "\"/>\n";
  }
  for (const double t : y_ticks) {
    svg << "<line x1=\"" << px(ax.pixel_lo) << "\" y1=\"" << px(ay.map(t)) << "\" x2=\""
        << px(ax.pixel_hi) << "\" y2=\"" << px(ay.map(t)) << "\"/>\n";
  }
  svg << "</g>\n<g class=\"ticks\" fill=\"#222222\">\n";
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1;
  for (const double t : x_ticks) {
    svg << "<text x=\"" << px(ax.map(t)) << "\" y=\"" << px(ay.pixel_lo + 18)
        << "\" text-anchor=\"middle\">" << (spec.log_x ? tick_label(t, t) : tick_label(t, x_step))
        << "</text>\n";
  }
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1;
  for (const double t : y_ticks) {
    svg << "<text x=\"" << px(ax.pixel_lo - 8) << "\" y=\"" << px(ay.map(t) + 4)
        << "\" text-anchor=\"end\">" << tick_label(t, y_step) << "</text>\n";
  }
  svg << "</g>\n";
  // Frame and axis labels.
  svg << "<rect x=\"" << px(ax.pixel_lo) << "\" y=\"" << px(ay.pixel_hi) << "\" width=\""
      << px(ax.pixel_hi - ax.pixel_lo) << "\" height=\"" << px(ay.pixel_lo - ay.pixel_hi)
      << "\" fill=\"none\" stroke=\"#222222\"/>\n";
  svg << "<text x=\"" << px((ax.pixel_lo + ax.pixel_hi) / 2) << "\" y=\"" << px(spec.height - 18.0)
      << "\" text-anchor=\"middle\">" << escape(spec.x_label) << "</text>\n";
  svg << "<text x=\"18\" y=\"" << px((ay.pixel_lo + ay.pixel_hi) / 2)
      << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 "
      << px((ay.pixel_lo + ay.pixel_hi) / 2) << ")\">" << escape(spec.y_label) << "</text>\n";
  // Series, clipped to the frame.
  const std::string frame_id = spec.id_prefix + "frame";
  const std::string clip = "clip-path=\"url(#" + escape(frame_id) + ")\"";
  svg << "<defs><clipPath id=\"" << escape(frame_id) << "\"><rect x=\"" << px(ax.pixel_lo)
      << "\" y=\"" << px(ay.pixel_hi) << "\" width=\"" << px(ax.pixel_hi - ax.pixel_lo)
      << "\" height=\"" << px(ay.pixel_lo - ay.pixel_hi) << "\"/></clipPath></defs>\n";
  draw_spans(svg, spec, ax, ay, clip);
  std::size_t next_colour = 0;
  std::vector<std::string> colours;
  for (const auto& s : spec.series) {
    const std::string colour =
        s.color.empty() ? plot_palette()[next_colour++ % plot_palette().size()] : s.color;
    colours.push_back(colour);
    svg << "<g class=\"series\" " << clip << "><title>" << escape(s.label) << "</title>\n";
    if (s.line) {
      svg << "<path d=\"";
      bool pen_down = false;
      for (const auto& [x, y] : s.points) {
        if (!std::isfinite(x) || !std::isfinite(y) || (spec.log_x && x <= 0)) {
          pen_down = false;
          continue;
        }
        svg << (pen_down ? 'L' : 'M') << px(ax.map(x)) << ',' << px(ay.map(y));
        pen_down = true;
      }
      svg << "\" fill=\"none\" stroke=\"" << escape(colour) << "\" stroke-width=\"2\""
          << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    }
    if (s.markers) {
      for (const auto& [x, y] : s.points) {
        if (!std::isfinite(x) || !std::isfinite(y) || (spec.log_x && x <= 0)) continue;
        svg << "<circle cx=\"" << px(ax.map(x)) << "\" cy=\"" << px(ay.map(y))
            << "\" r=\"3\" fill=\"" << escape(colour) << "\"/>\n";
      }
    }
    svg << "</g>\n";
  }
  // Annotations: a ring and the label, with the note as tooltip.
  for (const auto& a : spec.annotations) {
    if (!std::isfinite(a.x) || !std::isfinite(a.y)) continue;
    const double x = ax.map(a.x), y = ay.map(a.y);
    svg << "<g class=\"annotation\"><title>" << escape(a.note.empty() ? a.label : a.note)
        << "</title><circle cx=\"" << px(x) << "\" cy=\"" << px(y)
        << "\" r=\"7\" fill=\"none\" stroke=\"#000000\" stroke-width=\"2\"/><text x=\"" << px(x + 9)
        << "\" y=\"" << px(y - 9) << "\" font-weight=\"bold\">" << escape(a.label)
        << "</text></g>\n";
  }
  draw_marks(svg, spec, ax, ay);
  // Legend.
  double legend_y = top + 8;
  const double legend_x = spec.width - right + 16;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    svg << "<g class=\"legend\"><line x1=\"" << px(legend_x) << "\" y1=\"" << px(legend_y)
        << "\" x2=\"" << px(legend_x + 24) << "\" y2=\"" << px(legend_y) << "\" stroke=\""
        << escape(colours[i]) << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << (s.line ? "" : " stroke-opacity=\"0\"")
        << "/>";
    if (s.markers) {
      svg << "<circle cx=\"" << px(legend_x + 12) << "\" cy=\"" << px(legend_y)
          << "\" r=\"3\" fill=\"" << escape(colours[i]) << "\"/>";
    }
    svg << "<text x=\"" << px(legend_x + 30) << "\" y=\"" << px(legend_y + 4) << "\">"
        << escape(s.label) << "</text></g>\n";
    legend_y += 20;
  }
  if (!spec.spans.empty()) {
    svg << "<g class=\"legend\"><rect x=\"" << px(legend_x) << "\" y=\"" << px(legend_y - 6)
        << "\" width=\"24\" height=\"12\" fill=\"" << kSpanGrey << "\" fill-opacity=\""
        << kSpanOpacity << "\"/><text x=\"" << px(legend_x + 30) << "\" y=\"" << px(legend_y + 4)
        << "\">" << escape(spec.spans_label) << "</text></g>\n";
    legend_y += 20;
  }
  if (!spec.marks.empty()) {
    svg << "<g class=\"legend\">";
    cross(svg, legend_x + 12, legend_y);
    svg << "<text x=\"" << px(legend_x + 30) << "\" y=\"" << px(legend_y + 4) << "\">"
        << escape(spec.marks_label) << "</text></g>\n";
  }
  svg << "</svg>\n";
  return svg.take();
}

}  // namespace hem::server
