#include "hem/io/csv_safety.hpp"

#include <charconv>

namespace hem {

bool is_formula_like(std::string_view cell) {
  if (cell.empty()) return false;
  const char first = cell.front();
  if (first != '=' && first != '+' && first != '-' && first != '@' && first != '\t' &&
      first != '\r') {
    return false;
  }
  // from_chars takes no leading '+' (a number with one is still a number), and after one no '-'.
  const std::string_view digits = first == '+' ? cell.substr(1) : cell;
  if (digits.empty() || (first == '+' && digits.front() == '-')) return true;
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  return error != std::errc{} || end != digits.data() + digits.size();
}

std::string csv_safe_cell(std::string_view cell) {
  std::string out;
  if (is_formula_like(cell)) out.push_back('\'');
  out.append(cell);
  return out;
}

std::string csv_safe_line(std::string_view line) {
  std::string out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string piece(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    for (char& c : piece) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    out.append(csv_safe_cell(piece));
    if (comma == std::string_view::npos) return out;
    out.push_back(',');
    start = comma + 1;
  }
}

}  // namespace hem
