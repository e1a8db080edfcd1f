#pragma once
// One definition per model term, as Drake has one element per force law: each effect of
// docs/effects.md (a physical effect in the mount, an artefact of the rig, or a nuisance of real
// data) is one ModelTerm, written in one file, core/src/effects/<id>.cpp. A term says
//   - what it is: its catalogue entry (id, kind, texts, parameters with units and ranges);
//   - how it is stored in Effects, checked, and read or written by parameter key;
//   - where it enters the model's equations: its TermContributions, the places in Eqs. 16-17
//     that every solver implements (closed forms, harmonic balances, time domain), so that no
//     solver names a term;
//   - how the diagnosis fits it (its candidate) and what sizes of it are realistic.
// Every list of effects in hem is a loop over model_terms(): to add a term, write its file, add
// its struct to Effects (effects.hpp), declare it in core/src/effects/terms.hpp and list it in
// core/src/effects/registry.cpp. A term that needs a new place in the equations adds that place
// here and to the solvers.

#include <complex>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "hem/model/effect_catalogue.hpp"
#include "hem/model/effects.hpp"

namespace hem {

struct MountParams;
struct EffectCandidate;

// One value of a term by its parameter key; `element` indexes a list (Maxwell elements), -1
// for a plain key.
struct TermValue {
  std::string_view key;
  int element = -1;
  double value = 0;
};

// The places in the paper's equations where terms enter, summed over the terms present. The
// solvers read these and nothing else of the effects.
struct TermContributions {
  // Linear terms that only change the paper's parameters (the closed forms fold them in).
  double mass_kg = 0;                    // at the top, beyond mr: F_meas = F + m y1''
  double lower_compliance_n_per_m5 = 0;  // beyond Kl: p2 = -Kl (Ai y2 + Ad xd)
  // Linear terms that depend on frequency.
  std::vector<MaxwellElement> maxwell;  // the rubber's relaxation: F_r += sum k_i z_i
  double wall_damping_pa_s_per_m3 = 0;  // the upper chamber: p1 += cu V'
  // The measuring chain: the force channel's response over the displacement channel's at the
  // angular frequency w (a delay, a filter on either channel). The mount's K* is read as
  // K* H(w), and harmonic h of the force as F_h H(h w); a channel is linear, so this is exact
  // in every solver.
  std::vector<std::function<std::complex<double>(double omega)>> channel_response;
  // The rubber's kr and br at the dwell's displacement amplitude Y1 (rubber that softens with
  // amplitude): each law gives factors on them; none leaves them as they are.
  struct RubberScale {
    double stiffness = 1, damping = 1;
  };
  std::vector<std::function<RubberScale(double amplitude_m)>> rubber_amplitude;
  // Nonlinear terms.
  std::optional<double> turbulent_scale;  // the track: Darcy max(64/Re, scale 0.3164 Re^-1/4)
  std::optional<double> air_volume_m3;    // the upper chamber: p1 = Ku V / (1 + |V| / V0)
  std::optional<Decoupler> decoupler;     // a second fluid path through a caged membrane

  // The product of the channel responses at w (1 without any).
  std::complex<double> channel_at(double omega) const {
    std::complex<double> h = 1.0;
    for (const auto& response : channel_response)
      h *= response(omega);
    return h;
  }
  // The product of the rubber's amplitude laws at Y1.
  RubberScale rubber_at(double amplitude_m) const {
    RubberScale scale;
    for (const auto& law : rubber_amplitude) {
      const RubberScale s = law(amplitude_m);
      scale.stiffness *= s.stiffness;
      scale.damping *= s.damping;
    }
    return scale;
  }
  // No term beyond a change of mr and Kl: the paper's closed forms and invariants hold.
  bool only_paper_parameters() const {
    return maxwell.empty() && wall_damping_pa_s_per_m3 == 0 && channel_response.empty() &&
           rubber_amplitude.empty() && !nonlinear();
  }
  bool nonlinear() const {
    return turbulent_scale.has_value() || air_volume_m3.has_value() || decoupler.has_value();
  }
};

class ModelTerm {
 public:
  virtual ~ModelTerm() = default;

  // What it is, in words and units (id, label, kind, texts, parameters).
  virtual const EffectInfo& info() const = 0;
  std::string_view id() const { return info().id; }
  EffectKind kind() const { return info().kind; }

  // Its storage in Effects.
  virtual bool present(const Effects& effects) const = 0;
  virtual void remove(Effects& effects) const = 0;
  // Sets the term in `into` to its value in `from`, where `from` has it.
  virtual void copy(const Effects& from, Effects& into) const = 0;

  // Its values by parameter key (info().parameters), and the term set from such values (every
  // required key given; throws InvalidInput naming a missing one). Then validate().
  virtual std::vector<TermValue> values(const Effects& effects) const = 0;
  virtual void assign(Effects& effects, std::span<const TermValue> values) const = 0;
  // Throws InvalidInput naming the term and field of the first value that is not finite or
  // outside its physical range (the term present).
  virtual void validate(const Effects& effects) const = 0;

  // Where it enters the equations (the term present).
  virtual void contribute(const Effects& effects, TermContributions& into) const = 0;
  // Whether it stays in the main-rubber-only mount (the rubber part of the same sample and rig):
  // terms of the rubber itself and of the measurement do, those of the fluid do not.
  virtual bool acts_on_rubber_part() const { return false; }

  // The diagnosis's candidate for it; null for a term the diagnosis does not fit.
  virtual const EffectCandidate* candidate() const { return nullptr; }
  // The term added to `params` at the low, middle or high end (level 0, 1, 2) of its realistic
  // range for that mount (docs/effects.md): what the diagnosis study hides in rig data.
  virtual void add_example(MountParams& params, int level) const = 0;
};

// Every term, in catalogue order.
std::span<const ModelTerm* const> model_terms();
// The term of an id; throws NotFound naming the known ids.
const ModelTerm& model_term(std::string_view id);
// The contributions of every term present in `effects`.
TermContributions contributions(const Effects& effects);

}  // namespace hem
