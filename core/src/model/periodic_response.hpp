#pragma once
// Periodic steady state of a sinusoidally driven ODE and the harmonics of its output, for any
// system of fixed state size (internal to hem_core).
//
// The period is cut into N equal Runge-Kutta steps (Boost.Odeint's classic RK4), so every
// stage falls on a half-step of the grid and the drive is read from a table. The steady state
// is found by shooting: Newton on x0 -> Phi_T(x0) - x0, with the monodromy matrix from finite
// differences, started from a guess (the equivalent-linear solution). The result is then
// marched period by period until the per-period fundamental settles below a tolerance, and
// the requested periods are recorded.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/units.hpp"

namespace hem::detail {

// A System provides:
//   using State = std::array<double, n>;
//   void derivative(const State& x, State& dxdt, int half_step) const;  // half_step in [0, 2N]
//   double output(const State& x, int step) const;     // the force at grid step `step`
//   double drive(int step) const;                      // the displacement at grid step `step`
//   State scale() const;                               // typical size of each state variable
//   std::vector<int> active() const;                   // the state variables in use

struct PeriodicOptions {
  int steps_per_period = 256;
  int samples_per_period = 32;  // divides steps_per_period
  int recorded_periods = 32;
  double settle_tolerance_rel = 1e-10;
  int max_settle_periods = 20000;
  int harmonics = 5;
  bool keep_signals = false;
  int max_newton_iterations = 8;  // 0: no shooting, settle by marching alone
  // For nonsmooth, lightly damped systems (the decoupler membrane on its cage), where the full
  // Newton step often overshoots: halve the step up to this many times until the residual
  // falls (0: give up at the first full step that does not contract).
  int newton_backtracks = 0;
  // When shooting fails, march this many periods (the transient decays toward the attractor,
  // into Newton's basin) and shoot again, up to shooting_retries times.
  int shooting_retries = 0;
  int retry_march_periods = 0;
  // Accept a shot orbit only if it is stable (spectral radius of the monodromy matrix below 1):
  // a hardening resonance has an unstable middle branch that Newton can find but that a rig
  // never shows.
  bool require_stable_orbit = false;
  // Charged with steps_per_period for every period integrated, when set.
  StepBudget* budget = nullptr;
};

// How the Newton shooting on the period map ended.
enum class Shooting {
  off,            // max_newton_iterations 0: settled by marching alone
  converged,      // a periodic orbit (a stable one, where require_stable_orbit)
  not_converged,  // no contraction or no convergence: marched from the best iterate
  unstable_orbit  // an orbit, but unstable (a rig never shows it): marched off it
};

struct PeriodicResponse {
  std::vector<std::complex<double>> output_harmonics;  // complex amplitude, Re(F e^{j h w t})
  std::complex<double> drive_fundamental;
  std::vector<double> time_s, drive, output;  // samples when keep_signals
  std::vector<double> period_output;  // output at every grid step of the last recorded period
  bool converged = false;
  int settle_periods = 0;
  double settle_change_rel = 0;
  Shooting shooting = Shooting::off;  // of the last shot, retries included
  int newton_iterations = 0;          // Newton steps of that shot
};

// Unit phasors e^{-j 2 pi m / N}, m = 0..N-1, and the drive grid helpers.
class PeriodGrid {
 public:
  explicit PeriodGrid(int steps) : steps_(steps), phasor_(static_cast<std::size_t>(steps)) {
    for (int m = 0; m < steps; ++m) {
      const double angle = -2.0 * units::kPi * m / steps;
      phasor_[static_cast<std::size_t>(m)] = {std::cos(angle), std::sin(angle)};
    }
  }
  int steps() const { return steps_; }
  std::complex<double> phasor(long long m) const {
    return phasor_[static_cast<std::size_t>(m % steps_)];
  }

 private:
  int steps_;
  std::vector<std::complex<double>> phasor_;
};

template <class System>
class PeriodicSolver {
 public:
  using State = typename System::State;
  static constexpr int kDim = static_cast<int>(std::tuple_size_v<State>);

  PeriodicSolver(const System& system, double frequency_hz, const PeriodicOptions& options)
      : system_(system),
        options_(options),
        period_s_(1.0 / frequency_hz),
        step_s_(period_s_ / options.steps_per_period),
        grid_(options.steps_per_period) {}

  PeriodicResponse solve(State x) const {
    PeriodicResponse response;
    periods_integrated_ = 0;
    auto shot = shoot(x);
    for (int retry = 0;
         shot.outcome == Shooting::not_converged && retry < options_.shooting_retries; ++retry) {
      for (int k = 0; k < options_.retry_march_periods; ++k)
        integrate_period(x);
      shot = shoot(x);
    }
    // An unstable orbit is not shot again (Newton would find it again): marching leaves it.
    response.shooting = shot.outcome;
    response.newton_iterations = shot.iterations;

    // March until the per-period fundamental of the output has settled. After shooting one
    // quiet period suffices. Marching alone, the change is extrapolated to the end of the
    // transient with the decay rate of its envelope over the last kWindow periods: a slowly
    // decaying transient changes little per period but has far to go.
    constexpr int kWindow = 8;
    const bool on_orbit = shot.outcome == Shooting::converged;
    std::vector<double> changes;
    std::complex<double> previous = period_fundamental(x);
    double change = 0;
    while (periods_integrated_ < options_.max_settle_periods) {
      const std::complex<double> current = period_fundamental(x);
      // A diverged state never settles: stop now, not after max_settle_periods of NaN.
      if (!std::isfinite(current.real()) || !std::isfinite(current.imag())) {
        throw NumericalFailure(
            "time-domain: the integration diverged (the state is no longer "
            "finite) after " +
            std::to_string(periods_integrated_) + " periods");
      }
      const double step = std::abs(current - previous) / std::max(std::abs(current), 1e-300);
      previous = current;
      changes.push_back(step);
      if (on_orbit) {
        change = step;
        if (change < options_.settle_tolerance_rel) break;
        continue;
      }
      if (changes.size() <= kWindow) continue;
      const double old_step = changes[changes.size() - 1 - kWindow];
      const double ratio = old_step > 0 ? std::pow(step / old_step, 1.0 / kWindow) : 0.0;
      const double decay = std::clamp(ratio, 0.0, 0.999);
      change = step / (1.0 - decay);
      if (change < options_.settle_tolerance_rel) break;
    }
    response.settle_periods = periods_integrated_;
    response.settle_change_rel = change;
    response.converged = change < options_.settle_tolerance_rel;
    record(x, response);
    return response;
  }

 private:
  // Integrate one period in place; `visit(step, state)` sees the state at steps 0..N-1.
  template <class Visitor>
  void integrate_period(State& x, Visitor&& visit) const {
    const auto rhs = [this](const State& state, State& dxdt, double t) {
      system_.derivative(state, dxdt, static_cast<int>(std::lround(2.0 * t / step_s_)));
    };
    if (options_.budget != nullptr) options_.budget->charge(options_.steps_per_period);
    for (int k = 0; k < options_.steps_per_period; ++k) {
      visit(k, x);
      stepper_.do_step(rhs, x, k * step_s_, step_s_);
    }
    ++periods_integrated_;
  }

  void integrate_period(State& x) const {
    integrate_period(x, [](int, const State&) {});
  }

  std::complex<double> period_fundamental(State& x) const {
    std::complex<double> sum = 0;
    integrate_period(x,
                     [&](int k, const State& s) { sum += system_.output(s, k) * grid_.phasor(k); });
    return sum * (2.0 / options_.steps_per_period);
  }

  struct Shot {
    Shooting outcome;
    int iterations;
  };

  // Newton on the period map. Where it does not converge the state is left at the best iterate
  // and marching does the rest.
  Shot shoot(State& x) const {
    if (options_.max_newton_iterations == 0) return {Shooting::off, 0};
    const State scale = system_.scale();
    const std::vector<int> active = system_.active();
    const auto n = static_cast<Eigen::Index>(active.size());
    const auto at = [](int i) { return static_cast<std::size_t>(i); };
    const auto residual = [&](const State& x0) {
      State x1 = x0;
      integrate_period(x1);
      Eigen::VectorXd r(n);
      for (Eigen::Index i = 0; i < n; ++i)
        r[i] = x1[at(active[i])] - x0[at(active[i])];
      return r;
    };
    // A trial state whose period blew up (not finite) has an infinite residual, so that the
    // line search rejects it (std::max would drop a NaN).
    const auto norm = [&](const Eigen::VectorXd& r) {
      double largest = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double scaled = std::abs(r[i]) / scale[at(active[i])];
        if (!std::isfinite(scaled)) return std::numeric_limits<double>::infinity();
        largest = std::max(largest, scaled);
      }
      return largest;
    };
    const auto jacobian_at = [&](const State& x0, const Eigen::VectorXd& r0) {
      Eigen::MatrixXd jacobian(n, n);
      for (Eigen::Index j = 0; j < n; ++j) {
        State xp = x0;
        const double h = 1e-7 * scale[at(active[j])];
        xp[at(active[j])] += h;
        jacobian.col(j) = (residual(xp) - r0) / h;
      }
      return jacobian;
    };
    // The monodromy matrix is I + dr/dx0; its eigenvalues are the Floquet multipliers.
    const auto stable = [&](const Eigen::MatrixXd& jacobian) {
      if (!options_.require_stable_orbit) return true;
      const Eigen::MatrixXd monodromy = jacobian + Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXcd multipliers = monodromy.eigenvalues();
      double radius = 0;
      for (Eigen::Index i = 0; i < multipliers.size(); ++i) {
        radius = std::max(radius, std::hypot(multipliers[i].real(), multipliers[i].imag()));
      }
      return radius < 1.0;
    };
    Eigen::VectorXd r = residual(x);
    Eigen::MatrixXd jacobian;
    for (int iteration = 0; iteration < options_.max_newton_iterations; ++iteration) {
      if (norm(r) < 1e-13) {
        if (jacobian.size() == 0 && options_.require_stable_orbit) jacobian = jacobian_at(x, r);
        return stable(jacobian) ? Shot{Shooting::converged, iteration}
                                : leave_unstable(x, iteration);
      }
      jacobian = jacobian_at(x, r);
      const Eigen::VectorXd delta = jacobian.partialPivLu().solve(-r);
      // Backtracking line search on the scaled max-norm of the residual: a full step that does
      // not contract is halved (the period map of a membrane hitting its cage is strongly
      // nonlinear far from the orbit).
      double fraction = 1;
      bool accepted = false;
      for (int cut = 0; cut <= options_.newton_backtracks; ++cut, fraction *= 0.5) {
        State candidate = x;
        for (Eigen::Index i = 0; i < n; ++i)
          candidate[at(active[i])] += fraction * delta[i];
        const Eigen::VectorXd r_candidate = residual(candidate);
        if (norm(r_candidate) < norm(r)) {
          x = candidate;
          r = r_candidate;
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        return {Shooting::not_converged, iteration + 1};  // not contracting: let marching settle
      }
    }
    const int all = options_.max_newton_iterations;
    if (!(norm(r) < 1e-9)) return {Shooting::not_converged, all};
    if (options_.require_stable_orbit && !stable(jacobian_at(x, r))) return leave_unstable(x, all);
    return {Shooting::converged, all};
  }

  // An unstable orbit is a fixed point of marching too, up to round-off: nudge the state off it
  // (by 1e-3 of each variable's scale) so that the transient to the attractor is seen.
  Shot leave_unstable(State& x, int iterations) const {
    const State scale = system_.scale();
    for (const int i : system_.active())
      x[static_cast<std::size_t>(i)] += 1e-3 * scale[static_cast<std::size_t>(i)];
    return {Shooting::unstable_orbit, iterations};
  }

  void record(State& x, PeriodicResponse& response) const {
    const int harmonics = options_.harmonics;
    const int periods = options_.recorded_periods;
    const int stride = options_.steps_per_period / options_.samples_per_period;
    std::vector<std::complex<double>> sums(static_cast<std::size_t>(harmonics));
    std::complex<double> drive_sum = 0;
    if (options_.keep_signals) {
      const auto n = static_cast<std::size_t>(periods * options_.samples_per_period);
      response.time_s.reserve(n);
      response.drive.reserve(n);
      response.output.reserve(n);
    }
    response.period_output.resize(static_cast<std::size_t>(options_.steps_per_period));
    for (int period = 0; period < periods; ++period) {
      integrate_period(x, [&](int k, const State& s) {
        const double f = system_.output(s, k);
        response.period_output[static_cast<std::size_t>(k)] = f;
        const double y = system_.drive(k);
        for (int h = 1; h <= harmonics; ++h) {
          sums[static_cast<std::size_t>(h - 1)] += f * grid_.phasor(static_cast<long long>(h) * k);
        }
        drive_sum += y * grid_.phasor(k);
        if (options_.keep_signals && k % stride == 0) {
          response.time_s.push_back((period * options_.steps_per_period + k) * step_s_);
          response.drive.push_back(y);
          response.output.push_back(f);
        }
      });
    }
    const double norm = 2.0 / (static_cast<double>(periods) * options_.steps_per_period);
    response.output_harmonics.resize(static_cast<std::size_t>(harmonics));
    for (int h = 0; h < harmonics; ++h) {
      response.output_harmonics[static_cast<std::size_t>(h)] =
          sums[static_cast<std::size_t>(h)] * norm;
    }
    response.drive_fundamental = drive_sum * norm;
  }

  const System& system_;
  PeriodicOptions options_;
  double period_s_;
  double step_s_;
  PeriodGrid grid_;
  mutable boost::numeric::odeint::runge_kutta4<State> stepper_;
  mutable int periods_integrated_ = 0;
};

}  // namespace hem::detail
