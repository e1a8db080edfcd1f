#include "hem/global_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "hem/equivalent_linear.hpp"
#include "hem/error.hpp"
#include "hem/model_fit.hpp"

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
  throw InvalidInput("unknown fit parameter");
}

double get(const MountParams& p, FitParameter parameter) {
  return field(const_cast<MountParams&>(p), parameter);  // read only
}

// The fit's coordinates. Ceres' numeric derivative steps by relative_step_size x |x|, so every
// coordinate starts at 1 (not 0): p = p0 exp(x - 1) for the positive parameters (log units,
// relative steps), Kl = Ku0 (x - 1) for the lower chamber, which may be 0.
class Coordinates {
 public:
  Coordinates(const MountParams& start, std::vector<FitParameter> free)
      : start_(start), free_(std::move(free)) {}

  MountParams params(const double* x) const {
    MountParams p = start_;
    for (std::size_t i = 0; i < free_.size(); ++i) {
      if (free_[i] == FitParameter::Kl) {
        p.Kl_n_per_m5 = start_.Ku_n_per_m5 * (x[i] - 1.0);
      } else {
        field(p, free_[i]) = get(start_, free_[i]) * std::exp(x[i] - 1.0);
      }
    }
    return p;
  }
  // d p_i / d x_i at x.
  double derivative(std::size_t i, const double* x) const {
    if (free_[i] == FitParameter::Kl) return start_.Ku_n_per_m5;
    return get(start_, free_[i]) * std::exp(x[i] - 1.0);
  }
  const std::vector<FitParameter>& free() const { return free_; }

 private:
  MountParams start_;
  std::vector<FitParameter> free_;
};

// Residuals of every point: (Re, Im) of K*_model - K*_measured over their uncertainties.
struct WeightedResiduals {
  const Coordinates* coordinates;
  std::span<const FrfPoint> points;
  std::vector<std::pair<double, double>> sigmas;
  std::span<const std::complex<double>> correction;  // per point, or empty

  bool evaluate(const double* x, double* residuals) const {
    try {
      const EquivalentLinearModel model(coordinates->params(x));
      for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& p = points[i];
        std::complex<double> k = model.stiffness(p.frequency_hz, p.amplitude_m);  // Eq. (24)
        if (!correction.empty()) k *= correction[i];
        const std::complex<double> r = k - p.stiffness_n_per_m;
        residuals[2 * i] = r.real() / sigmas[i].first;
        residuals[2 * i + 1] = r.imag() / sigmas[i].second;
      }
      return true;
    } catch (const Error&) {
      return false;  // outside the valid parameter range: Ceres shortens the step
    }
  }
  bool operator()(double const* const* parameters, double* residuals) const {
    return evaluate(parameters[0], residuals);
  }
};

// Ceres owns the functor it is given; this one forwards to ours.
struct Forwarder {
  const WeightedResiduals* residuals;
  bool operator()(double const* const* parameters, double* out) const {
    return (*residuals)(parameters, out);
  }
};

std::vector<BandResidual> band_residuals(std::span<const FrfPoint> points,
                                         const MountParams& params,
                                         const std::vector<std::pair<double, double>>& sigmas,
                                         const std::vector<ResidualBand>& bands,
                                         std::span<const std::complex<double>> correction) {
  const EquivalentLinearModel model(params);
  std::vector<std::complex<double>> r(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::complex<double> k = model.stiffness(points[i].frequency_hz, points[i].amplitude_m);
    if (!correction.empty()) k *= correction[i];
    r[i] = k - points[i].stiffness_n_per_m;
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

  const Coordinates coordinates(start, options.free);
  if (!options.correction.empty() && options.correction.size() != points.size()) {
    throw InvalidInput("global fit: " + std::to_string(options.correction.size()) +
                       " corrections for " + std::to_string(points.size()) + " points");
  }
  WeightedResiduals residuals{&coordinates, points, {}, options.correction};
  for (const auto& p : points)
    residuals.sigmas.push_back(point_uncertainties(p, options.fallback_relative_uncertainty));

  std::vector<double> x(static_cast<std::size_t>(n), 1.0);
  ceres::Problem problem;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Forwarder, ceres::CENTRAL>(
      new Forwarder{&residuals});
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(m);
  problem.AddResidualBlock(cost, nullptr, x.data());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);

  GlobalFitResult result;
  result.free = options.free;
  result.params = coordinates.params(x.data());
  result.summary.termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
  result.summary.message = ceres_summary.message;
  result.summary.usable = ceres_summary.IsSolutionUsable();
  result.summary.iterations = static_cast<int>(ceres_summary.iterations.size());
  result.summary.initial_cost = ceres_summary.initial_cost;
  result.summary.final_cost = ceres_summary.final_cost;
  result.summary.brief_report = ceres_summary.BriefReport();
  result.chi2 = 2.0 * ceres_summary.final_cost;
  result.degrees_of_freedom = m - n;
  result.reduced_chi2 = result.chi2 / result.degrees_of_freedom;

  // Covariance of x from the Jacobian (J^T J)^-1, then to SI units by dp/dx.
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks{{x.data(), x.data()}};
  std::vector<double> cov(static_cast<std::size_t>(n * n), 0.0);
  result.summary.covariance_ok = covariance.Compute(blocks, &problem) &&
                                 covariance.GetCovarianceBlock(x.data(), x.data(), cov.data());
  const double scale = options.scale_covariance_by_chi2 ? std::max(1.0, result.reduced_chi2) : 1.0;
  result.uncertainties.assign(static_cast<std::size_t>(n), 0.0);
  result.correlation.assign(static_cast<std::size_t>(n),
                            std::vector<double>(static_cast<std::size_t>(n), 0.0));
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    result.values.push_back(result.value(result.free[i]));
    if (!result.summary.covariance_ok) continue;
    const double var_x = cov[i * static_cast<std::size_t>(n) + i] * scale;
    result.uncertainties[i] =
        std::sqrt(std::max(0.0, var_x)) * std::abs(coordinates.derivative(i, x.data()));
  }
  if (result.summary.covariance_ok) {
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
        const double cii = cov[i * static_cast<std::size_t>(n) + i];
        const double cjj = cov[j * static_cast<std::size_t>(n) + j];
        result.correlation[i][j] =
            cii > 0 && cjj > 0 ? cov[i * static_cast<std::size_t>(n) + j] / std::sqrt(cii * cjj)
                               : 0.0;
      }
    }
  }
  result.residuals =
      band_residuals(points, result.params, residuals.sigmas, options.bands, options.correction);
  return result;
}

}  // namespace hem
