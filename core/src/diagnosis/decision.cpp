// The decision: the cause named (one effect or a pair, or none), the extended model, its gain.
#include <algorithm>

#include "diagnosis_stages.hpp"

namespace hem::diagnosis_stages {

namespace {

// The share of the baseline's held-out misfit beyond the noise that `model` explains.
double explained_share(const ModelScore& model, const ModelScore& base) {
  const double rb2 = base.heldout_rms * base.heldout_rms;
  const double re2 = model.heldout_rms * model.heldout_rms;
  return rb2 > 1 ? (rb2 - re2) / (rb2 - 1) : 1.0;
}

}  // namespace

void decide(DiagnosisReport& report, const DiagnosisOptions& options) {
  const ModelScore& base = report.baseline;
  const ModelScore* chosen = &base;
  // The rubber part's evidence names what held-out points cannot see (gain about 1): the share
  // applies to what the points see.
  const auto explains_enough = [&](const ModelScore& m) {
    return m.heldout_rms * options.min_heldout_gain >= base.heldout_rms ||
           explained_share(m, base) >= options.min_explained_share;
  };
  if (!report.ranking.empty() && report.ranking.front().significant &&
      explains_enough(report.ranking.front())) {
    chosen = &report.ranking.front();
    report.causes = {report.ranking.front().effect};
    for (const auto& pair : report.pairs) {
      if (pair.significant && better_than(pair, *chosen, options) && explains_enough(pair)) {
        const auto plus = pair.effect.find('+');
        report.causes = {pair.effect.substr(0, plus), pair.effect.substr(plus + 1)};
        chosen = &pair;
        break;
      }
    }
  }
  if (report.causes.empty() && !report.ranking.empty() && report.ranking.front().significant) {
    const ModelScore& leader = report.ranking.front();
    report.notes.push_back(
        leader.effect + " predicts held-out data significantly better but explains only " +
        fixed(100 * explained_share(leader, base), 0) +
        " % of the misfit beyond the noise (held-out RMS " + fixed(base.heldout_rms, 1) + " -> " +
        fixed(leader.heldout_rms, 1) + " sigma): a leading candidate, not a cause.");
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
