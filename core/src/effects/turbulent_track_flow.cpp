// Track friction beyond laminar: the Blasius law at large amplitude.
#include <array>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"scale", "scale on Blasius", "1", "1", 1, 0.5, 3, 1},
};

constexpr EffectInfo kInfo{
    "turbulent_track_flow",
    "turbulent track flow",
    EffectKind::physical_effect,
    "friction beyond laminar: extra damping near fn at large amplitude",
    "The paper's track friction is laminar (64/Re) for a smooth wall. At large amplitude the "
    "flow in the track turns turbulent near resonance; the Darcy factor then follows "
    "Blasius, 0.3164 Re^−¼, times a scale for a rough wall. The turbulent law exceeds the "
    "laminar one only above Re = (202/scale)^(4/3), so at small scales the flow stays "
    "laminar nearly all the cycle and there is nothing to see.",
    "Δp = f (li/di) ½ρ|v|v,  f = max(64/Re, scale · 0.3164 Re^−¼)",
    "Re at resonance 2000-20000; scale 0.5-3 (1 = Blasius)",
    "extra, amplitude-dependent damping near fn at large amplitude; k'1 against Y1 departs "
    "from the paper's Eq. 46",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "the flow in the track is turbulent at large amplitude (extra damping near fn)";
  c.starts = 2;
  c.add = [](MountParams& p, const CandidateContext&, int variant) {
    p.effects.turbulent_track_flow = TurbulentTrackFlow{variant == 0 ? 1.0 : 3.0};
  };
  c.parameters = [](const MountParams&) {
    return std::vector{log_parameter(
        "turbulent_track_flow.scale",
        [](MountParams& p) -> double& { return p.effects.turbulent_track_flow->scale; }, 0.02, 50)};
  };
  c.magnitude = [](const MountParams& p) { return p.effects.turbulent_track_flow->scale; };
  c.magnitude_name = "scale on the Blasius factor";
  c.magnitude_quantity = {"scale on the Blasius factor", "1", "1", 1};
  return c;
}

class TurbulentTrackFlowTerm final : public StoredTerm<&Effects::turbulent_track_flow> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"scale", -1, stored(e).scale}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    TurbulentTrackFlow t;  // scale 1 (Blasius) when not given
    for (const auto& v : values) {
      if (v.key == "scale") t.scale = v.value;
    }
    stored(e) = t;
  }
  void validate(const Effects& e) const override { non_negative(id(), "scale", stored(e).scale); }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.turbulent_scale = stored(e).scale;
  }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    p.effects.turbulent_track_flow = TurbulentTrackFlow{pick(level, 0.5, 1.0, 2.0)};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& turbulent_track_flow_term() {
  static const TurbulentTrackFlowTerm term;
  return term;
}

}  // namespace hem::effects
