// Helpers of the server area's tests that run the hem binary or write params files.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "hem/model/presets.hpp"
#include "hem_server/params_json.hpp"
#include "hem_test.hpp"

namespace hem::test {

// Writes `j` to the test's directory as `name` and returns its path.
inline std::string params_file(const nlohmann::json& j, const std::string& name = "P.json") {
  const auto path = test_dir() / name;
  write_file(path, j.dump());
  return path.string();
}

// The paper's sample 1 as params JSON.
inline nlohmann::json sample1_json() {
  return server::params_to_json(preset("sample1").params);
}

// Sample 1's params JSON with `key` set to `value`.
inline nlohmann::json sample1_with(const std::string& key, double value) {
  nlohmann::json j = sample1_json();
  j[key] = value;
  return j;
}

// The command fails with exit 2, a message containing `needle` and nothing on stdout.
inline void expect_usage_error(const std::string& args, const std::string& needle) {
  const auto r = run_hem(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace hem::test
