#include "hem/identification/identify.hpp"

#include "hem/identification/model_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "hem/fixed_points/fixed_points.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}

double required(const IdentificationSample& sample, std::string_view key) {
  const auto& v = field_by_key(sample.known, key);
  if (!v) {
    throw InvalidInput(sample.name + ": the geometry misses the key " + std::string(key));
  }
  return *v;
}

// The fixed point Q of the data: the cluster of the most crossings (the tightest on a tie).
const FixedPoint& choose_q(const FixedPointReport& report, const std::string& name) {
  if (report.Q.empty()) {
    throw NotFound(name + ": no fixed point Q in the data (" + report.message +
                   "); fn needs in-phase curves of at least two amplitudes that cross");
  }
  return *std::min_element(report.Q.begin(), report.Q.end(),
                           [](const FixedPoint& a, const FixedPoint& b) {
                             if (a.crossings != b.crossings) return a.crossings > b.crossings;
                             return a.spread_hz < b.spread_hz;
                           });
}

// Standard uncertainty of a cluster's frequency: the largest finite one of the cluster's own,
// that of the mean of its members' and the spread of the members over sqrt(n).
double frequency_uncertainty(const FixedPoint& q) {
  double u = 0;
  const auto take = [&](double v) {
    if (std::isfinite(v)) u = std::max(u, v);
  };
  take(q.frequency_uncertainty_hz);
  take(q.spread_hz / std::sqrt(std::max(1, q.crossings)));
  if (!q.members.empty()) {
    double sum2 = 0;
    for (const auto& m : q.members)
      sum2 += m.frequency_uncertainty_hz * m.frequency_uncertainty_hz;
    take(std::sqrt(sum2) / static_cast<double>(q.members.size()));
  }
  return u;
}

// The fixed point P nearest below Q, if any.
std::optional<double> choose_p(const FixedPointReport& report, double fq_hz) {
  std::optional<double> best;
  for (const auto& p : report.P) {
    if (p.frequency_hz < fq_hz && (!best || p.frequency_hz > *best)) best = p.frequency_hz;
  }
  return best;
}

// k'1 at f = fn of every amplitude curve that spans fn (Eq. 42's measured side), from the
// curves whose grid step at fn is at most max_step_rel x fn where there are such curves (a coarse
// grid misses the peak of k' near fn).
std::vector<ResonanceLoss> losses_at(std::span<const FrfPoint> points, double fn_hz,
                                     double max_step_rel) {
  std::vector<ResonanceLoss> fine, all;
  for (const double a : distinct_amplitudes(points)) {
    const auto curve = amplitude_curve(points, a);
    if (curve.size() < 2 || fn_hz < curve.front().frequency_hz ||
        fn_hz > curve.back().frequency_hz) {
      continue;
    }
    const auto above =
        std::lower_bound(curve.begin() + 1, curve.end() - 1, fn_hz,
                         [](const FrfPoint& p, double f) { return p.frequency_hz < f; });
    const double step = above->frequency_hz - std::prev(above)->frequency_hz;
    const auto k2 = out_of_phase_stiffness_at(curve, fn_hz);
    all.push_back({a, k2.value, k2.uncertainty});
    if (step <= max_step_rel * fn_hz) fine.push_back(all.back());
  }
  if (all.empty()) throw NotFound("no amplitude curve spans fn for Df");
  return fine.empty() ? all : fine;
}

// sigma of Ap = sqrt((k_inf - kr) / Ku) to first order.
double piston_area_uncertainty(double Ap, double Ku, double u_kinf, double u_kr, double u_Ku) {
  const double d_dk = 1.0 / (2.0 * Ap * Ku);
  const double d_dKu = Ap / (2.0 * Ku);
  return std::sqrt(d_dk * d_dk * (u_kinf * u_kinf + u_kr * u_kr) + d_dKu * d_dKu * u_Ku * u_Ku);
}

struct SharedValues {
  std::optional<RubberProperties> rubber;
  std::optional<Estimate> Ku, Ap;  // track averages, for orifices
};

SampleIdentification identify_sample(const IdentificationSample& sample, IdentificationRoute route,
                                     const SharedValues& shared, const IdentifyOptions& options) {
  SampleIdentification out;
  out.name = sample.name;
  out.route = route;
  const auto& known = sample.known;

  MountParams p;
  p.Ai_m2 = required(sample, "Ai_m2");
  p.di_m = required(sample, "di_m");
  p.rho_kg_per_m3 = required(sample, "rho_kg_per_m3");
  p.mu_pa_s = required(sample, "mu_pa_s");
  p.Kl_n_per_m5 = known.Kl_n_per_m5.value_or(0.0);
  p.mr_kg = known.mr_kg.value_or(0.0);
  p.xi_d = known.xi_d.value_or(1.5);
  p.effects = known.effects;
  if (route == IdentificationRoute::inertia_track) p.li_m = required(sample, "li_m");

  // Step 1 (Eq. 2): fn = fq.
  const FixedPointReport fixed = find_fixed_points(sample.points);
  const FixedPoint& q = choose_q(fixed, sample.name);
  out.fq_hz = q.frequency_hz;
  out.fq_uncertainty_hz = frequency_uncertainty(q);
  out.kq_n_per_m = q.value;
  PimResult& pim = out.pim;
  pim.fn_hz = {out.fq_hz, out.fq_uncertainty_hz};

  // kr and br: given, from the rubber-only mount (Section 2.2.1), or a start from the sample.
  Estimate kr, br;
  if (known.kr_n_per_m) {
    kr = {*known.kr_n_per_m, 0};
    out.kr_source = "known";
  } else if (shared.rubber) {
    kr = {shared.rubber->kr_n_per_m.value, shared.rubber->kr_n_per_m.uncertainty};
    out.kr_source = "rubber";
  } else {
    // k -> kr as lambda -> 0 (Eq. 26, Kl = 0): the lowest frequency of the largest amplitude.
    const auto curve = amplitude_curve(sample.points, distinct_amplitudes(sample.points).back());
    kr = {curve.front().stiffness_n_per_m.real(), 0};
    out.kr_source = "estimated from the sample";
  }
  if (known.br_ns_per_m) {
    br = {*known.br_ns_per_m, 0};
    out.br_source = "known";
  } else if (shared.rubber) {
    br = {shared.rubber->br_ns_per_m.value, shared.rubber->br_ns_per_m.uncertainty};
    out.br_source = "rubber";
  } else {
    // k' = w br + (hydraulic loss >= 0), so the least k'/w bounds br from above.
    double b = std::numeric_limits<double>::infinity();
    for (const auto& point : sample.points) {
      b = std::min(b, point.stiffness_n_per_m.imag() / units::hz_to_rad_per_s(point.frequency_hz));
    }
    br = {std::max(b, 1e-6), 0};
    out.br_source = "estimated from the sample";
  }
  p.kr_n_per_m = kr.value;
  p.br_ns_per_m = br.value;
  out.kr_uncertainty_n_per_m = kr.uncertainty;
  out.br_uncertainty_ns_per_m = br.uncertainty;

  std::optional<HighBandMean> band;
  if (route == IdentificationRoute::inertia_track) {
    // Step 2 (Eq. 3): Ku from fn and the track's length.
    if (known.Ku_n_per_m5) {
      pim.Ku_n_per_m5 = {*known.Ku_n_per_m5, 0};
    } else {
      // Eq. (18) gives Ku + Kl; the paper's Kl is 0.
      const double Ku =
          chamber_stiffness_from_natural_frequency(out.fq_hz, p.rho_kg_per_m3, p.li_m, p.Ai_m2) -
          p.Kl_n_per_m5;
      pim.Ku_n_per_m5 = {Ku, 2.0 * Ku * out.fq_uncertainty_hz / out.fq_hz};
    }
    p.Ku_n_per_m5 = pim.Ku_n_per_m5.value;
    // Step 3 (Eq. 5): Ap from the high band.
    band = high_band_inphase_mean(sample.points, options.high_band_lo_hz, options.high_band_hi_hz);
    pim.k_inf_n_per_m = {band->k_inf.value, band->k_inf.uncertainty};
    pim.k_inf_amplitude_m = band->amplitude_m;
    if (known.Ap_m2) {
      pim.Ap_m2 = {*known.Ap_m2, 0};
    } else {
      if (out.fq_hz >= options.high_band_min_clearance * options.high_band_lo_hz) {
        pim.untrusted_reason =
            "fn " + format_number(std::round(out.fq_hz * 10) / 10) + " Hz lies in or near the " +
            format_number(options.high_band_lo_hz) + "-" + format_number(options.high_band_hi_hz) +
            " Hz band the PIM reads k_inf from, so k_inf holds the resonance and Ap and Df are "
            "off (an orifice: take Ku and Ap from an identified inertia-track sample)";
      }
      const double Ap = piston_area_from_high_band(band->k_inf.value, kr.value, p.Ku_n_per_m5);
      pim.Ap_m2 = {Ap, piston_area_uncertainty(Ap, p.Ku_n_per_m5, band->k_inf.uncertainty,
                                               kr.uncertainty, pim.Ku_n_per_m5.uncertainty)};
    }
    pim.li_equivalent_m = {p.li_m, 0};
  } else {
    // Step 4 (Section 2.4): the orifice as a track of equivalent length, Ku and Ap known.
    pim.Ku_n_per_m5 = known.Ku_n_per_m5 ? Estimate{*known.Ku_n_per_m5, 0} : *shared.Ku;
    pim.Ap_m2 = known.Ap_m2 ? Estimate{*known.Ap_m2, 0} : *shared.Ap;
    p.Ku_n_per_m5 = pim.Ku_n_per_m5.value;
    const double li =
        equivalent_track_length(out.fq_hz, p.Ai_m2, p.Ku_n_per_m5 + p.Kl_n_per_m5, p.rho_kg_per_m3);
    const double rel = std::hypot(2.0 * out.fq_uncertainty_hz / out.fq_hz,
                                  pim.Ku_n_per_m5.uncertainty / pim.Ku_n_per_m5.value);
    pim.li_equivalent_m = {li, li * rel};
    p.li_m = li;
  }
  p.Ap_m2 = pim.Ap_m2.value;

  // Step 5 (Eq. 47): Df from k' at fn over the amplitudes.
  // A Df the caller knows is taken as it is: Eq. (47) is not solved (where k' at fn holds more
  // than the track's loss, a decoupler's, it has no solution).
  const auto losses = losses_at(sample.points, out.fq_hz, options.df_max_grid_step_rel);
  const auto df_of = [&](const MountParams& at) {
    if (known.Df) {
      LocalLossFit given;
      given.Df = *known.Df;
      return given;
    }
    return local_loss_coefficient(at, out.fq_hz, losses);
  };
  pim.Df = df_of(p);
  p.Df = pim.Df.Df;
  pim.params = p;

  // The PIM corrected: Ap such that the model's band mean is the measured k_inf, then Df again
  // (the band mean depends a little on Df, Df on Ap: three passes settle both).
  CorrectedPimResult& corrected = out.pim_corrected;
  const auto correct = [&](MountParams c) {
    corrected.Ap_m2 = pim.Ap_m2;
    corrected.Df = df_of(c);
    c.Df = corrected.Df.Df;
    if (route == IdentificationRoute::inertia_track && !known.Ap_m2) {
      for (int pass = 0; pass < 3; ++pass) {
        const auto fix = piston_area_matching_band_mean(c, band->k_inf.value, band->amplitude_m,
                                                        band->frequencies_hz);
        if (pass == 0) corrected.k_inf_bias_n_per_m = fix.bias_n_per_m;
        c.Ap_m2 = fix.Ap_m2;
        corrected.Df = df_of(c);
        c.Df = corrected.Df.Df;
      }
      corrected.Ap_m2 = {c.Ap_m2, pim.Ap_m2.uncertainty * c.Ap_m2 / pim.Ap_m2.value};
    }
    return c;
  };
  MountParams c = correct(p);
  corrected.params = c;
  if (const auto fp = choose_p(fixed, out.fq_hz)) {
    const double kappa = c.Ku_n_per_m5 / (c.Ku_n_per_m5 + c.Kl_n_per_m5);
    corrected.fp_hz = *fp;
    corrected.from_p_and_q = volume_stiffness_from_p_and_q(*fp, out.fq_hz, out.kq_n_per_m, kappa);
    if (corrected.from_p_and_q->A_n_per_m > 0) {
      corrected.Ap_m2_from_p_and_q = std::sqrt(corrected.from_p_and_q->A_n_per_m / c.Ku_n_per_m5);
    }
  }

  out.best = c;
  out.best_source = "pim_corrected";
  if (options.global_fit) {
    GlobalFitOptions fit = options.fit;
    fit.free.clear();
    if (!known.kr_n_per_m) fit.free.push_back(FitParameter::kr);
    if (!known.br_ns_per_m) fit.free.push_back(FitParameter::br);
    if (route == IdentificationRoute::inertia_track) {
      if (!known.Ap_m2) fit.free.push_back(FitParameter::Ap);
      if (!known.Ku_n_per_m5) fit.free.push_back(FitParameter::Ku);
    } else {
      fit.free.push_back(FitParameter::li);
    }
    if (!known.Df) fit.free.push_back(FitParameter::Df);
    if (options.fit_Kl && !known.Kl_n_per_m5) fit.free.push_back(FitParameter::Kl);
    if (!fit.free.empty()) {
      out.global_fit = fit_global(sample.points, c, fit);
      for (int pass = 0; pass < options.time_domain_passes && out.global_fit->summary.usable;
           ++pass) {
        fit.correction = describing_function_correction(out.global_fit->params, sample.points,
                                                        options.correction_method);
        out.global_fit = fit_global(sample.points, out.global_fit->params, fit);
      }
      out.describing_function_max_rel = 0;
      for (const auto& f : fit.correction)
        out.describing_function_max_rel =
            std::max(out.describing_function_max_rel, std::abs(f - 1.0));
      // kr and br that were only a start for the fit take the fit's values (their estimate from
      // the sample is rough), and the corrected PIM is taken again with them.
      if (out.global_fit->summary.usable && !shared.rubber &&
          (!known.kr_n_per_m || !known.br_ns_per_m)) {
        MountParams again = c;
        if (!known.kr_n_per_m) {
          again.kr_n_per_m = out.global_fit->params.kr_n_per_m;
          out.kr_source = "global_fit";
        }
        if (!known.br_ns_per_m) {
          again.br_ns_per_m = out.global_fit->params.br_ns_per_m;
          out.br_source = "global_fit";
        }
        c = correct(again);
        corrected.params = c;
        out.best = c;
      }
      if (out.global_fit->summary.usable && out.global_fit->summary.covariance_ok &&
          out.global_fit->reduced_chi2 <= options.global_fit_max_reduced_chi2) {
        out.best = out.global_fit->params;
        out.best_source = "global_fit";
      }
    }
  }
  return out;
}

Estimate average(std::span<const Estimate> values) {
  Estimate e;
  const double n = static_cast<double>(values.size());
  for (const auto& v : values)
    e.value += v.value / n;
  if (values.size() > 1) {
    double ss = 0;
    for (const auto& v : values)
      ss += (v.value - e.value) * (v.value - e.value);
    e.uncertainty = std::sqrt(ss / (n - 1) / n);
  } else {
    e.uncertainty = values.front().uncertainty;
  }
  return e;
}

}  // namespace

std::vector<FrfPoint> average_repeated_points(std::span<const FrfPoint> points) {
  std::vector<FrfPoint> out;
  std::vector<int> count;
  std::vector<double> u_k2, u_k22;  // sums of squared uncertainties
  for (const auto& p : points) {
    std::size_t i = 0;
    while (i < out.size() && !(close(out[i].amplitude_m, p.amplitude_m) &&
                               close(out[i].frequency_hz, p.frequency_hz))) {
      ++i;
    }
    if (i == out.size()) {
      out.push_back(p);
      count.push_back(1);
      u_k2.push_back(std::pow(p.k_uncertainty_n_per_m.value_or(0.0), 2));
      u_k22.push_back(std::pow(p.k2_uncertainty_n_per_m.value_or(0.0), 2));
      continue;
    }
    out[i].stiffness_n_per_m += p.stiffness_n_per_m;
    ++count[i];
    u_k2[i] += std::pow(p.k_uncertainty_n_per_m.value_or(0.0), 2);
    u_k22[i] += std::pow(p.k2_uncertainty_n_per_m.value_or(0.0), 2);
    if (!p.k_uncertainty_n_per_m) out[i].k_uncertainty_n_per_m.reset();
    if (!p.k2_uncertainty_n_per_m) out[i].k2_uncertainty_n_per_m.reset();
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double n = count[i];
    out[i].stiffness_n_per_m /= n;
    if (out[i].k_uncertainty_n_per_m) out[i].k_uncertainty_n_per_m = std::sqrt(u_k2[i]) / n;
    if (out[i].k2_uncertainty_n_per_m) out[i].k2_uncertainty_n_per_m = std::sqrt(u_k22[i]) / n;
  }
  return out;
}

IdentificationReport identify(std::span<const IdentificationSample> samples,
                              std::span<const FrfPoint> rubber_points,
                              const IdentifyOptions& options) {
  if (samples.empty()) throw InvalidInput("identify: no sample");
  IdentificationReport report;
  SharedValues shared;
  if (!rubber_points.empty()) {
    report.rubber = rubber_properties(rubber_points, options.rubber);
    shared.rubber = report.rubber;
  }
  const auto route_of = [](const IdentificationSample& s) {
    if (s.known.Ku_n_per_m5 && s.known.Ap_m2) return IdentificationRoute::orifice;
    if (s.known.li_m) return IdentificationRoute::inertia_track;
    return IdentificationRoute::orifice;
  };
  std::vector<Estimate> Ku, Ap;
  std::vector<std::optional<SampleIdentification>> results(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (route_of(samples[i]) != IdentificationRoute::inertia_track) continue;
    results[i] = identify_sample(samples[i], IdentificationRoute::inertia_track, shared, options);
    Ku.push_back(results[i]->pim.Ku_n_per_m5);
    Ap.push_back(results[i]->pim_corrected.Ap_m2);
  }
  if (!Ku.empty()) {
    report.Ku_average_n_per_m5 = average(Ku);
    report.Ap_average_m2 = average(Ap);
    shared.Ku = report.Ku_average_n_per_m5;
    shared.Ap = report.Ap_average_m2;
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (results[i]) continue;
    const auto& s = samples[i];
    if ((!s.known.Ku_n_per_m5 && !shared.Ku) || (!s.known.Ap_m2 && !shared.Ap)) {
      throw InvalidInput(s.name + ": the geometry misses the key " +
                         std::string(s.known.li_m || s.known.Ku_n_per_m5 ? "Ap_m2" : "li_m") +
                         " (an inertia track needs li_m; an orifice needs Ku_n_per_m5 and Ap_m2, "
                         "given or identified on inertia-track samples)");
    }
    results[i] = identify_sample(s, IdentificationRoute::orifice, shared, options);
  }
  for (auto& r : results)
    report.samples.push_back(std::move(*r));
  return report;
}

IdentificationReport identify_with_track(std::span<const IdentificationSample> tracks,
                                         IdentificationSample sample,
                                         std::span<const FrfPoint> rubber_points,
                                         const IdentifyOptions& options) {
  if (tracks.empty()) throw InvalidInput(sample.name + ": no inertia-track sample for Ku and Ap");
  for (const auto& track : tracks) {
    if (!track.known.li_m) {
      throw InvalidInput(track.name +
                         ": the track sample's geometry misses li_m (Ku and Ap come from "
                         "inertia-track samples)");
    }
  }
  if (!sample.known.Ku_n_per_m5 || !sample.known.Ap_m2) sample.known.li_m.reset();
  std::vector<IdentificationSample> all(tracks.begin(), tracks.end());
  all.push_back(std::move(sample));
  return identify(all, rubber_points, options);
}

}  // namespace hem
