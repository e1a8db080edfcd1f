// The mount's properties drifting through the test (temperature): a nuisance, never a cause.
#include <array>
#include <cmath>
#include <string>

#include "hem/model/test_drift.hpp"
#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"stiffness_fall", "a (fall of kr)", "1", "%", 0.01, 0.01, 0.06, 0.03},
    EffectParameterInfo{"viscosity_fall", "c (fall of the viscosity)", "1", "%", 0.01, 0.05, 0.2,
                        0.1},
};

constexpr EffectInfo kInfo{
    "test_drift",
    "drift through the test",
    EffectKind::nuisance,
    "kr and the fluid's viscosity change from the first dwell to the last (the mount warms)",
    "A test of 174 dwells takes an hour; the mount warms with the work it dissipates and the "
    "lab with the day. Rubber softens a few tenths of a percent per kelvin and the glycol's "
    "viscosity falls 2-3 % per kelvin, so the last dwells meet a softer, thinner mount than "
    "the first. The paper takes the mount as it is at one temperature. Here kr and the "
    "viscosity change linearly with the dwell's position in the test (its order), about their "
    "values at mid-test. Frequency rises within each sweep of Table 3, so a drift in time "
    "looks like a drive-point mass to a model that does not know the order.",
    "kr(t) = kr (1 − a t),  mu(t) = mu (1 − c t),  t = −1/2 (first dwell) ... 1/2 (last)",
    "a = 1-6 %, c = 5-20 % over a test (a warming mount; negative: a cooling one)",
    "k and k' drift with the dwells' order, not with frequency or amplitude alone",
    kParameters,
};

// The baseline's nuisance (diagnosis): both falls from 0, signed (a cooling mount), up to
// +-50 % / +-90 %.
EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "kr and the fluid's viscosity drift through the test (the mount warms)";
  c.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.test_drift = TestDrift{0.0, 0.0};
  };
  c.parameters = [](const MountParams&) {
    return std::vector{FreeParameter{"test_drift.stiffness_fall",
                                     [](MountParams& q) -> double& {
                                       return q.effects.test_drift->stiffness_fall;
                                     },
                                     false, 0.02, -0.5, 0.5},
                       FreeParameter{"test_drift.viscosity_fall",
                                     [](MountParams& q) -> double& {
                                       return q.effects.test_drift->viscosity_fall;
                                     },
                                     false, 0.05, -0.9, 0.9}};
  };
  c.magnitude = [](const MountParams& p) { return 100 * p.effects.test_drift->stiffness_fall; };
  c.magnitude_name = "fall of kr over the test, %";
  c.magnitude_quantity = {"fall of kr over the test", "%", "%", 1};
  c.describe = [](const MountParams& p) {
    const auto& d = *p.effects.test_drift;
    return "kr " + std::string(d.stiffness_fall >= 0 ? "fell " : "rose ") +
           percent(std::abs(d.stiffness_fall)) + " and the viscosity " +
           (d.viscosity_fall >= 0 ? "fell " : "rose ") + percent(std::abs(d.viscosity_fall)) +
           " from the first dwell to the last";
  };
  return c;
}

class TestDriftTerm final : public StoredTerm<&Effects::test_drift> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"stiffness_fall", -1, stored(e).stiffness_fall},
            {"viscosity_fall", -1, stored(e).viscosity_fall}};
  }
  void assign(Effects& e, std::span<const TermValue> v) const override {
    stored(e) =
        TestDrift{value_of(*this, v, "stiffness_fall"), value_of(*this, v, "viscosity_fall")};
  }
  void validate(const Effects& e) const override {
    const auto& d = stored(e);
    require(d.stiffness_fall > -1 && d.stiffness_fall < 1, id(), "stiffness_fall", d.stiffness_fall,
            "in (-1, 1) (a fraction of kr; negative: kr rose)");
    require(d.viscosity_fall > -1 && d.viscosity_fall < 1, id(), "viscosity_fall", d.viscosity_fall,
            "in (-1, 1) (a fraction of the viscosity; negative: it rose)");
  }
  // No place in the equations: the model of each dwell is the mount as it was at that dwell's
  // time (drifted_to), evaluated by every solver as it is.
  void contribute(const Effects&, TermContributions&) const override {}
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    p.effects.test_drift = TestDrift{pick(level, 0.015, 0.03, 0.06), pick(level, 0.05, 0.1, 0.2)};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& test_drift_term() {
  static const TestDriftTerm term;
  return term;
}

}  // namespace hem::effects

namespace hem {

MountParams drifted_to(const MountParams& params, std::optional<double> test_position) {
  if (!params.effects.test_drift || !test_position) return params;
  MountParams p = params;
  const TestDrift d = *p.effects.test_drift;
  p.effects.test_drift.reset();
  p.kr_n_per_m *= 1 - d.stiffness_fall * *test_position;
  p.mu_pa_s *= 1 - d.viscosity_fall * *test_position;
  return p;
}

}  // namespace hem
