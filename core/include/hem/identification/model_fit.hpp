#pragma once
// Least squares of any subset of a model's parameters, effects' parameters included, to the
// dynamic stiffness of a mount (and, when given, of its main-rubber-only mount, which shares
// kr, br and the rig's artefacts), evaluated by the harmonic balance (harmonic_balance.hpp)
// times a per-point correction: the time-domain model's K* over the harmonic balance's, at a
// reference parameter set, so that what the one-harmonic approximation misses is not fitted as
// if it were physics. Residuals Re and Im over each point's standard uncertainty; Ceres'
// Levenberg-Marquardt; covariance from the Jacobian at the solution.

#include <complex>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hem/identification/fit_summary.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem {

// One fitted quantity: where it lives in the parameters and how it is scaled in the fit.
struct FreeParameter {
  std::string key;  // "kr_n_per_m", or "<effect id>.<field>" for an effect's parameter
  std::function<double&(MountParams&)> field;
  // log: value = start exp(x) (positive, relative steps); linear: value = typical x' >= 0, for
  // quantities that may be 0 (a mass, a delay, a compliance).
  bool log_scale = true;
  double typical = 1;  // linear scale: the size of a step of one in the fit's coordinate
  // Bounds on the value (log scale: both must be positive), where the physics has a range: a
  // parameter the data do not determine then stays where the model is valid.
  std::optional<double> lower, upper;
  // A linear parameter with a negative lower bound takes either sign (a channel's delay or
  // filter: the sign says which channel); otherwise a linear one stays >= 0.
  bool takes_either_sign() const { return !log_scale && lower && *lower < 0; }
};

// The base parameters by key: kr_n_per_m, br_ns_per_m, Ap_m2, Ku_n_per_m5, Df, li_m, Kl_n_per_m5
// (Kl linear, typical 0.05 Ku of `reference`). Throws InvalidInput on another key.
FreeParameter base_parameter(std::string_view key, const MountParams& reference);

struct ModelFitData {
  std::span<const FrfPoint> points;
  // K*_time-domain / K*_harmonic-balance per point (empty: 1 everywhere).
  std::span<const std::complex<double>> correction;
  // The main-rubber-only mount measured on the same rig (may be empty): modelled by the same
  // parameters with no fluid (Ap = 0) and only the terms that act on the rubber part
  // (ModelTerm::acts_on_rubber_part: the rubber's and the rig's). Its kr and br are the
  // mount's, or tied to them by the part-to-part scatter (ModelFitOptions).
  std::span<const FrfPoint> rubber_points;
  // The rubber part each rubber point was measured on (0, 1, ...; empty: all on one part).
  // With a part-to-part scatter each part has kr and br of its own.
  std::span<const std::size_t> rubber_parts = {};
};

// How many rubber parts `parts` (ModelFitData::rubber_parts) names for `points` points; throws
// InvalidInput when it is neither empty nor one index a point, or skips an index.
std::size_t rubber_part_count(std::size_t points, std::span<const std::size_t> parts);

// The part-to-part scatter of two or more rubber parts' kr and br: the pooled standard deviation
// of their logarithms (each part's by the paper's means, rubber_properties), relative. Throws
// InvalidInput with fewer than two parts.
double estimate_rubber_part_scatter(std::span<const FrfPoint> points,
                                    std::span<const std::size_t> parts);

// The part-to-part scatter hem assumes between a rubber-only part and the mount's own rubber
// when none is given (docs/diagnosis.md says where it comes from).
inline constexpr double kDefaultRubberPartScatter = 0.03;
// The smallest scatter taken from an estimate: two parts alike to 0.1 % say little about the
// next one, and a prior narrower than this would hold the mount's rubber to the parts' noise.
inline constexpr double kMinimumEstimatedPartScatter = 0.005;

struct ModelFitOptions {
  double fallback_relative_uncertainty = 0.01;  // for points without uncertainties
  int max_iterations = 60;
  // Ceres' stopping rules: relative change of the cost in one step, step in the coordinates
  // relative to their size, max-norm of the gradient.
  double function_tolerance = 1e-10;
  double parameter_tolerance = 1e-9;
  double gradient_tolerance = 1e-12;
  // The rubber-only mount is another part: its kr and br differ from the mount's rubber by
  // part-to-part scatter of this relative standard deviation. 0: they are the mount's (the
  // paper's assumption); > 0: each part's kr and br are two more fitted parameters, kr exp(u)
  // and br exp(v), with the prior u, v ~ N(0, scatter^2) as two more residuals.
  double rubber_part_scatter = 0;
};

// The rubber parts' kr and br against the mount's, from a fit with a part-to-part scatter.
struct RubberPartComparison {
  double scatter = 0;  // the prior's relative standard deviation
  int parts = 1;       // rubber parts measured
  // The mount's over the rubber parts' (their geometric mean; 1.019: the mount's kr is 1.9 %
  // above the parts'), and their standard uncertainties (NaN where the covariance is
  // undefined).
  double kr_ratio = 1, kr_ratio_uncertainty = 0;
  double br_ratio = 1, br_ratio_uncertainty = 0;
  // The prior's share of the chi-square, the sum of (u^2 + v^2) / scatter^2 over the parts:
  // how far the fit had to pull the rubbers apart, in the scatter's units (a chi-square of two
  // degrees of freedom a part).
  double tension_chi2 = 0;
};

struct ModelFitResult {
  MountParams params;
  std::vector<std::string> keys;  // free parameters, in the order below
  // SI, one standard deviation; NaN for a parameter held by its bound, infinite for every
  // parameter when the Jacobian of the others is rank deficient (summary.covariance_ok false).
  std::vector<double> values, uncertainties;
  // Correlation of the free parameters (keys order); 0 off the diagonal for one held by its
  // bound or when the covariance is undefined.
  std::vector<std::vector<double>> correlation;
  // Present when the fit had rubber points and a part-to-part scatter.
  std::optional<RubberPartComparison> rubber_part;
  double chi2 = 0;    // with the part-to-part prior's two terms, when it has one
  int residuals = 0;  // 2 x (points + rubber points), + 2 a part with the part-to-part prior
  double reduced_chi2 = 0;
  FitSummary summary;
};

// Throws InvalidInput when there are fewer residuals than free parameters or the start is
// invalid, NumericalFailure when the model cannot be evaluated where the solver ends (at the
// start). A fit that stops before converging is reported (iterations, message), not thrown.
ModelFitResult fit_model(const ModelFitData& data, const MountParams& start,
                         std::span<const FreeParameter> free, const ModelFitOptions& options = {});

// Standard uncertainties of k and k' of a point, the fallback where it has none.
std::pair<double, double> point_uncertainties(const FrfPoint& point, double fallback_relative);

// The model's K* at every point (harmonic balance x correction).
std::vector<std::complex<double>> predict(const MountParams& params,
                                          std::span<const FrfPoint> points,
                                          std::span<const std::complex<double>> correction = {});

// The rubber-only mount of `params` (see ModelFitData::rubber_points).
MountParams rubber_only(const MountParams& params);

// How the periodic K* of the time-domain model is found for the correction.
enum class CorrectionMethod {
  // The multi-harmonic balance (multi_harmonic_balance.hpp): the periodic state without a
  // transient, 12-36x faster than shooting; a parameter set with a decoupler keeps the shooting
  // (the membrane's contact needs up to 255 harmonics, where the balance is ~6x slower).
  multi_harmonic_balance,
  // The time-domain shooting and marching (time_domain.hpp): the reference, and the way the
  // correction was taken before.
  time_domain,
};

// K*_periodic / K*_one-harmonic-balance at every point, for ModelFitData::correction: what the
// describing functions miss. A point where the periodic state is not found (the balance does
// not converge; the time domain does not settle within a few hundred periods) keeps factor 1.
std::vector<std::complex<double>> describing_function_correction(
    const MountParams& params, std::span<const FrfPoint> points,
    CorrectionMethod method = CorrectionMethod::multi_harmonic_balance);

}  // namespace hem
