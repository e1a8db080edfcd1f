#include "hem/identification/model_fit.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>

#include "hem/identification/pim.hpp"
#include "hem/model/harmonic_balance.hpp"
#include "hem/model/model_term.hpp"
#include "hem/model/multi_harmonic_balance.hpp"
#include "hem/model/test_drift.hpp"
#include "hem/model/time_domain.hpp"
#include "hem/support/error.hpp"
#include "hem/support/invariant.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

// The fit's coordinates start at 1 (Ceres' numeric derivative steps relative to |x|):
// log: p = p0 exp(x - 1); linear: p = typical (x - 1), x >= 1 (clamped inside), or any x for a
// parameter that takes either sign.
class Coordinates {
 public:
  Coordinates(const MountParams& start, std::span<const FreeParameter> free)
      : start_(start), free_(free.begin(), free.end()) {
    for (auto& f : free_) {
      const double v = f.field(start_);
      start_values_.push_back(v);
      if (f.log_scale && !(v > 0)) {
        throw InvalidInput("fit: start value of " + f.key + " must be positive, got " +
                           std::to_string(v));
      }
      if (!f.log_scale && !(f.typical > 0)) {
        throw InvalidInput("fit: typical size of " + f.key + " must be positive");
      }
    }
  }
  std::vector<double> start_x() const {
    std::vector<double> x;
    for (std::size_t i = 0; i < free_.size(); ++i) {
      const auto& f = free_[i];
      x.push_back(f.log_scale             ? 1.0
                  : f.takes_either_sign() ? 1.0 + start_values_[i] / f.typical
                                          : 1.0 + std::max(0.0, start_values_[i]) / f.typical);
    }
    return x;
  }
  MountParams params(const double* x) const {
    MountParams p = start_;
    for (std::size_t i = 0; i < free_.size(); ++i)
      free_[i].field(p) = value(i, x[i]);
    return p;
  }
  double value(std::size_t i, double x) const {
    const auto& f = free_[i];
    if (f.log_scale) return start_values_[i] * std::exp(x - 1.0);
    return f.typical * (f.takes_either_sign() ? x - 1.0 : std::max(0.0, x - 1.0));
  }
  double derivative(std::size_t i, double x) const {
    return free_[i].log_scale ? value(i, x) : free_[i].typical;
  }
  const std::vector<FreeParameter>& free() const { return free_; }

 private:
  MountParams start_;
  std::vector<FreeParameter> free_;
  std::vector<double> start_values_;
};

// The model of each point: one for all points, or where the parameters drift through the test
// one per point, the mount as it was at that point's dwell (hem/model/test_drift.hpp).
template <class Model>
class PointModels {
 public:
  PointModels(const MountParams& params, std::span<const FrfPoint> points) {
    if (!drifts_through_test(params)) {
      models_.emplace_back(params);
      return;
    }
    models_.reserve(points.size());
    for (const auto& point : points)
      models_.emplace_back(drifted_to(params, point.test_position));
  }
  const Model& at(std::size_t i) const {
    return models_.size() == 1 ? models_.front() : models_[i];
  }

 private:
  std::vector<Model> models_;
};

struct Residuals {
  const Coordinates* coordinates;
  const ModelFitData* data;
  std::vector<std::pair<double, double>> sigmas;  // points then rubber points
  // With a part-to-part prior: each rubber part's log ratios u, v to the mount's kr, br are
  // coordinates after the free parameters (at 1 + u, 1 + v, part after part), and two
  // residuals u/s, v/s a part end the vector.
  double part_scatter = 0;
  std::size_t parts = 1;
  // Each point's amplitudes at the previous evaluation: the next one starts its Newton there
  // (a fit's evaluations are steps apart). One fit evaluates on one thread, in order.
  mutable std::vector<std::optional<std::array<double, 3>>> previous_amplitudes = {};

  bool operator()(double const* const* parameters, double* out) const {
    try {
      const MountParams p = coordinates->params(parameters[0]);
      const PointModels<HarmonicBalanceModel> models(p, data->points);
      std::size_t r = 0;
      const auto add = [&](const FrfPoint& point, std::complex<double> k) {
        const std::complex<double> d = k - point.stiffness_n_per_m;
        out[2 * r] = d.real() / sigmas[r].first;
        out[2 * r + 1] = d.imag() / sigmas[r].second;
        ++r;
      };
      previous_amplitudes.resize(data->points.size());
      for (std::size_t i = 0; i < data->points.size(); ++i) {
        const auto& point = data->points[i];
        auto& previous = previous_amplitudes[i];
        const auto solution = models.at(i).solve(point.frequency_hz, point.amplitude_m,
                                                 previous ? &*previous : nullptr);
        previous = solution.amplitudes;
        std::complex<double> k = solution.stiffness_n_per_m;
        if (!data->correction.empty()) k *= data->correction[i];
        add(point, k);
      }
      if (!data->rubber_points.empty()) {
        const MountParams rubber_part = rubber_only(p);
        const double* ratios = parameters[0] + coordinates->free().size();
        std::vector<HarmonicBalanceModel> rubber;  // one model a part
        for (std::size_t j = 0; j < parts; ++j) {
          MountParams part = rubber_part;
          if (part_scatter > 0) {
            part.kr_n_per_m *= std::exp(ratios[2 * j] - 1.0);
            part.br_ns_per_m *= std::exp(ratios[2 * j + 1] - 1.0);
          }
          rubber.emplace_back(part);
        }
        for (std::size_t i = 0; i < data->rubber_points.size(); ++i) {
          const auto& point = data->rubber_points[i];
          const auto& model_of_part =
              rubber[data->rubber_parts.empty() ? 0 : data->rubber_parts[i]];
          add(point, model_of_part.stiffness(point.frequency_hz, point.amplitude_m));
        }
        if (part_scatter > 0) {
          for (std::size_t j = 0; j < 2 * parts; ++j)
            out[2 * r + j] = (ratios[j] - 1.0) / part_scatter;
          r += parts;
        }
      }
      // A parameter set where the model breaks down (an amplitude solve that overflows) is
      // outside the valid range as well.
      for (std::size_t i = 0; i < 2 * r; ++i)
        if (!std::isfinite(out[i])) return false;
      return true;
    } catch (const Error&) {
      return false;  // outside the valid range: Ceres shortens the step
    }
  }
};

struct Forwarder {
  const Residuals* residuals;
  bool operator()(double const* const* parameters, double* out) const {
    return (*residuals)(parameters, out);
  }
};

}  // namespace

FreeParameter base_parameter(std::string_view key, const MountParams& reference) {
  // Log-scaled, bounded to six decades either side of the reference: a parameter the data push
  // towards zero (br, where a lagging force sensor makes k' small) stops at a tiny positive
  // value instead of underflowing to 0, which no later fit could start from.
  const auto make = [&](double& (*field)(MountParams&)) {
    MountParams r = reference;
    const double v = std::abs(field(r));
    return FreeParameter{std::string(key),
                         field,
                         true,
                         1,
                         v > 0 ? std::optional(1e-6 * v) : std::nullopt,
                         v > 0 ? std::optional(1e6 * v) : std::nullopt};
  };
  if (key == "kr_n_per_m") return make([](MountParams& p) -> double& { return p.kr_n_per_m; });
  if (key == "br_ns_per_m") return make([](MountParams& p) -> double& { return p.br_ns_per_m; });
  if (key == "Ap_m2") return make([](MountParams& p) -> double& { return p.Ap_m2; });
  if (key == "Ku_n_per_m5") return make([](MountParams& p) -> double& { return p.Ku_n_per_m5; });
  if (key == "Df") return make([](MountParams& p) -> double& { return p.Df; });
  if (key == "li_m") return make([](MountParams& p) -> double& { return p.li_m; });
  if (key == "Kl_n_per_m5") {
    return FreeParameter{std::string(key),
                         [](MountParams& p) -> double& { return p.Kl_n_per_m5; },
                         false,
                         0.05 * reference.Ku_n_per_m5,
                         0.0,
                         reference.Ku_n_per_m5};
  }
  throw InternalError("fit: " + std::string(key) + " is not a base parameter that can be fitted");
}

std::pair<double, double> point_uncertainties(const FrfPoint& p, double fallback_relative) {
  const double fallback = fallback_relative * std::abs(p.stiffness_n_per_m);
  const auto usable = [&](const std::optional<double>& u) {
    return u && *u > 0 && std::isfinite(*u) ? *u : fallback;
  };
  return {usable(p.k_uncertainty_n_per_m), usable(p.k2_uncertainty_n_per_m)};
}

MountParams rubber_only(const MountParams& params) {
  MountParams p = params;
  p.Ap_m2 = 0;
  // The terms of the rubber itself and of the measurement stay; those of the fluid go.
  Effects kept;
  for (const auto* term : model_terms()) {
    if (term->acts_on_rubber_part()) term->copy(params.effects, kept);
  }
  p.effects = kept;
  return p;
}

std::size_t rubber_part_count(std::size_t points, std::span<const std::size_t> parts) {
  if (parts.empty()) return 1;
  if (parts.size() != points) {
    throw InvalidInput("fit: " + std::to_string(parts.size()) + " rubber part indices for " +
                       std::to_string(points) + " rubber points");
  }
  const std::size_t count = *std::max_element(parts.begin(), parts.end()) + 1;
  for (std::size_t j = 0; j < count; ++j) {
    if (std::find(parts.begin(), parts.end(), j) == parts.end()) {
      throw InvalidInput("fit: rubber part " + std::to_string(j) + " has no points");
    }
  }
  return count;
}

double estimate_rubber_part_scatter(std::span<const FrfPoint> points,
                                    std::span<const std::size_t> parts) {
  const std::size_t count = rubber_part_count(points.size(), parts);
  if (parts.empty() || count < 2) {
    throw InvalidInput("part-to-part scatter: two or more rubber parts are needed to estimate it");
  }
  std::vector<double> log_kr, log_br;
  for (std::size_t j = 0; j < count; ++j) {
    std::vector<FrfPoint> own;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (parts[i] == j) own.push_back(points[i]);
    const RubberProperties rubber = rubber_properties(own);
    log_kr.push_back(std::log(rubber.kr_n_per_m.value));
    log_br.push_back(std::log(rubber.br_ns_per_m.value));
  }
  // Pooled: the sum of squared deviations of both over 2 (parts - 1) degrees of freedom.
  const auto squares = [](const std::vector<double>& v) {
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    double sum = 0;
    for (const double x : v)
      sum += (x - mean) * (x - mean);
    return sum;
  };
  return std::sqrt((squares(log_kr) + squares(log_br)) / (2.0 * static_cast<double>(count - 1)));
}

std::vector<std::complex<double>> predict(const MountParams& params,
                                          std::span<const FrfPoint> points,
                                          std::span<const std::complex<double>> correction) {
  const PointModels<HarmonicBalanceModel> models(params, points);
  std::vector<std::complex<double>> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::complex<double> k = models.at(i).stiffness(points[i].frequency_hz, points[i].amplitude_m);
    if (!correction.empty()) k *= correction[i];
    out.push_back(k);
  }
  return out;
}

namespace {

std::vector<std::complex<double>> time_domain_correction(const MountParams& params,
                                                         std::span<const FrfPoint> points) {
  const PointModels<HarmonicBalanceModel> models(params, points);
  TimeDomainOptions options;
  options.harmonics = 1;
  // Bounded work: a fit may ask for a membrane that rattles on a stiff cage, whose periodic
  // state takes thousands of periods to settle. Where the time domain does not settle in a few
  // hundred periods (or throws), that point keeps the harmonic balance as it is (factor 1).
  options.max_settle_periods = 300;
  // The membrane's contact sets the time step; past this many steps a period the point keeps
  // factor 1 as well (the rig's own decoupler presets need about 3000 at 2 Hz).
  double contact_hz = 0;
  if (const auto& d = contributions(params.effects).decoupler) {
    contact_hz =
        std::sqrt((params.Ku_n_per_m5 * d->Ad_m2 * d->Ad_m2 + d->kd_n_per_m + d->kc_n_per_m) /
                  (params.rho_kg_per_m3 * d->ld_m * d->Ad_m2)) /
        (2 * units::kPi);
  }
  // The points are independent: each on a core of its own, into its own slot.
  std::vector<std::complex<double>> out(points.size(), 1.0);
  parallel_for(points.size(), [&](std::size_t i) {
    const auto& p = points[i];
    if (options.min_steps_per_contact_period * contact_hz / p.frequency_hz > 20000) return;
    try {
      // Driven as the dwell was: a distorted drive's harmonics reach the fundamental through the
      // track's quadratic loss (+0.25 % in k at 10 Hz, 1 mm with 2 % and 1 % on sample 1).
      TimeDomainOptions dwell_options = options;
      for (std::size_t h = 0; h < p.drive_harmonics.size(); ++h)
        dwell_options.drive_harmonics.push_back({static_cast<int>(h + 2), p.drive_harmonics[h]});
      const auto td =
          simulate_dwell(models.at(i).params(), p.frequency_hz, p.amplitude_m, dwell_options);
      const auto hb = models.at(i).stiffness(p.frequency_hz, p.amplitude_m);
      if (td.summary.converged && std::isfinite(std::abs(td.stiffness_n_per_m / hb))) {
        out[i] = td.stiffness_n_per_m / hb;
      }
    } catch (const Error&) {
      // as above: factor 1
    }
  });
  return out;
}

}  // namespace

std::vector<std::complex<double>> describing_function_correction(const MountParams& params,
                                                                 std::span<const FrfPoint> points,
                                                                 CorrectionMethod method) {
  // A membrane striking its cage needs harmonics up to the contact's frequency (~2 kHz): the
  // balance then costs ~6x the shooting (bench_multi_harmonic, 93 ms against 15.5 ms a dwell),
  // so a decoupler's parameter set keeps the shooting.
  // A distorted drive is simulated as it was; the balance assumes a pure sine.
  const bool distorted = std::any_of(points.begin(), points.end(),
                                     [](const FrfPoint& p) { return !p.drive_harmonics.empty(); });
  if (method == CorrectionMethod::time_domain || contributions(params.effects).decoupler ||
      distorted) {
    return time_domain_correction(params, points);
  }
  const PointModels<MultiHarmonicBalanceModel> models(params, points);
  // The points are independent: each on a core of its own, into its own slot.
  std::vector<std::complex<double>> out(points.size(), 1.0);
  parallel_for(points.size(), [&](std::size_t i) {
    const auto& p = points[i];
    try {
      const auto s = models.at(i).solve(p.frequency_hz, p.amplitude_m);
      const std::complex<double> ratio = s.stiffness_n_per_m / s.one_harmonic_stiffness_n_per_m;
      if (s.converged && std::isfinite(ratio.real()) && std::isfinite(ratio.imag())) out[i] = ratio;
    } catch (const Error&) {
      // A parameter set where the balance fails (a fit's trial far outside the valid range):
      // factor 1, as for a dwell the time domain does not settle.
    }
  });
  return out;
}

ModelFitResult fit_model(const ModelFitData& data, const MountParams& start,
                         std::span<const FreeParameter> free, const ModelFitOptions& options) {
  // Ceres logs through glog at ERROR level when a start lies where the model is invalid; that
  // outcome is reported in the result, so the log would only be noise on a server's console.
  static std::once_flag quiet;
  std::call_once(quiet, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
  validate(start);
  // The correction is made by hem from these points (describing_function_correction).
  check_invariant(data.correction.empty() || data.correction.size() == data.points.size(),
                  "fit: one correction per point");
  if (!(options.rubber_part_scatter >= 0) || !std::isfinite(options.rubber_part_scatter)) {
    throw InvalidInput("fit: the rubber part's part-to-part scatter must be finite and >= 0, got " +
                       std::to_string(options.rubber_part_scatter));
  }
  const bool prior = options.rubber_part_scatter > 0 && !data.rubber_points.empty();
  const int n = static_cast<int>(free.size());
  const int m = 2 * static_cast<int>(data.points.size() + data.rubber_points.size());
  if (n == 0) throw InvalidInput("fit: no free parameter");
  if (m <= n) {
    throw InvalidInput("fit: " + std::to_string(m) + " residuals, not more than the " +
                       std::to_string(n) + " free parameters");
  }
  const Coordinates coordinates(start, free);
  Residuals residuals{&coordinates, &data, {}};
  for (const auto& p : data.points)
    residuals.sigmas.push_back(point_uncertainties(p, options.fallback_relative_uncertainty));
  for (const auto& p : data.rubber_points)
    residuals.sigmas.push_back(point_uncertainties(p, options.fallback_relative_uncertainty));
  const std::size_t parts = rubber_part_count(data.rubber_points.size(), data.rubber_parts);
  residuals.parts = parts;
  if (prior) residuals.part_scatter = options.rubber_part_scatter;
  // The coordinates: the free parameters, then with the prior each part's two log ratios (at
  // 1: the part's kr and br are the mount's), each with a residual of its own.
  const int extra = prior ? 2 * static_cast<int>(parts) : 0;
  const int n_all = n + extra;
  const int m_all = m + extra;

  std::vector<double> x = coordinates.start_x();
  x.insert(x.end(), static_cast<std::size_t>(extra), 1.0);
  ceres::Problem problem;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Forwarder, ceres::CENTRAL>(
      new Forwarder{&residuals});
  cost->AddParameterBlock(n_all);
  cost->SetNumResiduals(m_all);
  problem.AddResidualBlock(cost, nullptr, x.data());
  std::vector<std::pair<double, double>> bounds;  // of the coordinates
  for (int i = 0; i < n; ++i) {
    const auto& f = free[static_cast<std::size_t>(i)];
    MountParams probe = start;
    const double v0 = f.field(probe);
    const auto coordinate = [&](double value) {
      return f.log_scale ? 1.0 + std::log(value / v0) : 1.0 + value / f.typical;
    };
    double lo = f.log_scale || f.takes_either_sign() ? -1e300 : 1.0;
    double hi = 1e300;
    if (f.lower && (!f.log_scale || *f.lower > 0)) lo = std::max(lo, coordinate(*f.lower));
    if (f.upper && (!f.log_scale || *f.upper > 0)) hi = std::max(lo, coordinate(*f.upper));
    auto& xi = x[static_cast<std::size_t>(i)];
    xi = std::clamp(xi, lo, hi);  // a start outside the bounds moves to the nearest one
    if (lo > -1e300) problem.SetParameterLowerBound(x.data(), i, lo);
    if (hi < 1e300) problem.SetParameterUpperBound(x.data(), i, hi);
    bounds.emplace_back(lo, hi);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  // The chi-square is that of the point the solver ends on, evaluated again: when the model
  // cannot be evaluated at the start (a membrane start outside its valid range) Ceres' own
  // final cost is not the data's and once won a candidate's choice of starts (chi2 ~ 0). A
  // solve that stops later on a failed Jacobian (a difference step outside the valid range)
  // keeps its last accepted point, which is a fit.
  double cost_at_solution = 0;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost_at_solution, nullptr, nullptr,
                        nullptr) ||
      !std::isfinite(cost_at_solution)) {
    throw NumericalFailure("fit: the model cannot be evaluated at the solver's point (" +
                           summary.message + ")");
  }

  ModelFitResult result;
  result.params = coordinates.params(x.data());
  result.chi2 = 2.0 * cost_at_solution;
  result.residuals = m_all;
  result.reduced_chi2 = result.chi2 / (m_all - n_all);
  result.summary.termination = ceres::TerminationTypeToString(summary.termination_type);
  result.summary.message = summary.message;
  result.summary.usable = summary.IsSolutionUsable();
  result.summary.converged = summary.termination_type == ceres::CONVERGENCE;
  result.summary.iterations = static_cast<int>(summary.iterations.size());
  result.summary.initial_cost = summary.initial_cost;
  result.summary.final_cost = cost_at_solution;
  result.summary.brief_report = summary.BriefReport();

  // Covariance (J^T J)^-1 of the coordinates from the Jacobian at the solution, by SVD: a
  // direction the data do not determine (singular value below 1e-9 of the largest) leaves the
  // covariance undefined, reported as infinite uncertainties instead of a made-up number.
  ceres::CRSMatrix crs;
  const bool evaluated = problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost_at_solution,
                                          nullptr, nullptr, &crs);
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(m_all, n_all);
  if (evaluated) {
    for (int row = 0; row < crs.num_rows; ++row) {
      for (int k = crs.rows[static_cast<std::size_t>(row)];
           k < crs.rows[static_cast<std::size_t>(row) + 1]; ++k) {
        jacobian(row, crs.cols[static_cast<std::size_t>(k)]) =
            crs.values[static_cast<std::size_t>(k)];
      }
    }
  }
  // A parameter held by its bound (a mass or delay at 0, br pushed to its floor) is not a
  // direction of the fit: the covariance is that of the others, and its uncertainty undefined
  // (NaN, null in JSON) rather than a number the data did not give.
  std::vector<Eigen::Index> inside;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const double margin = 1e-7 * std::max(1.0, std::abs(x[i]));
    if (x[i] - bounds[i].first > margin && bounds[i].second - x[i] > margin) {
      inside.push_back(static_cast<Eigen::Index>(i));
    }
  }
  for (int i = n; i < n_all; ++i)
    inside.push_back(i);  // the part's ratios have no bounds
  const auto k_inside = static_cast<Eigen::Index>(inside.size());
  Eigen::MatrixXd reduced(m_all, k_inside);
  for (Eigen::Index j = 0; j < k_inside; ++j)
    reduced.col(j) = jacobian.col(inside[static_cast<std::size_t>(j)]);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(k_inside, k_inside, 0.0);
  bool& covariance_ok = result.summary.covariance_ok;
  covariance_ok = evaluated && reduced.allFinite();
  if (k_inside > 0 && covariance_ok) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(reduced, Eigen::ComputeThinV);
    const auto& singular = svd.singularValues();
    covariance_ok = singular.size() == k_inside && singular[k_inside - 1] > 1e-9 * singular[0];
    if (covariance_ok) {
      const Eigen::VectorXd inverse_squares = singular.array().square().inverse();
      cov = svd.matrixV() * inverse_squares.asDiagonal() * svd.matrixV().transpose();
    }
  }
  for (std::size_t i = 0; i < free.size(); ++i) {
    result.keys.push_back(free[i].key);
    result.values.push_back(coordinates.value(i, x[i]));
    double u = covariance_ok ? std::numeric_limits<double>::quiet_NaN()
                             : std::numeric_limits<double>::infinity();
    const auto at = std::find(inside.begin(), inside.end(), static_cast<Eigen::Index>(i));
    if (covariance_ok && at != inside.end()) {
      const auto k = at - inside.begin();
      u = std::sqrt(std::max(0.0, cov(k, k))) * std::abs(coordinates.derivative(i, x[i]));
    }
    result.uncertainties.push_back(u);
  }
  if (prior) {
    // The mount's over the parts' geometric mean: exp(-mean u), its uncertainty by the
    // derivative, exp(-mean u) d(mean u), from the covariance of the parts' ratios (the last
    // coordinates, and the last of the covariance).
    RubberPartComparison part;
    part.scatter = options.rubber_part_scatter;
    part.parts = static_cast<int>(parts);
    const Eigen::Index first = k_inside - extra;
    const auto ratio = [&](int which, double& value, double& uncertainty) {
      Eigen::VectorXd mean_of = Eigen::VectorXd::Zero(k_inside);
      double mean = 0;
      for (std::size_t j = 0; j < parts; ++j) {
        const auto index = static_cast<std::size_t>(n) + 2 * j + static_cast<std::size_t>(which);
        mean += (x[index] - 1.0) / static_cast<double>(parts);
        mean_of[first + static_cast<Eigen::Index>(2 * j) + which] =
            1.0 / static_cast<double>(parts);
      }
      value = std::exp(-mean);
      uncertainty = covariance_ok ? value * std::sqrt(std::max(0.0, mean_of.dot(cov * mean_of)))
                                  : std::numeric_limits<double>::quiet_NaN();
    };
    ratio(0, part.kr_ratio, part.kr_ratio_uncertainty);
    ratio(1, part.br_ratio, part.br_ratio_uncertainty);
    for (int j = n; j < n_all; ++j) {
      const double u = x[static_cast<std::size_t>(j)] - 1.0;
      part.tension_chi2 += u * u / (part.scatter * part.scatter);
    }
    result.rubber_part = part;
  }
  const auto count = free.size();
  result.correlation.assign(count, std::vector<double>(count, 0.0));
  for (std::size_t i = 0; i < count; ++i) {
    result.correlation[i][i] = 1;
    const auto a = std::find(inside.begin(), inside.end(), static_cast<Eigen::Index>(i));
    if (!covariance_ok || a == inside.end()) continue;
    for (std::size_t j = 0; j < count; ++j) {
      const auto b = std::find(inside.begin(), inside.end(), static_cast<Eigen::Index>(j));
      if (b == inside.end() || i == j) continue;
      const auto ka = a - inside.begin(), kb = b - inside.begin();
      const double norm = std::sqrt(cov(ka, ka) * cov(kb, kb));
      result.correlation[i][j] = norm > 0 ? cov(ka, kb) / norm : 0.0;
    }
  }
  return result;
}

}  // namespace hem
