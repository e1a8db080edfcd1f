// The decision: the cause named (one effect or a pair, or none), the extended model, its gain.
#include <algorithm>

#include "diagnosis_stages.hpp"

namespace hem::diagnosis_stages {

void decide(DiagnosisReport& report, const DiagnosisOptions& options) {
  const ModelScore& base = report.baseline;
  const ModelScore* chosen = &base;
  if (!report.ranking.empty() && report.ranking.front().significant) {
    chosen = &report.ranking.front();
    report.causes = {report.ranking.front().effect};
    for (const auto& pair : report.pairs) {
      if (pair.significant && better_than(pair, *chosen, options)) {
        const auto plus = pair.effect.find('+');
        report.causes = {pair.effect.substr(0, plus), pair.effect.substr(plus + 1)};
        chosen = &pair;
        break;
      }
    }
  }
  report.cause = report.causes.empty() ? "none" : report.causes.front();
  if (report.causes.size() == 2) {
    // The ranking shows both effects of the named pair first, in the pair's order.
    std::stable_sort(
        report.ranking.begin(), report.ranking.end(),
        [&](const ModelScore& x, const ModelScore& y) {
          const auto place = [&](const ModelScore& m) {
            return m.effect == report.causes[0] ? 0 : m.effect == report.causes[1] ? 1 : 2;
          };
          return place(x) < place(y);
        });
  }
  report.extended = *chosen;
  // The cause's own gain: a nuisance kept on top of it (fit_nuisances_on_leader) is not its.
  report.gain = chosen == &base ? 1.0 : chosen->gain;
}

}  // namespace hem::diagnosis_stages
