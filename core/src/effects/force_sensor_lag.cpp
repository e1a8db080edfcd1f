// The force channel lags the displacement (a filter or amplifier).
#include <array>
#include <cmath>
#include <complex>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"tau_s", "τ", "s", "µs", 1e-6, 20e-6, 300e-6, 100e-6},
};

constexpr EffectInfo kInfo{
    "force_sensor_lag",
    "force-sensor lag",
    EffectKind::rig_artefact,
    "the force channel lags: loss angle lower by 360 f τ degrees",
    "A filter or amplifier in the force channel delays it against the displacement. K* is "
    "rotated by −ωτ: the loss angle falls by 360 f τ degrees, an error growing with "
    "frequency; in the high band k' can fall below ω br, an apparently negative damping of "
    "the fluid. A negative τ is the displacement channel lagging by |τ|: the loss angle "
    "rises instead.",
    "F_meas(t) = F(t − τ)",
    "20-300 µs",
    "the loss angle lower by 360 f τ degrees, growing with f; k' below ω br at high band",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "the force channel lags (the loss angle falls in proportion to f)";
  c.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.force_sensor_lag = ForceSensorLag{0.0};
  };
  // Fitted on the force's side only: a displacement channel that lags is, to first order in
  // w tau, the channel filter's negative side, and a lag free in sign imitated the rubber's
  // rising loss (Diagnosis.NamesBothEffectsOfAPairThatAThirdImitates named it for rubber
  // viscoelasticity under entrained air).
  c.parameters = [](const MountParams&) {
    return std::vector{linear_parameter(
        "force_sensor_lag.tau_s",
        [](MountParams& p) -> double& { return p.effects.force_sensor_lag->tau_s; }, 100e-6, 2e-3)};
  };
  c.magnitude = [](const MountParams& p) { return p.effects.force_sensor_lag->tau_s; };
  c.magnitude_name = "tau_s";
  c.magnitude_quantity = display_quantity(kParameters[0]);
  return c;
}

class ForceSensorLagTerm final : public StoredTerm<&Effects::force_sensor_lag> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"tau_s", -1, stored(e).tau_s}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    stored(e) = ForceSensorLag{value_of(*this, values, "tau_s")};
  }
  void validate(const Effects& e) const override {
    const double tau = stored(e).tau_s;
    require(std::abs(tau) <= 1e-2, id(), "tau_s", tau,
            "within ±0.01 s (a channel's delay against the other)");
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.channel_response.push_back(
        [tau = stored(e).tau_s](double omega) { return std::polar(1.0, -omega * tau); });
  }
  bool acts_on_rubber_part() const override { return true; }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    p.effects.force_sensor_lag = ForceSensorLag{pick(level, 20e-6, 100e-6, 300e-6)};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& force_sensor_lag_term() {
  static const ForceSensorLagTerm term;
  return term;
}

}  // namespace hem::effects
