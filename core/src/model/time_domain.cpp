#include "hem/model/time_domain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "hem/io/frf_csv.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/units.hpp"
#include "model/membrane_link.hpp"
#include "model/mount_dynamics.hpp"
#include "model/periodic_response.hpp"

namespace hem {
namespace {

// The mount as an ODE on the half-step grid of one period, y1 = Y1 sin(w t) (plus the drive's
// harmonics, when the options give any) from tables.
// State: y2, y2' (track), xd, xd' (decoupler fluid), xm, xm' (a compliant membrane), z1..z3
// (Maxwell elements).
class MountSystem {
 public:
  using State = std::array<double, 9>;
  // Where each part starts (clang -Wunused-const-variable: the track's y2, y2' are x[0], x[1]).
  [[maybe_unused]] static constexpr std::size_t kTrack = 0;
  static constexpr std::size_t kDecoupler = 2, kMembrane = 4, kMaxwell = 6;

  MountSystem(const MountParams& p, double frequency_hz, double amplitude_m, int steps_per_period,
              double fluid_scale_m, double contact_smoothing,
              std::span<const DriveHarmonic> drive_harmonics)
      : p_(p),
        dynamics_(p, contact_smoothing),
        omega_(units::hz_to_rad_per_s(frequency_hz)),
        amplitude_(amplitude_m),
        fluid_scale_(fluid_scale_m),
        y_(static_cast<std::size_t>(2 * steps_per_period + 1)),
        rate_(y_.size()),
        acceleration_(y_.size()) {
    // y = Y1 Im(e^{j theta} + sum c_h e^{j h theta}).
    for (std::size_t j = 0; j < y_.size(); ++j) {
      const double phase = units::kPi * static_cast<double>(j) / steps_per_period;
      std::complex<double> y = std::polar(1.0, phase), rate = y * omega_,
                           acceleration = -y * omega_ * omega_;
      for (const auto& h : drive_harmonics) {
        const double w = h.order * omega_;
        const std::complex<double> yh = h.relative * std::polar(1.0, h.order * phase);
        y += yh;
        rate += yh * w;  // Im(j w c e^{j h theta}) = Re(w c e^{...}): the real part, below
        acceleration -= yh * w * w;
      }
      y_[j] = amplitude_ * y.imag();
      rate_[j] = amplitude_ * rate.real();
      acceleration_[j] = amplitude_ * acceleration.imag();
    }
    maxwell_ = dynamics_.terms().maxwell;
    const auto scale = dynamics_.terms().rubber_at(amplitude_m);
    kr_ = p.kr_n_per_m * scale.stiffness;
    br_ = p.br_ns_per_m * scale.damping;
  }

  void derivative(const State& x, State& dxdt, int half_step) const {
    const auto j = static_cast<std::size_t>(half_step);
    const double y1 = y_[j];
    const double y1_rate = rate_[j];
    const auto a = dynamics_.accelerations(fluid(x), y1, y1_rate);
    dxdt[0] = x[1];
    dxdt[1] = a.track;
    dxdt[kDecoupler] = dynamics_.terms().decoupler ? x[kDecoupler + 1] : 0.0;
    dxdt[kDecoupler + 1] = a.decoupler;
    dxdt[kMembrane] = compliant_ ? x[kMembrane + 1] : 0.0;
    dxdt[kMembrane + 1] = a.membrane;
    for (std::size_t i = 0; i < 3; ++i) {
      dxdt[kMaxwell + i] =
          i < maxwell_.size() ? y1_rate - x[kMaxwell + i] / maxwell_[i].tau_s : 0.0;
    }
  }

  double drive(int step) const { return y_[static_cast<std::size_t>(2 * step)]; }

  // The force at the top, Eq. (17) with the chamber pressure: f1 = mr y1'' + F_rubber - Ap p1.
  double output(const State& x, int step) const {
    const auto j = static_cast<std::size_t>(2 * step);
    const double y1 = y_[j];
    const double y1_rate = rate_[j];
    double rubber = kr_ * y1 + br_ * y1_rate;
    for (std::size_t i = 0; i < maxwell_.size(); ++i)
      rubber += maxwell_[i].k_n_per_m * x[kMaxwell + i];
    return dynamics_.mass() * acceleration_[j] + rubber -
           p_.Ap_m2 * dynamics_.pressures(fluid(x), y1, y1_rate).first;
  }

  State scale() const {
    State s{};
    s.fill(amplitude_);
    s[0] = fluid_scale_;
    s[1] = omega_ * fluid_scale_;
    if (const auto& d = dynamics_.terms().decoupler) {
      s[kDecoupler] = d->gap_m;
      s[kDecoupler + 1] = omega_ * d->gap_m;
      s[kMembrane] = d->gap_m;
      s[kMembrane + 1] = omega_ * d->gap_m;
    }
    return s;
  }

  const TermContributions& terms() const { return dynamics_.terms(); }

  std::vector<int> active() const {
    std::vector<int> indices{0, 1};
    if (dynamics_.terms().decoupler)
      indices.insert(indices.end(), {int(kDecoupler), int(kDecoupler) + 1});
    if (compliant_) indices.insert(indices.end(), {int(kMembrane), int(kMembrane) + 1});
    for (std::size_t i = 0; i < maxwell_.size(); ++i)
      indices.push_back(int(kMaxwell + i));
    return indices;
  }

 private:
  static detail::FluidState fluid(const State& x) {
    return {x[0], x[1], x[kDecoupler], x[kDecoupler + 1], x[kMembrane], x[kMembrane + 1]};
  }

  const MountParams& p_;
  detail::MountDynamics dynamics_;
  double omega_, amplitude_, fluid_scale_;
  double kr_ = 0, br_ = 0;  // the rubber's at this dwell's amplitude
  bool compliant_ = dynamics_.terms().decoupler && dynamics_.terms().decoupler->compliant();
  std::vector<MaxwellElement> maxwell_;
  std::vector<double> y_, rate_, acceleration_;  // the drive on the half-step grid
};

// The fastest motions of the model: the free oscillation of the fluid (track and decoupler)
// against the chamber stiffness and of the decoupler membrane on its cage, in Hz, and the
// fastest decay of a state variable, in 1/s. An explicit RK4 step must resolve the first two and
// stay inside its stability limit on the third (|h lambda| < 2.79 on the negative real axis): a
// tiny track diameter makes the laminar friction a decay of millions per second, and a step
// sized by the oscillations alone then blows up to inf and NaN.
struct TimeScales {
  double natural_hz = 0, contact_hz = 0, decay_per_s = 0;
};

// `fluid_velocity_m_per_s` is the amplitude of y2' that the equivalent-linear solution expects;
// the quadratic losses decay at a rate proportional to it.
TimeScales time_scales(const MountParams& p, double fluid_velocity_m_per_s) {
  const TermContributions terms = contributions(p.effects);
  const double Kl = p.Kl_n_per_m5 + terms.lower_compliance_n_per_m5;
  const double bulk = p.Ku_n_per_m5 + Kl;
  double track2 = p.Ai_m2 * bulk / (p.rho_kg_per_m3 * p.li_m);
  TimeScales scales;
  if (terms.decoupler) {
    const auto oscillations = detail::decoupler_oscillations(p, terms);
    track2 += oscillations.fluid;  // coupled modes lie below
    scales.contact_hz = units::rad_per_s_to_hz(std::sqrt(oscillations.contact));
  }
  scales.natural_hz = units::rad_per_s_to_hz(std::sqrt(track2));
  // Track friction linearised at the expected velocity: laminar C, the local loss
  // d(D |v| v)/dv = 2 D |v|, Blasius 1.75 times its own rate; lossy walls cu Ai^2 / (rho li).
  const double v = std::abs(fluid_velocity_m_per_s);
  double track_decay = 32.0 * p.mu_pa_s / (p.rho_kg_per_m3 * p.di_m * p.di_m) +
                       2.0 * p.Df * p.xi_d / (2.0 * p.li_m) * v;
  if (const auto& t = terms.turbulent_scale; t && v > 0) {
    const double reynolds = p.rho_kg_per_m3 * v * p.di_m / std::max(p.mu_pa_s, 1e-300);
    track_decay += 1.75 * *t * 0.3164 / std::pow(reynolds, 0.25) * v / (2.0 * p.di_m);
  }
  if (const double cu = terms.wall_damping_pa_s_per_m3; cu != 0) {
    track_decay += cu * p.Ai_m2 * p.Ai_m2 / (p.rho_kg_per_m3 * p.li_m);
  }
  scales.decay_per_s = track_decay;
  for (const auto& element : terms.maxwell)
    scales.decay_per_s = std::max(scales.decay_per_s, 1.0 / element.tau_s);
  return scales;
}

// RK4 steps a period: enough for every time scale. A double, not rounded to the recording
// grid, and possibly far beyond an int: what the cost estimate reads before anything is refused.
double wanted_steps_per_period(const TimeDomainOptions& options, const TimeScales& scales,
                               double frequency_hz) {
  // h * decay at most 2, inside the stability limit with room for the linearisation (the
  // quadratic loss peaks above its estimate where the velocity does).
  constexpr double kStepTimesDecay = 2.0;
  const double by_track = options.min_steps_per_natural_period * scales.natural_hz / frequency_hz;
  const double by_contact = options.min_steps_per_contact_period * scales.contact_hz / frequency_hz;
  const double by_decay = scales.decay_per_s / (kStepTimesDecay * frequency_hz);
  // std::max would pass a NaN of an overflowing scale through as a small number.
  for (const double n : {by_track, by_contact, by_decay}) {
    if (std::isnan(n)) return std::numeric_limits<double>::infinity();
  }
  return std::ceil(
      std::max({double(options.min_steps_per_period), by_track, by_contact, by_decay}));
}

int steps_per_period(const TimeDomainOptions& options, const TimeScales& scales,
                     double frequency_hz) {
  const double wanted = wanted_steps_per_period(options, scales, frequency_hz);
  if (!(wanted <= 5e6)) {
    throw TooCostly("time-domain: " + format_number(wanted) + " steps a period needed at " +
                    format_number(frequency_hz) +
                    " Hz; the model's fastest motion is too fast for this frequency (a time "
                    "scale of the parameters is out of proportion to the period)");
  }
  const int block = options.samples_per_period;
  return (static_cast<int>(wanted) + block - 1) / block * block;
}

// A start for the mount with a decoupler: the harmonic-balance (describing-function) solution
// of track and decoupler in parallel, y2 = Im(Y2 e^{jwt}), xd = Im(Xd e^{jwt}) (and a compliant
// membrane's xm = Im(Xm e^{jwt})) for y1 = Y1 sin wt.
// Quadratic losses are replaced by their energy-equivalent linear damping (8/(3 pi)) w |X|, the
// contact by the describing function of the dead-zone spring,
//   kc [1 - (2/pi)(asin(h/X) + (h/X) sqrt(1 - (h/X)^2))]  for X > h,
// and the amplitudes by a damped fixed-point iteration. Only the start of shooting: it puts
// Newton in the basin of the orbit also when the membrane bottoms.
struct DecouplerStart {
  std::complex<double> Y2, Xd, Xm;
};
DecouplerStart decoupler_start(const MountParams& p, double frequency_hz, double amplitude_m) {
  using Complex = std::complex<double>;
  const TermContributions terms = contributions(p.effects);
  const auto& d = *terms.decoupler;
  const double w = units::hz_to_rad_per_s(frequency_hz);
  const double Kl = p.Kl_n_per_m5 + terms.lower_compliance_n_per_m5;
  const double rho = p.rho_kg_per_m3;
  const double laminar = 32.0 * p.mu_pa_s / (rho * p.di_m * p.di_m);
  const double local = p.Df * p.xi_d / (2.0 * p.li_m);
  const double quadratic = 8.0 / (3.0 * units::kPi);
  double y2 = 0, xd = 0;  // amplitudes of the iteration
  Complex Y2, Xd, Xm;
  for (int iteration = 0; iteration < 60; ++iteration) {
    // Pressure-per-displacement impedances of the two paths (track, decoupler), with
    // p2 - p1 = -(Ku + Kl)(Ai Y2 + Ad Xd) + Ku Ap Y1.
    const Complex track =
        rho * p.li_m * Complex(-w * w, w * (laminar + local * quadratic * w * y2));
    const detail::MembraneLink link = detail::membrane_link(d, w, xd);
    const Complex membrane =
        Complex(-rho * d.ld_m * w * w, w * 0.5 * rho * d.xi * quadratic * w * xd) +
        link.force_per_m / d.Ad_m2;
    const double bulk = p.Ku_n_per_m5 + Kl;
    // [track + bulk Ai, bulk Ad; bulk Ai, membrane + bulk Ad] [Y2; Xd] = Ku Ap Y1 [1; 1]
    // by Cramer's rule.
    const Complex a11 = track + bulk * p.Ai_m2, a12 = bulk * d.Ad_m2;
    const Complex a21 = bulk * p.Ai_m2, a22 = membrane + bulk * d.Ad_m2;
    const double load = p.Ku_n_per_m5 * p.Ap_m2 * amplitude_m;
    const Complex det = a11 * a22 - a12 * a21;
    Y2 = load * (a22 - a12) / det;
    Xd = load * (a11 - a21) / det;
    Xm = link.follows * Xd;
    const double relax = iteration == 0 ? 1.0 : 0.5;
    y2 += relax * (std::abs(Y2) - y2);
    xd += relax * (std::abs(Xd) - xd);
  }
  return {Y2, Xd, Xm};
}

// The equivalent-linear solution of the paper's model (the effects left out) at one dwell: the
// start of the integration and the fluid velocity the step count is sized for.
struct LinearStart {
  LinearStart(const MountParams& params, double frequency_hz, double amplitude_m) {
    MountParams base = params;
    base.effects = {};
    const EquivalentLinearModel linear(base);
    const double y2 = linear.solve_fluid_amplitude(frequency_hz, amplitude_m).fluid_amplitude_m;
    hf = linear.fluid_transfer(frequency_hz, y2);
    velocity_m_per_s = units::hz_to_rad_per_s(frequency_hz) * std::abs(hf) * amplitude_m;
  }
  std::complex<double> hf;
  double velocity_m_per_s = 0;
};

void check_options(const TimeDomainOptions& o) {
  if (o.samples_per_period < 4) throw InvalidInput("samples_per_period must be at least 4");
  if (o.min_steps_per_period < o.samples_per_period) {
    throw InvalidInput("min_steps_per_period must be at least samples_per_period");
  }
  if (o.recorded_periods < 1) throw InvalidInput("recorded_periods must be at least 1");
  for (const auto& h : o.drive_harmonics) {
    if (h.order < 2 || 2 * h.order >= o.samples_per_period) {
      throw InvalidInput(
          "a drive harmonic's order must be from 2 to below half the samples per "
          "period, got " +
          std::to_string(h.order));
    }
    if (!std::isfinite(std::abs(h.relative)) || std::abs(h.relative) > 0.5) {
      throw InvalidInput("drive harmonic " + std::to_string(h.order) +
                         ": its relative amplitude must be finite and at most 0.5, got " +
                         format_number(std::abs(h.relative)));
    }
  }
  if (o.harmonics < 1) throw InvalidInput("harmonics must be at least 1");
  if (!(o.settle_tolerance_rel > 0)) throw InvalidInput("settle_tolerance_rel must be positive");
  if (!(o.decoupler_contact_smoothing >= 0 && o.decoupler_contact_smoothing <= 1)) {
    throw InvalidInput("decoupler_contact_smoothing must be in [0, 1] (a fraction of the gap)");
  }
}

// The recorded samples as the measuring chain reads them (TermContributions::channel_response):
// the steady period's output at every grid step, each of its harmonics passed through the
// channels' response (exact for a periodic signal the grid resolves; a delay by interpolation
// was the one law before, error ~ (w h)^4), taken at the recorded samples' steps. The Nyquist
// bin of an even grid is left as it is (no channel law acts there at 256 steps a period).
std::vector<double> through_channels(const std::vector<double>& period_output,
                                     const std::vector<double>& time_s, double period_s,
                                     const TermContributions& terms) {
  const std::size_t n = period_output.size();
  std::vector<std::complex<double>> twiddle(n);
  for (std::size_t m = 0; m < n; ++m) {
    twiddle[m] = std::polar(1.0, -2 * units::kPi * static_cast<double>(m) / static_cast<double>(n));
  }
  const double omega = 2 * units::kPi / period_s;
  const std::size_t top = (n - 1) / 2;  // harmonics below Nyquist
  double mean = 0;
  for (double f : period_output)
    mean += f;
  mean /= static_cast<double>(n);
  std::vector<double> period(n, mean * terms.channel_at(0.0).real());
  if (n % 2 == 0) {
    double nyquist = 0;
    for (std::size_t k = 0; k < n; ++k)
      nyquist += (k % 2 ? -1.0 : 1.0) * period_output[k];
    nyquist /= static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k)
      period[k] += (k % 2 ? -1.0 : 1.0) * nyquist;
  }
  for (std::size_t h = 1; h <= top; ++h) {
    std::complex<double> c = 0;
    for (std::size_t k = 0; k < n; ++k)
      c += period_output[k] * twiddle[(h * k) % n];
    c *= 2.0 / static_cast<double>(n) * terms.channel_at(static_cast<double>(h) * omega);
    for (std::size_t k = 0; k < n; ++k)
      period[k] += (c * std::conj(twiddle[(h * k) % n])).real();
  }
  const double step_s = period_s / static_cast<double>(n);
  std::vector<double> out(time_s.size());
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    const auto k = static_cast<long long>(std::llround(time_s[i] / step_s));
    out[i] = period[static_cast<std::size_t>(k % static_cast<long long>(n))];
  }
  return out;
}

void check_dwell(const MountParams& params, double frequency_hz, double amplitude_m,
                 const TimeDomainOptions& options) {
  check_options(options);
  validate(params);
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz)) {
    throw InvalidInput("frequency must be positive and finite");
  }
  if (!(amplitude_m > 0) || !std::isfinite(amplitude_m)) {
    throw InvalidInput("amplitude must be positive and finite");
  }
}

// Periods a dwell typically integrates: the first residual, each Newton iteration's residual
// and finite-difference Jacobian (one period per active state variable), a settling period or
// two, and the recorded periods. Calibrated on the presets (README, "Reliability").
double typical_periods(const MountParams& params, const TimeDomainOptions& options) {
  if (!options.shooting) return 200.0 + options.recorded_periods;  // marching alone: ~1/damping
  const TermContributions terms = contributions(params.effects);
  double active = 2;
  if (terms.decoupler) active += terms.decoupler->compliant() ? 4 : 2;
  active += double(terms.maxwell.size());
  const double newton_iterations = terms.decoupler ? 8 : 3;
  return 1 + newton_iterations * (active + 1) + 2 + options.recorded_periods;
}

}  // namespace

double estimated_dwell_steps(const MountParams& params, double frequency_hz, double amplitude_m,
                             const TimeDomainOptions& options) {
  check_dwell(params, frequency_hz, amplitude_m, options);
  const LinearStart linear_start(params, frequency_hz, amplitude_m);
  const double per_period = wanted_steps_per_period(
      options, time_scales(params, linear_start.velocity_m_per_s), frequency_hz);
  return std::max(per_period, double(options.samples_per_period)) *
         typical_periods(params, options);
}

TimeDomainResult simulate_dwell(const MountParams& params, double frequency_hz, double amplitude_m,
                                const TimeDomainOptions& options) {
  check_dwell(params, frequency_hz, amplitude_m, options);
  // Start on the equivalent-linear steady state of the paper's model: y2(t) = Im(Hf Y1 e^{jwt}),
  // z_i(t) = Im(j w tau_i / (1 + j w tau_i) Y1 e^{jwt}); the decoupler at rest.
  const LinearStart linear_start(params, frequency_hz, amplitude_m);
  const std::complex<double> hf = linear_start.hf;
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  const int steps =
      steps_per_period(options, time_scales(params, linear_start.velocity_m_per_s), frequency_hz);
  const double fluid_scale =
      std::abs(hf) * amplitude_m > 0 ? std::abs(hf) * amplitude_m : amplitude_m;
  const MountSystem system(params, frequency_hz, amplitude_m, steps, fluid_scale,
                           options.decoupler_contact_smoothing, options.drive_harmonics);
  const TermContributions& terms = system.terms();
  MountSystem::State start{};
  start[0] = amplitude_m * hf.imag();
  start[1] = omega * amplitude_m * hf.real();
  if (terms.decoupler) {
    const auto [y2, xd, xm] = decoupler_start(params, frequency_hz, amplitude_m);
    start[0] = y2.imag();
    start[1] = omega * y2.real();
    start[MountSystem::kDecoupler] = xd.imag();
    start[MountSystem::kDecoupler + 1] = omega * xd.real();
    if (terms.decoupler->compliant()) {
      start[MountSystem::kMembrane] = xm.imag();
      start[MountSystem::kMembrane + 1] = omega * xm.real();
    }
  }
  for (std::size_t i = 0; i < terms.maxwell.size(); ++i) {
    const std::complex<double> jwt(0, omega * terms.maxwell[i].tau_s);
    start[MountSystem::kMaxwell + i] = amplitude_m * (jwt / (1.0 + jwt)).imag();
  }

  detail::PeriodicOptions periodic;
  periodic.steps_per_period = steps;
  periodic.samples_per_period = options.samples_per_period;
  periodic.recorded_periods = options.recorded_periods;
  periodic.settle_tolerance_rel = options.settle_tolerance_rel;
  periodic.max_settle_periods = options.max_settle_periods;
  periodic.harmonics = options.harmonics;
  periodic.keep_signals = options.keep_signals;
  periodic.budget = options.budget;
  if (terms.decoupler) {
    // The membrane on its cage: a lightly damped, strongly nonlinear period map. Shoot with a
    // line search and more iterations, march a little and retry if that fails, and accept
    // only a stable orbit.
    periodic.max_newton_iterations = 30;
    periodic.newton_backtracks = 6;
    periodic.shooting_retries = 3;
    periodic.retry_march_periods = 20;
    periodic.require_stable_orbit = true;
  }
  if (!options.shooting) periodic.max_newton_iterations = 0;
  auto response = detail::PeriodicSolver<MountSystem>(system, frequency_hz, periodic).solve(start);

  TimeDomainResult result;
  result.force_harmonics = response.output_harmonics;
  if (!terms.channel_response.empty()) {
    // The measuring chain reads harmonic h of the force through its response at h w.
    for (std::size_t h = 0; h < result.force_harmonics.size(); ++h) {
      result.force_harmonics[h] *= terms.channel_at(static_cast<double>(h + 1) * omega);
    }
    if (options.keep_signals) {
      response.output =
          through_channels(response.period_output, response.time_s, 1.0 / frequency_hz, terms);
    }
  }
  result.stiffness_n_per_m = result.force_harmonics.front() / response.drive_fundamental;
  double distortion = 0;
  for (std::size_t h = 1; h < result.force_harmonics.size(); ++h) {
    distortion += std::norm(result.force_harmonics[h]);
  }
  result.total_harmonic_distortion =
      std::sqrt(distortion) / std::abs(result.force_harmonics.front());
  // The step count keeps RK4 stable on every time scale it knows; a model beyond them (or past
  // the double range) is refused here rather than printed as inf or NaN.
  if (!std::isfinite(result.stiffness_n_per_m.real()) ||
      !std::isfinite(result.stiffness_n_per_m.imag()) ||
      !std::isfinite(result.total_harmonic_distortion)) {
    throw NumericalFailure("time-domain: the dwell at " + format_number(frequency_hz) + " Hz, " +
                           format_number(units::m_to_mm(amplitude_m)) +
                           " mm has no finite stiffness: the parameters are outside the range "
                           "the integration can resolve");
  }
  result.signals = {std::move(response.time_s), std::move(response.drive),
                    std::move(response.output)};
  auto& summary = result.summary;
  summary.converged = response.converged;
  summary.settle_periods = response.settle_periods;
  summary.settle_change_rel = response.settle_change_rel;
  summary.steps_per_period = steps;
  summary.integration_steps =
      static_cast<double>(response.settle_periods + options.recorded_periods) * steps;
  std::ostringstream message;
  message << (response.converged ? "settled" : "not settled") << " after "
          << response.settle_periods << " periods (shooting " << [&]() -> std::string {
    switch (response.shooting) {
      case detail::Shooting::converged:
        return std::to_string(response.newton_iterations) + " Newton steps";
      case detail::Shooting::off:
        return "off; marched";
      case detail::Shooting::unstable_orbit:
        return "found an unstable orbit; marched";
      case detail::Shooting::not_converged:
        break;
    }
    return "did not converge; marched";
  }() << "), last per-period change "
      << response.settle_change_rel << ", " << steps << " RK4 steps per period";
  summary.message = message.str();
  return result;
}

}  // namespace hem
