// Air in the upper chamber: a bulk stiffness that falls with the volume swing.
#include <array>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"V0_m3", "V0", "m³", "cm³", 1e-6, air_volume_for(kSampleAp, 1e-3, 0.25),
                        air_volume_for(kSampleAp, 1e-3, 0.05), 30e-6},
};

constexpr EffectInfo kInfo{
    "entrained_air",
    "entrained air",
    EffectKind::physical_effect,
    "air in the upper chamber: fn and k∞ fall with amplitude, Q is no longer fixed",
    "A little air dissolved or trapped in the fluid makes the upper chamber softer the larger "
    "its volume swing: the effective Ku falls with amplitude. The paper's fixed point Q then "
    "moves (fn falls with amplitude), k∞ falls, and the force carries odd harmonics.",
    "p1 = Ku V / (1 + |V|/V0)",
    "the effective Ku at the largest test amplitude 5-25 % below Ku",
    "fn and k∞ fall with amplitude: the in-phase curves no longer cross at one point",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "air in the upper chamber softens it at large amplitude (fn and Q move)";
  c.starts = 2;
  c.add = [](MountParams& p, const CandidateContext& context, int variant) {
    // Softening of 5 % or 15 % at the piston's volume swing of the largest amplitude.
    p.effects.entrained_air = EntrainedAir{
        air_volume_for(p.Ap_m2, context.largest_amplitude_m, variant == 0 ? 0.05 : 0.15)};
  };
  c.parameters = [](const MountParams&) {
    return std::vector{log_parameter(
        "entrained_air.V0_m3",
        [](MountParams& p) -> double& { return p.effects.entrained_air->V0_m3; }, 1e-12, 1.0)};
  };
  c.magnitude = [](const MountParams& p) { return p.effects.entrained_air->V0_m3; };
  c.magnitude_name = "V0_m3";
  c.magnitude_quantity = display_quantity(kParameters[0]);
  return c;
}

class EntrainedAirTerm final : public StoredTerm<&Effects::entrained_air> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"V0_m3", -1, stored(e).V0_m3}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    stored(e) = EntrainedAir{value_of(*this, values, "V0_m3")};
  }
  void validate(const Effects& e) const override { positive(id(), "V0_m3", stored(e).V0_m3); }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.air_volume_m3 = stored(e).V0_m3;
  }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    // The effective Ku at the largest amplitude (1 mm) 5-25 % below Ku.
    p.effects.entrained_air =
        EntrainedAir{air_volume_for(p.Ap_m2, 1e-3, pick(level, 0.05, 0.15, 0.25))};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& entrained_air_term() {
  static const EntrainedAirTerm term;
  return term;
}

}  // namespace hem::effects
