// The one formatter of quantities for people (display_quantity.hpp): values in display units
// with sensible digits and no exponent for ordinary sizes, σ to two significant digits with the
// value to the same place, ranges low to high, and a display unit for every parameter hem has.

#include "hem/model/display_quantity.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "hem/model/params.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

// Whether `text` holds a C exponent ("1.4e+05", "9.8e-06"): what a person cannot read.
bool display_has_c_exponent(const std::string& text) {
  for (std::size_t i = 1; i + 2 < text.size(); ++i) {
    if ((text[i] == 'e' || text[i] == 'E') &&
        std::isdigit(static_cast<unsigned char>(text[i - 1])) &&
        (text[i + 1] == '+' || text[i + 1] == '-') &&
        std::isdigit(static_cast<unsigned char>(text[i + 2])))
      return true;
  }
  return false;
}

TEST(DisplayQuantity, NumbersHaveSignificantDigitsAndNoExponentForOrdinarySizes) {
  EXPECT_EQ(display_number(0.00029, 2), "0.00029");
  EXPECT_EQ(display_number(140000, 2), "140000");
  EXPECT_EQ(display_number(1234567, 3), "1230000");  // the digits past the significant ones
  EXPECT_EQ(display_number(217.843, 4), "217.8");
  EXPECT_EQ(display_number(0.05, 3), "0.05");  // no trailing zeros
  EXPECT_EQ(display_number(9.996, 3), "10");   // rounding carries into the next digit
  EXPECT_EQ(display_number(-1, 4), "-1");
  EXPECT_EQ(display_number(-0.0004, 1), "-0.0004");
  EXPECT_EQ(display_number(0), "0");
  // Beyond 1e-4 .. 1e9 a power of ten is factored out, in superscript.
  EXPECT_EQ(display_number(2.9e-5, 2), "2.9 × 10⁻⁵");
  EXPECT_EQ(display_number(1.234e10, 3), "1.23 × 10¹⁰");
  EXPECT_EQ(display_number(std::numeric_limits<double>::quiet_NaN()), "n/a");
  EXPECT_EQ(display_number(std::numeric_limits<double>::infinity()), "∞");
}

TEST(DisplayQuantity, ValuesInTheirDisplayUnit) {
  EXPECT_EQ(format_value(display_quantity("kr_n_per_m"), 217843.0), "218 N/mm");
  EXPECT_EQ(format_value(display_quantity("kr_n_per_m"), 217843.0, 5), "217.84 N/mm");
  EXPECT_EQ(format_value(display_quantity("Ku_n_per_m5"), 40.1e9), "40.1 GN/m⁵");
  EXPECT_EQ(format_value(display_quantity("Ap_m2"), 2.88947e-3, 4), "2889 mm²");
  EXPECT_EQ(format_value(display_quantity("entrained_air.V0_m3"), 4.7e-3, 2), "4700 cm³");
  EXPECT_EQ(format_value(display_quantity("chamber_wall_damping.cu_pa_s_per_m3"), 1.4e5, 2),
            "0.14 MPa·s/m³");
  EXPECT_EQ(format_value(display_quantity("force_sensor_lag.tau_s"), 3.8e-6, 2), "3.8 µs");
  EXPECT_EQ(format_value(display_quantity("test_drift.stiffness_fall"), 0.031), "3.1 %");
  // A pure number has no unit.
  EXPECT_EQ(format_value(display_quantity("Df"), 1.234), "1.23");
  EXPECT_EQ(format_value(display_quantity("decoupler.xi"), 40), "40");
}

TEST(DisplayQuantity, SigmaToTwoDigitsAndTheValueToTheSamePlace) {
  const auto kl = display_quantity("lower_chamber_compliance.Kl_n_per_m5");
  EXPECT_EQ(format_value(kl, 260e6, 780e6), "0.26 ± 0.78 GN/m⁵");
  const auto kr = display_quantity("kr_n_per_m");
  EXPECT_EQ(format_value(kr, 217843.0, 523.0), "217.84 ± 0.52 N/mm");
  EXPECT_EQ(format_value(kr, 217843.0, 7890.0), "217.8 ± 7.9 N/mm");
  EXPECT_EQ(format_value(kr, 217843.0, 78900.0), "218 ± 79 N/mm");
  EXPECT_EQ(format_value(kr, 217843.0, 789000.0), "220 ± 790 N/mm");  // σ's place is tens
  // σ 0.996 is 1.0 to two digits: the value to one decimal, not two.
  EXPECT_EQ(format_value(kr, 217843.0, 996.0), "217.8 ± 1.0 N/mm");
  EXPECT_EQ(format_value(display_quantity("entrained_air.V0_m3"), 12.3e-6, 45e-6), "12 ± 45 cm³");
  // The paper's br in its N·s/mm: σ's place in the millionths, still written out.
  EXPECT_EQ(format_value(display_quantity("br_ns_per_m"), 80.381, 0.034),
            "0.080381 ± 0.000034 N·s/mm");
  // A value that rounds to zero has no sign.
  EXPECT_EQ(format_value(display_quantity("Df"), -0.001, 0.5), "0.00 ± 0.50");
  // Beyond the ordinary sizes both share one power of ten.
  EXPECT_EQ(format_value(display_quantity("Df"), 3e-8, 1e-9), "(3.00 ± 0.10) × 10⁻⁸");
  // No σ to give (held by a bound, undetermined): the value alone.
  EXPECT_EQ(format_value(kr, 217843.0, std::numeric_limits<double>::quiet_NaN()), "218 N/mm");
  EXPECT_EQ(format_value(kr, 217843.0, std::numeric_limits<double>::infinity()), "218 N/mm");
  EXPECT_EQ(format_value(kr, 217843.0, 0.0), "218 N/mm");
  EXPECT_EQ(format_value(kr, 217843.0, 0.0, 5), "217.84 N/mm");
  EXPECT_EQ(format_named(kl, 260e6, 780e6), "Kl = 0.26 ± 0.78 GN/m⁵");
  EXPECT_EQ(format_named(display_quantity("drive_point_mass.mr_kg"), 0.0397), "mr = 39.7 g");
  EXPECT_EQ(format_named(display_quantity("drive_point_mass.mr_kg"), 0.039987, 4.2e-6),
            "mr = 39.9870 ± 0.0042 g");
}

TEST(DisplayQuantity, RangesLowToHigh) {
  const auto v0 = display_quantity("entrained_air.V0_m3");
  // Entrained air's size falls as the effect grows: its realistic ends come high first.
  EXPECT_EQ(format_range(v0, 4.9e-5, 9.8e-6), "9.8-49 cm³");
  EXPECT_EQ(format_range(v0, 9.8e-6, 4.9e-5), "9.8-49 cm³");
  EXPECT_EQ(format_range(display_quantity("drive_point_mass.mr_kg"), 0.1, 0.01), "10-100 g");
  const DisplayQuantity fall{"a", "1", "%", 0.01};
  EXPECT_EQ(format_range(fall, 0.05, -0.03), "-3 to 5 %");
  EXPECT_EQ(format_range(fall, 0.05, 0.05), "5 %");
}

// Every parameter a fit or a report can name has a label and a display unit: the catalogue's
// effect parameters (as the fits name them, <effect>.<key>) and every base parameter.
TEST(DisplayQuantity, EveryCatalogueAndBaseParameterHasADisplayUnit) {
  int effect_parameters = 0;
  for (const auto& effect : effect_catalogue()) {
    for (const auto& p : effect.parameters) {
      const std::string key = std::string(effect.id) + "." + std::string(p.key);
      SCOPED_TRACE(key);
      const auto q = find_display_quantity(key);
      ASSERT_TRUE(q.has_value());
      EXPECT_FALSE(q->label.empty());
      EXPECT_FALSE(q->unit_si.empty());
      EXPECT_FALSE(q->unit_display.empty());
      EXPECT_GT(q->display_scale, 0);
      // Its typical range reads without an exponent.
      const std::string range = format_range(*q, p.typical_low_si, p.typical_high_si);
      EXPECT_FALSE(display_has_c_exponent(range)) << range;
      EXPECT_EQ(range.find("×"), std::string::npos) << range;
      ++effect_parameters;
    }
  }
  EXPECT_GE(effect_parameters, 25);
  const auto base = base_display_quantities();
  ASSERT_GE(base.size(), params_keys().size());
  for (std::size_t i = 0; i < params_keys().size(); ++i) {
    SCOPED_TRACE(std::string(params_keys()[i]));
    EXPECT_EQ(base[i].key, params_keys()[i]) << "in the order of hem-params";
    const auto q = find_display_quantity(params_keys()[i]);
    ASSERT_TRUE(q.has_value());
    EXPECT_FALSE(q->label.empty());
    EXPECT_FALSE(q->unit_si.empty());
    EXPECT_FALSE(q->unit_display.empty());
    EXPECT_GT(q->display_scale, 0);
  }
  // The paper's sample 1, every base parameter as a person reads it: no exponent.
  const PartialMountParams sample = to_partial(test::sample1());
  for (const auto key : params_keys()) {
    const std::string text = format_named(display_quantity(key), *field_by_key(sample, key));
    EXPECT_FALSE(display_has_c_exponent(text)) << text;
    EXPECT_EQ(text.find("×"), std::string::npos) << text;
  }
  EXPECT_EQ(format_named(display_quantity("Ku_n_per_m5"), test::sample1().Ku_n_per_m5),
            "Ku = 40.1 GN/m⁵");
  for (const auto key : {"fn_hz", "k_inf_n_per_m", "li_equivalent_m"})
    EXPECT_TRUE(find_display_quantity(key).has_value()) << key;
}

TEST(DisplayQuantity, RefusesAKeyItDoesNotKnow) {
  EXPECT_FALSE(find_display_quantity("gremlins_kg").has_value());
  EXPECT_FALSE(find_display_quantity("entrained_air.gremlins").has_value());
  EXPECT_FALSE(find_display_quantity("gremlins.V0_m3").has_value());
  try {
    (void)display_quantity("gremlins_kg");
    ADD_FAILURE() << "an unknown key was given a unit";
  } catch (const NotFound& e) {
    EXPECT_TRUE(test::contains(e.what(), "gremlins_kg")) << e.what();
  }
}

}  // namespace
}  // namespace hem
