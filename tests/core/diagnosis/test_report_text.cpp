// How the diagnosis's sizes read (display_quantity.hpp). The texts of real reports are checked
// where the diagnosis tests make them (report_text_checks.hpp, test_diagnosis.cpp).

#include <string>
#include <vector>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/effect_catalogue.hpp"
#include "hem_test.hpp"
#include "report_text_checks.hpp"

namespace hem {
namespace {

// Every candidate and nuisance says how its size reads; the sizes that are one of the effect's
// parameters read in that parameter's display unit.
TEST(ReportText, EveryCandidatesSizeHasALabelAndUnits) {
  std::vector<EffectCandidate> all(effect_candidates().begin(), effect_candidates().end());
  all.insert(all.end(), nuisance_candidates().begin(), nuisance_candidates().end());
  EXPECT_EQ(all.size(), effect_catalogue().size());
  int parameters = 0;
  for (const auto& c : all) {
    SCOPED_TRACE(std::string(c.id));
    const auto& q = c.magnitude_quantity;
    EXPECT_FALSE(q.label.empty());
    EXPECT_FALSE(q.unit_si.empty());
    EXPECT_FALSE(q.unit_display.empty());
    EXPECT_GT(q.display_scale, 0);
    if (const auto parameter =
            find_display_quantity(std::string(c.id) + "." + std::string(c.magnitude_name))) {
      EXPECT_EQ(q.unit_display, parameter->unit_display);
      EXPECT_EQ(q.display_scale, parameter->display_scale);
      EXPECT_EQ(q.label, parameter->label);
      ++parameters;
    }
  }
  // mr, Kl, cu, V0, the lag's τ and the channel filter's: the sizes that are a parameter of
  // their effect.
  EXPECT_EQ(parameters, 6);
}

// The check the diagnosis tests apply to their reports' texts finds what the issue saw.
TEST(ReportText, TheCheckFindsSiKeysAndExponents) {
  EXPECT_EQ(test::unreadable_in("drive_point_mass: mr_kg above 0.00029 would"), "mr_kg");
  EXPECT_EQ(test::unreadable_in("cu_pa_s_per_m3 above 1.4e+05"), "cu_pa_s_per_m3");
  EXPECT_EQ(test::unreadable_in("(realistic 4.9e-05-9.8e-06)"), "9e-0");
  EXPECT_EQ(test::unreadable_in("Kl_n_per_m5 = 260000000"), "Kl_n_per_m5");
  EXPECT_EQ(test::unreadable_in("force_sensor_lag: tau_s above"), "tau_s");
  // Effect ids and display units are what a person reads.
  EXPECT_EQ(test::unreadable_in("drive_point_mass: mr above 0.29 g would have been named in "
                                "these data (realistic 10-100 g); force_sensor_lag: τ above "
                                "3.8 µs; entrained_air: V0 below 4700 cm³"),
            "");
}

}  // namespace
}  // namespace hem
