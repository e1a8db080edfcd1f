// Lossy upper-chamber walls: a pressure in phase with the rate of volume change.
#include <array>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"cu_pa_s_per_m3", "cu", "Pa·s/m³", "MPa·s/m³", 1e6,
                        wall_damping_for(kSampleKu, 0.03), wall_damping_for(kSampleKu, 0.2), 6e6},
};

constexpr EffectInfo kInfo{
    "chamber_wall_damping",
    "chamber-wall damping",
    EffectKind::physical_effect,
    "lossy chamber walls: high-band loss angle grows with f",
    "The upper chamber's rubber walls are not a lossless volume stiffness: their pressure "
    "has a part in phase with the rate of volume change. That adds loss Ap²·ω·cu to k' "
    "above the track's resonance, where the paper's model has only the rubber's ω br.",
    "p1 = Ku V + cu V',  V = Ai ŷ2 − Ap y1",
    "ηu = ω cu/Ku of 0.03-0.2 at 100 Hz",
    "the high-band loss angle above the rubber's, growing with f",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "the upper chamber's walls are lossy (the loss angle grows with f)";
  c.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.chamber_wall_damping = ChamberWallDamping{wall_damping_for(p.Ku_n_per_m5, 0.02)};
  };
  c.parameters = [](const MountParams& p) {
    return std::vector{linear_parameter(
        "chamber_wall_damping.cu_pa_s_per_m3",
        [](MountParams& q) -> double& { return q.effects.chamber_wall_damping->cu_pa_s_per_m3; },
        wall_damping_for(p.Ku_n_per_m5, 0.1), wall_damping_for(p.Ku_n_per_m5, 2.0))};
  };
  c.magnitude = [](const MountParams& p) { return p.effects.chamber_wall_damping->cu_pa_s_per_m3; };
  c.magnitude_name = "cu_pa_s_per_m3";
  c.magnitude_quantity = display_quantity(kParameters[0]);
  return c;
}

class ChamberWallDampingTerm final : public StoredTerm<&Effects::chamber_wall_damping> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"cu_pa_s_per_m3", -1, stored(e).cu_pa_s_per_m3}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    stored(e) = ChamberWallDamping{value_of(*this, values, "cu_pa_s_per_m3")};
  }
  void validate(const Effects& e) const override {
    non_negative(id(), "cu_pa_s_per_m3", stored(e).cu_pa_s_per_m3);
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.wall_damping_pa_s_per_m3 += stored(e).cu_pa_s_per_m3;
  }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    // eta_u = w cu / Ku of 0.03-0.2 at 100 Hz.
    p.effects.chamber_wall_damping =
        ChamberWallDamping{pick(level, 0.03, 0.1, 0.2) * p.Ku_n_per_m5 / (2 * kPi * 100)};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& chamber_wall_damping_term() {
  static const ChamberWallDampingTerm term;
  return term;
}

}  // namespace hem::effects
