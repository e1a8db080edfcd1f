// The JSON form of a rig profile (hem_server/rig_profile_json.hpp): every built-in profile goes
// to JSON and back unchanged, and a document that is not a profile is refused naming the key.

#include "hem_server/rig_profile_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "hem/io/builtin_rig_profiles.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using nlohmann::json;
using test::invalid_input_message;

// A small valid profile: an analyser's FRF text export, tab-separated, tan δ.
json analyser_json() {
  return json::parse(R"({
    "name": "lab-analyser", "kind": "frf", "delimiter": "tab", "header_line": 2,
    "mapping": {"frequency": {"index": 1, "unit": "Hz"}, "amplitude": {"index": 2, "unit": "µm"},
                "modulus": {"index": 3, "unit": "kN/mm"}, "loss": {"index": 4, "unit": "tan δ"}},
    "metadata": {"Specimen": "sample"}})");
}

TEST(RigProfileJson, BuiltInsGoToJsonAndBack) {
  for (const auto& profile : builtin_rig_profiles()) {
    const json once = server::rig_profile_to_json(profile);
    const RigProfile back = server::rig_profile_from_json(once, "profile");
    EXPECT_EQ(server::rig_profile_to_json(back), once) << profile.name;
  }
  const json lms = server::rig_profile_to_json(builtin_rig_profiles()[2]);
  EXPECT_EQ(lms["delimiter"], ";");
  EXPECT_EQ(lms["decimal_separator"], ",");
  EXPECT_EQ(lms["mapping"]["loss"], (json{{"column", "Loss angle [deg]"}, {"unit", "deg"}}));
  const json mts = server::rig_profile_to_json(builtin_rig_profiles()[0]);
  EXPECT_EQ(mts["mapping"]["amplitude"], (json{{"metadata", "Amplitude (mm)"}, {"unit", "mm"}}));
  EXPECT_EQ(mts["units_row"], true);
}

TEST(RigProfileJson, SpellingsOfUnitsAndDelimitersAreRead) {
  const RigProfile p = server::rig_profile_from_json(analyser_json(), "P.json");
  EXPECT_EQ(p.delimiter, FieldDelimiter::tab);
  EXPECT_EQ(p.header_line, 2u);
  EXPECT_EQ(p.amplitude->unit, RigUnit::um);
  EXPECT_EQ(p.loss->unit, RigUnit::tan_delta);
  EXPECT_EQ(p.modulus->column->index, 3u);
  ASSERT_EQ(p.metadata_keys.size(), 1u);
  EXPECT_EQ(p.metadata_keys[0], (std::pair<std::string, std::string>{"Specimen", "sample"}));
  // Written with the units' names, it reads back the same.
  const json written = server::rig_profile_to_json(p);
  EXPECT_EQ(written["mapping"]["amplitude"]["unit"], "um");
  EXPECT_EQ(written["mapping"]["loss"]["unit"], "tan_delta");
  EXPECT_EQ(written["delimiter"], "\t");
  EXPECT_EQ(server::rig_profile_to_json(server::rig_profile_from_json(written, "P.json")), written);
}

TEST(RigProfileJson, WhatIsNotAProfileIsNamed) {
  const auto message = [](const json& document) {
    return invalid_input_message([&] { server::rig_profile_from_json(document, "P.json"); });
  };
  json j = analyser_json();
  j["delimeter"] = ";";
  EXPECT_EQ(message(j), "P.json: unknown key 'delimeter'");
  j = analyser_json();
  j["mapping"]["loss"]["unit"] = "percent";
  EXPECT_EQ(message(j),
            "P.json: mapping.loss.unit: 'percent' is not a unit hem reads (s, ms, m, mm, um, N, "
            "kN, Hz, N/m, N/mm, kN/mm, deg, rad, tan_delta)");
  j = analyser_json();
  j["mapping"]["loss"]["unit"] = "N";
  EXPECT_EQ(message(j),
            "profile 'lab-analyser': mapping.loss.unit: 'N' is a unit of force; loss "
            "takes deg, rad, tan_delta");
  j = analyser_json();
  j["mapping"].erase("loss");
  EXPECT_EQ(message(j),
            "profile 'lab-analyser': mapping: missing loss (the modulus needs its loss "
            "angle or loss factor)");
  j = analyser_json();
  j["mapping"]["force"] = {{"index", 5}, {"unit", "N"}};
  EXPECT_EQ(message(j),
            "profile 'lab-analyser': mapping.force: an frf profile maps amplitude, "
            "frequency, and modulus with loss or k with k2");
  j = analyser_json();
  j["mapping"]["forse"] = {{"index", 5}, {"unit", "N"}};
  EXPECT_EQ(message(j),
            "P.json: mapping: unknown quantity 'forse' (time, displacement, force, "
            "amplitude, frequency, modulus, loss, k, k2)");
  j = analyser_json();
  j["mapping"]["frequency"] = {{"unit", "Hz"}};
  EXPECT_EQ(message(j),
            "P.json: mapping.frequency: missing column, index or metadata (where the value is "
            "read)");
  j = analyser_json();
  j["mapping"]["frequency"]["column"] = "f";
  EXPECT_EQ(message(j), "P.json: mapping.frequency: give column or index, not both");
  j = analyser_json();
  j["delimiter"] = ":";
  EXPECT_TRUE(test::contains(message(j), "P.json: delimiter must be"));
  j = analyser_json();
  j["kind"] = "frequency";
  EXPECT_EQ(message(j), "P.json: kind must be timeseries or frf, got 'frequency'");
  j = analyser_json();
  j["skip_lines"] = -1;
  EXPECT_EQ(message(j), "P.json: skip_lines must be a whole number from 0 to 100000");
  j = analyser_json();
  j.erase("name");
  EXPECT_EQ(message(j), "P.json: missing name");
  EXPECT_EQ(message(json::array()), "P.json must be a JSON object");
}

}  // namespace
}  // namespace hem
