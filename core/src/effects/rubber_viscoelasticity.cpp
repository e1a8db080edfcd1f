// The main rubber's relaxation: Maxwell elements in parallel with the paper's kr and br.
#include <array>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"k_n_per_m", "k₁", "N/m", "N/mm", 1e3, 0.1 * kSampleKr, 0.4 * kSampleKr,
                        40e3, 0},
    EffectParameterInfo{"tau_s", "τ₁", "s", "ms", 1e-3, tau_for(150), tau_for(10), 2e-3, 0},
    EffectParameterInfo{"k_n_per_m", "k₂", "N/m", "N/mm", 1e3, 0.1 * kSampleKr, 0.4 * kSampleKr, 0,
                        1, true},
    EffectParameterInfo{"tau_s", "τ₂", "s", "ms", 1e-3, tau_for(150), tau_for(10), 0, 1, true},
};

constexpr EffectInfo kInfo{
    "rubber_viscoelasticity",
    "rubber viscoelasticity",
    EffectKind::physical_effect,
    "Maxwell elements in the main rubber: k keeps rising across the high band",
    "The paper takes the main rubber as a spring kr and a dashpot br. Filled rubber relaxes: "
    "its stiffness rises with frequency and its loss is not proportional to it. Each Maxwell "
    "element, a spring ki in series with a dashpot of time constant τi, adds "
    "ki jωτi/(1 + jωτi) to the rubber's K*: nothing well below its corner 1/(2πτi), ki well "
    "above it, most loss near it. Left out, it biases Ap, which the paper's method takes "
    "from the high-band plateau of k.",
    "F_r = kr y1 + br y1' + Σ ki zi,  zi' = y1' − zi/τi",
    "one or two elements, Σ ki = 0.1-0.4 kr, corners 1/(2πτi) in 10-150 Hz",
    "in-phase k keeps rising across 50-200 Hz instead of a plateau; the rubber's loss is not "
    "proportional to ω",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "the main rubber is viscoelastic (its stiffness rises with frequency)";
  c.starts = 3;
  c.add = [](MountParams& p, const CandidateContext&, int variant) {
    // One Maxwell element of 0.2 kr with its corner at 20, 60 or 150 Hz.
    constexpr std::array corners_hz{20.0, 60.0, 150.0};
    const double tau = 1.0 / (2 * kPi * corners_hz[static_cast<std::size_t>(variant)]);
    p.effects.rubber_viscoelasticity = RubberViscoelasticity{{{0.2 * p.kr_n_per_m, tau}}};
  };
  c.parameters = [](const MountParams& p) {
    using E = MaxwellElement;
    const auto field = [](double E::*member) {
      return [member](MountParams& q) -> double& {
        return q.effects.rubber_viscoelasticity->elements[0].*member;
      };
    };
    // Corners within 5-500 Hz: outside, an element is only more br or more kr.
    return std::vector{log_parameter("rubber_viscoelasticity.k_n_per_m", field(&E::k_n_per_m),
                                     0.002 * p.kr_n_per_m, 2 * p.kr_n_per_m),
                       log_parameter("rubber_viscoelasticity.tau_s", field(&E::tau_s),
                                     1 / (2 * kPi * 500), 1 / (2 * kPi * 5))};
  };
  c.magnitude = [](const MountParams& p) {
    double sum = 0;
    for (const auto& e : p.effects.rubber_viscoelasticity->elements)
      sum += e.k_n_per_m;
    return sum / p.kr_n_per_m;
  };
  c.magnitude_name = "sum of the Maxwell stiffnesses over kr";
  c.magnitude_quantity = {"the Maxwell stiffnesses over kr", "1", "%", 0.01};
  return c;
}

class RubberViscoelasticityTerm final : public StoredTerm<&Effects::rubber_viscoelasticity> {
 public:
  const EffectInfo& info() const override { return kInfo; }

  std::vector<TermValue> values(const Effects& e) const override {
    std::vector<TermValue> out;
    int index = 0;
    for (const auto& element : stored(e).elements) {
      out.push_back({"k_n_per_m", index, element.k_n_per_m});
      out.push_back({"tau_s", index, element.tau_s});
      ++index;
    }
    return out;
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    int elements = 0;
    for (const auto& v : values)
      elements = std::max(elements, v.element + 1);
    RubberViscoelasticity r;
    for (int i = 0; i < elements; ++i)
      r.elements.push_back(
          {value_of(*this, values, "k_n_per_m", i), value_of(*this, values, "tau_s", i)});
    stored(e) = std::move(r);
  }
  void validate(const Effects& e) const override {
    const auto& elements = stored(e).elements;
    if (elements.empty() || elements.size() > 3) {
      throw InvalidInput("effect rubber_viscoelasticity: give 1 to 3 elements, got " +
                         std::to_string(elements.size()));
    }
    for (const auto& element : elements) {
      positive(id(), "k_n_per_m", element.k_n_per_m);
      positive(id(), "tau_s", element.tau_s);
    }
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    const auto& elements = stored(e).elements;
    into.maxwell.insert(into.maxwell.end(), elements.begin(), elements.end());
  }
  bool acts_on_rubber_part() const override { return true; }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    // One element, sum k = 0.1-0.4 kr, corner 50 Hz.
    p.effects.rubber_viscoelasticity =
        RubberViscoelasticity{{{pick(level, 0.1, 0.25, 0.4) * p.kr_n_per_m, tau_for(50)}}};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& rubber_viscoelasticity_term() {
  static const RubberViscoelasticityTerm term;
  return term;
}

}  // namespace hem::effects
