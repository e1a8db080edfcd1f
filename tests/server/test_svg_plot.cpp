// SVG plots: valid XML, deterministic, nice ticks, one path per curve, labelled fixed points.

#include "hem_server/svg_plot.hpp"

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/property_plot.hpp"
#include "hem_test.hpp"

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
