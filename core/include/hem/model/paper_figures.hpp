#pragma once
// The numbers Fan & Lu (2007) print for their figures (Section 2.2, Fig. 5, Case 2), for
// plots that show the model and the measured data beside them: a measured extremum of the
// modulus K at a frequency, or a mean level of K over a band. Values as printed (N/mm, Hz);
// tests/core/model/test_paper_figures.cpp checks them against tests/data/fan-lu-2007.json.

#include <span>
#include <string_view>

namespace hem {

struct PaperFigureNumber {
  std::string_view figure;  // "5"
  std::string_view kind;    // the sample kind it belongs to (MountKind names)
  std::string_view label;   // what the paper calls it
  double from_hz = 0;       // a point when from_hz == to_hz, a level over the band otherwise
  double to_hz = 0;
  double modulus_n_per_mm = 0;
};

// Every printed number of the paper's figures, by figure.
std::span<const PaperFigureNumber> paper_figure_numbers();

}  // namespace hem
