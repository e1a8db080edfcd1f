// A lower bellow that is not free: the lower chamber's bulk stiffness Kl.
#include <array>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"Kl_n_per_m5", "Kl", "N/m⁵", "GN/m⁵", 1e9, 0.02 * kSampleKu,
                        0.1 * kSampleKu, 2e9},
};

constexpr EffectInfo kInfo{
    "lower_chamber_compliance",
    "lower-chamber compliance",
    EffectKind::physical_effect,
    "a stiff bellow, Kl > 0: low-band k above kr (visible only with the main rubber known)",
    "The paper takes the lower bellow as free (Kl = 0). A bellow with some stiffness resists "
    "the fluid that the track pushes into it, which raises the track's resonance and lifts "
    "the low-band stiffness above kr. From one mount's dynamic stiffness alone it is a blind "
    "spot: kr + Ap²Ku·Kl/(Ku+Kl), Ku + Kl and Ap·Ku/(Ku+Kl) with Kl = 0 give exactly the "
    "same K*. It shows only when kr is measured on its own, on the main-rubber-only mount "
    "(--rubber, rubber_sample_id).",
    "p2 = −Kl (Ai ŷ2 + Ad xd)",
    "Kl = 0.02-0.1 Ku",
    "low-band k above kr by about Ap²Ku·Kl/(Ku+Kl); fn higher than the Ku from k∞ predicts",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "the lower chamber's bellow is not free (it stiffens the fluid path)";
  c.needs_rubber_part =
      "Kl trades against kr, Ku and Ap exactly; the main-rubber-only mount resolves it: give its "
      "data as the rubber sample";
  c.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.lower_chamber_compliance = LowerChamberCompliance{0.02 * p.Ku_n_per_m5};
  };
  c.parameters = [](const MountParams& p) {
    return std::vector{linear_parameter(
        "lower_chamber_compliance.Kl_n_per_m5",
        [](MountParams& q) -> double& { return q.effects.lower_chamber_compliance->Kl_n_per_m5; },
        0.05 * p.Ku_n_per_m5, p.Ku_n_per_m5)};
  };
  c.magnitude = [](const MountParams& p) {
    return p.effects.lower_chamber_compliance->Kl_n_per_m5;
  };
  c.magnitude_name = "Kl_n_per_m5";
  c.magnitude_quantity = display_quantity(kParameters[0]);
  return c;
}

class LowerChamberComplianceTerm final : public StoredTerm<&Effects::lower_chamber_compliance> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"Kl_n_per_m5", -1, stored(e).Kl_n_per_m5}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    stored(e) = LowerChamberCompliance{value_of(*this, values, "Kl_n_per_m5")};
  }
  void validate(const Effects& e) const override {
    non_negative(id(), "Kl_n_per_m5", stored(e).Kl_n_per_m5);
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.lower_compliance_n_per_m5 += stored(e).Kl_n_per_m5;
  }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    p.effects.lower_chamber_compliance =
        LowerChamberCompliance{pick(level, 0.02, 0.05, 0.1) * p.Ku_n_per_m5};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& lower_chamber_compliance_term() {
  static const LowerChamberComplianceTerm term;
  return term;
}

}  // namespace hem::effects
