#include "hem_server/params_json.hpp"

#include <limits>

#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

std::string error_of(const json& j) {
  try {
    (void)params_from_json(j, "P.json");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(ParamsJson, RoundTripsEveryKey) {
  const MountParams original = preset("orifice-785-plate").params;
  const auto document = params_from_json(params_to_json(original), "memory");
  const MountParams back = document.params.complete();
  const auto a = to_partial(original);
  const auto b = to_partial(back);
  for (const auto key : params_keys())
    EXPECT_EQ(*field_by_key(a, key), *field_by_key(b, key)) << key;
  EXPECT_TRUE(document.params.effects.empty());
}

TEST(ParamsJson, ReadsTheInterfaceExample) {
  const auto j = json::parse(R"({
    "format": "hem-params v1",
    "kr_n_per_m": 217840, "br_ns_per_m": 80.4, "mr_kg": 0,
    "Ap_m2": 2.88947e-3, "Ku_n_per_m5": 3.86e10, "Kl_n_per_m5": 0,
    "Ai_m2": 5.69e-5, "li_m": 0.21659, "di_m": 7.98e-3,
    "rho_kg_per_m3": 980, "mu_pa_s": 0.02, "Df": 2.74,
    "effects": { "drive_point_mass": { "mr_kg": 0.03 } }
  })");
  const auto document = params_from_json(j, "example");
  const MountParams p = document.params.complete();
  EXPECT_EQ(p.Ku_n_per_m5, 3.86e10);
  EXPECT_EQ(p.xi_d, 1.5);
  ASSERT_TRUE(document.params.effects.drive_point_mass.has_value());
  EXPECT_EQ(document.params.effects.drive_point_mass->mr_kg, 0.03);
}

TEST(ParamsJson, SubsetsAreAllowedAndMissingKeysNamedLater) {
  const auto document = params_from_json(json{{"Ai_m2", 5.69e-5}, {"li_m", 0.2}}, "G.json");
  EXPECT_EQ(document.params.Ai_m2, 5.69e-5);
  EXPECT_FALSE(document.params.Ku_n_per_m5.has_value());
  EXPECT_EQ(document.params.missing_keys().size(), 8u);
}

TEST(ParamsJson, RejectsUnknownKeys) {
  EXPECT_EQ(error_of(json{{"Ku", 3.8e10}}),
            "P.json: unknown key 'Ku' (hem-params v1 keys end in their unit, e.g. Ku_n_per_m5)");
}

TEST(ParamsJson, RejectsWrongTypes) {
  EXPECT_EQ(error_of(json{{"kr_n_per_m", "217840"}}),
            "P.json: kr_n_per_m must be a number, got \"217840\"");
  EXPECT_EQ(error_of(json{{"Df", nullptr}}), "P.json: Df must be a number, got null");
  EXPECT_EQ(error_of(json{{"effects", 3}}), "P.json: effects must be a JSON object");
  EXPECT_EQ(error_of(json::array()), "P.json: hem-params must be a JSON object");
}

TEST(ParamsJson, RejectsAnotherFormat) {
  EXPECT_EQ(error_of(json{{"format", "hem-params v2"}}),
            "P.json: format must be \"hem-params v1\", got \"hem-params v2\"");
}

TEST(ParamsJson, FileErrorsNameTheFile) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "nan.json", R"({"kr_n_per_m": NaN})");
  try {
    (void)load_params_file(dir / "nan.json");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("nan.json is not valid JSON"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("line 1, column"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)load_params_file(dir / "absent.json"), InvalidInput);
}

TEST(ParamsJson, EveryValueIsCheckedAgainstItsRange) {
  // A partial set too: a stored sample's geometry is never completed before it is stored.
  EXPECT_EQ(error_of(json{{"Ai_m2", -1}}), "P.json: Ai_m2 must be > 0, got -1");
  EXPECT_EQ(error_of(json{{"rho_kg_per_m3", 0}}), "P.json: rho_kg_per_m3 must be > 0, got 0");
  EXPECT_EQ(error_of(json{{"li_m", 0.2}, {"di_m", -8e-3}}), "P.json: di_m must be > 0, got -0.008");
  EXPECT_EQ(error_of(json{{"br_ns_per_m", -80}}), "P.json: br_ns_per_m must be >= 0, got -80");
  EXPECT_EQ(error_of(json{{"Ku_n_per_m5", 0}}), "P.json: Ku_n_per_m5 must be > 0, got 0");
  EXPECT_EQ(error_of(json{{"Df", 0}, {"Ap_m2", 0}, {"mu_pa_s", 0}, {"Kl_n_per_m5", 0}}), "");
}

TEST(ParamsJson, AnOverflowingLiteralIsNamedByItsKey) {
  // 1e400 is beyond the double range: the parser threw json::out_of_range, which left hem
  // simulate with "internal error" and exit 1.
  const auto dir = test::scratch_dir();
  test::write_file(dir / "big.json", R"({"li_m": 0.2, "Ku_n_per_m5": 1e400})");
  EXPECT_EQ(test::invalid_input_message([&] { (void)load_params_file(dir / "big.json"); }),
            (dir / "big.json").string() +
                ": Ku_n_per_m5 must be a finite number (number overflow parsing '1e400')");
  // An infinity that reaches the reader another way is refused by its key too.
  EXPECT_EQ(error_of(json{{"Ku_n_per_m5", std::numeric_limits<double>::infinity()}}),
            "P.json: Ku_n_per_m5 must be a finite number, got inf");
}

TEST(ParamsJson, QuotesOfLargeValuesAreBounded) {
  const json big_list(std::vector<double>(1000000, 1.0));
  EXPECT_EQ(error_of(json{{"kr_n_per_m", big_list}}),
            "P.json: kr_n_per_m must be a number, got a list of 1000000 items");
  EXPECT_EQ(error_of(json{{"format", big_list}}),
            "P.json: format must be \"hem-params v1\", got a list of 1000000 items");
  EXPECT_LT(error_of(json{{"format", std::string(1000000, 'v')}}).size(), 200u);
  EXPECT_LT(error_of(json{{std::string(1000000, 'k'), 1}}).size(), 200u);
  EXPECT_LT(error_of(json{{"effects", {{"entrained_air", {{"V0_m3", big_list}}}}}}).size(), 200u);
  EXPECT_LT(error_of(json{{"effects", {{std::string(1000000, 'e'), 1}}}}).size(), 200u);
}

TEST(ParamsJson, ADeeplyNestedFileIsRefusedWithoutRecursing) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "deep.json", R"({"kr_n_per_m": )" + std::string(100000, '[') +
                                          std::string(100000, ']') + "}");
  EXPECT_EQ(test::invalid_input_message([&] { (void)load_params_file(dir / "deep.json"); }),
            (dir / "deep.json").string() + " nests deeper than 64 levels");
}

TEST(ParamsJson, EffectsRoundTripAndAreStrict) {
  MountParams p = preset("sample1").params;
  p.effects.rubber_viscoelasticity = RubberViscoelasticity{{{3e4, 2e-3}, {2e4, 5e-4}}};
  p.effects.decoupler = Decoupler{.Ad_m2 = 5e-4,
                                  .ld_m = 0.025,
                                  .gap_m = 5e-4,
                                  .kd_n_per_m = 1.4e3,
                                  .kc_n_per_m = 1e5,
                                  .xi = 30,
                                  .cb_m_per_n = 0,
                                  .mm_kg = 0,
                                  .cf_ns_per_m = 0,
                                  .cm_ns_per_m = 0};
  p.effects.force_sensor_lag = ForceSensorLag{1e-4};
  const json j = params_to_json(p);
  const auto back = params_from_json(j, "memory").params.complete();
  EXPECT_EQ(params_to_json(back), j);
  ASSERT_TRUE(back.effects.rubber_viscoelasticity.has_value());
  EXPECT_EQ(back.effects.rubber_viscoelasticity->elements[1].tau_s, 5e-4);
  EXPECT_EQ(back.effects.decoupler->xi, 30);
  // A rigid membrane's params carry none of the compliant one's fields; a compliant one's
  // round-trip with them.
  EXPECT_FALSE(j["effects"]["decoupler"].contains("cb_m_per_n"));
  p.effects.decoupler->cb_m_per_n = 1.4e-4;
  p.effects.decoupler->mm_kg = 0.05;
  p.effects.decoupler->cm_ns_per_m = 6;
  const json compliant = params_to_json(p);
  EXPECT_EQ(compliant["effects"]["decoupler"]["mm_kg"], 0.05);
  EXPECT_FALSE(compliant["effects"]["decoupler"].contains("cf_ns_per_m"));
  EXPECT_EQ(params_to_json(params_from_json(compliant, "memory").params.complete()), compliant);
  auto massless = compliant;
  massless["effects"]["decoupler"].erase("mm_kg");
  EXPECT_EQ(error_of(massless).rfind("P.json: effect decoupler: mm_kg must be positive for a "
                                     "compliant membrane",
                                     0),
            0u);
  EXPECT_EQ(error_of(json{{"effects", {{"bubbles", json::object()}}}})
                .rfind("P.json: unknown effect 'bubbles'", 0),
            0u);
  EXPECT_EQ(error_of(json{{"effects", {{"force_sensor_lag", {{"tau", 1e-4}}}}}}),
            "P.json: effect force_sensor_lag: missing tau_s");
  EXPECT_EQ(error_of(json{{"effects", {{"force_sensor_lag", {{"tau_s", 1e-4}, {"x", 1}}}}}}),
            "P.json: effect force_sensor_lag: unknown field 'x'");
  EXPECT_EQ(error_of(json{{"effects", {{"entrained_air", {{"V0_m3", "big"}}}}}}),
            "P.json: effect entrained_air: V0_m3 must be a number, got \"big\"");
  EXPECT_EQ(error_of(json{{"effects", {{"entrained_air", {{"V0_m3", -1}}}}}}),
            "P.json: effect entrained_air: V0_m3 must be positive, got -1");
}

}  // namespace
}  // namespace hem::server
