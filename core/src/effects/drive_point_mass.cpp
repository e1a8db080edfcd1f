// A mass at the top that the rig does not cancel.
#include <array>

#include "term_support.hpp"
#include "terms.hpp"

namespace hem::effects {
namespace {

constexpr std::array kParameters{
    EffectParameterInfo{"mr_kg", "mr", "kg", "g", 1e-3, 0.01, 0.1, 0.05},
};

constexpr EffectInfo kInfo{
    "drive_point_mass",
    "drive-point mass",
    EffectKind::rig_artefact,
    "an uncancelled mass at the top: high-band k falls ∝ f²",
    "The force is measured through whatever moves with the top of the mount: the rubber's "
    "own top, the fixture, the load cell's moving half. A rig that does not cancel that mass "
    "measures F + mr y1'', so k falls by mr ω², invisible at 20 Hz and tens of N/mm at "
    "200 Hz.",
    "F_meas = F + mr y1''",
    "10-100 g",
    "high-band k falls like f²; k' and the loss angle are untouched",
    kParameters,
};

EffectCandidate make_candidate() {
  EffectCandidate c;
  c.id = kInfo.id;
  c.what = "a mass at the top of the mount is not cancelled (k falls like f^2)";
  c.add = [](MountParams& p, const CandidateContext&, int) {
    p.effects.drive_point_mass = DrivePointMass{0.0};
  };
  c.parameters = [](const MountParams&) {
    return std::vector{linear_parameter(
        "drive_point_mass.mr_kg",
        [](MountParams& p) -> double& { return p.effects.drive_point_mass->mr_kg; }, 0.05, 1.0)};
  };
  c.magnitude = [](const MountParams& p) { return p.effects.drive_point_mass->mr_kg; };
  c.magnitude_name = "mr_kg";
  c.magnitude_quantity = display_quantity(kParameters[0]);
  return c;
}

class DrivePointMassTerm final : public StoredTerm<&Effects::drive_point_mass> {
 public:
  const EffectInfo& info() const override { return kInfo; }
  std::vector<TermValue> values(const Effects& e) const override {
    return {{"mr_kg", -1, stored(e).mr_kg}};
  }
  void assign(Effects& e, std::span<const TermValue> values) const override {
    stored(e) = DrivePointMass{value_of(*this, values, "mr_kg")};
  }
  void validate(const Effects& e) const override { non_negative(id(), "mr_kg", stored(e).mr_kg); }
  void contribute(const Effects& e, TermContributions& into) const override {
    into.mass_kg += stored(e).mr_kg;
  }
  bool acts_on_rubber_part() const override { return true; }
  const EffectCandidate* candidate() const override { return &candidate_; }
  void add_example(MountParams& p, int level) const override {
    p.effects.drive_point_mass = DrivePointMass{pick(level, 0.01, 0.04, 0.1)};
  }

 private:
  EffectCandidate candidate_ = make_candidate();
};

}  // namespace

const ModelTerm& drive_point_mass_term() {
  static const DrivePointMassTerm term;
  return term;
}

}  // namespace hem::effects
