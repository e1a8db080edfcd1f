// A second fluid path through a free membrane in a cage (the paper's types 2 and 3).
#include <array>
#include <initializer_list>

#include "hem/model/decoupler.hpp"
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
    // The compliant membrane (effects.hpp, docs/decoupler.md); left out: rigid.
    EffectParameterInfo{"cb_m_per_n", "cb", "m/N", "mm/N", 1e-3, 0.02e-3, 0.5e-3, 0, -1, true},
    EffectParameterInfo{"mm_kg", "mm", "kg", "g", 1e-3, 2e-3, 40e-3, 0, -1, true},
    EffectParameterInfo{"cf_ns_per_m", "cf", "N s/m", "N s/m", 1, 0.5, 10, 0, -1, true},
    EffectParameterInfo{"cm_ns_per_m", "cm", "N s/m", "N s/m", 1, 0.5, 10, 0, -1, true},
};

// The catalogue's example membrane (rigid) for the diagnosis's candidate and the study's hidden
// decoupler: the track-decoupler preset's of before it was calibrated compliant on the paper's
// numbers. The diagnosis's tests and detection limits were measured on it.
constexpr Decoupler kExampleMembrane{.Ad_m2 = 5.406e-4,
                                     .ld_m = 16.24e-3,
                                     .gap_m = 0.75e-3,
                                     .kd_n_per_m = 3.691e3,
                                     .kc_n_per_m = 3.927e5,
                                     .xi = 40,
                                     .cb_m_per_n = 0,
                                     .mm_kg = 0,
                                     .cf_ns_per_m = 0,
                                     .cm_ns_per_m = 0};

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
    "beyond the gap; compliant (cb > 0): Fm = (xd − xm)/cb + cf xd' plus the cage on xd, and "
    "the membrane mm xm'' = (xd − xm)/cb − kd xm − cm xm'",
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
    // The catalogue's example membrane, its fluid length set for a resonance of 120 or 200 Hz.
    Decoupler d = kExampleMembrane;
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
  c.magnitude_quantity = {"membrane resonance", "Hz", "Hz", 1};
  return c;
}

class DecouplerTerm final : public StoredTerm<&Effects::decoupler> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    const auto& d = stored(e);
    std::vector<TermValue> out{{"Ad_m2", -1, d.Ad_m2},           {"ld_m", -1, d.ld_m},
                               {"gap_m", -1, d.gap_m},           {"kd_n_per_m", -1, d.kd_n_per_m},
                               {"kc_n_per_m", -1, d.kc_n_per_m}, {"xi", -1, d.xi}};
    // The compliant membrane's, where given (a rigid one's params read as before).
    for (const TermValue& v : std::initializer_list<TermValue>{{"cb_m_per_n", -1, d.cb_m_per_n},
                                                               {"mm_kg", -1, d.mm_kg},
                                                               {"cf_ns_per_m", -1, d.cf_ns_per_m},
                                                               {"cm_ns_per_m", -1, d.cm_ns_per_m}})
      if (v.value != 0) out.push_back(v);
    return out;
  }
  void assign(Effects& e, std::span<const TermValue> v) const override {
    stored(e) = Decoupler{.Ad_m2 = value_of(*this, v, "Ad_m2"),
                          .ld_m = value_of(*this, v, "ld_m"),
                          .gap_m = value_of(*this, v, "gap_m"),
                          .kd_n_per_m = value_of(*this, v, "kd_n_per_m"),
                          .kc_n_per_m = value_of(*this, v, "kc_n_per_m"),
                          .xi = value_of(*this, v, "xi"),
                          .cb_m_per_n = value_of(*this, v, "cb_m_per_n"),
                          .mm_kg = value_of(*this, v, "mm_kg"),
                          .cf_ns_per_m = value_of(*this, v, "cf_ns_per_m"),
                          .cm_ns_per_m = value_of(*this, v, "cm_ns_per_m")};
  }
  void validate(const Effects& e) const override {
    const auto& d = stored(e);
    positive(id(), "Ad_m2", d.Ad_m2);
    positive(id(), "ld_m", d.ld_m);
    positive(id(), "gap_m", d.gap_m);
    non_negative(id(), "kd_n_per_m", d.kd_n_per_m);
    non_negative(id(), "kc_n_per_m", d.kc_n_per_m);
    non_negative(id(), "xi", d.xi);
    non_negative(id(), "cb_m_per_n", d.cb_m_per_n);
    non_negative(id(), "mm_kg", d.mm_kg);
    non_negative(id(), "cf_ns_per_m", d.cf_ns_per_m);
    non_negative(id(), "cm_ns_per_m", d.cm_ns_per_m);
    // The compliant membrane's own equation of motion needs its mass.
    if (d.compliant() && !(d.mm_kg > 0)) {
      throw InvalidInput("effect " + std::string(id()) +
                         ": mm_kg must be positive for a compliant membrane (cb_m_per_n > 0), "
                         "got " +
                         format_number(d.mm_kg));
    }
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.decoupler = stored(e);
  }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    // The catalogue's example membrane, gap 0.25-1 mm.
    Decoupler d = kExampleMembrane;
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
  const double chamber = p.Ku_n_per_m5 * d.Ad_m2 * d.Ad_m2;  // N/m on the fluid's displacement
  const double fluid_mass = p.rho_kg_per_m3 * d.ld_m * d.Ad_m2;
  if (!d.compliant()) {
    return std::sqrt((chamber + d.kd_n_per_m) / (fluid_mass + d.mm_kg)) / (2 * units::kPi);
  }
  // The lower root of det(K - w^2 M) = 0 for M = diag(m1, mm), K = [[a + kb, -kb], [-kb, kb + kd]].
  const double kb = 1.0 / d.cb_m_per_n;
  const double a = (chamber + kb) / fluid_mass, b = (kb + d.kd_n_per_m) / d.mm_kg;
  const double c = kb * kb / (fluid_mass * d.mm_kg);
  const double lower = 0.5 * (a + b) - std::sqrt(0.25 * (a - b) * (a - b) + c);
  return std::sqrt(std::max(lower, 0.0)) / (2 * units::kPi);
}

double decoupler_length_for(const MountParams& p, const Decoupler& d, double hz) {
  const double w = 2 * units::kPi * hz;
  return ((p.Ku_n_per_m5 * d.Ad_m2 * d.Ad_m2 + d.kd_n_per_m) / (w * w) - d.mm_kg) /
         (p.rho_kg_per_m3 * d.Ad_m2);
}

const Decoupler& example_rigid_membrane() {
  return effects::kExampleMembrane;
}

Decoupler decoupler_tuned_to(const MountParams& p, Decoupler d, double hz) {
  MountParams q = p;
  q.effects.decoupler = d;
  const double now = decoupler_resonance_hz(q);
  if (!(now > 0) || !(hz > 0)) return d;
  const double scale = (now / hz) * (now / hz);  // every frequency goes as 1/sqrt(inertia)
  d.ld_m *= scale;
  d.mm_kg *= scale;
  return d;
}

}  // namespace hem
