// A second fluid path through a free membrane in a cage (the paper's types 2 and 3).
#include <array>

#include "hem/model/decoupler.hpp"
#include "hem/model/presets.hpp"
#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"Ad_m2", "Ad", "m²", "mm²", 1e-6, 300e-6, 900e-6, 540.6e-6},
    EffectParameterInfo{"ld_m", "ld", "m", "mm", 1e-3, 10e-3, 25e-3, 16.24e-3},
    EffectParameterInfo{"gap_m", "half-gap h", "m", "mm", 1e-3, 0.2e-3, 1e-3, 0.75e-3},
    EffectParameterInfo{"kd_n_per_m", "kd", "N/m", "N/mm", 1e3, 2e3, 10e3, 3.691e3},
    EffectParameterInfo{"kc_n_per_m", "kc", "N/m", "N/mm", 1e3, 100e3, 1000e3, 392.7e3},
    EffectParameterInfo{"xi", "ξ", "1", "1", 1, 20, 80, 40},
};

constexpr EffectInfo kInfo{
    "decoupler",
    "decoupler",
    EffectKind::physical_effect,
    "a free membrane in a cage: dip and peak at 100-200 Hz at small amplitude",
    "A second fluid path, parallel to the track: a membrane of area Ad moving freely in a "
    "cage of half-gap h, with the fluid inertance ρ ld/Ad, a membrane stiffness kd inside "
    "the gap, the cage's contact stiffness kc outside it, and a local loss ξ across it. At "
    "small amplitude it short-circuits the upper chamber: the stiffness dips, then peaks at "
    "the membrane's resonance. At large amplitude the membrane bottoms on its cage and the "
    "mount acts like one without it. The paper's types 2 and 3 are decoupler mounts.",
    "ρ ld xd'' = p2 − p1 − Fm(xd)/Ad − ½ρξ|xd'|xd',  Fm = kd xd, plus kc (|xd| − h) "
    "beyond the gap",
    "membrane resonance 100-250 Hz; half-gap 0.2-1 mm",
    "at small amplitude a stiffness dip then a peak at 100-200 Hz (the paper's type 2: K min "
    "209 N/mm at 132 Hz, peak 789 N/mm at 180 Hz); at large amplitude none",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "a decoupler membrane opens a second fluid path (dip and peak at 100-200 Hz)";
  c.starts = 2;
  c.dear = true;  // the membrane's contact: 60 % of a hidden mass's diagnosis
  c.add = [](MountParams& p, const CandidateContext&, int variant) {
    // The type-2 membrane of the presets, its fluid length set for a resonance of 120 or 200 Hz.
    Decoupler d = *preset("track-decoupler").params.effects.decoupler;
    d.ld_m = decoupler_length_for(p, d, variant == 0 ? 120.0 : 200.0);
    p.effects.decoupler = d;
  };
  c.parameters = [](const MountParams& p) {
    const auto field = [](double Decoupler::*member) {
      return [member](MountParams& q) -> double& { return (*q.effects.decoupler).*member; };
    };
    const Decoupler& d = *p.effects.decoupler;
    return std::vector{
        log_parameter("decoupler.Ad_m2", field(&Decoupler::Ad_m2), 1e-3 * d.Ad_m2, 5 * d.Ad_m2),
        log_parameter("decoupler.ld_m", field(&Decoupler::ld_m), decoupler_length_for(p, d, 400),
                      decoupler_length_for(p, d, 50)),
        log_parameter("decoupler.gap_m", field(&Decoupler::gap_m), 0.05e-3, 3e-3),
        log_parameter("decoupler.xi", field(&Decoupler::xi), 0.05, 50)};
  };
  c.magnitude = decoupler_resonance_hz;
  c.magnitude_name = "membrane resonance, Hz";
  return c;
}

class DecouplerTerm final : public StoredTerm<&Effects::decoupler> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    const auto& d = stored(e);
    return {{"Ad_m2", -1, d.Ad_m2},           {"ld_m", -1, d.ld_m},
            {"gap_m", -1, d.gap_m},           {"kd_n_per_m", -1, d.kd_n_per_m},
            {"kc_n_per_m", -1, d.kc_n_per_m}, {"xi", -1, d.xi}};
  }
  void assign(Effects& e, std::span<const TermValue> v) const override {
    stored(e) = Decoupler{value_of(*this, v, "Ad_m2"),      value_of(*this, v, "ld_m"),
                          value_of(*this, v, "gap_m"),      value_of(*this, v, "kd_n_per_m"),
                          value_of(*this, v, "kc_n_per_m"), value_of(*this, v, "xi")};
  }
  void validate(const Effects& e) const override {
    const auto& d = stored(e);
    positive(id(), "Ad_m2", d.Ad_m2);
    positive(id(), "ld_m", d.ld_m);
    positive(id(), "gap_m", d.gap_m);
    non_negative(id(), "kd_n_per_m", d.kd_n_per_m);
    non_negative(id(), "kc_n_per_m", d.kc_n_per_m);
    non_negative(id(), "xi", d.xi);
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.decoupler = stored(e);
  }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    // The type-2 membrane of the presets, gap 0.25-1 mm.
    Decoupler d = *preset("track-decoupler").params.effects.decoupler;
    d.gap_m = pick(level, 0.25e-3, 0.5e-3, 1.0e-3);
    p.effects.decoupler = d;
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& decoupler_term() {
  static const DecouplerTerm term;
  return term;
}

}  // namespace hem::effects

namespace hem {

double decoupler_resonance_hz(const MountParams& p) {
  if (!p.effects.decoupler) return 0;
  const auto& d = *p.effects.decoupler;
  return std::sqrt((p.Ku_n_per_m5 * d.Ad_m2 * d.Ad_m2 + d.kd_n_per_m) /
                   (p.rho_kg_per_m3 * d.ld_m * d.Ad_m2)) /
         (2 * units::kPi);
}

double decoupler_length_for(const MountParams& p, const Decoupler& d, double hz) {
  const double w = 2 * units::kPi * hz;
  return (p.Ku_n_per_m5 * d.Ad_m2 * d.Ad_m2 + d.kd_n_per_m) / (p.rho_kg_per_m3 * d.Ad_m2 * w * w);
}

}  // namespace hem
