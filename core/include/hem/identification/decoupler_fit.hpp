#pragma once
// The decoupler membrane of a type 2 or type 3 mount (the paper's Section 2.2.3-2.2.4)
// identified from the mount's measured dynamic stiffness: a rigid membrane's area Ad, the length
// ld of the fluid slug through it, the half-gap h of its cage, its stiffness kd and the loss ξ
// across it, or a compliant membrane's (effects.hpp) ld, h, kd, compliance cb, mass mm and
// viscous losses cf and cm, fitted by least squares with the sample's own kr, br, Ap and Ku
// (another part than the type 1 mount: part-to-part scatter) and the rest of the mount held at the
// type 1 mount's parameters (the same track and chamber: the lab's identified type 1 mount, or the
// sample's own PIM where there is none). The model is the harmonic balance times the time-domain
// model's correction (model_fit.hpp), refreshed after each pass: the membrane's contact on its cage
// is far from one harmonic. Each parameter is said to be determined by the data or not, from its
// standard uncertainty. The nuisances real data carry (rubber that softens with amplitude, a drift
// through the test) are tried with the membrane and kept where they explain much of the misfit.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/identification/fit_summary.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem {

struct DecouplerParameter {
  // "Ad_m2", "ld_m", "gap_m", "kd_n_per_m", "kc_n_per_m", "xi", and for a compliant membrane
  // "cb_m_per_n", "mm_kg", "cf_ns_per_m", "cm_ns_per_m"
  std::string key;
  double value = 0;
  // One standard deviation, SI, scaled by sqrt(chi2 / dof) where the fit's misfit exceeds the
  // noise; NaN when held or pinned at a bound of its physical range.
  double uncertainty = 0;
  bool fitted = true;       // false: held at its start (the cage's kc; a compliant one's Ad and ξ)
  bool determined = false;  // fitted, and its relative uncertainty within the option's limit
  std::string note;         // why it is held or not determined; empty when determined
};

// A nuisance of the catalogue (`hem effects`: rubber_amplitude_softening, test_drift) tried
// with the membrane.
struct DecouplerNuisance {
  std::string id;
  bool kept = false;  // in the fitted model (DecouplerIdentification::params)
  // χ² per degree of freedom of the trial with it (and the others kept), and of the trial
  // without it (the others, or none), on the same correction.
  double reduced_chi2 = 0, chi2_without = 0;
  double magnitude = 0;  // its size as one number (`magnitude_name`), as fitted
  std::string magnitude_name;
  std::string magnitude_unit;  // the unit of `magnitude` (EffectCandidate::magnitude_quantity)
  std::string note;            // what it amounts to where kept; why it was not, otherwise
};

struct DecouplerIdentification {
  MountParams params;  // the type 1 parameters with the fitted membrane
  // The membrane's, in the order of `keys` above, then the sample's own kr_n_per_m,
  // br_ns_per_m, Ap_m2 and Ku_n_per_m5 (fitted with it: another part than the type 1 mount).
  std::vector<DecouplerParameter> parameters;
  // Each nuisance tried, in the catalogue's order; those kept are in `params` and their
  // parameters ("test_drift.stiffness_fall", ...) end `correlation_keys`.
  std::vector<DecouplerNuisance> nuisances;
  // Correlation of the fitted parameters, in the order of their keys here.
  std::vector<std::string> correlation_keys;
  std::vector<std::vector<double>> correlation;
  // The membrane's fluid resonance against the upper chamber (decoupler_resonance_hz).
  double membrane_resonance_hz = 0;
  // χ² per degree of freedom with the membrane, and of the type 1 model alone at the same points
  // (the time-domain correction included in both): what the membrane explains.
  double reduced_chi2 = 0, type1_reduced_chi2 = 0;
  int points = 0;
  int correction_passes = 0;  // time-domain corrections taken
  FitSummary summary;
};

// The membrane's forms the fit tries (effects.hpp): either, the best fit deciding, or one alone
// (where the lab knows its mount's, or to spare the starts of the other).
enum class MembraneForm { any, rigid, compliant };
// "any", "rigid", "compliant"; parse_membrane_form throws InvalidInput naming them on another.
std::string_view membrane_form_name(MembraneForm form);
MembraneForm parse_membrane_form(std::string_view text);

struct DecouplerFitOptions {
  MembraneForm form = MembraneForm::any;
  // A fitted parameter is determined when its relative standard uncertainty is at most this.
  double determined_max_relative = 0.25;
  // Above this χ² per degree of freedom the fitted model does not describe the data and no
  // parameter is called determined, whatever its uncertainty: on the rig's data of the presets'
  // membranes the fit reaches 9-11 (what the time-domain correction leaves at 1 % noise); a
  // membrane that rattles on its cage, whose periodic state the rig and the model may find on
  // different branches, left 470.
  double determined_max_reduced_chi2 = 30;
  // Passes of the time-domain correction after the harmonic-balance fit (0: none), and up to
  // `max_correction_passes` while each still lowers χ² per degree of freedom by a tenth or more:
  // on the type 2 preset's rig data four passes reach the noise; on type 3's, whose membrane
  // slams its cage at 1 mm (the one-harmonic balance 16 % off), four left χ²/dof at 10-15 and
  // the losses 10-15 % off, eight 1.2 and every coefficient within 0.7 %.
  int correction_passes = 4;
  int max_correction_passes = 10;
  // Whether the catalogue's nuisances are tried (after the passes; then `nuisance_passes` more
  // where one is kept), and the likelihood ratio that keeps one: the fall of χ² it brings, in
  // units of the misfit per degree of freedom with it (where that exceeds 1). On clean rig data
  // of the presets' membranes they bring none; a drift of kr by 3 % through the test and a
  // rubber softening 4 % with amplitude in the same data, 220 and 100.
  bool fit_nuisances = true;
  double nuisance_min_likelihood_ratio = 25;
  int nuisance_passes = 2;
  ModelFitOptions fit;
};

// Fits the membrane, kr, br, Ap and Ku to `points` with everything else held at `type1` (the type 1
// mount of the same track and chamber). Starts from the presets' (compliant) type 2 and type 3
// membranes and the catalogue's rigid one, each with its inertias scaled for a resonance at the
// data's second peak of |K*|, and keeps the best: its form is the fitted membrane's. The points are
// taken to be in the order they were measured, where they carry no test_position
// (with_test_positions). Throws InvalidInput when `type1` already has a decoupler or there are
// fewer points than parameters, NumericalFailure when no start can be fitted.
DecouplerIdentification identify_decoupler(std::span<const FrfPoint> points,
                                           const MountParams& type1,
                                           const DecouplerFitOptions& options = {});

}  // namespace hem
