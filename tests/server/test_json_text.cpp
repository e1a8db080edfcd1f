// JSON in and out (server/src/json_text.cpp): bounded depth, UTF-8-safe output, short excerpts.

#include "hem_server/json_text.hpp"

#include <gtest/gtest.h>

#include "hem/io/text.hpp"
#include "hem_test.hpp"

namespace hem::server {
namespace {

TEST(JsonText, ParsesDocumentsUpToTheDepthLimit) {
  const std::string at_limit = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json(at_limit, "body"));
  EXPECT_EQ(parse_json(R"({"a": [1, 2.5]})", "body")["a"][1].get<double>(), 2.5);
}

TEST(JsonText, RefusesDeepNestingWithoutRecursing) {
  // 100,000 levels crashed the server (stack overflow in copies and dump of the message).
  const std::string deep = std::string(100'000, '[') + std::string(100'000, ']');
  const std::string message = test::invalid_input_message([&] { parse_json(deep, "body"); });
  EXPECT_TRUE(test::contains(message, "body nests deeper than 64 levels"));
  const std::string deep_objects = [] {
    std::string text;
    for (int i = 0; i < 50'000; ++i)
      text += R"({"a":)";
    return text;
  }();
  EXPECT_TRUE(test::contains(
      test::invalid_input_message([&] { parse_json(deep_objects, "params"); }), "params nests"));
}

TEST(JsonText, ParseErrorsAreBoundedAndValidUtf8) {
  const std::string message =
      test::invalid_input_message([] { parse_json("{\"name\": \"M\xFCller\"}", "request body"); });
  EXPECT_TRUE(test::contains(message, "request body is not valid JSON"));
  EXPECT_TRUE(is_valid_utf8(message));
  const std::string huge = "[" + std::string(5'000'000, '1') + "x]";
  EXPECT_LT(test::invalid_input_message([&] { parse_json(huge, "body"); }).size(), 400u);
}

TEST(JsonText, NumbersBeyondDoubleAreInvalidInput) {
  // nlohmann reports these as out_of_range, not parse_error: they were "internal error" (500).
  EXPECT_TRUE(test::contains(
      test::invalid_input_message([] { parse_json(R"({"kr_n_per_m": 1e400})", "params"); }),
      "params: kr_n_per_m must be a finite number (number overflow"));
  EXPECT_TRUE(test::contains(test::invalid_input_message([] { parse_json("-1e99999", "body"); }),
                             "number overflow"));
}

TEST(JsonText, DumpReplacesIllFormedUtf8) {
  const nlohmann::json value = {{"file_name",
                                 "a\xFF"
                                 "b.csv"}};
  EXPECT_THROW((void)value.dump(), nlohmann::json::type_error);  // what the server used to do
  EXPECT_EQ(dump_json(value),
            "{\"file_name\":\"a\xEF\xBF\xBD"
            "b.csv\"}");
}

TEST(JsonText, ExcerptNamesContainersBySize) {
  EXPECT_EQ(json_excerpt(nlohmann::json::array({1, 2, 3})), "a list of 3 items");
  EXPECT_EQ(json_excerpt(nlohmann::json{{"a", 1}}), "an object of 1 keys");
  EXPECT_EQ(json_excerpt("text"), "\"text\"");
  EXPECT_LE(json_excerpt(std::string(1'000'000, 'x')).size(), 63u);
}

}  // namespace
}  // namespace hem::server
