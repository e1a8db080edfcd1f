// The effect catalogue is the one description of the effects that the CLI, the REST API, the
// dashboard and docs/effects.md show: it must cover exactly the effects the model has, and
// every parameter must carry what a form needs (units, a factor, a typical range).

#include "hem/model/effect_catalogue.hpp"

#include <set>
#include <string>

#include "hem/model/effects.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

TEST(EffectCatalogue, CoversEveryEffectOfTheModelInItsOrder) {
  const auto catalogue = effect_catalogue();
  ASSERT_EQ(catalogue.size(), effect_ids().size());
  for (std::size_t i = 0; i < catalogue.size(); ++i)
    EXPECT_EQ(catalogue[i].id, effect_ids()[i]);
}

TEST(EffectCatalogue, EveryParameterHasUnitsAScaleAndATypicalRange) {
  for (const auto& effect : effect_catalogue()) {
    SCOPED_TRACE(std::string(effect.id));
    EXPECT_FALSE(effect.label.empty());
    EXPECT_FALSE(effect.summary.empty());
    EXPECT_GT(effect.text.size(), 100u) << "one paragraph";
    EXPECT_FALSE(effect.equation.empty());
    EXPECT_FALSE(effect.range.empty());
    ASSERT_FALSE(effect.parameters.empty());
    std::set<std::pair<int, std::string_view>> keys;
    for (const auto& p : effect.parameters) {
      SCOPED_TRACE(std::string(p.key));
      EXPECT_TRUE(keys.insert({p.element, p.key}).second) << "a key twice";
      EXPECT_FALSE(p.unit_si.empty());
      EXPECT_FALSE(p.unit_display.empty());
      EXPECT_GT(p.display_scale, 0);
      EXPECT_GT(p.typical_low_si, 0);
      EXPECT_LT(p.typical_low_si, p.typical_high_si);
      if (p.optional) {
        EXPECT_EQ(p.default_si, 0);
      } else {
        EXPECT_GE(p.default_si, p.typical_low_si);
        EXPECT_LE(p.default_si, p.typical_high_si);
      }
    }
  }
}

// The defaults are a model the core accepts: what the rig form sends when nothing is changed.
TEST(EffectCatalogue, DefaultsAreValidEffects) {
  Effects effects;
  const auto value = [](std::string_view id, std::string_view key) {
    for (const auto& p : effect_info(id).parameters)
      if (p.key == key && p.element <= 0) return p.default_si;
    ADD_FAILURE() << id << "." << key << " not in the catalogue";
    return 0.0;
  };
  effects.rubber_viscoelasticity = RubberViscoelasticity{
      {{value("rubber_viscoelasticity", "k_n_per_m"), value("rubber_viscoelasticity", "tau_s")}}};
  effects.drive_point_mass = DrivePointMass{value("drive_point_mass", "mr_kg")};
  effects.entrained_air = EntrainedAir{value("entrained_air", "V0_m3")};
  effects.force_sensor_lag = ForceSensorLag{value("force_sensor_lag", "tau_s")};
  EXPECT_NO_THROW(validate(effects));
}

TEST(EffectCatalogue, AnUnknownIdIsNotFoundAndTheMessageNamesTheKnownOnes) {
  try {
    effect_info("air");
    FAIL() << "no NotFound";
  } catch (const NotFound& e) {
    EXPECT_TRUE(test::contains(e.what(), "entrained_air"));
  }
  EXPECT_EQ(effect_info("decoupler").label, "decoupler");
}

}  // namespace
}  // namespace hem
