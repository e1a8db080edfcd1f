// Crossings clustered into fixed points.
#include "fixed_point_stages.hpp"

namespace hem::fixed_point_stages {

namespace {

// Mean as first + mean deviation from it: exact when the members are equal (closed forms).
double mean_of(const std::vector<Crossing>& members, double Crossing::*field) {
  const double first = members.front().*field;
  double sum = 0;
  for (const auto& c : members)
    sum += c.*field - first;
  return first + sum / static_cast<double>(members.size());
}

FixedPoint summarise(std::vector<Crossing> members) {
  FixedPoint p;
  p.property = members.front().property;
  p.crossings = static_cast<int>(members.size());
  p.frequency_hz = mean_of(members, &Crossing::frequency_hz);
  p.value = mean_of(members, &Crossing::value);
  double spread2 = 0, f_var = 0, v_var = 0;
  for (const auto& c : members) {
    spread2 += (c.frequency_hz - p.frequency_hz) * (c.frequency_hz - p.frequency_hz);
    f_var += c.frequency_uncertainty_hz * c.frequency_uncertainty_hz;
    v_var += c.value_uncertainty * c.value_uncertainty;
  }
  const double n = static_cast<double>(members.size());
  // The spread describes the set of crossings (population SD); the centre's uncertainty treats
  // the members' noise as independent (pairs share curves, so it is a lower bound).
  p.spread_hz = std::sqrt(spread2 / n);
  p.frequency_uncertainty_hz = std::sqrt(f_var) / n;
  p.value_uncertainty = std::sqrt(v_var) / n;
  p.members = std::move(members);
  return p;
}

bool repeats_a_pair(std::span<const Crossing> members) {
  for (std::size_t i = 0; i < members.size(); ++i) {
    for (std::size_t j = i + 1; j < members.size(); ++j) {
      if (members[i].amplitude_a_m == members[j].amplitude_a_m &&
          members[i].amplitude_b_m == members[j].amplitude_b_m) {
        return true;
      }
    }
  }
  return false;
}

// Splits a frequency-sorted run at its widest gap until no part holds one pair twice.
void split_repeated_pairs(std::vector<Crossing> run, std::vector<std::vector<Crossing>>& out) {
  if (run.size() < 2 || !repeats_a_pair(run)) {
    out.push_back(std::move(run));
    return;
  }
  std::size_t cut = 1;
  double widest = -1;
  for (std::size_t i = 1; i < run.size(); ++i) {
    const double gap = run[i].frequency_hz - run[i - 1].frequency_hz;
    if (gap > widest) {
      widest = gap;
      cut = i;
    }
  }
  std::vector<Crossing> right(run.begin() + static_cast<std::ptrdiff_t>(cut), run.end());
  run.resize(cut);
  split_repeated_pairs(std::move(run), out);
  split_repeated_pairs(std::move(right), out);
}

}  // namespace

std::vector<FixedPoint> cluster(std::vector<Crossing> crossings, double gap_rel) {
  std::sort(crossings.begin(), crossings.end(),
            [](const Crossing& a, const Crossing& b) { return a.frequency_hz < b.frequency_hz; });
  std::vector<std::vector<Crossing>> groups;
  std::vector<Crossing> run;
  for (const auto& c : crossings) {
    if (!run.empty()) {
      const double f0 = run.back().frequency_hz;
      if (c.frequency_hz - f0 > gap_rel * 0.5 * (f0 + c.frequency_hz)) {
        split_repeated_pairs(std::move(run), groups);
        run.clear();
      }
    }
    run.push_back(c);
  }
  if (!run.empty()) split_repeated_pairs(std::move(run), groups);
  std::vector<FixedPoint> points;
  for (auto& g : groups)
    points.push_back(summarise(std::move(g)));
  // Strongest first (most crossings), then by frequency: points[0] is the fixed point a reader
  // wants, a lone crossing of one noisy pair comes last.
  std::stable_sort(points.begin(), points.end(), [](const FixedPoint& a, const FixedPoint& b) {
    return a.crossings > b.crossings;
  });
  return points;
}

}  // namespace hem::fixed_point_stages
