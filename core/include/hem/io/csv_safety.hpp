#pragma once
// Text that hem writes into CSV files, made safe to open in a spreadsheet: a cell that begins
// with = + - @, a tab or a carriage return is read there as a formula (CSV injection, OWASP),
// so such a cell gets a leading single quote, which spreadsheets show as text. Numbers such as
// -1.5 or +3e-4 stay as they are.

#include <string>
#include <string_view>

namespace hem {

// Whether a spreadsheet would take `cell` for a formula: it begins with one of = + - @ \t \r
// and is not a number.
bool is_formula_like(std::string_view cell);

// `cell`, with a leading ' when it is formula-like.
std::string csv_safe_cell(std::string_view cell);

// A line of text that a spreadsheet splits at its commas (a "# key: value" comment of hem's
// formats): line breaks become spaces, so that it stays one row, and each of its
// comma-separated pieces is made safe as csv_safe_cell does.
std::string csv_safe_line(std::string_view line);

}  // namespace hem
