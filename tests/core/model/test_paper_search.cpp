#include "hem/model/paper_search.hpp"

#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

TEST(PaperSearch, AgreesWithTheExactSolveWithinItsStep) {
  const EquivalentLinearModel model(preset("sample1").params);
  for (double a_mm : {0.05, 0.4, 1.0}) {
    for (double f : {4.0, 12.0, 16.0, 16.5, 20.0, 60.0, 180.0}) {
      const double a = units::mm_to_m(a_mm);
      const double exact = model.solve_fluid_amplitude(f, a).fluid_amplitude_m;
      const double step = exact * 1e-5;
      const auto search = paper_search_fluid_amplitude(model, f, a, step);
      // The search stops on the first grid point at or past the root.
      EXPECT_GE(search.fluid_amplitude_m, exact - 1e-12 * exact) << f << " Hz " << a_mm << " mm";
      EXPECT_LE(search.fluid_amplitude_m - exact, step * (1 + 1e-9))
          << f << " Hz " << a_mm << " mm";
      EXPECT_NEAR(static_cast<double>(search.steps), 1e5, 1.0);
    }
  }
}

TEST(PaperSearch, RejectsBadStepsAndGivesUp) {
  const EquivalentLinearModel model(preset("sample1").params);
  EXPECT_THROW((void)paper_search_fluid_amplitude(model, 16, 1e-3, 0), InvalidInput);
  EXPECT_THROW((void)paper_search_fluid_amplitude(model, 16, 1e-3, -1e-6), InvalidInput);
  EXPECT_THROW((void)paper_search_fluid_amplitude(model, 16, 1e-3, 1e-9, 1000), NumericalFailure);
}

}  // namespace
}  // namespace hem
