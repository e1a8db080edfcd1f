#include "hem_server/svg_plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"

namespace hem::server {
namespace {

// Text as XML 1.0 character data: markup escaped, ill-formed UTF-8 and the control characters
// XML does not allow even as references (all below U+0020 but tab, line feed and return) as
// U+FFFD, so that a sample named "a\x01b" still gives a document every parser reads.
std::string escape(std::string_view raw) {
  const std::string text = to_valid_utf8(raw);
  std::string out;
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      out.append("\xEF\xBF\xBD");
      continue;
    }
    switch (c) {
      case '&':
        out.append("&amp;");
        break;
      case '<':
        out.append("&lt;");
        break;
      case '>':
        out.append("&gt;");
        break;
      case '"':
        out.append("&quot;");
        break;
      case '\'':
        out.append("&apos;");
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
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
  svg << "<defs><clipPath id=\"frame\"><rect x=\"" << px(ax.pixel_lo) << "\" y=\""
      << px(ay.pixel_hi) << "\" width=\"" << px(ax.pixel_hi - ax.pixel_lo) << "\" height=\""
      << px(ay.pixel_lo - ay.pixel_hi) << "\"/></clipPath></defs>\n";
  std::size_t next_colour = 0;
  std::vector<std::string> colours;
  for (const auto& s : spec.series) {
    const std::string colour =
        s.color.empty() ? plot_palette()[next_colour++ % plot_palette().size()] : s.color;
    colours.push_back(colour);
    svg << "<g class=\"series\" clip-path=\"url(#frame)\"><title>" << escape(s.label)
        << "</title>\n";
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
  svg << "</svg>\n";
  return svg.take();
}

}  // namespace hem::server
