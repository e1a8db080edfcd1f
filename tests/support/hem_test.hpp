#pragma once
// Helpers shared by the test programs: explicit-tolerance comparisons, the golden data of
// tests/data, a scratch folder, and running the `hem` binary as a user would.

#include <gtest/gtest.h>

#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace hem::test {

// The golden data live in the repository (tests/data/README.md says where each comes from), so
// that a clone tests itself with nothing beside it.
// The paper's sample 1 (preset inertia-track-216), the parameters most tests start from.
inline const MountParams& sample1() {
  return preset("sample1").params;
}

// `count` doubles of every magnitude and awkward digits: the `specials` first, then random bits
// kept finite and in a range that survives a factor of 1000 either way (mm as m and back).
inline std::vector<double> awkward_doubles(std::size_t count, std::uint64_t seed,
                                           std::vector<double> specials) {
  std::mt19937_64 random(seed);
  std::vector<double> values = std::move(specials);
  while (values.size() < count) {
    const std::uint64_t bits = random();
    double value = 0;
    std::memcpy(&value, &bits, sizeof value);
    if (std::isfinite(value) && std::abs(value) < 1e300 && std::abs(value) > 1e-300) {
      values.push_back(value);
    }
  }
  return values;
}

inline std::filesystem::path data_dir() {
  return std::filesystem::path(HEM_SOURCE_DIR) / "tests" / "data";
}
inline std::filesystem::path data_file(const std::string& name) {
  return data_dir() / name;
}

// The paper's printed numbers (tests/data/fan-lu-2007.json).
inline const nlohmann::json& paper() {
  static const nlohmann::json json = [] {
    std::ifstream in(data_file("fan-lu-2007.json"));
    if (!in) throw std::runtime_error("cannot open " + data_file("fan-lu-2007.json").string());
    return nlohmann::json::parse(in);
  }();
  return json;
}

// The message of the hem::InvalidInput that `action` throws; a failure if it throws none.
template <typename Action>
std::string invalid_input_message(Action&& action) {
  try {
    action();
  } catch (const hem::InvalidInput& error) {
    return error.what();
  }
  ADD_FAILURE() << "no hem::InvalidInput thrown";
  return {};
}

inline ::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// Where g changes sign in [lo, hi], by bisection to `iterations` halvings or the last bit.
template <typename Function>
double bisect(Function&& g, double lo, double hi, int iterations = 200) {
  double g_lo = g(lo);
  if (g_lo * g(hi) > 0) throw std::runtime_error("bisect: no sign change");
  for (int i = 0; i < iterations && hi - lo > 1e-15 * std::abs(hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    const double g_mid = g(mid);
    if ((g_mid > 0) == (g_lo > 0)) {
      lo = mid;
      g_lo = g_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// |actual - expected| <= tolerance * |expected|.
inline ::testing::AssertionResult near_rel(double actual, double expected, double tolerance) {
  const double error = std::abs(actual - expected);
  if (error <= tolerance * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << ": relative error "
         << error / std::abs(expected) << " > " << tolerance;
}

inline ::testing::AssertionResult near_rel(std::complex<double> actual,
                                           std::complex<double> expected, double tolerance) {
  const double error = std::abs(actual - expected);
  if (error <= tolerance * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << ": relative error "
         << error / std::abs(expected) << " > " << tolerance;
}

// The folder of the running test (created, not cleared).
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::path(HEM_TEST_TMP_DIR) /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::create_directories(dir);
  return dir;
}

// The folder of the running test, emptied: call once at the start of a test.
inline std::filesystem::path scratch_dir() {
  std::filesystem::remove_all(test_dir());
  return test_dir();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The data rows of CSV text (comment lines skipped) as column -> value.
inline std::vector<std::map<std::string, double>> parse_csv_text(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> header;
  std::vector<std::map<std::string, double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');)
      cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t i = 0; i < cells.size(); ++i)
      row[header.at(i)] = std::stod(cells[i]);
    rows.push_back(std::move(row));
  }
  return rows;
}

// A small, independent reader for the golden CSV files of tests/data: rows as column -> value,
// plus the `# params: {...}` header line as JSON.
struct ReferenceTable {
  nlohmann::json params;
  std::vector<std::map<std::string, double>> rows;
};

inline ReferenceTable read_reference_csv(const std::string& name) {
  std::ifstream in(data_file(name), std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + data_file(name).string());
  std::ostringstream text;
  text << in.rdbuf();
  ReferenceTable table;
  const std::string content = text.str();
  if (const auto at = content.find("# params:"); at != std::string::npos) {
    table.params = nlohmann::json::parse(content.substr(at + 9, content.find('\n', at) - at - 9));
  }
  table.rows = parse_csv_text(content);
  return table;
}

// xmllint (libxml2-utils) parses the text; true when it is well-formed XML.
inline bool is_well_formed_xml(const std::string& text) {
  const auto path = test_dir() / "document.xml";
  write_file(path, text);
  return std::system(("xmllint --noout \"" + path.string() + "\" 2>/dev/null").c_str()) == 0;
}

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs `hem <args>` through the shell (args are trusted test strings), capturing both streams.
inline CommandResult run_hem(const std::string& args, const std::string& stdin_text = "") {
  const auto dir = test_dir() / "run";
  std::filesystem::create_directories(dir);
  write_file(dir / "stdin", stdin_text);
  const std::string command = std::string("\"") + HEM_BINARY + "\" " + args + " <\"" +
                              (dir / "stdin").string() + "\" >\"" + (dir / "stdout").string() +
                              "\" 2>\"" + (dir / "stderr").string() + "\"";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_file(dir / "stdout");
  result.err = read_file(dir / "stderr");
  return result;
}

}  // namespace hem::test
