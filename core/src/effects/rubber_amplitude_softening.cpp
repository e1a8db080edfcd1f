// Rubber that softens with amplitude (the Payne effect): a nuisance of real data, never a cause.
#include <array>
#include <string>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"softening", "softening", "1", "%", 0.01, 0.01, 0.1, 0.04},
    EffectParameterInfo{"damping_rise", "damping rise", "1", "%", 0.01, 0.01, 0.1, 0.05},
    EffectParameterInfo{"corner_m", "corner amplitude", "m", "mm", 1e-3, 0.1e-3, 1e-3, 0.3e-3},
};

constexpr EffectInfo kInfo{
    "rubber_amplitude_softening",
    "rubber softening with amplitude",
    EffectKind::nuisance,
    "filled rubber softens with amplitude (Payne): k at 1 mm a few % below k at 0.05 mm",
    "Filled rubber is stiffer at small strain than at large: the filler's network breaks up "
    "and re-forms with every cycle (the Payne effect), so the rubber's stiffness falls with "
    "the dwell's amplitude and its loss grows. The paper takes kr and br as constants. In "
    "Kraus' form, kr and br at amplitude Y1 are kr (1 − s g) and br (1 + d g), with "
    "g = Y1/(Y1 + Yc): s the softening and d the rise of the damping at large amplitude, Yc "
    "the corner amplitude. It is a property of the part, present in the main-rubber-only "
    "mount too; a test plan that ties amplitude to band (Table 3) makes it look like rubber "
    "that stiffens with frequency.",
    "kr(Y1) = kr (1 − s g),  br(Y1) = br (1 + d g),  g = Y1/(Y1 + Yc)",
    "s = 1-10 % and d = 0-10 % at large amplitude, Yc = 0.1-1 mm",
    "k falls with amplitude at every frequency (the rubber part's too), k' rises with it",
    kParameters,
};

// Kraus' shape with exponent 1/2: 0 at zero amplitude, 1/2 at the corner, 1 at large amplitude.
double kraus(double amplitude_m, double corner_m) {
  return amplitude_m / (amplitude_m + corner_m);
}

// The baseline's nuisance (diagnosis: fitted and kept where the data support it, never a
// cause): softening and damping rise linear from 0, the corner log-bounded in 0.05-5 mm.
EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "the rubber softens with amplitude (Payne): k falls and k' rises with the amplitude";
  c.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.rubber_amplitude_softening = RubberAmplitudeSoftening{0.01, 0.01, 0.3e-3};
  };
  c.parameters = [](const MountParams&) {
    const auto field = [](double RubberAmplitudeSoftening::*member) {
      return [member](MountParams& q) -> double& {
        return (*q.effects.rubber_amplitude_softening).*member;
      };
    };
    return std::vector{linear_parameter("rubber_amplitude_softening.softening",
                                        field(&RubberAmplitudeSoftening::softening), 0.02, 0.5),
                       linear_parameter("rubber_amplitude_softening.damping_rise",
                                        field(&RubberAmplitudeSoftening::damping_rise), 0.02, 1.0),
                       log_parameter("rubber_amplitude_softening.corner_m",
                                     field(&RubberAmplitudeSoftening::corner_m), 0.05e-3, 5e-3)};
  };
  // The fall of kr from 0.05 to 1 mm, in %.
  c.magnitude = [](const MountParams& p) {
    const auto& r = *p.effects.rubber_amplitude_softening;
    return 100 * r.softening * (kraus(1e-3, r.corner_m) - kraus(0.05e-3, r.corner_m));
  };
  c.magnitude_name = "fall of kr from 0.05 to 1 mm, %";
  c.magnitude_quantity = {"fall of kr from 0.05 to 1 mm", "%", "%", 1};
  c.describe = [](const MountParams& p) {
    const auto& r = *p.effects.rubber_amplitude_softening;
    const double g = kraus(1e-3, r.corner_m) - kraus(0.05e-3, r.corner_m);
    return "the rubber softens " + percent(r.softening * g) +
           " from 0.05 to 1 mm and its damping " + "rises " + percent(r.damping_rise * g);
  };
  return c;
}

class RubberAmplitudeSofteningTerm final : public StoredTerm<&Effects::rubber_amplitude_softening> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    const auto& r = stored(e);
    return {{"softening", -1, r.softening},
            {"damping_rise", -1, r.damping_rise},
            {"corner_m", -1, r.corner_m}};
  }
  void assign(Effects& e, std::span<const TermValue> v) const override {
    stored(e) = RubberAmplitudeSoftening{value_of(*this, v, "softening"),
                                         value_of(*this, v, "damping_rise"),
                                         value_of(*this, v, "corner_m")};
  }
  void validate(const Effects& e) const override {
    const auto& r = stored(e);
    require(r.softening >= 0 && r.softening < 1, id(), "softening", r.softening,
            "in [0, 1) (a fraction of kr)");
    non_negative(id(), "damping_rise", r.damping_rise);
    positive(id(), "corner_m", r.corner_m);
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.rubber_amplitude.push_back([r = stored(e)](double amplitude_m) {
      const double g = kraus(amplitude_m, r.corner_m);
      return TermContributions::RubberScale{1.0 - r.softening * g, 1.0 + r.damping_rise * g};
    });
  }
  bool acts_on_rubber_part() const override { return true; }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    const double s = pick(level, 0.02, 0.04, 0.08);
    p.effects.rubber_amplitude_softening = RubberAmplitudeSoftening{s, s, 0.3e-3};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& rubber_amplitude_softening_term() {
  static const RubberAmplitudeSofteningTerm term;
  return term;
}

}  // namespace hem::effects
