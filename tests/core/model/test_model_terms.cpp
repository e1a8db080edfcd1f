// Every model term (core/src/effects/<id>.cpp) as the rest of hem uses it through the registry:
// stored, written and read back by key, checked, removed and copied; where it enters the
// equations (TermContributions); and that the solvers see the term only through those
// contributions: a term of the paper's parameters alone (a mass, a bellow) gives the same K* as
// the paper's model with mr or Kl raised by it, bitwise.

#include "hem/model/model_term.hpp"

#include <cmath>
#include <complex>
#include <set>
#include <string>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/model/params.hpp"
#include "hem/model/presets.hpp"
#include "hem/model/test_drift.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem_test.hpp"

namespace hem {
namespace {

using test::sample1;

TEST(ModelTerms, AreTheCatalogueInItsOrderWithUniqueIds) {
  const auto terms = model_terms();
  ASSERT_EQ(terms.size(), effect_catalogue().size());
  std::set<std::string_view> ids;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    EXPECT_EQ(terms[i]->id(), effect_catalogue()[i].id);
    EXPECT_EQ(&model_term(terms[i]->id()), terms[i]);
    EXPECT_TRUE(ids.insert(terms[i]->id()).second) << terms[i]->id();
  }
  EXPECT_THROW(model_term("air"), NotFound);
}

TEST(ModelTerms, EachExampleIsStoredValidAndReadsBackFromItsValues) {
  for (const auto* term : model_terms()) {
    SCOPED_TRACE(std::string(term->id()));
    for (int level = 0; level < 3; ++level) {
      MountParams p = sample1();
      ASSERT_FALSE(term->present(p.effects));
      term->add_example(p, level);
      ASSERT_TRUE(term->present(p.effects));
      EXPECT_EQ(p.effects.active_ids(), std::vector<std::string_view>{term->id()});
      EXPECT_NO_THROW(term->validate(p.effects));
      EXPECT_NO_THROW(validate(p));

      // Its values by key, and the term assigned from them, are the same term.
      const auto values = term->values(p.effects);
      ASSERT_FALSE(values.empty());
      Effects read;
      term->assign(read, values);
      const auto again = term->values(read);
      ASSERT_EQ(again.size(), values.size());
      for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(again[i].key, values[i].key);
        EXPECT_EQ(again[i].element, values[i].element);
        EXPECT_EQ(again[i].value, values[i].value);
      }
      // Every value's key is one of its catalogue parameters.
      for (const auto& v : values) {
        bool described = false;
        for (const auto& parameter : term->info().parameters)
          described =
              described || (parameter.key == v.key && (v.element < 0) == (parameter.element < 0));
        EXPECT_TRUE(described) << v.key;
      }

      Effects copied;
      term->copy(p.effects, copied);
      EXPECT_TRUE(term->present(copied));
      term->remove(copied);
      EXPECT_FALSE(term->present(copied));
      EXPECT_TRUE(copied.empty());
    }
  }
}

TEST(ModelTerms, LargerExamplesAreLargerByTheirCandidatesMeasure) {
  for (const auto* term : model_terms()) {
    SCOPED_TRACE(std::string(term->id()));
    const auto* candidate = term->candidate();
    ASSERT_NE(candidate, nullptr);
    EXPECT_EQ(candidate->id, term->id());
    // A nuisance is never named as a cause: the diagnosis fits it on the baseline only.
    if (term->kind() == EffectKind::nuisance) {
      EXPECT_THROW((void)effect_candidate(term->id()), InvalidInput);
    } else {
      EXPECT_EQ(effect_candidate(term->id()).id, term->id());
    }
    double previous = 0;
    for (int level = 0; level < 3; ++level) {
      MountParams p = sample1();
      term->add_example(p, level);
      // A channel's filter or delay is signed by the channel it is on: its size is |tau|.
      const double size = std::abs(candidate->magnitude(p));
      // Entrained air is sized by V0: more air is a smaller V0; a decoupler by its resonance,
      // which its gap (the level) does not move.
      if (level > 0) {
        if (term->id() == "entrained_air") {
          EXPECT_LT(size, previous);
        } else if (term->id() == "decoupler") {
          EXPECT_EQ(size, previous);
        } else {
          EXPECT_GT(size, previous);
        }
      }
      previous = size;
    }
  }
}

TEST(ModelTerms, AMissingKeyIsNamedAndABadValueRefused) {
  const auto& mass = model_term("drive_point_mass");
  Effects e;
  try {
    mass.assign(e, {});
    FAIL() << "no value was given";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("drive_point_mass: missing mr_kg"), std::string::npos)
        << error.what();
  }
  const TermValue negative[] = {{"mr_kg", -1, -0.01}};
  mass.assign(e, negative);
  EXPECT_THROW(mass.validate(e), InvalidInput);
  // A Maxwell element without its time constant.
  const TermValue half_element[] = {{"k_n_per_m", 0, 1e4}};
  EXPECT_THROW(model_term("rubber_viscoelasticity").assign(e, half_element), InvalidInput);
  // Turbulent flow defaults to Blasius (scale 1).
  model_term("turbulent_track_flow").assign(e, {});
  EXPECT_EQ(e.turbulent_track_flow->scale, 1.0);
}

TEST(ModelTerms, ContributeWhereTheyEnterTheEquations) {
  MountParams p = sample1();
  const TermContributions none = contributions(p.effects);
  EXPECT_TRUE(none.only_paper_parameters());
  EXPECT_FALSE(none.nonlinear());
  for (const auto* term : model_terms())
    term->add_example(p, 1);
  const TermContributions all = contributions(p.effects);
  EXPECT_EQ(all.mass_kg, p.effects.drive_point_mass->mr_kg);
  EXPECT_EQ(all.lower_compliance_n_per_m5, p.effects.lower_chamber_compliance->Kl_n_per_m5);
  EXPECT_EQ(all.wall_damping_pa_s_per_m3, p.effects.chamber_wall_damping->cu_pa_s_per_m3);
  // The lag and the filter, each its own response, multiplied.
  ASSERT_EQ(all.channel_response.size(), 2u);
  const double omega = 2 * 3.141592653589793 * 100;
  const std::complex<double> filter(1, omega * std::abs(p.effects.channel_filter->tau_s));
  EXPECT_EQ(all.channel_response[0](omega),
            std::polar(1.0, -omega * p.effects.force_sensor_lag->tau_s));
  EXPECT_EQ(all.channel_response[1](omega), filter);  // the example is on the displacement
  EXPECT_EQ(all.channel_at(omega), all.channel_response[0](omega) * filter);
  ASSERT_EQ(all.maxwell.size(), 1u);
  EXPECT_EQ(all.maxwell[0].k_n_per_m, p.effects.rubber_viscoelasticity->elements[0].k_n_per_m);
  EXPECT_EQ(all.turbulent_scale, p.effects.turbulent_track_flow->scale);
  EXPECT_EQ(all.air_volume_m3, p.effects.entrained_air->V0_m3);
  ASSERT_TRUE(all.decoupler.has_value());
  EXPECT_EQ(all.decoupler->gap_m, p.effects.decoupler->gap_m);
  EXPECT_TRUE(all.nonlinear());

  // Only a mass and a bellow leave the paper's closed forms as they are (and a drift through the
  // test, which changes the parameters from dwell to dwell, not the equations).
  for (const auto* term : model_terms()) {
    MountParams q = sample1();
    term->add_example(q, 1);
    const bool paper = term->id() == "drive_point_mass" ||
                       term->id() == "lower_chamber_compliance" || term->id() == "test_drift";
    EXPECT_EQ(contributions(q.effects).only_paper_parameters(), paper) << term->id();
    const bool nonlinear = term->id() == "turbulent_track_flow" || term->id() == "decoupler" ||
                           term->id() == "entrained_air";
    EXPECT_EQ(contributions(q.effects).nonlinear(), nonlinear) << term->id();
    EXPECT_EQ(q.effects.has_nonlinear(), nonlinear) << term->id();
  }
}

TEST(ModelTerms, RubberPartKeepsTheTermsOfTheRubberAndTheMeasurement) {
  std::set<std::string_view> kept;
  for (const auto* term : model_terms()) {
    if (term->acts_on_rubber_part()) kept.insert(term->id());
  }
  EXPECT_EQ(kept, (std::set<std::string_view>{"rubber_viscoelasticity", "drive_point_mass",
                                              "force_sensor_lag", "channel_filter",
                                              "rubber_amplitude_softening"}));
}

// The solvers see a mass and a bellow through the contributions alone: the same K* as the paper's
// model with mr and Kl raised by them: in the closed forms (folded) and the harmonic balance
// bitwise, in the time domain to its shooting tolerance.
TEST(ModelTerms, AMassAndABellowAreThePapersParametersRaised) {
  MountParams with_terms = sample1();
  with_terms.effects.drive_point_mass = DrivePointMass{0.04};
  with_terms.effects.lower_chamber_compliance = LowerChamberCompliance{2e9};
  MountParams raised = sample1();
  raised.mr_kg += 0.04;
  raised.Kl_n_per_m5 += 2e9;
  const EquivalentLinearModel a(with_terms), b(raised);
  const HarmonicBalanceModel ha(with_terms), hb(raised);
  for (const double f : {5.0, 11.0, 40.0, 150.0}) {
    EXPECT_EQ(a.stiffness(f, 0.5e-3), b.stiffness(f, 0.5e-3)) << f;
    EXPECT_EQ(ha.stiffness(f, 0.5e-3), hb.stiffness(f, 0.5e-3)) << f;
  }
  EXPECT_TRUE(a.params().effects.empty()) << "folded into mr and Kl";
  // The time domain starts from the paper's model without its effects, so the two shoot from
  // different starts to the same orbit.
  const auto ta = simulate_dwell(with_terms, 11.0, 0.5e-3);
  const auto tb = simulate_dwell(raised, 11.0, 0.5e-3);
  EXPECT_LT(std::abs(ta.stiffness_n_per_m / tb.stiffness_n_per_m - 1.0), 1e-8);
  // And they do move K*: by more than 1 % at 150 Hz (the mass) and near fn (the bellow).
  const EquivalentLinearModel paper(sample1());
  EXPECT_GT(std::abs(a.stiffness(150, 0.5e-3) / paper.stiffness(150, 0.5e-3) - 1.0), 0.01);
  EXPECT_GT(std::abs(a.stiffness(11, 0.5e-3) / paper.stiffness(11, 0.5e-3) - 1.0), 0.01);
}

}  // namespace
}  // namespace hem

namespace hem {
namespace {

// The mount at a moment of its test: kr and the viscosity as they were then, the drift gone.
TEST(TestDrift, TheMountAtAMomentOfItsTest) {
  MountParams p = sample1();
  EXPECT_EQ(drifted_to(p, 0.5).kr_n_per_m, p.kr_n_per_m);  // nothing drifts
  p.effects.test_drift = TestDrift{0.03, 0.1};
  const MountParams first = drifted_to(p, -0.5), last = drifted_to(p, 0.5);
  EXPECT_DOUBLE_EQ(first.kr_n_per_m / last.kr_n_per_m, 1.015 / 0.985);
  EXPECT_DOUBLE_EQ(first.mu_pa_s / p.mu_pa_s, 1.05);
  EXPECT_FALSE(first.effects.test_drift.has_value());
  EXPECT_EQ(drifted_to(p, std::nullopt).effects.test_drift.has_value(), true);
  EXPECT_DOUBLE_EQ(drifted_to(p, 0.0).kr_n_per_m, p.kr_n_per_m);
}

}  // namespace
}  // namespace hem
