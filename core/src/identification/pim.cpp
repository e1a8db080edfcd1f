#include "hem/identification/pim.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "hem/io/frf_csv.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

using units::kPi;

// A stiffness for a message: "540.1 N/mm".
std::string pim_stiffness_text(double n_per_m) {
  return display_number(units::n_per_m_to_n_per_mm(n_per_m), 4) + " N/mm";
}

bool same_amplitude(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}

void require_positive(double value, const char* what) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw InvalidInput(std::string(what) + " must be positive and finite, got " +
                       format_number(value));
  }
}

// Mean, sd and the uncertainty of the mean of `values`; `uncertainties` (same length, or empty)
// are the values' own standard uncertainties.
MeasuredMean mean_of(std::span<const double> values, std::span<const double> uncertainties) {
  MeasuredMean m;
  m.count = static_cast<int>(values.size());
  if (values.empty()) return m;
  const double n = static_cast<double>(values.size());
  m.value = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double ss = 0;
  for (const double v : values)
    ss += (v - m.value) * (v - m.value);
  m.sd = values.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  if (!uncertainties.empty()) {
    double u2 = 0;
    for (const double u : uncertainties)
      u2 += u * u;
    m.uncertainty = std::sqrt(u2) / n;
  } else {
    m.uncertainty = m.sd / std::sqrt(n);
  }
  return m;
}

// The cubic through the four nearest points of a curve (three or two at its ends), with the
// uncertainty propagated from the points' own.
InterpolatedValue interpolate(std::span<const FrfPoint> curve, double frequency_hz,
                              bool imaginary) {
  const std::size_t n = curve.size();
  if (n < 2 || frequency_hz < curve.front().frequency_hz - 1e-9 ||
      frequency_hz > curve.back().frequency_hz + 1e-9) {
    throw InvalidInput("f = " + display_number(frequency_hz, 4) +
                       " Hz lies outside the measured frequencies of the curve");
  }
  // The window of (up to) four points around f: two below, two above where the curve allows.
  const auto above =
      std::lower_bound(curve.begin(), curve.end(), frequency_hz,
                       [](const FrfPoint& p, double f) { return p.frequency_hz < f; });
  const std::size_t width = std::min<std::size_t>(4, n);
  std::size_t first = static_cast<std::size_t>(std::max<std::ptrdiff_t>(
      0, std::distance(curve.begin(), above) - static_cast<std::ptrdiff_t>(width / 2)));
  first = std::min(first, n - width);
  InterpolatedValue result;
  double u2 = 0;
  for (std::size_t i = first; i < first + width; ++i) {
    double w = 1;  // Lagrange weight of point i
    for (std::size_t j = first; j < first + width; ++j) {
      if (j != i) {
        w *= (frequency_hz - curve[j].frequency_hz) /
             (curve[i].frequency_hz - curve[j].frequency_hz);
      }
    }
    const auto& p = curve[i];
    result.value += w * (imaginary ? p.stiffness_n_per_m.imag() : p.stiffness_n_per_m.real());
    const double u = (imaginary ? p.k2_uncertainty_n_per_m : p.k_uncertainty_n_per_m).value_or(0.0);
    u2 += w * w * u * u;
  }
  result.uncertainty = std::sqrt(u2);
  return result;
}

}  // namespace

double chamber_stiffness_from_natural_frequency(double fn_hz, double rho_kg_per_m3, double li_m,
                                                double Ai_m2) {
  require_positive(fn_hz, "fn");
  require_positive(rho_kg_per_m3, "rho_kg_per_m3");
  require_positive(li_m, "li_m");
  require_positive(Ai_m2, "Ai_m2");
  const double omega_n = units::hz_to_rad_per_s(fn_hz);
  return omega_n * omega_n * rho_kg_per_m3 * li_m / Ai_m2;  // Eq. (3)
}

double piston_area_from_high_band(double k_inf_n_per_m, double kr_n_per_m, double Ku_n_per_m5) {
  require_positive(Ku_n_per_m5, "Ku_n_per_m5");
  if (!(k_inf_n_per_m > kr_n_per_m)) {
    throw NumericalFailure("k_inf (" + pim_stiffness_text(k_inf_n_per_m) + ") is not above kr (" +
                           pim_stiffness_text(kr_n_per_m) + "): no piston area to identify");
  }
  return std::sqrt((k_inf_n_per_m - kr_n_per_m) / Ku_n_per_m5);  // Eq. (5)
}

double equivalent_track_length(double fq_hz, double Ai_m2, double Ku_n_per_m5,
                               double rho_kg_per_m3) {
  require_positive(fq_hz, "fq");
  require_positive(Ai_m2, "Ai_m2");
  require_positive(Ku_n_per_m5, "Ku_n_per_m5");
  require_positive(rho_kg_per_m3, "rho_kg_per_m3");
  const double omega_q = units::hz_to_rad_per_s(fq_hz);
  return Ai_m2 * Ku_n_per_m5 / (rho_kg_per_m3 * omega_q * omega_q);  // Eq. (3) for li
}

std::vector<double> distinct_amplitudes(std::span<const FrfPoint> points) {
  std::vector<double> amplitudes;
  for (const auto& p : points) {
    if (std::none_of(amplitudes.begin(), amplitudes.end(),
                     [&](double a) { return same_amplitude(a, p.amplitude_m); })) {
      amplitudes.push_back(p.amplitude_m);
    }
  }
  std::sort(amplitudes.begin(), amplitudes.end());
  return amplitudes;
}

std::vector<FrfPoint> amplitude_curve(std::span<const FrfPoint> points, double amplitude_m) {
  std::vector<FrfPoint> curve;
  for (const auto& p : points) {
    if (same_amplitude(p.amplitude_m, amplitude_m)) curve.push_back(p);
  }
  std::sort(curve.begin(), curve.end(),
            [](const FrfPoint& a, const FrfPoint& b) { return a.frequency_hz < b.frequency_hz; });
  return curve;
}

HighBandMean high_band_inphase_mean(std::span<const FrfPoint> points, double lo_hz, double hi_hz) {
  for (const double a : distinct_amplitudes(points)) {
    HighBandMean band;
    band.amplitude_m = a;
    std::vector<double> k, u;
    bool all_have_uncertainty = true;
    for (const auto& p : amplitude_curve(points, a)) {
      if (p.frequency_hz < lo_hz - 1e-9 || p.frequency_hz > hi_hz + 1e-9) continue;
      band.frequencies_hz.push_back(p.frequency_hz);
      k.push_back(p.stiffness_n_per_m.real());
      if (p.k_uncertainty_n_per_m) {
        u.push_back(*p.k_uncertainty_n_per_m);
      } else {
        all_have_uncertainty = false;
      }
    }
    if (k.empty()) continue;
    if (!all_have_uncertainty) u.clear();
    band.k_inf = mean_of(k, u);
    return band;
  }
  throw InvalidInput("no measured point between " + display_number(lo_hz, 4) + " and " +
                     display_number(hi_hz, 4) + " Hz for k_inf (the paper's 50-200 Hz band)");
}

RubberProperties rubber_properties(std::span<const FrfPoint> points, const RubberOptions& options) {
  if (points.empty()) throw InvalidInput("rubber data: no points");
  std::vector<double> k, b;
  for (const auto& p : points) {
    k.push_back(p.stiffness_n_per_m.real());
    b.push_back(p.stiffness_n_per_m.imag() / units::hz_to_rad_per_s(p.frequency_hz));
  }
  RubberProperties r;
  r.kr_n_per_m = mean_of(k, {});
  r.br_ns_per_m = mean_of(b, {});
  if (!(r.kr_n_per_m.value > 0)) throw InvalidInput("rubber data: mean in-phase stiffness <= 0");
  const double relative_sd = r.kr_n_per_m.sd / r.kr_n_per_m.value;
  if (relative_sd > options.max_relative_sd_of_k) {
    throw InvalidInput(
        "rubber data: the in-phase stiffness varies by " + display_number(100 * relative_sd, 2) +
        " % (sd / mean) over frequency, more than the " +
        display_number(100 * options.max_relative_sd_of_k, 2) +
        " % of a rubber-only mount: the data show a fluid resonance (an HEM, not the main "
        "rubber alone)");
  }
  return r;
}

InterpolatedValue out_of_phase_stiffness_at(std::span<const FrfPoint> curve, double frequency_hz) {
  return interpolate(curve, frequency_hz, /*imaginary=*/true);
}

InterpolatedValue inphase_stiffness_at(std::span<const FrfPoint> curve, double frequency_hz) {
  return interpolate(curve, frequency_hz, /*imaginary=*/false);
}

LocalLossFit local_loss_coefficient(const MountParams& params, double fn_hz,
                                    std::span<const ResonanceLoss> losses) {
  if (losses.empty()) throw InvalidInput("Df: no amplitude with k' at f = fn");
  require_positive(fn_hz, "fn");
  const MountParams& p = params;
  const double omega_n = units::hz_to_rad_per_s(fn_hz);
  const double A = p.Ap_m2 * p.Ap_m2 * p.Ku_n_per_m5;
  const double kappa = p.Ku_n_per_m5 / (p.Ku_n_per_m5 + p.Kl_n_per_m5);
  const double C = 32.0 * p.mu_pa_s / (p.rho_kg_per_m3 * p.di_m * p.di_m);
  const double D0 = 4.0 * p.xi_d / (3.0 * kPi * p.li_m);
  LocalLossFit fit;
  double sxx = 0, sxy = 0, sxxuu = 0;
  for (const auto& loss : losses) {
    const double hydraulic = loss.k2_n_per_m - omega_n * p.br_ns_per_m;  // Ap^2 Ku eta_f (42)
    if (!(hydraulic > 0)) {
      throw NumericalFailure("Df: k' at fn (" + pim_stiffness_text(loss.k2_n_per_m) +
                             ") is not above wn br: no hydraulic loss to measure");
    }
    const double G = 2.0 * A * kappa * omega_n / hydraulic;  // (46)
    const double x = 4.0 * D0 * (p.Ap_m2 / (p.rho_kg_per_m3 * p.li_m)) * p.Ku_n_per_m5 *
                     loss.amplitude_m;  // (47)
    const double y = G * G - 2.0 * G * C;
    const double dy_dk2 = 2.0 * (G - C) * (-G / hydraulic);
    const double uy = dy_dk2 * loss.k2_uncertainty_n_per_m;
    fit.amplitudes_m.push_back(loss.amplitude_m);
    fit.x.push_back(x);
    fit.y.push_back(y);
    fit.Df_per_point.push_back(y / x);
    sxx += x * x;
    sxy += x * y;
    sxxuu += x * x * uy * uy;
  }
  fit.Df = sxy / sxx;
  fit.Df_uncertainty = std::sqrt(sxxuu) / sxx;
  // The loss factor at fn falls as Df rises; k' above the laminar-only value (Df = 0) asks for a
  // negative Df, which no track has: the data's problem, said in the data's terms.
  if (!(fit.Df >= 0) || !std::isfinite(fit.Df)) {
    double largest = 0;
    for (const auto& loss : losses)
      largest = std::max(largest, loss.k2_n_per_m);
    throw NumericalFailure("Df: k' at fn (up to " + pim_stiffness_text(largest) +
                           ") is above what the track's laminar friction alone gives, so "
                           "Eq. (47) has no local loss to fit (it gives Df = " +
                           display_number(fit.Df, 3) + ")");
  }
  return fit;
}

CorrectedPistonArea piston_area_matching_band_mean(const MountParams& params, double k_inf_n_per_m,
                                                   double amplitude_m,
                                                   std::span<const double> frequencies_hz) {
  if (frequencies_hz.empty()) throw InvalidInput("corrected Ap: no band frequencies");
  const auto band_mean = [&](double Ap) {
    MountParams p = params;
    p.Ap_m2 = Ap;
    const EquivalentLinearModel model(p);
    double sum = 0;
    for (const double f : frequencies_hz)
      sum += model.stiffness(f, amplitude_m).real();
    return sum / static_cast<double>(frequencies_hz.size());
  };
  CorrectedPistonArea result;
  const double Ap0 = params.Ap_m2;
  result.model_mean_at_paper_Ap_n_per_m = band_mean(Ap0);
  result.bias_n_per_m =
      result.model_mean_at_paper_Ap_n_per_m - (params.kr_n_per_m + Ap0 * Ap0 * params.Ku_n_per_m5);
  // Secant on g(Ap) = band mean - k_inf; g rises with Ap (the volume stiffness Ap^2 Ku does).
  double a = Ap0, ga = result.model_mean_at_paper_Ap_n_per_m - k_inf_n_per_m;
  double b = Ap0 * 0.99, gb = band_mean(b) - k_inf_n_per_m;
  for (result.iterations = 1; result.iterations <= 50; ++result.iterations) {
    if (gb == ga) break;
    const double c = std::max(0.5 * b, b - gb * (b - a) / (gb - ga));
    a = b;
    ga = gb;
    b = c;
    gb = band_mean(b) - k_inf_n_per_m;
    if (std::abs(b - a) <= 1e-13 * b) break;
  }
  if (!std::isfinite(b) || !(b > 0)) throw NumericalFailure("corrected Ap: no solution");
  result.Ap_m2 = b;
  return result;
}

FixedPointAreaEstimate volume_stiffness_from_p_and_q(double fp_hz, double fq_hz, double kq_n_per_m,
                                                     double kappa) {
  require_positive(fp_hz, "fp");
  require_positive(fq_hz, "fq");
  if (!(fp_hz < fq_hz)) throw NumericalFailure("fixed point P must lie below Q");
  const double r = fp_hz / fq_hz;
  FixedPointAreaEstimate e;
  e.A_n_per_m = 2.0 * kq_n_per_m * (1.0 - r * r) / kappa;
  e.kr_n_per_m = kq_n_per_m - e.A_n_per_m;
  return e;
}

}  // namespace hem
