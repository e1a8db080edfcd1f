// Advice on the test plan: what this plan cannot tell apart or cannot see, and the dwells that
// would (DiagnosisReport::plan_advice). Read from the plan itself (which amplitudes share which
// frequencies, whether a dwell is repeated) and from the detection limits.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "diagnosis_stages.hpp"
#include "hem/identification/pim.hpp"
#include "hem/model/effect_catalogue.hpp"
#include "hem/support/units.hpp"

namespace hem::diagnosis_stages {
namespace {

// Whether three or more frequencies (within 1e-6 Hz) each have three or more amplitudes spanning
// at least a factor `span`: where amplitude and frequency can be told apart.
bool amplitudes_share_frequencies(std::span<const FrfPoint> points, double span) {
  std::map<double, std::set<double>> amplitudes_at;  // frequency -> amplitudes measured there
  for (const auto& p : points)
    amplitudes_at[std::round(p.frequency_hz * 1e6) / 1e6].insert(p.amplitude_m);
  int shared = 0;
  for (const auto& [f, amplitudes] : amplitudes_at) {
    if (amplitudes.size() >= 3 && *amplitudes.rbegin() >= span * *amplitudes.begin()) ++shared;
  }
  return shared >= 3;
}

// Whether some dwell (amplitude and frequency) is measured again at least a third of the test
// later: a drift can then be seen in the data, not only through the model.
bool has_repeated_dwell(std::span<const FrfPoint> points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      if (points[i].amplitude_m != points[j].amplitude_m ||
          std::abs(points[i].frequency_hz - points[j].frequency_hz) > 1e-6)
        continue;
      const double a = points[i].test_position.value_or(0), b = points[j].test_position.value_or(0);
      if (std::abs(b - a) >= 1.0 / 3) return true;
    }
  }
  return false;
}

bool kept(const DiagnosisReport& report, std::string_view id) {
  return std::any_of(report.nuisances.begin(), report.nuisances.end(),
                     [&](const ModelScore& n) { return n.effect == id && n.significant; });
}

}  // namespace

std::vector<std::string> plan_advice(const DiagnosisInput& input, const DiagnosisReport& report) {
  std::vector<std::string> advice;
  const auto& points = input.points;
  if (distinct_amplitudes(points).size() >= 2 && !amplitudes_share_frequencies(points, 5)) {
    advice.push_back(
        "No three amplitudes a factor 5 apart share three frequencies in this plan, so rubber "
        "that softens with amplitude and rubber that stiffens with frequency look alike: dwells "
        "at every amplitude at three or more common frequencies (20-50 Hz, say) would tell them "
        "apart.");
  }
  if (!has_repeated_dwell(points)) {
    advice.push_back(
        std::string(kept(report, "test_drift")
                        ? "The mount drifted through the test (a nuisance kept in the model); "
                        : "") +
        "no dwell is repeated in this plan, so a drift through the test is told from the model "
        "alone: a reference dwell (the first one, say) repeated in the middle and at the end of "
        "the test would measure it directly.");
  }
  for (const auto& d : report.detection_limits) {
    const bool invisible = std::isinf(d.limit) ||
                           (std::isfinite(d.limit) && (d.decreasing ? d.limit < d.realistic_high
                                                                    : d.limit > d.realistic_high));
    if (!invisible) continue;
    advice.push_back("This plan cannot resolve " + d.effect +
                     " at the sizes of its realistic range (" + d.text + "); it shows " +
                     std::string(effect_info(d.effect).shows) + ": dwells there would.");
  }
  if (input.rubber_points.empty()) {
    advice.push_back(
        "Without the main-rubber-only mount's data lower-chamber compliance cannot be seen (it "
        "trades exactly against kr, Ku and Ap): test the rubber part on the same rig, Case 2 "
        "at least.");
  }
  return advice;
}

}  // namespace hem::diagnosis_stages
