#include "hem/identification/global_fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "hem/identification/model_fit.hpp"
#include "hem/support/error.hpp"
#include "hem/support/invariant.hpp"

namespace hem {
namespace {

double& field(MountParams& p, FitParameter parameter) {
  switch (parameter) {
    case FitParameter::kr:
      return p.kr_n_per_m;
    case FitParameter::br:
      return p.br_ns_per_m;
    case FitParameter::Ap:
      return p.Ap_m2;
    case FitParameter::Ku:
      return p.Ku_n_per_m5;
    case FitParameter::Kl:
      return p.Kl_n_per_m5;
    case FitParameter::li:
      return p.li_m;
    case FitParameter::Df:
      return p.Df;
  }
  throw InternalError("unknown fit parameter");
}

double get(const MountParams& p, FitParameter parameter) {
  return field(const_cast<MountParams&>(p), parameter);  // read only
}

std::vector<BandResidual> band_residuals(std::span<const FrfPoint> points,
                                         const MountParams& params, double fallback_relative,
                                         const std::vector<ResidualBand>& bands,
                                         std::span<const std::complex<double>> correction) {
  const auto predicted = predict(params, points, correction);
  std::vector<std::complex<double>> r(points.size());
  std::vector<std::pair<double, double>> sigmas;
  for (std::size_t i = 0; i < points.size(); ++i) {
    r[i] = predicted[i] - points[i].stiffness_n_per_m;
    sigmas.push_back(point_uncertainties(points[i], fallback_relative));
  }
  std::vector<BandResidual> out;
  for (const bool imaginary : {false, true}) {
    for (const auto& band : bands) {
      BandResidual b;
      b.property = imaginary ? "k2" : "k";
      b.band = band.name;
      double sum = 0, sum2 = 0, sumn2 = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double f = points[i].frequency_hz;
        if (f < band.lo_hz || f >= band.hi_hz) continue;
        const double v = imaginary ? r[i].imag() : r[i].real();
        const double s = imaginary ? sigmas[i].second : sigmas[i].first;
        ++b.points;
        sum += v;
        sum2 += v * v;
        sumn2 += (v / s) * (v / s);
      }
      if (b.points > 0) {
        b.mean_n_per_m = sum / b.points;
        b.rms_n_per_m = std::sqrt(sum2 / b.points);
        b.rms_normalised = std::sqrt(sumn2 / b.points);
      }
      out.push_back(b);
    }
  }
  return out;
}

}  // namespace

std::string_view params_key(FitParameter parameter) {
  switch (parameter) {
    case FitParameter::kr:
      return "kr_n_per_m";
    case FitParameter::br:
      return "br_ns_per_m";
    case FitParameter::Ap:
      return "Ap_m2";
    case FitParameter::Ku:
      return "Ku_n_per_m5";
    case FitParameter::Kl:
      return "Kl_n_per_m5";
    case FitParameter::li:
      return "li_m";
    case FitParameter::Df:
      return "Df";
  }
  return "unknown";
}

double GlobalFitResult::value(FitParameter parameter) const {
  return get(params, parameter);
}

double GlobalFitResult::uncertainty(FitParameter parameter) const {
  for (std::size_t i = 0; i < free.size(); ++i) {
    if (free[i] == parameter) return uncertainties[i];
  }
  return 0;
}

GlobalFitResult fit_global(std::span<const FrfPoint> points, const MountParams& start,
                           const GlobalFitOptions& options) {
  validate(start);
  const int n = static_cast<int>(options.free.size());
  const int m = 2 * static_cast<int>(points.size());
  if (n == 0) throw InvalidInput("global fit: no free parameter");
  if (m <= n) {
    throw InvalidInput("global fit: " + std::to_string(points.size()) + " points give " +
                       std::to_string(m) + " residuals, not more than the " + std::to_string(n) +
                       " free parameters");
  }
  for (const auto parameter : options.free) {
    if (parameter != FitParameter::Kl) {
      if (!(get(start, parameter) > 0)) {
        throw InvalidInput("global fit: start value of " + std::string(params_key(parameter)) +
                           " must be positive");
      }
    }
  }

  // The one fitter (model_fit.hpp) with the base parameters in log units (Kl linear, from 0),
  // on the equivalent-linear model (the harmonic balance is that model when no effect is
  // nonlinear), with the identification's tighter stopping rules.
  std::vector<FreeParameter> free;
  for (const auto parameter : options.free)
    free.push_back(base_parameter(params_key(parameter), start));
  const ModelFitResult fit =
      fit_model({points, options.correction, {}}, start, free, options.solver);

  GlobalFitResult result;
  result.free = options.free;
  result.params = fit.params;
  result.values = fit.values;
  result.summary = fit.summary;
  result.chi2 = fit.chi2;
  result.degrees_of_freedom = m - n;
  result.reduced_chi2 = fit.reduced_chi2;
  const double scale =
      options.scale_covariance_by_chi2 ? std::sqrt(std::max(1.0, result.reduced_chi2)) : 1.0;
  // Undefined uncertainties (a parameter held by its bound, a rank-deficient Jacobian) are 0
  // here, as the identification report has always given them, with covariance_ok false.
  for (const double u : fit.uncertainties)
    result.uncertainties.push_back(std::isfinite(u) ? u * scale : 0.0);
  result.correlation = fit.correlation;
  result.residuals =
      band_residuals(points, result.params, options.solver.fallback_relative_uncertainty,
                     options.bands, options.correction);
  return result;
}

}  // namespace hem
