#include "hem/model/equivalent_linear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hem/io/frf_csv.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

void check_point(double frequency_hz, double amplitude_m) {
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz)) {
    throw InvalidInput("frequency must be positive and finite, got " +
                       std::to_string(frequency_hz) + " Hz");
  }
  if (!(amplitude_m >= 0) || !std::isfinite(amplitude_m)) {
    throw InvalidInput("amplitude must be non-negative and finite, got " +
                       std::to_string(amplitude_m) + " m");
  }
}

// The terms that are only a change of the paper's parameters (mr, Kl), folded in and removed.
MountParams with_linear_effects_folded(const MountParams& params) {
  MountParams p = params;
  for (const auto* term : model_terms()) {
    if (!term->present(p.effects)) continue;
    TermContributions alone;
    term->contribute(p.effects, alone);
    if (!alone.only_paper_parameters()) continue;
    p.Kl_n_per_m5 += alone.lower_compliance_n_per_m5;
    p.mr_kg += alone.mass_kg;
    term->remove(p.effects);
  }
  return p;
}

// Ku* / Ku = 1 + j w cu / Ku: lossy chamber walls make the bulk stiffness complex.
std::complex<double> wall_factor(const MountParams& p, const TermContributions& terms,
                                 double omega) {
  const double cu = terms.wall_damping_pa_s_per_m3;
  return {1.0, cu != 0 ? omega * cu / p.Ku_n_per_m5 : 0.0};
}

MountParams checked_for_equivalent_linear(const MountParams& params) {
  validate(params);
  if (params.effects.has_nonlinear()) {
    std::string ids;
    for (const auto* term : model_terms()) {
      if (!term->present(params.effects)) continue;
      TermContributions alone;
      term->contribute(params.effects, alone);
      if (alone.nonlinear()) ids += (ids.empty() ? "" : ", ") + std::string(term->id());
    }
    throw InvalidInput("the equivalent-linear model has no describing function for " + ids +
                       " yet; use the time-domain model");
  }
  return with_linear_effects_folded(params);
}

}  // namespace

LinearisedCoefficients linearised_coefficients(const MountParams& params) {
  validate(params);
  const MountParams p = with_linear_effects_folded(params);
  const double bulk = p.Ku_n_per_m5 + p.Kl_n_per_m5;
  LinearisedCoefficients c;
  c.omega_n_rad_per_s = std::sqrt(p.Ai_m2 * bulk / (p.rho_kg_per_m3 * p.li_m));  // (18)
  c.C_per_s = 32.0 * p.mu_pa_s / (p.rho_kg_per_m3 * p.di_m * p.di_m);            // laminar
  c.D_per_m = 4.0 * p.Df * p.xi_d / (3.0 * units::kPi * p.li_m);                 // (45)
  c.E = p.Ap_m2 * p.Ku_n_per_m5 / (p.Ai_m2 * bulk);
  c.kappa = p.Ku_n_per_m5 / bulk;
  c.A_n_per_m = p.Ap_m2 * p.Ap_m2 * p.Ku_n_per_m5;
  // Every value may be in range and these still over- or underflow (rho = 1e-300, Ku = 1e308):
  // refused here, by the coefficient and its formula, instead of surfacing as NaN in K*.
  const auto require = [](bool ok, double value, const char* what) {
    if (!ok) {
      throw InvalidInput("the parameters are outside the range the model can compute: " +
                         std::string(what) + " is " + format_number(value));
    }
  };
  const double wn = c.omega_n_rad_per_s;
  require(std::isfinite(wn) && wn > 0, wn, "wn = sqrt(Ai (Ku + Kl) / (rho li))");
  require(std::isfinite(c.C_per_s), c.C_per_s, "C = 32 mu / (rho di^2)");
  require(std::isfinite(c.D_per_m), c.D_per_m, "D = 4 Df xi_d / (3 pi li)");
  require(std::isfinite(c.E), c.E, "E = Ap Ku / (Ai (Ku + Kl))");
  require(std::isfinite(c.A_n_per_m), c.A_n_per_m, "Ap^2 Ku");
  return c;
}

double natural_frequency_hz(const MountParams& params) {
  return units::rad_per_s_to_hz(linearised_coefficients(params).omega_n_rad_per_s);
}

EquivalentLinearModel::EquivalentLinearModel(const MountParams& params)
    : params_(checked_for_equivalent_linear(params)),
      coefficients_(linearised_coefficients(params_)),
      terms_(contributions(params_.effects)) {}

FluidAmplitudeSolution EquivalentLinearModel::solve_fluid_amplitude(double frequency_hz,
                                                                    double amplitude_m) const {
  check_point(frequency_hz, amplitude_m);
  const auto& k = coefficients_;
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  const double lambda = omega / k.omega_n_rad_per_s;
  const std::complex<double> wall = wall_factor(params_, terms_, omega);
  const double a = 1.0 - lambda * lambda;  // 1 - l^2
  // Laminar part of g (with lossy walls, kappa w cu / Ku more).
  const double c = k.C_per_s * lambda / k.omega_n_rad_per_s + k.kappa * wall.imag();
  const double d = k.D_per_m * lambda * lambda;         // g = c + d Y2
  const double s = std::abs(wall) * k.E * amplitude_m;  // |Ku*/Ku| E Y1
  if (s == 0) return {0.0, 0};

  // The root lies in [upper / 2, upper]: the left side is at least
  // max(x^2 (a^2 + c^2), d^2 x^4) and at most twice their sum.
  const double r = std::hypot(a, c);
  double upper = std::numeric_limits<double>::infinity();
  if (r > 0) upper = s / r;
  if (d > 0) upper = std::min(upper, std::sqrt(s / d));
  if (!std::isfinite(upper)) {
    throw NumericalFailure(
        "no damping and excitation at resonance: the fluid amplitude is "
        "unbounded");
  }
  if (d == 0) return {upper, 0};  // linear damping only: the bound is the root
  const double lower = 0.5 * upper;

  // Newton on a convex, increasing quartic from above decreases monotonically to the root;
  // the bracket only guards against round-off.
  double x = upper;
  int iterations = 0;
  for (; iterations < 100; ++iterations) {
    const double q = c + d * x;
    const double residual = x * x * (a * a + q * q) - s * s;
    if (residual <= 0) break;
    const double slope = 2.0 * x * (a * a + q * q) + 2.0 * x * x * d * q;
    double next = x - residual / slope;
    if (!(next >= lower)) next = 0.5 * (x + lower);
    if (x - next <= 2.0 * std::numeric_limits<double>::epsilon() * x) {
      x = next;
      ++iterations;
      break;
    }
    x = next;
  }
  return {x, iterations};
}

std::complex<double> EquivalentLinearModel::fluid_transfer(double frequency_hz,
                                                           double fluid_amplitude_m) const {
  const auto& k = coefficients_;
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  const double lambda = omega / k.omega_n_rad_per_s;
  const std::complex<double> wall = wall_factor(params_, terms_, omega);
  const double g = k.C_per_s * lambda / k.omega_n_rad_per_s + k.kappa * wall.imag() +
                   k.D_per_m * fluid_amplitude_m * lambda * lambda;
  return k.E * wall / std::complex<double>(1.0 - lambda * lambda, g);  // (23)
}

std::complex<double> EquivalentLinearModel::stiffness_at_fluid_amplitude(
    double frequency_hz, double fluid_amplitude_m) const {
  const auto& p = params_;
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  // Without a mass there is no mass term, also where w^2 overflows (0 * inf would be NaN).
  const double inertia = p.mr_kg > 0 ? p.mr_kg * omega * omega : 0.0;
  std::complex<double> rubber(p.kr_n_per_m - inertia, omega * p.br_ns_per_m);
  for (const auto& element : terms_.maxwell) {
    const std::complex<double> jwt(0, omega * element.tau_s);
    rubber += element.k_n_per_m * jwt / (1.0 + jwt);  // Maxwell element
  }
  const std::complex<double> Ku_star = p.Ku_n_per_m5 * wall_factor(p, terms_, omega);
  std::complex<double> k =
      rubber + p.Ap_m2 * p.Ap_m2 * Ku_star -
      p.Ap_m2 * p.Ai_m2 * Ku_star * fluid_transfer(frequency_hz, fluid_amplitude_m);
  if (!terms_.channel_response.empty()) k *= terms_.channel_at(omega);
  return k;
}

std::complex<double> EquivalentLinearModel::rubber_amplitude_change(double frequency_hz,
                                                                    double amplitude_m) const {
  if (terms_.rubber_amplitude.empty()) return 0.0;
  const auto scale = terms_.rubber_at(amplitude_m);
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  std::complex<double> change((scale.stiffness - 1.0) * params_.kr_n_per_m,
                              omega * (scale.damping - 1.0) * params_.br_ns_per_m);
  if (!terms_.channel_response.empty()) change *= terms_.channel_at(omega);
  return change;
}

std::complex<double> EquivalentLinearModel::stiffness(double frequency_hz,
                                                      double amplitude_m) const {
  const std::complex<double> k =
      stiffness_at_fluid_amplitude(
          frequency_hz, solve_fluid_amplitude(frequency_hz, amplitude_m).fluid_amplitude_m) +
      rubber_amplitude_change(frequency_hz, amplitude_m);
  if (!std::isfinite(k.real()) || !std::isfinite(k.imag())) {
    throw InvalidInput("the model's K* at " + format_number(frequency_hz) + " Hz, " +
                       format_number(units::m_to_mm(amplitude_m)) +
                       " mm is not a finite number: the parameters or the point are outside the "
                       "range the model can compute");
  }
  return k;
}

double fluid_amplitude_at_resonance(const MountParams& params, double amplitude_m) {
  const auto k = linearised_coefficients(params);
  const double c = k.C_per_s / k.omega_n_rad_per_s;
  const double s = k.E * amplitude_m;
  // (37): (-C + sqrt(C^2 + 4 wn^2 D E Y1)) / (2 wn D), rationalised.
  return 2.0 * s / (c + std::sqrt(c * c + 4.0 * k.D_per_m * s));
}

double hydraulic_loss_factor_at_resonance(const MountParams& p, double amplitude_m) {
  const auto k = linearised_coefficients(p);
  const double C = k.C_per_s;
  // (44)
  return 2.0 * k.kappa * k.omega_n_rad_per_s /
         (C + std::sqrt(C * C + 4.0 * k.D_per_m * (p.Ap_m2 / (p.rho_kg_per_m3 * p.li_m)) *
                                    p.Ku_n_per_m5 * amplitude_m));
}

std::complex<double> stiffness_at_resonance(const MountParams& p, double amplitude_m) {
  const auto k = linearised_coefficients(p);
  const double wn = k.omega_n_rad_per_s;
  return {p.kr_n_per_m + k.A_n_per_m - p.mr_kg * wn * wn,  // (38)
          wn * p.br_ns_per_m + k.A_n_per_m * hydraulic_loss_factor_at_resonance(p, amplitude_m)};
}

double high_band_inphase_limit_n_per_m(const MountParams& p) {
  return p.kr_n_per_m + linearised_coefficients(p).A_n_per_m;
}

double low_band_inphase_limit_n_per_m(const MountParams& p) {
  const auto k = linearised_coefficients(p);
  return p.kr_n_per_m + k.A_n_per_m * (1.0 - k.kappa);
}

FixedPointLocation q_point(const MountParams& p) {
  const auto k = linearised_coefficients(p);
  const double wn = k.omega_n_rad_per_s;
  return {units::rad_per_s_to_hz(wn), p.kr_n_per_m + k.A_n_per_m - p.mr_kg * wn * wn};
}

FixedPointLocation p_point(const MountParams& p) {
  const auto k = linearised_coefficients(p);
  const double stiff = p.kr_n_per_m + k.A_n_per_m;
  const double one_minus_lambda2 = k.kappa * k.A_n_per_m / (2.0 * stiff);
  return {units::rad_per_s_to_hz(k.omega_n_rad_per_s) * std::sqrt(1.0 - one_minus_lambda2), stiff};
}

double mean_inphase_stiffness_n_per_m(const EquivalentLinearModel& model, double amplitude_m,
                                      double lo_hz, double hi_hz, double step_hz) {
  if (!(step_hz > 0) || !(hi_hz >= lo_hz)) throw InvalidInput("bad frequency band for a mean");
  double sum = 0;
  int count = 0;
  const int n = static_cast<int>(std::floor((hi_hz - lo_hz) / step_hz + 1e-9));
  for (int i = 0; i <= n; ++i) {
    sum += model.stiffness(lo_hz + i * step_hz, amplitude_m).real();
    ++count;
  }
  return sum / count;
}

}  // namespace hem
