#include "hem/time_domain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "hem/equivalent_linear.hpp"
#include "hem/error.hpp"
#include "hem/units.hpp"
#include "periodic_response.hpp"

namespace hem {
namespace {

// Eqs. (16)-(17) with y1 = Y1 sin(w t) read from tables on the half-step grid.
class TrackSystem {
 public:
  using State = std::array<double, 2>;  // y2 (m), y2' (m/s)

  TrackSystem(const MountParams& p, const LinearisedCoefficients& k, double frequency_hz,
              double amplitude_m, int steps_per_period, double fluid_scale_m)
      : omega_(units::hz_to_rad_per_s(frequency_hz)),
        wn2_(k.omega_n_rad_per_s * k.omega_n_rad_per_s),
        C_(k.C_per_s),
        quadratic_(p.Df * p.xi_d / (2.0 * p.li_m)),
        gain_(k.E),
        in_phase_(p.kr_n_per_m + k.A_n_per_m - p.mr_kg * omega_ * omega_),
        damping_(p.br_ns_per_m * omega_),
        coupling_(p.Ap_m2 * p.Ai_m2 * p.Ku_n_per_m5),
        amplitude_(amplitude_m),
        fluid_scale_(fluid_scale_m),
        sin_(static_cast<std::size_t>(2 * steps_per_period + 1)),
        cos_(sin_.size()) {
    for (std::size_t j = 0; j < sin_.size(); ++j) {
      const double phase = units::kPi * static_cast<double>(j) / steps_per_period;
      sin_[j] = std::sin(phase);
      cos_[j] = std::cos(phase);
    }
  }

  void derivative(const State& x, State& dxdt, int half_step) const {
    const double y1 = amplitude_ * sin_[static_cast<std::size_t>(half_step)];
    dxdt[0] = x[1];
    dxdt[1] = -(C_ + quadratic_ * std::abs(x[1])) * x[1] - wn2_ * x[0] + wn2_ * gain_ * y1;  // (16)
  }

  double drive(int step) const { return amplitude_ * sin_[static_cast<std::size_t>(2 * step)]; }

  double output(const State& x, int step) const {
    const auto j = static_cast<std::size_t>(2 * step);
    // (17): in-phase part (kr + Ap^2 Ku - mr w^2) y1, rubber damping br y1', track -Ap Ai Ku y2.
    return in_phase_ * amplitude_ * sin_[j] + damping_ * amplitude_ * cos_[j] - coupling_ * x[0];
  }

  State scale() const { return {fluid_scale_, omega_ * fluid_scale_}; }

 private:
  double omega_, wn2_, C_, quadratic_, gain_, in_phase_, damping_, coupling_, amplitude_,
      fluid_scale_;
  std::vector<double> sin_, cos_;
};

int steps_per_period(const TimeDomainOptions& options, double natural_hz, double frequency_hz) {
  const double by_track =
      std::ceil(options.min_steps_per_natural_period * natural_hz / frequency_hz);
  const int wanted =
      std::max(options.min_steps_per_period, static_cast<int>(std::min(by_track, 1e8)));
  const int block = options.samples_per_period;
  return (wanted + block - 1) / block * block;
}

void check_options(const TimeDomainOptions& o) {
  if (o.samples_per_period < 4) throw InvalidInput("samples_per_period must be at least 4");
  if (o.min_steps_per_period < o.samples_per_period) {
    throw InvalidInput("min_steps_per_period must be at least samples_per_period");
  }
  if (o.recorded_periods < 1) throw InvalidInput("recorded_periods must be at least 1");
  if (o.harmonics < 1) throw InvalidInput("harmonics must be at least 1");
  if (!(o.settle_tolerance_rel > 0)) throw InvalidInput("settle_tolerance_rel must be positive");
}

}  // namespace

TimeDomainResult simulate_dwell(const MountParams& params, double frequency_hz, double amplitude_m,
                                const TimeDomainOptions& options) {
  check_options(options);
  const EquivalentLinearModel linear(params);  // validates params
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz)) {
    throw InvalidInput("frequency must be positive and finite");
  }
  if (!(amplitude_m > 0) || !std::isfinite(amplitude_m)) {
    throw InvalidInput("amplitude must be positive and finite");
  }
  const auto& k = linear.coefficients();
  const int steps =
      steps_per_period(options, units::rad_per_s_to_hz(k.omega_n_rad_per_s), frequency_hz);

  // Start on the equivalent-linear steady state: y2(t) = Im(Hf Y1 e^{j w t}).
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  const auto y2_lin = linear.solve_fluid_amplitude(frequency_hz, amplitude_m).fluid_amplitude_m;
  const std::complex<double> hf = linear.fluid_transfer(frequency_hz, y2_lin);
  const double fluid_scale =
      std::abs(hf) * amplitude_m > 0 ? std::abs(hf) * amplitude_m : amplitude_m;
  const TrackSystem system(params, k, frequency_hz, amplitude_m, steps, fluid_scale);
  const TrackSystem::State start{amplitude_m * hf.imag(), omega * amplitude_m * hf.real()};

  detail::PeriodicOptions periodic;
  periodic.steps_per_period = steps;
  periodic.samples_per_period = options.samples_per_period;
  periodic.recorded_periods = options.recorded_periods;
  periodic.settle_tolerance_rel = options.settle_tolerance_rel;
  periodic.max_settle_periods = options.max_settle_periods;
  periodic.harmonics = options.harmonics;
  periodic.keep_signals = options.keep_signals;
  if (!options.shooting) periodic.max_newton_iterations = 0;
  const auto response =
      detail::PeriodicSolver<TrackSystem>(system, frequency_hz, periodic).solve(start);

  TimeDomainResult result;
  result.force_harmonics = response.output_harmonics;
  result.stiffness_n_per_m = response.output_harmonics.front() / response.drive_fundamental;
  double distortion = 0;
  for (std::size_t h = 1; h < response.output_harmonics.size(); ++h) {
    distortion += std::norm(response.output_harmonics[h]);
  }
  result.total_harmonic_distortion =
      std::sqrt(distortion) / std::abs(response.output_harmonics.front());
  result.signals = {response.time_s, response.drive, response.output};
  auto& summary = result.summary;
  summary.converged = response.converged;
  summary.settle_periods = response.settle_periods;
  summary.settle_change_rel = response.settle_change_rel;
  summary.steps_per_period = steps;
  std::ostringstream message;
  message << (response.converged ? "settled" : "not settled") << " after "
          << response.settle_periods << " periods (shooting "
          << (response.newton_iterations >= 0
                  ? std::to_string(response.newton_iterations) + " Newton steps"
                  : std::string(options.shooting ? "did not converge; marched" : "off; marched"))
          << "), last per-period change " << response.settle_change_rel << ", " << steps
          << " RK4 steps per period";
  summary.message = message.str();
  return result;
}

}  // namespace hem
