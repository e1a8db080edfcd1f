#pragma once
// Fixed points of the dynamic properties (Fan & Lu 2007, Section 2.3; docs/model.md, fixed points):
// curves of one property against frequency, one per excitation amplitude, cross near common
// points: P (modulus K), Q (in-phase k), R (loss angle phi), S (out-of-phase k'), T (damping b).
// Q is exact in the paper's model (k = kr + Ap^2 Ku at f = fn for every amplitude), P is exact
// for br = 0; R, S and T move with the pair of amplitudes, so their spread is information.
// T is at S's frequencies by construction: b = k'/w at one w, so two k' curves and the two b
// curves cross at the same frequency (in data too); T adds only the value k'/w there.

#include <complex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem {

enum class Property { modulus, inphase, quadrature, loss_angle, damping };

inline constexpr Property kProperties[] = {Property::modulus, Property::inphase,
                                           Property::quadrature, Property::loss_angle,
                                           Property::damping};

// "K", "k", "k2", "phi", "b" (the names of the plots and of hem-frf's columns' stems).
std::string_view to_string(Property property);
Property property_from_string(std::string_view name);  // throws InvalidInput
// 'P', 'Q', 'R', 'S', 'T'.
char fixed_point_label(Property property);
// The property of K* at f, SI: N/m (K, k, k'), rad (phi), N s/m (b).
double property_value(Property property, std::complex<double> stiffness_n_per_m,
                      double frequency_hz);

// How crossings are found and clustered. The defaults suit the paper's protocol (Table 3: steps
// of 2 or 5 Hz, four or two amplitudes) with rig-level noise.
struct FixedPointOptions {
  // A point of the difference of two curves has a sign only when it is more than this many of
  // its standard uncertainties from zero. A crossing is a change between opposite significant
  // signs, so noise wiggles where two curves lie on top of each other are not crossings.
  double significance_sigma = 2;
  // Each side of a crossing needs at least this many significant points of its sign: a lone
  // point beyond 2 sigma is one dwell in twenty, and two curves that coincide over a band (the
  // low and high ends, where the track's amplitude dependence fades) would otherwise cross
  // wherever two such points of opposite sign meet.
  int min_points_per_side = 2;
  // A change of sign through more than this many insignificant points in a row is a stretch
  // where the curves coincide, not a point crossing: counted in the message, not reported.
  int max_coincident_points = 3;
  // A crossing whose frequency uncertainty exceeds this fraction of the grid step around it is
  // too shallow to place (two curves running within noise of each other): counted in the
  // message, not reported. Crossings at the fixed points are hundreds of times sharper.
  double max_frequency_uncertainty_per_step = 0.25;
  // Locate each crossing on local rational fits of the two curves' K* (the form of Eq. 24 with
  // the fluid's damping held constant over the window), which follow the track resonance;
  // false, or where such a fit fails: a local polynomial fit of the difference.
  bool rational_fit = true;
  // Points on each side of the change of sign that the local fits use (fewer at the ends of
  // the band).
  int fit_points_per_side = 3;
  // Degree of the local polynomial (lowered where there are too few points).
  int fit_degree = 3;
  // Two amplitudes, or two frequencies, are the same within this relative difference (values
  // that went through a text file and back, or a rig's commanded values).
  double same_value_rel = 1e-9;
  // Crossings of one property more than this fraction of their frequency apart start separate
  // fixed points; a cluster that holds two crossings of the same pair of curves is split at its
  // widest gap (one pair crosses once at each fixed point).
  double cluster_gap_rel = 0.15;
  // predicted_fixed_points: the model's curves are scanned on this step, then every change of
  // sign is refined on the model itself to machine precision.
  double model_grid_step_hz = 0.05;
  // Fixed points compare every pair of curves, so their work grows with the square of the
  // amplitudes: more distinct amplitudes than this are refused (TooCostly) rather than
  // compared (5000 amplitudes took 25 s). A test plan has 2-10; 64 compare in milliseconds.
  std::size_t max_amplitudes = 64;
};

// One crossing of the curves of two amplitudes.
struct Crossing {
  Property property = Property::inphase;
  double amplitude_a_m = 0, amplitude_b_m = 0;
  double frequency_hz = 0;
  double value = 0;                     // SI, as property_value
  double frequency_uncertainty_hz = 0;  // standard uncertainty from the points' noise
  double value_uncertainty = 0;         // (NaN where the data cannot tell: two points, no
                                        // uncertainties)
  double slope_difference_per_hz = 0;   // d(value_a - value_b)/df there: steep is precise
};

// A cluster of crossings of one property: a fixed point.
struct FixedPoint {
  Property property = Property::inphase;
  double frequency_hz = 0;              // centre of the cluster
  double value = 0;                     // SI, at the centre
  double spread_hz = 0;                 // standard deviation of the member crossings' frequencies
  int crossings = 0;                    // number of member crossings
  double frequency_uncertainty_hz = 0;  // of the centre, from the data's noise
  double value_uncertainty = 0;
  bool closed_form = false;  // predicted from a closed form (Q; P for br = 0), not from crossings
  std::vector<Crossing> members;
};

struct FixedPointReport {
  std::vector<double> amplitudes_m;  // the distinct amplitudes found in the data
  // Clusters per property; a property may have none or several (phi, k', b cross twice).
  // Strongest first (most crossings), ties by frequency.
  std::vector<FixedPoint> P, Q, R, S, T;
  std::vector<Crossing> crossings;  // every crossing found
  int coincident_stretches = 0;     // changes of sign ignored: the curves coincide there
  int shallow_crossings = 0;        // crossings left out: too shallow to place
  double lo_hz = 0, hi_hz = 0;      // the band searched
  std::string message;              // for a person: what was found, or why nothing was

  const std::vector<FixedPoint>& of(Property property) const;
};

// Finds every pairwise crossing of every property in measured points (one curve per amplitude)
// and clusters them into P, Q, R, S, T. Throws InvalidInput on points that cannot be curves
// (non-finite values); fewer than two amplitudes is not an error: the report is empty and its
// message says why.
FixedPointReport find_fixed_points(std::span<const FrfPoint> points,
                                   const FixedPointOptions& options = {});

// The fixed points the model predicts for these amplitudes over [lo_hz, hi_hz]: Q and P from
// their closed forms where they hold (Q always, P only for br = 0 and mr = 0; both need a model
// without frequency-dependent effects), the others, and P otherwise, as crossings of the
// equivalent-linear model's curves (EquivalentLinearModel::stiffness), clustered as
// find_fixed_points does. Uncertainties are zero. Throws InvalidInput for a band that is not
// 0 < lo < hi, a non-finite or non-positive amplitude, or parameters the equivalent-linear
// model does not cover (nonlinear effects).
FixedPointReport predicted_fixed_points(const MountParams& params,
                                        std::span<const double> amplitudes_m, double lo_hz,
                                        double hi_hz, const FixedPointOptions& options = {});

}  // namespace hem
