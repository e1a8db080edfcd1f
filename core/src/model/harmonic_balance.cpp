#include "hem/model/harmonic_balance.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>

#include "hem/model/equivalent_linear.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "model/membrane_link.hpp"

namespace hem {
namespace {

using Complex = std::complex<double>;
constexpr double kQuadraticGain = 8.0 / (3.0 * units::kPi);  // fundamental of |cos| cos

// Gauss-Legendre rule of 16 nodes on [-1, 1], from Newton on the Legendre polynomial.
struct GaussLegendre {
  static constexpr int kNodes = 16;
  std::array<double, kNodes> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kNodes; ++i) {
      double z = std::cos(units::kPi * (i + 0.75) / (kNodes + 0.5));
      double derivative = 1;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p0 = 1, p1 = z;
        for (int n = 2; n <= kNodes; ++n) {
          const double p2 = ((2.0 * n - 1) * z * p1 - (n - 1.0) * p0) / n;
          p0 = p1;
          p1 = p2;
        }
        derivative = kNodes * (z * p1 - p0) / (z * z - 1);
        const double step = p1 / derivative;
        z -= step;
        if (std::abs(step) < 1e-15) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1 - z * z) * derivative * derivative);
    }
  }
  // Integral of f over [a, b].
  template <class F>
  double integrate(F f, double a, double b) const {
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    double sum = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      sum += w[i] * f(mid + half * x[i]);
    return half * sum;
  }
};

const GaussLegendre& gauss_legendre() {
  static const GaussLegendre rule;
  return rule;
}

// Coefficients of the one-harmonic balance that do not depend on the amplitudes.
struct Constants {
  double omega = 0;
  double Kl = 0, mass = 0;
  double laminar = 0;          // 32 mu / (rho di^2): laminar friction per velocity (acceleration)
  double local = 0;            // Df xi_d / (2 li): quadratic loss coefficient (acceleration)
  double blasius = 0;          // s 0.3164 (rho di / mu)^-1/4 / (2 di): friction = blasius |v|^1.75
  double turbulent_onset = 0;  // velocity where Blasius exceeds laminar friction
  Complex rubber;              // kr + j w br + Maxwell elements - mass w^2
};

// Equivalent friction (per velocity) of the track at velocity amplitude U: the fundamental of
// max(laminar v, blasius |v|^0.75 v) over one cycle, split where the law switches.
double track_friction_gain(const Constants& c, double U) {
  if (c.blasius <= 0 || U <= c.turbulent_onset) return c.laminar;
  const double theta = std::acos(c.turbulent_onset / U);
  const double laminar_part = 4.0 * c.laminar / units::kPi *
                              (0.5 * (0.5 * units::kPi - theta) - 0.25 * std::sin(2 * theta));
  const double turbulent_integral =
      gauss_legendre().integrate([](double t) { return std::pow(std::cos(t), 2.75); }, 0, theta);
  return laminar_part + 4.0 / (units::kPi * U) * c.blasius * std::pow(U, 1.75) * turbulent_integral;
}

class OneHarmonicBalance {
 public:
  OneHarmonicBalance(const MountParams& p, const TermContributions& terms, double frequency_hz,
                     double amplitude_m)
      : p_(p), t_(terms), Y1_(amplitude_m) {
    c_.omega = units::hz_to_rad_per_s(frequency_hz);
    c_.Kl = p.Kl_n_per_m5 + t_.lower_compliance_n_per_m5;
    c_.mass = p.mr_kg + t_.mass_kg;
    c_.laminar = 32.0 * p.mu_pa_s / (p.rho_kg_per_m3 * p.di_m * p.di_m);
    c_.local = p.Df * p.xi_d / (2.0 * p.li_m);
    if (const auto& scale = t_.turbulent_scale; scale && p.mu_pa_s > 0) {
      c_.blasius =
          *scale * 0.3164 * std::pow(p.rho_kg_per_m3 * p.di_m / p.mu_pa_s, -0.25) / (2.0 * p.di_m);
      if (c_.blasius > 0) c_.turbulent_onset = std::pow(c_.laminar / c_.blasius, 4.0 / 3.0);
    }
    const double w = c_.omega;
    const auto scale = t_.rubber_at(amplitude_m);
    c_.rubber = Complex(p.kr_n_per_m * scale.stiffness - c_.mass * w * w,
                        w * p.br_ns_per_m * scale.damping);
    for (const auto& element : t_.maxwell) {
      const Complex jwt(0, w * element.tau_s);
      c_.rubber += element.k_n_per_m * jwt / (1.0 + jwt);
    }
  }

  // The linear solve at given amplitudes a = (track |Y2|, membrane |Xd|, volume |V|).
  struct Linear {
    Complex Y2, Xd, V, P1, Xm;  // Xm: a compliant membrane's rigid motion (Xd when rigid)
  };
  Linear solve_linear(const std::array<double, 3>& a) const {
    const double w = c_.omega, rho = p_.rho_kg_per_m3;
    double Ku = p_.Ku_n_per_m5;
    if (t_.air_volume_m3) Ku *= entrained_air_gain(a[2] / *t_.air_volume_m3);
    const double cu = t_.wall_damping_pa_s_per_m3;
    const Complex Ku_star(Ku, cu != 0 ? w * cu : 0);
    const Complex bulk = Ku_star + c_.Kl;
    const double friction =
        track_friction_gain(c_, w * a[0]) + c_.local * kQuadraticGain * w * a[0];
    const Complex track = rho * p_.li_m * Complex(-w * w, w * friction) + bulk * p_.Ai_m2;
    const Complex load = Ku_star * p_.Ap_m2 * Y1_;
    Linear s;
    Complex follows = 1.0;  // Xm / Xd
    if (const auto& d = t_.decoupler) {
      const detail::MembraneLink link = detail::membrane_link(*d, w, a[1]);
      follows = link.follows;
      const Complex membrane =
          Complex(-rho * d->ld_m * w * w, w * 0.5 * rho * d->xi * kQuadraticGain * w * a[1]) +
          link.force_per_m / d->Ad_m2;
      // [track, bulk Ad; bulk Ai, membrane + bulk Ad] [Y2; Xd] = load [1; 1]
      const Complex a11 = track, a12 = bulk * d->Ad_m2, a21 = bulk * p_.Ai_m2,
                    a22 = membrane + bulk * d->Ad_m2;
      const Complex det = a11 * a22 - a12 * a21;
      s.Y2 = load * (a22 - a12) / det;
      s.Xd = load * (a11 - a21) / det;
      s.Xm = follows * s.Xd;
    } else {
      s.Y2 = load / track;
    }
    const double Ad = t_.decoupler ? t_.decoupler->Ad_m2 : 0.0;
    s.V = p_.Ai_m2 * s.Y2 + Ad * s.Xd - p_.Ap_m2 * Y1_;
    s.P1 = Ku_star * s.V;
    return s;
  }

  HarmonicBalanceSolution solve(const std::array<double, 3>* start) const {
    const bool decoupler = t_.decoupler.has_value();
    const bool air = t_.air_volume_m3.has_value();
    // Amplitude scales: the static fluid displacement and the piston's volume.
    const double bulk = p_.Ku_n_per_m5 + c_.Kl;
    const double fluid_scale = p_.Ap_m2 * p_.Ku_n_per_m5 / (p_.Ai_m2 * bulk) * Y1_;
    const std::array<double, 3> scale{
        fluid_scale, decoupler ? p_.Ap_m2 * Y1_ / t_.decoupler->Ad_m2 : 1.0, p_.Ap_m2 * Y1_};
    std::array<bool, 3> active{true, decoupler, air};
    auto map = [&](const std::array<double, 3>& a) {
      const Linear s = solve_linear(a);
      return std::array<double, 3>{std::abs(s.Y2), decoupler ? std::abs(s.Xd) : 0.0,
                                   air ? std::abs(s.V) : 0.0};
    };
    std::vector<std::size_t> dims;
    for (std::size_t k = 0; k < 3; ++k)
      if (active[k]) dims.push_back(k);
    const auto n = static_cast<Eigen::Index>(dims.size());
    auto residual = [&](const std::array<double, 3>& x) {
      const auto m = map(x);
      Eigen::VectorXd r(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const auto k = dims[static_cast<std::size_t>(i)];
        r[i] = (m[k] - x[k]) / scale[k];
      }
      return r;
    };
    HarmonicBalanceSolution out;
    // Newton on r(a) = map(a) - a in the active amplitudes, scaled, with backtracking.
    auto newton = [&](std::array<double, 3>& x) {
      Eigen::VectorXd r = residual(x);
      for (int iteration = 0; iteration < 60; ++iteration) {
        if (r.norm() < 1e-13) return true;
        Eigen::MatrixXd J(n, n);
        for (Eigen::Index j = 0; j < n; ++j) {
          const auto k = dims[static_cast<std::size_t>(j)];
          auto shifted = x;
          const double h = 1e-7 * std::max(x[k], 1e-3 * scale[k]);
          shifted[k] += h;
          J.col(j) = (residual(shifted) - r) / (h / scale[k]);
        }
        const Eigen::VectorXd step = J.fullPivLu().solve(-r);
        double t = 1;
        bool accepted = false;
        for (int trial = 0; trial < 30; ++trial, t *= 0.5) {
          auto next = x;
          for (Eigen::Index i = 0; i < n; ++i) {
            const auto k = dims[static_cast<std::size_t>(i)];
            next[k] = std::max(0.0, x[k] + t * step[i] * scale[k]);
          }
          const Eigen::VectorXd r_next = residual(next);
          if (r_next.norm() < (1 - 1e-4 * t) * r.norm() || r_next.norm() < 1e-13) {
            x = next;
            r = r_next;
            accepted = true;
            break;
          }
        }
        ++out.iterations;
        if (!accepted) break;
      }
      return r.norm() < 1e-9;
    };
    // Relaxed fixed-point steps from the solution without amplitude terms: a start in Newton's
    // basin; where the contact makes the map stiff (the membrane bottoming), longer and slower.
    auto relaxed = [&](int steps, double relax) {
      std::array<double, 3> x = map({0, 0, 0});
      for (int i = 0; i < steps; ++i) {
        const auto next = map(x);
        for (std::size_t k = 0; k < 3; ++k)
          x[k] += relax * (next[k] - x[k]);
      }
      return x;
    };
    std::array<double, 3> a{};
    bool converged = false;
    if (start != nullptr) {
      a = *start;
      converged = newton(a);
    }
    if (!converged) {
      a = relaxed(4, 0.5);
      if (!newton(a)) {
        a = relaxed(120, 0.25);
        if (!newton(a)) {
          throw NumericalFailure("harmonic balance: the amplitudes did not converge (residual " +
                                 std::to_string(residual(a).norm()) + ")");
        }
      }
    }
    out.amplitudes = a;
    const Linear s = solve_linear(a);
    Complex k = c_.rubber - p_.Ap_m2 * s.P1 / Y1_;
    if (!t_.channel_response.empty()) k *= t_.channel_at(c_.omega);
    out.stiffness_n_per_m = k;
    out.fluid_amplitude_m = s.Y2;
    out.decoupler_amplitude_m = s.Xd;
    out.membrane_amplitude_m = s.Xm;
    return out;
  }

 private:
  const MountParams& p_;
  const TermContributions& t_;
  double Y1_;
  Constants c_;
};

}  // namespace

double entrained_air_gain(double a) {
  if (!(a >= 0) || !std::isfinite(a))
    throw InvalidInput("entrained air: amplitude ratio must be finite and >= 0");
  if (a == 0) return 1;
  // N(a) = (4/pi) int_0^{pi/2} cos^2 t / (1 + a cos t) dt: analytic on the interval. The
  // interval is fixed, so the nodes' cosines are taken once (they were 17 % of a diagnosis's
  // time); the sum is the rule's, in its order, so the value is the same to the last bit.
  static const auto cosines = [] {
    const auto& rule = gauss_legendre();
    const double half = 0.25 * units::kPi, mid = 0.25 * units::kPi;
    std::array<double, GaussLegendre::kNodes> c{};
    for (std::size_t i = 0; i < c.size(); ++i)
      c[i] = std::cos(mid + half * rule.x[i]);
    return c;
  }();
  const auto& rule = gauss_legendre();
  double sum = 0;
  for (std::size_t i = 0; i < cosines.size(); ++i) {
    const double c = cosines[i];
    sum += rule.w[i] * (c * c / (1.0 + a * c));
  }
  return 4.0 / units::kPi * (0.25 * units::kPi * sum);
}

HarmonicBalanceModel::HarmonicBalanceModel(const MountParams& params)
    : params_(params), terms_(contributions(params.effects)) {
  validate(params_);
  if (!terms_.nonlinear()) linear_.emplace(params_);
}

HarmonicBalanceSolution HarmonicBalanceModel::solve(double frequency_hz, double amplitude_m,
                                                    const std::array<double, 3>* start) const {
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz)) {
    throw InvalidInput("frequency must be positive and finite, got " +
                       std::to_string(frequency_hz) + " Hz");
  }
  if (!(amplitude_m > 0) || !std::isfinite(amplitude_m)) {
    throw InvalidInput("amplitude must be positive and finite, got " + std::to_string(amplitude_m) +
                       " m");
  }
  if (linear_) {
    const EquivalentLinearModel& linear = *linear_;
    const auto y2 = linear.solve_fluid_amplitude(frequency_hz, amplitude_m);
    HarmonicBalanceSolution out;
    out.stiffness_n_per_m =
        linear.stiffness_at_fluid_amplitude(frequency_hz, y2.fluid_amplitude_m) +
        linear.rubber_amplitude_change(frequency_hz, amplitude_m);
    out.fluid_amplitude_m = linear.fluid_transfer(frequency_hz, y2.fluid_amplitude_m) * amplitude_m;
    out.iterations = y2.newton_iterations;
    return out;
  }
  return OneHarmonicBalance(params_, terms_, frequency_hz, amplitude_m).solve(start);
}

std::complex<double> HarmonicBalanceModel::stiffness(double frequency_hz,
                                                     double amplitude_m) const {
  return solve(frequency_hz, amplitude_m).stiffness_n_per_m;
}

}  // namespace hem
