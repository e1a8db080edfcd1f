#include "hem/model/multi_harmonic_balance.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/units.hpp"
#include "model/mount_dynamics.hpp"

namespace hem {
namespace {

using Complex = std::complex<double>;

// One truncation H: the odd harmonics k = 1, 3, ..., H and the first half of a period grid of
// N = 2 M points, t_n = n T / N. N is at least samples_per_harmonic (H + 1) and `min_points`
// (what the contact's time scale asks): the accelerations are projected from a grid finer than
// the harmonics need when the law has a kink or a stiff contact. Every transform reads one table
// of cos and sin 2 pi i / N at i = k n mod N, so that a grid costs O(N) memory whatever H.
struct HarmonicGrid {
  HarmonicGrid(int harmonics, int samples_per_harmonic, Eigen::Index min_points, double w)
      : omega(w),
        count((harmonics + 1) / 2),
        points(std::max<Eigen::Index>(samples_per_harmonic * (harmonics + 1) / 2,
                                      (min_points + 1) / 2)),
        cos_table(static_cast<std::size_t>(2 * points)),
        sin_table(cos_table.size()) {
    const double N = static_cast<double>(cos_table.size());
    for (std::size_t i = 0; i < cos_table.size(); ++i) {
      cos_table[i] = std::cos(2.0 * units::kPi * static_cast<double>(i) / N);
      sin_table[i] = std::sin(2.0 * units::kPi * static_cast<double>(i) / N);
    }
  }

  // i + step modulo N for 0 <= i, step < N, without a division in the inner loops.
  static Eigen::Index next_index(Eigen::Index i, Eigen::Index step, Eigen::Index N) {
    i += step;
    return i >= N ? i - N : i;
  }

  // Harmonic k's frequency (the coefficients' order: cos, sin of k = 1, 3, ...).
  double frequency(Eigen::Index i) const { return static_cast<double>(2 * i + 1) * omega; }

  // x(t_n) and x'(t_n) of the coefficients.
  void synthesize(const Eigen::Ref<const Eigen::VectorXd>& coefficients, Eigen::VectorXd& value,
                  Eigen::VectorXd& rate) const {
    value.setZero(points);
    rate.setZero(points);
    const auto N = static_cast<Eigen::Index>(cos_table.size());
    for (Eigen::Index i = 0; i < count; ++i) {
      const Eigen::Index k = 2 * i + 1;
      const double a = coefficients[2 * i], b = coefficients[2 * i + 1], kw = frequency(i);
      for (Eigen::Index n = 0, index = 0; n < points; ++n, index = next_index(index, k, N)) {
        const double c = cos_table[static_cast<std::size_t>(index)];
        const double s = sin_table[static_cast<std::size_t>(index)];
        value[n] += a * c + b * s;
        rate[n] += kw * (b * c - a * s);
      }
    }
  }

  // The coefficients of a signal sampled on the half grid: an odd-harmonic signal is
  // antiperiodic over T/2, so they are (2 / M) times the sums over the first half alone.
  Eigen::VectorXd project(const Eigen::VectorXd& samples) const {
    Eigen::VectorXd out(2 * count);
    const auto N = static_cast<Eigen::Index>(cos_table.size());
    for (Eigen::Index i = 0; i < count; ++i) {
      const Eigen::Index k = 2 * i + 1;
      double a = 0, b = 0;
      for (Eigen::Index n = 0, index = 0; n < points; ++n, index = next_index(index, k, N)) {
        a += samples[n] * cos_table[static_cast<std::size_t>(index)];
        b += samples[n] * sin_table[static_cast<std::size_t>(index)];
      }
      out[2 * i] = 2.0 * a / static_cast<double>(points);
      out[2 * i + 1] = 2.0 * b / static_cast<double>(points);
    }
    return out;
  }

  // Complex amplitude X of harmonic 2i+1, x = Re(X e^{jkwt}), from (a, b) of a cos + b sin.
  static Complex phasor(const Eigen::VectorXd& coefficients, Eigen::Index i) {
    return {coefficients[2 * i], -coefficients[2 * i + 1]};
  }

  // d/du of the projection of g(t) x(t) (by_rate: g(t) x'(t)), x from the coefficients u, added
  // to `block` times `weight`: the product rules cos k cos m = (cos(k-m) + cos(k+m)) / 2 etc.
  // turn it into the even harmonics C_j = (1/N) sum g cos j w t, S_j of g alone (g, the
  // derivative of an odd law, is periodic over T/2): O(N H + H^2), not a product of tables.
  void add_product_jacobian(const Eigen::VectorXd& g, bool by_rate, double weight,
                            Eigen::Ref<Eigen::MatrixXd> block) const {
    const Eigen::Index evens = 2 * count;  // j = 0, 2, ..., 2 (2 count - 1)
    Eigen::VectorXd C(evens), S(evens);
    const auto N = static_cast<Eigen::Index>(cos_table.size());
    for (Eigen::Index e = 0; e < evens; ++e) {
      double c = 0, s = 0;
      for (Eigen::Index n = 0, index = 0; n < points; ++n, index = next_index(index, 2 * e, N)) {
        c += g[n] * cos_table[static_cast<std::size_t>(index)];
        s += g[n] * sin_table[static_cast<std::size_t>(index)];
      }
      C[e] = c / static_cast<double>(points);
      S[e] = s / static_cast<double>(points);
    }
    const auto cos_at = [&](Eigen::Index j) { return C[std::abs(j) / 2]; };
    const auto sin_at = [&](Eigen::Index j) { return j < 0 ? -S[-j / 2] : S[j / 2]; };
    for (Eigen::Index r = 0; r < count; ++r) {
      const Eigen::Index k = 2 * r + 1;
      for (Eigen::Index q = 0; q < count; ++q) {
        const Eigen::Index m = 2 * q + 1;
        const double cc = cos_at(k - m) + cos_at(k + m), ss = cos_at(k - m) - cos_at(k + m);
        const double cs = sin_at(k + m) + sin_at(m - k), sc = sin_at(k + m) + sin_at(k - m);
        if (!by_rate) {
          block(2 * r, 2 * q) += weight * cc;
          block(2 * r, 2 * q + 1) += weight * cs;
          block(2 * r + 1, 2 * q) += weight * sc;
          block(2 * r + 1, 2 * q + 1) += weight * ss;
        } else {
          // x' of a_m cos is -m w a_m sin, of b_m sin is m w b_m cos.
          const double mw = weight * frequency(q);
          block(2 * r, 2 * q) -= mw * cs;
          block(2 * r, 2 * q + 1) += mw * cc;
          block(2 * r + 1, 2 * q) -= mw * ss;
          block(2 * r + 1, 2 * q + 1) += mw * sc;
        }
      }
    }
  }

  double omega;
  Eigen::Index count, points;
  std::vector<double> cos_table, sin_table;
};

// The balance of one truncation: the unknowns are the coefficients of the track's y2 and, with
// a decoupler, of xd (and a compliant membrane's xm), one block of 2 count each. Residual of
// state s, scaled by its size:
//   R_s = ((k w)^2 u_s + P a_s(t)) / scale_s,
// the harmonics of x'' - a(x, x', t) with x'' = -(k w)^2 x.
class TruncatedBalance {
 public:
  TruncatedBalance(const detail::MountDynamics& dynamics, const HarmonicGrid& grid, double omega,
                   double amplitude_m, std::array<double, 3> scale, int states)
      : dynamics_(dynamics),
        grid_(grid),
        omega_(omega),
        amplitude_(amplitude_m),
        scale_(scale),
        states_(states) {}

  Eigen::Index unknowns() const { return states_ * 2 * grid_.count; }

  // The fluid state and the drive at grid point n.
  struct Sample {
    detail::FluidState fluid;
    double y1 = 0, y1_rate = 0;
  };
  std::vector<Sample> samples(const Eigen::VectorXd& u) const {
    const Eigen::Index block = 2 * grid_.count;
    Eigen::VectorXd y2, y2_rate, xd = Eigen::VectorXd::Zero(grid_.points), xd_rate = xd, xm = xd,
                                 xm_rate = xd;
    grid_.synthesize(u.head(block), y2, y2_rate);
    if (states_ >= 2) grid_.synthesize(u.segment(block, block), xd, xd_rate);
    if (states_ == 3) grid_.synthesize(u.segment(2 * block, block), xm, xm_rate);
    std::vector<Sample> out(static_cast<std::size_t>(grid_.points));
    for (Eigen::Index n = 0; n < grid_.points; ++n) {
      auto& s = out[static_cast<std::size_t>(n)];
      s.fluid = {y2[n], y2_rate[n], xd[n], xd_rate[n], xm[n], xm_rate[n]};
      const auto index = static_cast<std::size_t>(n);
      s.y1 = amplitude_ * grid_.cos_table[index];
      s.y1_rate = -amplitude_ * omega_ * grid_.sin_table[index];
    }
    return out;
  }

  // The residual; with `jacobian` also dR/du, from forward differences of the pointwise
  // accelerations (exact up to the difference step: a(t) depends on the state at t alone).
  Eigen::VectorXd residual(const Eigen::VectorXd& u, Eigen::MatrixXd* jacobian) const {
    const Eigen::Index block = 2 * grid_.count, points = grid_.points;
    const auto at = [](Eigen::Index n) { return static_cast<std::size_t>(n); };
    const std::vector<Sample> grid_samples = samples(u);
    Eigen::MatrixXd acceleration(points, states_);
    for (Eigen::Index n = 0; n < points; ++n) {
      const Sample& s = grid_samples[at(n)];
      store(dynamics_.accelerations(s.fluid, s.y1, s.y1_rate), acceleration.row(n));
    }
    Eigen::VectorXd r(unknowns());
    for (int s = 0; s < states_; ++s) {
      const Eigen::VectorXd projected = grid_.project(acceleration.col(s));
      for (Eigen::Index i = 0; i < block; ++i) {
        const double kw = grid_.frequency(i / 2);
        r[s * block + i] = (kw * kw * u[s * block + i] + projected[i]) / scale_[at(s)];
      }
    }
    if (jacobian == nullptr) return r;

    // d a_s / d x_q and d a_s / d x_q' at every point, q over the states' value and rate.
    jacobian->setZero(unknowns(), unknowns());
    for (int q = 0; q < states_; ++q) {
      for (const bool by_rate : {false, true}) {
        const double step = 1e-7 * scale_[at(q)] * (by_rate ? omega_ : 1.0);
        Eigen::MatrixXd derivative(points, states_);
        for (Eigen::Index n = 0; n < points; ++n) {
          Sample s = grid_samples[at(n)];
          coordinate(s.fluid, q, by_rate) += step;
          store(dynamics_.accelerations(s.fluid, s.y1, s.y1_rate), derivative.row(n));
          derivative.row(n) = (derivative.row(n) - acceleration.row(n)) / step;
        }
        for (int s = 0; s < states_; ++s) {
          grid_.add_product_jacobian(derivative.col(s), by_rate, 1.0 / scale_[at(s)],
                                     jacobian->block(s * block, q * block, block, block));
        }
      }
    }
    for (int s = 0; s < states_; ++s) {
      for (Eigen::Index i = 0; i < block; ++i) {
        const double kw = grid_.frequency(i / 2);
        (*jacobian)(s * block + i, s * block + i) += kw * kw / scale_[at(s)];
      }
    }
    return r;
  }

  // Newton with a backtracking line search on |R|; returns the iterations, throws when it does
  // not converge. The Jacobian and its factors are kept while a step reduces |R| at least
  // fourfold (a chord step costs one residual; the Jacobian costs ~5 and its LU O(n^3)), and
  // taken anew at the current point when not, or when the chord step is refused.
  int newton(Eigen::VectorXd& u, int max_iterations) const {
    const Eigen::Index block = 2 * grid_.count;
    const auto scaled_step = [&](const Eigen::VectorXd& delta) {
      double largest = 0;
      for (int s = 0; s < states_; ++s) {
        largest = std::max(largest, delta.segment(s * block, block).cwiseAbs().maxCoeff() /
                                        scale_[static_cast<std::size_t>(s)]);
      }
      return largest;
    };
    Eigen::MatrixXd jacobian;
    Eigen::VectorXd r = residual(u, &jacobian);
    Eigen::PartialPivLU<Eigen::MatrixXd> factors(jacobian);
    bool fresh = true;  // the factors are of the Jacobian at u
    const auto refresh = [&] {
      r = residual(u, &jacobian);
      factors.compute(jacobian);
      fresh = true;
    };
    for (int iteration = 1; iteration <= max_iterations; ++iteration) {
      const Eigen::VectorXd delta = factors.solve(-r);
      const double size = scaled_step(delta);
      if (!std::isfinite(size)) {
        if (fresh) break;
        refresh();
        continue;
      }
      if (size < 1e-9) {
        // Converged: a Newton step leaves an error of order size^2, a chord step that
        // contracts fourfold one below size / 3, both far below round-off in K*, and the
        // residual may no longer fall measurably, so take it without the test.
        u += delta;
        return iteration;
      }
      double fraction = 1;
      bool accepted = false;
      for (int cut = 0; cut < (fresh ? 16 : 1); ++cut, fraction *= 0.5) {
        const Eigen::VectorXd candidate = u + fraction * delta;
        const Eigen::VectorXd r_candidate = residual(candidate, nullptr);
        if (r_candidate.allFinite() && r_candidate.norm() < (1.0 - 1e-4 * fraction) * r.norm()) {
          const bool fast = fraction == 1 && r_candidate.norm() < 0.25 * r.norm();
          u = candidate;
          r = r_candidate;
          accepted = true;
          fresh = false;
          if (!fast) refresh();
          break;
        }
      }
      if (!accepted) {
        if (fresh) break;
        refresh();
      }
    }
    throw NumericalFailure("multi-harmonic balance: Newton did not converge with harmonics up to " +
                           std::to_string(2 * grid_.count - 1) + " (residual " +
                           format_number(r.norm()) + ")");
  }

  // The odd harmonics of the upper chamber's pressure p1 (cos, sin coefficients).
  Eigen::VectorXd upper_pressure(const Eigen::VectorXd& u) const {
    const std::vector<Sample> grid_samples = samples(u);
    Eigen::VectorXd p1(grid_.points);
    for (Eigen::Index n = 0; n < grid_.points; ++n) {
      const Sample& s = grid_samples[static_cast<std::size_t>(n)];
      p1[n] = dynamics_.pressures(s.fluid, s.y1, s.y1_rate).first;
    }
    return grid_.project(p1);
  }

 private:
  // The first `states_` of the accelerations (track, decoupler fluid, membrane) into `row`.
  void store(const detail::FluidAccelerations& a,
             Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) const {
    row[0] = a.track;
    if (states_ >= 2) row[1] = a.decoupler;
    if (states_ == 3) row[2] = a.membrane;
  }
  // State q's value (or rate) in `fluid`.
  static double& coordinate(detail::FluidState& fluid, int q, bool rate) {
    switch (q) {
      case 0:
        return rate ? fluid.y2_rate : fluid.y2;
      case 1:
        return rate ? fluid.xd_rate : fluid.xd;
      default:
        return rate ? fluid.xm_rate : fluid.xm;
    }
  }

  const detail::MountDynamics& dynamics_;
  const HarmonicGrid& grid_;
  double omega_, amplitude_;
  std::array<double, 3> scale_;
  int states_;
};

void check_options(const MultiHarmonicBalanceOptions& o) {
  const auto odd_positive = [](int h) { return h >= 1 && h % 2 == 1; };
  if (!odd_positive(o.first_harmonics)) {
    throw InvalidInput("multi-harmonic balance: first_harmonics must be odd and >= 1, got " +
                       std::to_string(o.first_harmonics));
  }
  if (!odd_positive(o.max_harmonics) || o.max_harmonics < o.first_harmonics) {
    throw InvalidInput(
        "multi-harmonic balance: max_harmonics must be odd and >= first_harmonics, got " +
        std::to_string(o.max_harmonics));
  }
  if (o.max_harmonics > 1023) {
    throw InvalidInput("multi-harmonic balance: max_harmonics must be at most 1023, got " +
                       std::to_string(o.max_harmonics));
  }
  if (!(o.convergence_rel > 0)) {
    throw InvalidInput("multi-harmonic balance: convergence_rel must be positive");
  }
  if (o.samples_per_harmonic < 4 || o.samples_per_harmonic > 64) {
    throw InvalidInput("multi-harmonic balance: samples_per_harmonic must be in [4, 64], got " +
                       std::to_string(o.samples_per_harmonic));
  }
  if (o.samples_per_contact_period < 4 || o.samples_per_contact_period > 1024) {
    throw InvalidInput(
        "multi-harmonic balance: samples_per_contact_period must be in [4, 1024], got " +
        std::to_string(o.samples_per_contact_period));
  }
  if (!(o.decoupler_contact_smoothing >= 0 && o.decoupler_contact_smoothing <= 1)) {
    throw InvalidInput(
        "multi-harmonic balance: decoupler_contact_smoothing must be in [0, 1] (a fraction of "
        "the gap)");
  }
  if (o.max_newton_iterations < 1) {
    throw InvalidInput("multi-harmonic balance: max_newton_iterations must be at least 1");
  }
}

// The rubber's force per displacement with the mass at the top: kr + j w br + sum of the
// Maxwell elements k_i j w tau_i / (1 + j w tau_i) - m w^2 (effects.hpp), kr and br at the
// dwell's amplitude.
Complex rubber_stiffness(const MountParams& p, const TermContributions& terms, double mass_kg,
                         double omega, double amplitude_m) {
  const auto scale = terms.rubber_at(amplitude_m);
  Complex rubber(p.kr_n_per_m * scale.stiffness - (mass_kg > 0 ? mass_kg * omega * omega : 0.0),
                 omega * p.br_ns_per_m * scale.damping);
  for (const auto& element : terms.maxwell) {
    const Complex jwt(0, omega * element.tau_s);
    rubber += element.k_n_per_m * jwt / (1.0 + jwt);
  }
  return rubber;
}

}  // namespace

MultiHarmonicBalanceModel::MultiHarmonicBalanceModel(const MountParams& params,
                                                     const MultiHarmonicBalanceOptions& options)
    : params_(params), options_(options), one_harmonic_(params) {
  check_options(options_);
}

MultiHarmonicBalanceSolution MultiHarmonicBalanceModel::solve(double frequency_hz,
                                                              double amplitude_m) const {
  // The one-harmonic balance checks the dwell (InvalidInput) and gives the start.
  const HarmonicBalanceSolution start = one_harmonic_.solve(frequency_hz, amplitude_m);
  const MountParams& p = params_;
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  const detail::MountDynamics dynamics(p, options_.decoupler_contact_smoothing);
  const TermContributions& terms = dynamics.terms();
  const int states = !terms.decoupler ? 1 : terms.decoupler->compliant() ? 3 : 2;
  // Sizes of the unknowns: the start's amplitudes, or where they vanish (a rubber-only mount)
  // the static fluid displacement and the gap.
  const double Kl = p.Kl_n_per_m5 + terms.lower_compliance_n_per_m5;
  double track_scale = std::abs(start.fluid_amplitude_m);
  if (!(track_scale > 0))
    track_scale = p.Ap_m2 * p.Ku_n_per_m5 / (p.Ai_m2 * (p.Ku_n_per_m5 + Kl)) * amplitude_m;
  if (!(track_scale > 0)) track_scale = amplitude_m;
  const double decoupler_scale =
      terms.decoupler ? std::max(std::abs(start.decoupler_amplitude_m), terms.decoupler->gap_m)
                      : 1.0;
  const double membrane_scale =
      states == 3 ? std::max(std::abs(start.membrane_amplitude_m), terms.decoupler->gap_m) : 1.0;
  const std::array<double, 3> scale{track_scale, decoupler_scale, membrane_scale};

  int harmonics = options_.first_harmonics;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(states * (harmonics + 1));
  const Eigen::Index first_block = harmonics + 1;
  u[0] = start.fluid_amplitude_m.real();
  u[1] = -start.fluid_amplitude_m.imag();
  if (states >= 2) {
    u[first_block] = start.decoupler_amplitude_m.real();
    u[first_block + 1] = -start.decoupler_amplitude_m.imag();
  }
  if (states == 3) {
    u[2 * first_block] = start.membrane_amplitude_m.real();
    u[2 * first_block + 1] = -start.membrane_amplitude_m.imag();
  }

  const Complex rubber = rubber_stiffness(p, terms, dynamics.mass(), omega, amplitude_m);
  const Complex lag = terms.channel_at(omega);
  MultiHarmonicBalanceSolution out;
  out.one_harmonic_stiffness_n_per_m = start.stiffness_n_per_m;
  // The grid resolves the membrane's contact like the time domain's RK4 grid does.
  const double points_per_period =
      terms.decoupler
          ? options_.samples_per_contact_period * detail::contact_frequency_hz(p) / frequency_hz
          : 0.0;
  if (!(points_per_period <= 1 << 20)) {
    throw TooCostly("multi-harmonic balance: " + format_number(points_per_period) +
                    " time samples a period needed at " + format_number(frequency_hz) +
                    " Hz for the decoupler's contact (its time scale is out of proportion to the "
                    "period)");
  }
  const auto min_points = static_cast<Eigen::Index>(std::ceil(points_per_period));
  // Below a quarter of the contact's frequency K* can stagnate from one H to the next (6 Hz,
  // 0.6 mm on track-decoupler: 1e-5 from 15 to 31, yet 1.5e-4 off) and move again as the
  // harmonics reach it: the change test counts from there.
  const double test_from =
      terms.decoupler ? detail::contact_frequency_hz(p) / (4.0 * frequency_hz) : 0.0;
  Eigen::VectorXd pressure;
  // The balance at H from the coefficients u (of H as well); its K*.
  const auto balance_at = [&](int h, Eigen::VectorXd& coefficients) {
    const HarmonicGrid grid(h, options_.samples_per_harmonic, min_points, omega);
    const TruncatedBalance balance(dynamics, grid, omega, amplitude_m, scale, states);
    out.newton_iterations += balance.newton(coefficients, options_.max_newton_iterations);
    pressure = balance.upper_pressure(coefficients);
    const Complex k = (rubber - p.Ap_m2 * HarmonicGrid::phasor(pressure, 0) / amplitude_m) * lag;
    if (!std::isfinite(k.real()) || !std::isfinite(k.imag())) {
      throw NumericalFailure("multi-harmonic balance: no finite stiffness at " +
                             format_number(frequency_hz) + " Hz, " +
                             format_number(units::m_to_mm(amplitude_m)) + " mm");
    }
    return k;
  };
  // The coefficients of H widened to `next`: those found, the new harmonics from zero.
  const auto widened = [&](const Eigen::VectorXd& coefficients, int h, int next) {
    const Eigen::Index old_block = h + 1, new_block = next + 1;
    Eigen::VectorXd wider = Eigen::VectorXd::Zero(states * new_block);
    for (int s = 0; s < states; ++s)
      wider.segment(s * new_block, old_block) = coefficients.segment(s * old_block, old_block);
    return wider;
  };
  out.stiffness_n_per_m = balance_at(harmonics, u);
  out.harmonics = harmonics;
  while (harmonics < options_.max_harmonics) {
    // H -> 2H + 1; where Newton does not converge from the coarser state (a membrane that hits
    // its cage hard needs the harmonics in between), a shorter step, down to H + 2.
    int next = std::min(2 * harmonics + 1, options_.max_harmonics);
    const bool full_step = next == 2 * harmonics + 1;
    Eigen::VectorXd wider;
    Complex k;
    for (;;) {
      wider = widened(u, harmonics, next);
      try {
        k = balance_at(next, wider);
        break;
      } catch (const NumericalFailure&) {
        if (next - harmonics <= 2) throw;
        next = harmonics + 2 * std::max(1, (next - harmonics) / 4);
      }
    }
    const bool doubled = full_step && next == 2 * harmonics + 1 && harmonics >= test_from;
    out.change_rel = std::abs(k - out.stiffness_n_per_m) / std::abs(k);
    u = std::move(wider);
    harmonics = next;
    out.stiffness_n_per_m = k;
    out.harmonics = harmonics;
    // The test compares truncations a doubling apart (a shorter step changes K* less), with the
    // contact from a quarter of its frequency on.
    if (doubled && out.change_rel < options_.convergence_rel) {
      out.converged = true;
      break;
    }
  }

  // Force harmonics: the rubber's at the fundamental, -Ap p1 at every odd one, the sensor's lag,
  // then turned to the time domain's drive y1 = Y1 sin wt = Y1 cos w(t - T/4): harmonic h by
  // e^{-j h pi/2}.
  out.force_harmonics.assign(static_cast<std::size_t>(harmonics), Complex(0.0));
  double distortion = 0;
  for (Eigen::Index i = 0; 2 * i + 1 <= harmonics; ++i) {
    const auto h = static_cast<double>(2 * i + 1);
    Complex f = -p.Ap_m2 * HarmonicGrid::phasor(pressure, i);
    if (i == 0) f += rubber * amplitude_m;
    if (!terms.channel_response.empty()) f *= terms.channel_at(h * omega);
    f *= std::polar(1.0, -h * 0.5 * units::kPi);
    out.force_harmonics[static_cast<std::size_t>(2 * i)] = f;
    if (i > 0) distortion += std::norm(f);
  }
  out.total_harmonic_distortion = std::sqrt(distortion) / std::abs(out.force_harmonics.front());
  return out;
}

std::complex<double> MultiHarmonicBalanceModel::stiffness(double frequency_hz,
                                                          double amplitude_m) const {
  return solve(frequency_hz, amplitude_m).stiffness_n_per_m;
}

}  // namespace hem
