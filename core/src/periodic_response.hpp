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
#include <vector>

#include "hem/units.hpp"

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
};

struct PeriodicResponse {
  std::vector<std::complex<double>> output_harmonics;  // complex amplitude, Re(F e^{j h w t})
  std::complex<double> drive_fundamental;
  std::vector<double> time_s, drive, output;  // samples when keep_signals
  std::vector<double> period_output;  // output at every grid step of the last recorded period
  bool converged = false;
  int settle_periods = 0;
  double settle_change_rel = 0;
  int newton_iterations = 0;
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
    response.newton_iterations = shoot(x);

    // March until the per-period fundamental of the output has settled. After shooting one
    // quiet period suffices. Marching alone, the change is extrapolated to the end of the
    // transient with the decay rate of its envelope over the last kWindow periods: a slowly
    // decaying transient changes little per period but has far to go.
    constexpr int kWindow = 8;
    const bool shot = response.newton_iterations >= 0;
    std::vector<double> changes;
    std::complex<double> previous = period_fundamental(x);
    double change = 0;
    while (periods_integrated_ < options_.max_settle_periods) {
      const std::complex<double> current = period_fundamental(x);
      const double step = std::abs(current - previous) / std::max(std::abs(current), 1e-300);
      previous = current;
      changes.push_back(step);
      if (shot) {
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

  // Newton on the period map; returns the iterations used, or -1 if it did not converge (the
  // state is then left at the best iterate and marching does the rest).
  int shoot(State& x) const {
    if (options_.max_newton_iterations == 0) return -1;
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
    const auto norm = [&](const Eigen::VectorXd& r) {
      double largest = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        largest = std::max(largest, std::abs(r[i]) / scale[at(active[i])]);
      }
      return largest;
    };
    Eigen::VectorXd r = residual(x);
    for (int iteration = 0; iteration < options_.max_newton_iterations; ++iteration) {
      if (norm(r) < 1e-13) return iteration;
      Eigen::MatrixXd jacobian(n, n);
      for (Eigen::Index j = 0; j < n; ++j) {
        State xp = x;
        const double h = 1e-7 * scale[at(active[j])];
        xp[at(active[j])] += h;
        jacobian.col(j) = (residual(xp) - r) / h;
      }
      const Eigen::VectorXd delta = jacobian.partialPivLu().solve(-r);
      State candidate = x;
      for (Eigen::Index i = 0; i < n; ++i)
        candidate[at(active[i])] += delta[i];
      const Eigen::VectorXd r_candidate = residual(candidate);
      if (!(norm(r_candidate) < norm(r))) return -1;  // not contracting: let marching settle
      x = candidate;
      r = r_candidate;
    }
    return norm(r) < 1e-9 ? options_.max_newton_iterations : -1;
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
