#pragma once
// A table for a terminal: every column as wide as its widest cell (header included), two spaces
// between columns, text left-aligned and numbers right-aligned as their column says; the last
// column is not padded. The CLI's tables (hem presets, hem effects, hem samples, hem
// fixed-points) print through it, so that a long value never runs into the next column.
// Widths count UTF-8 characters, not bytes (µs, cm³, ±).

#include <algorithm>
#include <ostream>
#include <string>
#include <vector>

#include "hem/io/text.hpp"

namespace hem::server {

class TextTable {
 public:
  enum class Align { left, right };

  // One alignment per column.
  explicit TextTable(std::vector<Align> columns) : align_(std::move(columns)) {}

  // A row of cells, one per column (fewer: the rest empty).
  TextTable& row(std::vector<std::string> cells) {
    cells.resize(align_.size());
    rows_.push_back(std::move(cells));
    return *this;
  }

  void print(std::ostream& out, const std::string& indent = "") const {
    std::vector<std::size_t> width(align_.size(), 0);
    for (const auto& cells : rows_)
      for (std::size_t c = 0; c < cells.size(); ++c)
        width[c] = std::max(width[c], utf8_length(cells[c]));
    for (const auto& cells : rows_) {
      std::string line = indent;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::size_t pad = width[c] - utf8_length(cells[c]);
        const bool last = c + 1 == cells.size();
        if (align_[c] == Align::right) line.append(pad, ' ');
        line.append(cells[c]);
        if (align_[c] == Align::left && !last) line.append(pad, ' ');
        if (!last) line.append("  ");
      }
      while (!line.empty() && line.back() == ' ')
        line.pop_back();
      out << line << '\n';
    }
  }

 private:
  std::vector<Align> align_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace hem::server
