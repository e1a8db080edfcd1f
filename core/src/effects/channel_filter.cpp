// A first-order filter on one measuring channel that nobody compensated (an anti-alias filter or
// a conditioning amplifier's bandwidth on the force or on the displacement channel).
#include <array>
#include <cmath>
#include <complex>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

// τ is signed so that one term takes either channel: τ > 0 the force channel is filtered,
// τ < 0 the displacement channel (by |τ|). The typical range is of |τ|.
constexpr std::array kParameters{
    EffectParameterInfo{"tau_s", "τ", "s", "µs", 1e-6, 20e-6, 300e-6, 100e-6},
};

constexpr EffectInfo kInfo{
    "channel_filter",
    "uncompensated channel filter",
    EffectKind::rig_artefact,
    "one channel low-pass filtered: K* turned and scaled by 1 + jωτ, growing with f",
    "A first-order low-pass (an anti-alias filter, an amplifier's bandwidth) on one channel "
    "that the rig software does not compensate. On the force channel (τ > 0) K* reads "
    "K*/(1 + jωτ): the loss angle falls by atan(ωτ) and |K| by 1/√(1 + ω²τ²). On the "
    "displacement channel (τ < 0) K* reads K*(1 + jω|τ|): the loss angle rises and |K| with "
    "it, k′ grows like ω|τ| k and k falls like ω|τ| k′, which a drive-point mass plus "
    "chamber-wall damping would imitate. Unlike a pure delay it changes |K| as well as the "
    "phase.",
    "F_meas = F/(1 + jωτ) (τ > 0);  y_meas = y/(1 + jω|τ|) (τ < 0)",
    "|τ| 20-300 µs (corners 0.5-8 kHz)",
    "the loss angle off by atan(ωτ) and |K| off by 1/√(1 + ω²τ²), growing with f, at every "
    "amplitude and in the rubber part too",
    kParameters,
};

// The force channel's response over the displacement channel's at w.
std::complex<double> relative_response(double tau_s, double omega) {
  const std::complex<double> pole(1, omega * std::abs(tau_s));
  return tau_s >= 0 ? 1.0 / pole : pole;
}

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "one channel is low-pass filtered (|K| and the loss angle off, growing with f)";
  c.starts = 2;  // either channel: a start on each side of 0
  c.add = [](MountParams& p, const CandidateContext&, int variant) {
    p.effects.channel_filter = ChannelFilter{variant == 0 ? 50e-6 : -50e-6};
  };
  c.parameters = [](const MountParams&) {
    return std::vector{
        FreeParameter{"channel_filter.tau_s",
                      [](MountParams& p) -> double& { return p.effects.channel_filter->tau_s; },
                      false, 100e-6, -2e-3, 2e-3}};
  };
  c.magnitude = [](const MountParams& p) { return p.effects.channel_filter->tau_s; };
  c.magnitude_name = "tau_s";
  c.magnitude_quantity = display_quantity(kParameters[0]);
  c.describe = [](const MountParams& p) {
    const double tau = p.effects.channel_filter->tau_s;
    // Below 80 us, w tau < 0.1 at 200 Hz: |K| differs from a delay's by under 0.5 %.
    const bool like_a_delay = std::abs(tau) < 80e-6;
    // In display units (display_quantity.hpp): "τ = 52.3 µs (a corner at 3040 Hz)".
    return std::string(tau >= 0 ? "the force" : "the displacement") +
           " channel low-pass filtered, τ = " +
           format_value(display_quantity(kParameters[0]), std::abs(tau)) + " (a corner at " +
           display_number(1 / (2 * kPi * std::abs(tau)), 3) + " Hz)" +
           (like_a_delay ? "; at this size a delay of the same τ between the channels reads "
                           "almost the same"
                         : "") +
           ": compensate it in the rig software or record the channels' response";
  };
  return c;
}

class ChannelFilterTerm final : public StoredTerm<&Effects::channel_filter> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"tau_s", -1, stored(e).tau_s}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    stored(e) = ChannelFilter{value_of(*this, values, "tau_s")};
  }
  void validate(const Effects& e) const override {
    const double tau = stored(e).tau_s;
    require(std::abs(tau) <= 1e-2, id(), "tau_s", tau,
            "within ±0.01 s (a channel's filter, corner above 16 Hz)");
  }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.channel_response.push_back(
        [tau = stored(e).tau_s](double omega) { return relative_response(tau, omega); });
  }
  bool acts_on_rubber_part() const override { return true; }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    // The displacement channel: the case a mass and wall damping imitate.
    p.effects.channel_filter = ChannelFilter{-pick(level, 20e-6, 100e-6, 300e-6)};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& channel_filter_term() {
  static const ChannelFilterTerm term;
  return term;
}

}  // namespace hem::effects
