// SVG plots: valid XML, deterministic, nice ticks, one path per curve, labelled fixed points,
// shaded spans and crossed marks where the data put them.

#include "hem_server/svg_plot.hpp"

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/property_plot.hpp"
#include "hem_test.hpp"
#include "xpath_values.hpp"

namespace hem::server {
namespace {

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
    ++n;
  return n;
}

TEST(SvgPlot, NiceTicks) {
  EXPECT_EQ(nice_ticks(0, 200, 8), (std::vector<double>{0, 50, 100, 150, 200}));
  EXPECT_EQ(nice_ticks(2, 50, 6), (std::vector<double>{10, 20, 30, 40, 50}));
  EXPECT_EQ(nice_ticks(-130, 1600, 6), (std::vector<double>{0, 500, 1000, 1500}));
  EXPECT_EQ(nice_ticks(0.03, 0.11, 4), (std::vector<double>{0.04, 0.06, 0.08, 0.1}));
  EXPECT_EQ(log_ticks(2, 200), (std::vector<double>{2, 5, 10, 20, 50, 100, 200}));
}

TEST(SvgPlot, ValidDeterministicAndComplete) {
  PlotSpec spec;
  spec.title = "K <sample & \"1\">";
  spec.x_label = "frequency (Hz)";
  spec.y_label = "K (N/mm)";
  spec.series.push_back(
      {"0.4 mm", "", {{2, 210}, {10, 120}, {16, 880}, {50, 560}}, true, true, false});
  spec.series.push_back(
      {"1 mm", "", {{2, 212}, {10, 150}, {16, 725}, {50, 560}}, true, true, false});
  spec.series.push_back({"model", "", {{2, 211}, {50, 561}}, true, false, true});
  spec.annotations.push_back({"Q", 16.5, 540, "Q 16.5 Hz"});
  const std::string svg = render_svg(spec);
  EXPECT_EQ(svg, render_svg(spec));
  EXPECT_TRUE(test::is_well_formed_xml(svg)) << svg.substr(0, 400);
  EXPECT_EQ(count(svg, "<path "), 3u);                                    // one per curve
  EXPECT_EQ(count(svg, "<circle cx=") - count(svg, "r=\"7\""), 8u + 2u);  // markers + legend
  EXPECT_NE(svg.find(">Q</text>"), std::string::npos);
  EXPECT_NE(svg.find("K &lt;sample &amp; &quot;1&quot;&gt;"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  spec.log_x = true;
  EXPECT_TRUE(test::is_well_formed_xml(render_svg(spec)));
  spec.series.clear();
  spec.annotations.clear();
  EXPECT_THROW((void)render_svg(spec), InvalidInput);
}

// A span sits exactly over its band of x: its rectangle runs from the x of a marker at its low
// end to that of a marker at its high end, on a linear and a logarithmic axis; a span of one x is
// a line there; a mark is a cross centred on its point; several plots in one page keep their ids
// apart (id_prefix).
TEST(SvgPlot, SpansAndMarksSitAtTheirX) {
  for (const bool log_x : {false, true}) {
    PlotSpec spec;
    spec.title = "residuals";
    spec.log_x = log_x;
    spec.id_prefix = "fig6-";
    spec.series.push_back(
        {"0.1 mm", "", {{5, 1}, {50, -2}, {80, 0.5}, {120, 3}, {200, 1}}, true, true, false});
    spec.spans.push_back({"F1 0.1 mm", 50, 120, "#D55E00", "F1: k over-predicted <here>"});
    spec.spans.push_back({"F2", 80, 80, "", "an outlier at 80 Hz"});
    spec.marks.push_back({80, 0.5, "0.1 mm, 80 Hz: drift"});
    const std::string svg = render_svg(spec);
    ASSERT_TRUE(test::is_well_formed_xml(svg)) << svg.substr(0, 400);
    const std::string dots = "//*[local-name()='g'][@class='series']/*[local-name()='circle']";
    const std::string span = "//*[local-name()='g'][@class='span']";
    const std::string flagged = "//*[local-name()='g'][@class='flagged']";
    auto v = test::xpath_values(svg, {{"x50", "(" + dots + ")[2]/@cx"},
                                      {"x80", "(" + dots + ")[3]/@cx"},
                                      {"x120", "(" + dots + ")[4]/@cx"},
                                      {"rect x", span + "[1]/*[local-name()='rect']/@x"},
                                      {"rect width", span + "[1]/*[local-name()='rect']/@width"},
                                      {"rect fill", span + "[1]/*[local-name()='rect']/@fill"},
                                      {"label", span + "[1]/*[local-name()='text']"},
                                      {"note", span + "[1]/*[local-name()='title']"},
                                      {"line x1", span + "[2]/*[local-name()='line']/@x1"},
                                      {"line x2", span + "[2]/*[local-name()='line']/@x2"},
                                      {"cross", flagged + "/*[local-name()='path']/@d"},
                                      {"cross note", flagged + "/*[local-name()='title']"}});
    const auto number = [&](const std::string& name) {
      return v[name].empty() ? std::nan("") : std::stod(v[name]);
    };
    EXPECT_NEAR(number("rect x"), number("x50"), 0.011) << log_x;
    EXPECT_NEAR(number("rect x") + number("rect width"), number("x120"), 0.021) << log_x;
    EXPECT_EQ(v["rect fill"], "#D55E00");
    EXPECT_EQ(v["label"], "F1 0.1 mm");
    EXPECT_EQ(v["note"], "F1: k over-predicted <here>");
    // The one-frequency span: a vertical line at 80 Hz.
    EXPECT_NEAR(number("line x1"), number("x80"), 0.011);
    EXPECT_NEAR(number("line x2"), number("x80"), 0.011);
    // The cross: two strokes through the point's centre, its note the tooltip.
    const std::string& cross = v["cross"];
    ASSERT_FALSE(cross.empty());
    EXPECT_NEAR(std::stod(cross.substr(1, cross.find(',') - 1)) + 6, number("x80"), 0.011) << cross;
    EXPECT_EQ(v["cross note"], "0.1 mm, 80 Hz: drift");
    // Spans under the curves, marks over them; both in the legend; the prefixed clip path.
    EXPECT_LT(svg.find("class=\"span\""), svg.find("class=\"series\""));
    EXPECT_GT(svg.find("class=\"flagged\""), svg.find("class=\"series\""));
    EXPECT_NE(svg.find(">finding (band)</text>"), std::string::npos);
    EXPECT_NE(svg.find(">flagged dwell</text>"), std::string::npos);
    EXPECT_NE(svg.find("<clipPath id=\"fig6-frame\">"), std::string::npos);
    EXPECT_EQ(count(svg, "url(#fig6-frame)"), 3u);  // the series and the two spans
    EXPECT_EQ(count(svg, "url(#frame)"), 0u);
  }
}

TEST(SvgPlot, PropertyPlotsOfRigData) {
  RigOptions options;
  options.noise_rel = 0.01;
  const auto run = run_rig(preset("sample1").params, protocol("case1"), options);
  const auto points = estimate_frf(run.dwells);
  const auto fixed = find_fixed_points(points);
  for (const Property property : kProperties) {
    PropertyPlotInput input;
    input.property = property;
    input.title = "sample1";
    input.measured = points;
    input.fixed_points = &fixed;
    const std::string svg = render_svg(property_plot_spec(input));
    EXPECT_TRUE(test::is_well_formed_xml(svg)) << to_string(property);
    EXPECT_EQ(count(svg, "<path "), 4u) << to_string(property);  // four amplitudes
    const std::string label(1, fixed_point_label(property));
    if (!fixed.of(property).empty()) {
      EXPECT_NE(svg.find(">" + label + "</text>"), std::string::npos) << label;
    }
    const auto plot = property_plot_json(input);
    EXPECT_EQ(plot["series"].size(), 4u);
    EXPECT_EQ(plot["series"][0]["points"].size(), 25u);
  }
  ASSERT_FALSE(fixed.Q.empty());
}

}  // namespace
}  // namespace hem::server
