// Single bad dwells (issue 28): a dwell far from the paper's model while the dwells beside it at
// its amplitude are not. A mount's effect is smooth in frequency (its narrowest, a decoupler's
// dip, spans several 5 Hz steps); a slipped grip, a record taken before it settled or a
// transducer's glitch is one dwell. Such a dwell is named and kept out of every model's evidence,
// so that no cause is named on the strength of one or two dwells.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "diagnosis_stages.hpp"
#include "hem/support/units.hpp"

namespace hem::diagnosis_stages {
namespace {

// The rule (docs/diagnosis.md): a dwell is a lone outlier when its residual against the fitted
// baseline exceeds kLoneMinSigmas and kLoneRatio times the median of its neighbours' (up to two
// on each side in frequency at its amplitude, at least three in all). At most kLoneShare of the
// points, and never fewer than two, are taken out (the worst first): many lone outliers are
// not lone, they are noise larger than the points' stated uncertainties.
constexpr double kLoneMinSigmas = 8;
constexpr double kLoneRatio = 5;
constexpr double kLoneShare = 0.05;
constexpr std::size_t kLoneNeighboursEachSide = 2;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool same_amplitude(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}

// Each point's residual, in sigma: the RMS of its k and k' residuals.
std::vector<double> residual_sigmas(std::span<const FrfPoint> points,
                                    std::span<const std::complex<double>> predicted,
                                    double fallback) {
  std::vector<double> sigmas(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [sk, sk2] = point_uncertainties(points[i], fallback);
    const auto d = points[i].stiffness_n_per_m - predicted[i];
    sigmas[i] = std::sqrt(0.5 * (std::pow(d.real() / sk, 2) + std::pow(d.imag() / sk2, 2)));
  }
  return sigmas;
}

// The median residual of point i's neighbours: the nearest frequencies at its amplitude, up to
// two on each side, among the points not in `skip`; nullopt with fewer than three.
std::optional<double> neighbours_median(std::span<const FrfPoint> points,
                                        const std::vector<double>& sigmas, std::size_t i,
                                        const std::vector<bool>& skip) {
  std::vector<std::pair<double, std::size_t>> below, above;
  for (std::size_t j = 0; j < points.size(); ++j) {
    if (j == i || skip[j] || !same_amplitude(points[j].amplitude_m, points[i].amplitude_m))
      continue;
    const double df = points[j].frequency_hz - points[i].frequency_hz;
    if (df < 0) below.emplace_back(-df, j);
    if (df > 0) above.emplace_back(df, j);
  }
  std::sort(below.begin(), below.end());
  std::sort(above.begin(), above.end());
  std::vector<double> around;
  for (const auto* side : {&below, &above}) {
    for (std::size_t k = 0; k < std::min(kLoneNeighboursEachSide, side->size()); ++k)
      around.push_back(sigmas[(*side)[k].second]);
  }
  if (around.size() < 3) return std::nullopt;
  return median(std::move(around));
}

void describe(ExcludedDwell& d, const FrfPoint& p, std::complex<double> predicted, double sigmas,
              double neighbours) {
  d.amplitude_m = p.amplitude_m;
  d.frequency_hz = p.frequency_hz;
  d.modulus_rel = std::abs(p.stiffness_n_per_m) / std::abs(predicted) - 1;
  d.loss_angle_deg = units::rad_to_deg(std::arg(p.stiffness_n_per_m / predicted));
  d.sigmas = sigmas;
  d.neighbours_sigmas = neighbours;
  const double percent = 100 * d.modulus_rel;
  d.text = general(units::m_to_mm(d.amplitude_m), 3) + " mm, " + general(d.frequency_hz, 4) +
           " Hz: |K| " + fixed(std::abs(percent), 1) + " % " + (percent < 0 ? "below" : "above") +
           " the model and the loss angle " + fixed(std::abs(d.loss_angle_deg), 2) + "° " +
           (d.loss_angle_deg < 0 ? "below" : "above") + " it, " + fixed(d.sigmas, 0) +
           " σ while the dwells beside it are within " + fixed(d.neighbours_sigmas, 1) +
           " σ: excluded from the diagnosis; check the grip, the record's settling and the "
           "transducers at that dwell";
}

}  // namespace

std::vector<LoneDwell> lone_dwells(std::span<const FrfPoint> points,
                                   std::span<const std::complex<double>> predicted,
                                   double fallback) {
  const auto sigmas = residual_sigmas(points, predicted, fallback);
  const std::vector<bool> none(points.size(), false);
  std::vector<LoneDwell> found;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!(sigmas[i] > kLoneMinSigmas)) continue;
    const auto neighbours = neighbours_median(points, sigmas, i, none);
    if (!neighbours || !(sigmas[i] > kLoneRatio * *neighbours)) continue;
    LoneDwell d;
    d.index = i;
    describe(d, points[i], predicted[i], sigmas[i], *neighbours);
    found.push_back(d);
  }
  std::sort(found.begin(), found.end(),
            [](const LoneDwell& a, const LoneDwell& b) { return a.sigmas > b.sigmas; });
  const auto cap = std::max<std::size_t>(
      2, static_cast<std::size_t>(kLoneShare * static_cast<double>(points.size())));
  if (found.size() > cap) found.resize(cap);
  return found;
}

void measure_against_final(std::vector<ExcludedDwell>& excluded,
                           std::span<const FrfPoint> excluded_points,
                           std::span<const FrfPoint> kept,
                           std::span<const std::complex<double>> kept_predicted,
                           std::span<const std::complex<double>> excluded_predicted,
                           double fallback) {
  std::vector<FrfPoint> all(kept.begin(), kept.end());
  all.insert(all.end(), excluded_points.begin(), excluded_points.end());
  std::vector<std::complex<double>> predicted(kept_predicted.begin(), kept_predicted.end());
  predicted.insert(predicted.end(), excluded_predicted.begin(), excluded_predicted.end());
  const auto sigmas = residual_sigmas(all, predicted, fallback);
  std::vector<bool> skip(all.size(), false);
  for (std::size_t k = kept.size(); k < all.size(); ++k)
    skip[k] = true;
  for (std::size_t k = 0; k < excluded.size(); ++k) {
    const std::size_t i = kept.size() + k;
    describe(excluded[k], all[i], predicted[i], sigmas[i],
             neighbours_median(all, sigmas, i, skip).value_or(excluded[k].neighbours_sigmas));
  }
}

std::vector<FrfPoint> without_dwells(std::span<const FrfPoint> points,
                                     std::span<const LoneDwell> lone) {
  std::vector<FrfPoint> kept;
  kept.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::none_of(lone.begin(), lone.end(), [i](const LoneDwell& d) { return d.index == i; }))
      kept.push_back(points[i]);
  }
  return kept;
}

}  // namespace hem::diagnosis_stages
