#include "hem/model/params.hpp"

#include <cmath>
#include <limits>

#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::sample1;

std::string validation_message(const MountParams& p) {
  try {
    validate(p);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(Params, PresetValidates) {
  EXPECT_NO_THROW(validate(sample1()));
}

TEST(Params, NegativeAreaIsNamed) {
  auto p = sample1();
  p.Ai_m2 = -5.69e-5;
  EXPECT_EQ(validation_message(p), "Ai_m2 must be > 0, got -5.69e-05");
}

TEST(Params, ZeroLengthIsNamed) {
  auto p = sample1();
  p.li_m = 0;
  EXPECT_EQ(validation_message(p), "li_m must be > 0, got 0");
}

TEST(Params, NegativeDampingIsNamed) {
  auto p = sample1();
  p.br_ns_per_m = -1;
  EXPECT_EQ(validation_message(p), "br_ns_per_m must be >= 0, got -1");
}

TEST(Params, NonFiniteValuesAreNamed) {
  auto p = sample1();
  p.Ku_n_per_m5 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validation_message(p), "Ku_n_per_m5 must be a finite number, got nan");
  p = sample1();
  p.rho_kg_per_m3 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validation_message(p), "rho_kg_per_m3 must be a finite number, got inf");
}

TEST(Params, ZeroDampingAndRubberOnlyAreAllowed) {
  auto p = sample1();
  p.br_ns_per_m = 0;
  p.mu_pa_s = 0;
  p.Ap_m2 = 0;
  EXPECT_NO_THROW(validate(p));
}

TEST(Params, OneFieldIsCheckedByItsKey) {
  EXPECT_EQ(test::invalid_input_message([] { validate_field("Ai_m2", -1); }),
            "Ai_m2 must be > 0, got -1");
  EXPECT_EQ(test::invalid_input_message([] { validate_field("rho_kg_per_m3", 0); }),
            "rho_kg_per_m3 must be > 0, got 0");
  EXPECT_EQ(test::invalid_input_message([] { validate_field("Df", -0.5); }),
            "Df must be >= 0, got -0.5");
  EXPECT_EQ(test::invalid_input_message(
                [] { validate_field("kr_n_per_m", std::numeric_limits<double>::infinity()); }),
            "kr_n_per_m must be a finite number, got inf");
  EXPECT_NO_THROW(validate_field("Df", 0));
  EXPECT_NO_THROW(validate_field("Ap_m2", 0));  // a rubber-only mount
  EXPECT_NO_THROW(validate_field("Ku_n_per_m5", 4.01e10));
  // An unknown key, however long, is quoted in a bounded excerpt.
  const std::string message =
      test::invalid_input_message([] { validate_field(std::string(100000, 'k'), 1); });
  EXPECT_EQ(message.rfind("unknown parameter key 'kkk", 0), 0u) << message.substr(0, 100);
  EXPECT_LT(message.size(), 120u);
}

TEST(Params, CompleteNamesEveryMissingKey) {
  PartialMountParams partial = to_partial(sample1());
  partial.Ku_n_per_m5.reset();
  partial.li_m.reset();
  try {
    (void)partial.complete();
    FAIL() << "complete() accepted missing keys";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "missing parameters Ku_n_per_m5, li_m");
  }
}

TEST(Params, CompleteFillsPhysicalDefaults) {
  PartialMountParams partial = to_partial(sample1());
  partial.mr_kg.reset();
  partial.Kl_n_per_m5.reset();
  partial.xi_d.reset();
  const MountParams p = partial.complete();
  EXPECT_EQ(p.mr_kg, 0.0);
  EXPECT_EQ(p.Kl_n_per_m5, 0.0);
  EXPECT_EQ(p.xi_d, 1.5);
  EXPECT_EQ(p.Ku_n_per_m5, 40.1e9);
}

TEST(Params, CompleteValidates) {
  PartialMountParams partial = to_partial(sample1());
  partial.di_m = -1.0;
  EXPECT_THROW((void)partial.complete(), InvalidInput);
}

TEST(Params, MergeTakesOverridesOnly) {
  PartialMountParams geometry;
  geometry.Ai_m2 = 1e-4;
  geometry.li_m = 0.1;
  PartialMountParams known;
  known.li_m = 0.2;
  const auto merged = geometry.merged_with(known);
  EXPECT_EQ(merged.Ai_m2, 1e-4);
  EXPECT_EQ(merged.li_m, 0.2);
  EXPECT_FALSE(merged.Ku_n_per_m5.has_value());
}

TEST(Params, KeyLookup) {
  PartialMountParams partial;
  field_by_key(partial, "Df") = 2.74;
  EXPECT_EQ(partial.Df, 2.74);
  EXPECT_EQ(params_keys().size(), 13u);
  EXPECT_THROW((void)field_by_key(partial, "Ku"), InvalidInput);
}

}  // namespace
}  // namespace hem
