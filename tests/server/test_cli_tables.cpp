// The command line's tables (hem_server/text_table.hpp): every column as wide as its widest
// cell, so that a long value never runs into the next one (`hem effects` printed
// "rubber_amplitude_softeningnuisance").

#include <gtest/gtest.h>

#include <sstream>

#include "hem/model/effect_catalogue.hpp"
#include "hem_server/text_table.hpp"
#include "hem_test.hpp"

namespace hem::server {

TEST(TextTable, ColumnsAsWideAsTheirWidestCellInCharacters) {
  TextTable table({TextTable::Align::left, TextTable::Align::right, TextTable::Align::left});
  table.row({"id", "value", "unit"}).row({"a_long_identifier", "1.5", "µs"}).row({"b", "-12.25"});
  std::ostringstream out;
  table.print(out, "  ");
  EXPECT_EQ(out.str(),
            "  id                  value  unit\n"
            "  a_long_identifier     1.5  µs\n"
            "  b                  -12.25\n");
}

TEST(TextTable, HemEffectsKeepsTwoSpacesAfterTheLongestId) {
  const auto r = test::run_hem("effects");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t longest = 0;
  for (const auto& effect : effect_catalogue())
    longest = std::max(longest, effect.id.size());
  std::istringstream lines(r.out);
  int rows = 0;
  for (std::string line; std::getline(lines, line) && !line.empty();) {
    ++rows;
    // The kind column starts two spaces after the longest id, on every row.
    ASSERT_GT(line.size(), longest + 2) << line;
    EXPECT_EQ(line.substr(longest, 2), "  ") << line;
    EXPECT_NE(line[longest + 2], ' ') << line;
  }
  EXPECT_EQ(rows, static_cast<int>(effect_catalogue().size()) + 1);  // and the header
}

}  // namespace hem::server
