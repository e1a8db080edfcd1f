// The paper's printed figure numbers (GET /api/paper/figures, the Compare view's marks) are
// those of tests/data/fan-lu-2007.json, every one.

#include <string>

#include "hem/model/paper_figures.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::paper;

const PaperFigureNumber& number(std::string_view label) {
  for (const auto& n : paper_figure_numbers())
    if (n.label == label) return n;
  throw std::runtime_error("no paper figure number " + std::string(label));
}

TEST(PaperFigures, AreThePapersPrintedNumbers) {
  const auto& m = paper()["measured"];
  const auto point = [&](std::string_view label, const nlohmann::json& printed) {
    SCOPED_TRACE(std::string(label));
    const auto& n = number(label);
    EXPECT_EQ(n.from_hz, n.to_hz);
    EXPECT_EQ(n.from_hz, printed["frequency_hz"].get<double>());
    EXPECT_EQ(n.modulus_n_per_mm, printed["value_n_per_mm"].get<double>());
  };
  point("type 2 second minimum", m["type2_second_min_modulus"]);
  point("type 2 second peak", m["type2_second_peak_modulus"]);
  point("type 3 second minimum", m["type3_second_min_modulus"]);
  point("type 3 second peak", m["type3_second_peak_modulus"]);
  EXPECT_EQ(number("type 1 K∞ (50-200 Hz)").modulus_n_per_mm,
            m["type1_high_band_modulus_Kinf_n_per_mm"].get<double>());
  EXPECT_EQ(number("type 2 mean below 160 Hz").modulus_n_per_mm,
            m["type2_mean_modulus_below_160hz_n_per_mm"].get<double>());
  EXPECT_EQ(number("type 2 mean below 160 Hz").to_hz, 160);
  EXPECT_EQ(number("type 3 mean").modulus_n_per_mm, m["type3_mean_modulus_n_per_mm"].get<double>());
  EXPECT_EQ(number("main rubber Kr").modulus_n_per_mm,
            m["rubber_modulus_Kr_n_per_mm"].get<double>());
  // Every number belongs to a sample kind of the figure.
  for (const auto& n : paper_figure_numbers()) {
    EXPECT_EQ(n.figure, "5");
    EXPECT_LE(n.from_hz, n.to_hz);
    EXPECT_GT(n.modulus_n_per_mm, 0);
  }
  EXPECT_EQ(paper_figure_numbers().size(), 8u);
}

}  // namespace
}  // namespace hem
