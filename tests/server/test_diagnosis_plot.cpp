// The residual plots of a diagnosis mark what it located: every finding of the property with a
// band (lo_hz..hi_hz) as a span labelled as the report lists it, in its amplitude's colour; a
// finding of one frequency as a line; any kind of finding, whatever else it carries; the
// sample's flagged dwells as crosses where they are plotted.

#include "hem_server/diagnosis_plot.hpp"

#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/svg_plot.hpp"
#include "hem_test.hpp"
#include "xpath_values.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

// A stored diagnosis of two amplitudes, k and k', at 10, 20, 40, 80 Hz: the model misses by
// 1 + i sigma at the i-th point before the extension, and by 0.1 sigma after.
json two_amplitude_diagnosis(json findings) {
  json series = json::array();
  for (const char* property : {"k", "k2"}) {
    for (const double amplitude : {0.1, 1.0}) {
      json s = {{"property", property},
                {"amplitude_mm", amplitude},
                {"frequency_hz", {10, 20, 40, 80}},
                {"measured", {100, 200, 300, 400}},
                {"uncertainty", {2, 2, 2, 2}}};
      s["baseline"] = {102, 204, 306, 408};
      s["extended"] = {100.2, 200.2, 300.2, 400.2};
      series.push_back(s);
    }
  }
  return {{"cause", "drive_point_mass"}, {"series", series}, {"findings", std::move(findings)}};
}

TEST(DiagnosisPlot, FindingsOfThePropertyAreItsSpans) {
  const json findings = {
      {{"property", "k"}, {"amplitude_mm", 1.0}, {"lo_hz", 20}, {"hi_hz", 80}, {"text", "k one"}},
      {{"property", "k2"}, {"amplitude_mm", 0.1}, {"lo_hz", 10}, {"hi_hz", 40}, {"text", "k2"}},
      // A kind that does not exist yet: a per-dwell outlier at one frequency, with more fields.
      {{"property", "k"},
       {"kind", "dwell_outlier"},
       {"amplitude_mm", 0.1},
       {"lo_hz", 40},
       {"hi_hz", 40},
       {"sigma", 9.5},
       {"text", "an outlier"}},
      // Located in no property: drawn on both.
      {{"lo_hz", 15}, {"hi_hz", 25}, {"text", "both"}},
      // Not located: on no plot.
      {{"property", "k"}, {"text", "the Q crossing moves"}},
  };
  const json result = two_amplitude_diagnosis(findings);
  const PlotSpec k = diagnosis_residual_plot_spec(result, "k", {});
  ASSERT_EQ(k.spans.size(), 3u);
  EXPECT_EQ(k.spans[0].label, "F1 1 mm");
  EXPECT_EQ(k.spans[0].x_lo, 20);
  EXPECT_EQ(k.spans[0].x_hi, 80);
  EXPECT_EQ(k.spans[0].color, plot_palette()[1]);  // 1 mm is the second curve
  EXPECT_EQ(k.spans[0].note, "F1 1 mm: k one");
  EXPECT_EQ(k.spans[1].label, "F3 0.1 mm");  // numbered as the report's list, not the plot's
  EXPECT_EQ(k.spans[1].x_lo, k.spans[1].x_hi);
  EXPECT_EQ(k.spans[1].color, plot_palette()[0]);
  EXPECT_EQ(k.spans[2].label, "F4");
  EXPECT_EQ(k.spans[2].color, "");  // no amplitude: grey
  const PlotSpec k2 = diagnosis_residual_plot_spec(result, "k2", {});
  ASSERT_EQ(k2.spans.size(), 2u);
  EXPECT_EQ(k2.spans[0].label, "F2 0.1 mm");
  EXPECT_EQ(k2.spans[1].label, "F4");
  // The residuals themselves: (model - measured) / uncertainty before and after.
  ASSERT_EQ(k.series.size(), 4u);
  EXPECT_NEAR(k.series[0].points[3].second, 4.0, 1e-12);
  EXPECT_NEAR(k.series[1].points[3].second, 0.1, 1e-9);
  EXPECT_FALSE(k.log_x);  // 10-80 Hz: within a decade, a linear axis
}

TEST(DiagnosisPlot, FlaggedDwellsAreCrossedWherePlotted) {
  std::vector<FrfPoint> points;
  for (const double amplitude_mm : {0.1, 1.0}) {
    for (const double f : {10.0, 20.0, 40.0, 80.0}) {
      FrfPoint p;
      p.amplitude_m = units::mm_to_m(amplitude_mm);
      p.frequency_hz = f;
      if (amplitude_mm == 1.0 && f == 20.0) p.flags = {"drift", "clipping"};
      if (amplitude_mm == 0.1 && f == 80.0) p.flags = {"high_distortion"};
      points.push_back(p);
    }
  }
  FrfPoint elsewhere;  // a flagged dwell the diagnosis did not plot
  elsewhere.amplitude_m = units::mm_to_m(0.4);
  elsewhere.frequency_hz = 20;
  elsewhere.flags = {"drift"};
  points.push_back(elsewhere);
  const PlotSpec spec =
      diagnosis_residual_plot_spec(two_amplitude_diagnosis(json::array()), "k", points);
  ASSERT_EQ(spec.marks.size(), 2u);
  EXPECT_EQ(spec.marks[0].x, 80);
  EXPECT_NEAR(spec.marks[0].y, 4.0, 1e-12);  // on the dot before the extension
  EXPECT_EQ(spec.marks[0].note, "0.1 mm, 80 Hz: high_distortion");
  EXPECT_EQ(spec.marks[1].x, 20);
  EXPECT_NEAR(spec.marks[1].y, 2.0, 1e-12);
  EXPECT_EQ(spec.marks[1].note, "1 mm, 20 Hz: clipping, drift");
  const std::string svg = render_svg(spec);
  EXPECT_TRUE(test::is_well_formed_xml(svg));
  EXPECT_EQ(test::xml_xpath(svg, "count(//*[local-name()='g'][@class='flagged'])"), "2");
  EXPECT_TRUE(spec.spans.empty());
  EXPECT_THROW((void)diagnosis_residual_plot_spec(json{{"series", json::array()}}, "k", points),
               NotFound);
}

}  // namespace
}  // namespace hem::server
