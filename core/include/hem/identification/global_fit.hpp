#pragma once
// The second identification route, beyond the paper (docs/model.md): a nonlinear least-squares fit
// of the lumped parameters to every measured point of a sample at once, residuals Re and Im of
// K*_model - K*_measured (Eq. 24 with the exact fluid amplitude) divided by each point's
// standard uncertainty, started from the PIM values. Parameters are fitted in log units
// (p = p0 exp(x)) for conditioning; the covariance comes from the Jacobian at the solution.
// It is the one fitter of model_fit.hpp in the identification's configuration.

#include <complex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/identification/fit_summary.hpp"
#include "hem/identification/model_fit.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem {

// The parameters a fit may free; the others stay as in the start parameters.
enum class FitParameter { kr, br, Ap, Ku, Kl, li, Df };

// hem-params key of a parameter ("kr_n_per_m", ...).
std::string_view params_key(FitParameter parameter);

// A frequency band for the residual report: [lo_hz, hi_hz).
struct ResidualBand {
  std::string name;
  double lo_hz = 0;
  double hi_hz = 0;
};

struct GlobalFitOptions {
  // Parameters fitted; Kl is fitted in linear units (it may be 0), relative to Ku.
  std::vector<FitParameter> free{FitParameter::kr, FitParameter::br, FitParameter::Ap,
                                 FitParameter::Ku, FitParameter::Df};
  // The one fitter's options (model_fit.hpp), with the identification's tighter stopping rules:
  // the fallback uncertainty of points that carry none is a fraction of |K*| (the chi-square
  // then measures misfit against this guess, not against the noise).
  ModelFitOptions solver{.fallback_relative_uncertainty = 0.01,
                         .max_iterations = 100,
                         .function_tolerance = 1e-12,
                         .parameter_tolerance = 1e-10,
                         .gradient_tolerance = 1e-14};
  // Multiply the covariance by the reduced chi-square when it exceeds 1 (Birge ratio): honest
  // uncertainties when the model does not describe the data to within the noise.
  bool scale_covariance_by_chi2 = false;
  // Per point, a factor on the model's K*: the time-domain model's K* over the
  // equivalent-linear one at a reference parameter set (model_fit.hpp), so that the fit is not
  // biased by what the describing function misses (empty: none).
  std::vector<std::complex<double>> correction;
  // Bands of the residual report (per property k and k').
  std::vector<ResidualBand> bands{{"below 50 Hz", 0, 50}, {"50 Hz and above", 50, 1e30}};
};

// Residual statistics of one property in one band.
struct BandResidual {
  std::string property;  // "k" or "k2"
  std::string band;
  int points = 0;
  double rms_n_per_m = 0;     // RMS of model - measured
  double mean_n_per_m = 0;    // mean of model - measured (bias)
  double rms_normalised = 0;  // RMS of (model - measured) / uncertainty
};

using GlobalFitSummary = FitSummary;

struct GlobalFitResult {
  MountParams params;                 // start with the fitted values in place
  std::vector<FitParameter> free;     // in the order of values, uncertainties, correlation
  std::vector<double> values;         // SI
  std::vector<double> uncertainties;  // one standard deviation, SI
  std::vector<std::vector<double>> correlation;
  double chi2 = 0;
  int degrees_of_freedom = 0;  // 2 x points - free parameters
  double reduced_chi2 = 0;
  std::vector<BandResidual> residuals;
  GlobalFitSummary summary;

  // Value and uncertainty of a parameter (the start value and 0 if it was not free).
  double value(FitParameter parameter) const;
  double uncertainty(FitParameter parameter) const;
};

// Throws InvalidInput when there are fewer residuals than free parameters or the start is not a
// valid parameter set; a fit that does not converge is reported in the summary, not thrown.
GlobalFitResult fit_global(std::span<const FrfPoint> points, const MountParams& start,
                           const GlobalFitOptions& options = {});

}  // namespace hem
