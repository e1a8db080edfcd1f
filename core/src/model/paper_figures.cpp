#include "hem/model/paper_figures.hpp"

#include <array>

namespace hem {
namespace {

// Section 2.2.2-2.2.4: type 1's high-band modulus K_inf (50-200 Hz, Case 2), type 2's second
// minimum and peak and its mean below 160 Hz, type 3's minimum, peak and mean (over Case 2's
// 20-200 Hz).
constexpr std::array<PaperFigureNumber, 8> kNumbers{{
    {"5", "inertia_track", "type 1 K∞ (50-200 Hz)", 50, 200, 564.08},
    {"5", "track_decoupler", "type 2 second minimum", 132, 132, 209.29},
    {"5", "track_decoupler", "type 2 second peak", 180, 180, 789.11},
    {"5", "track_decoupler", "type 2 mean below 160 Hz", 20, 160, 260.00},
    {"5", "track_decoupler_plate", "type 3 second minimum", 132, 132, 316.03},
    {"5", "track_decoupler_plate", "type 3 second peak", 170, 170, 402.38},
    {"5", "track_decoupler_plate", "type 3 mean", 20, 200, 341.57},
    {"5", "rubber", "main rubber Kr", 20, 200, 225.17},
}};

}  // namespace

std::span<const PaperFigureNumber> paper_figure_numbers() {
  return kNumbers;
}

}  // namespace hem
