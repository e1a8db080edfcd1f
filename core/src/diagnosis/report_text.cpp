// The report's text: the baseline's findings, the Q crossing's drift, the series of the plots
// and the summary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <tuple>

#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/fixed_points/fixed_points.hpp"
#include "hem/identification/pim.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/effect_catalogue.hpp"
#include "hem/support/chi_square.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {

std::string magnitude_text(const ModelScore& m) {
  if (!m.magnitude) return "";
  // Where the size is one of the effect's fitted parameters (a pair's: its first effect's), with
  // the fit's standard deviation.
  const std::string key = m.effect.substr(0, m.effect.find('+')) + "." + m.magnitude_name;
  std::optional<double> sigma;
  for (std::size_t i = 0; i < m.fit.keys.size(); ++i) {
    if (m.fit.keys[i] == key && i < m.fit.uncertainties.size()) sigma = m.fit.uncertainties[i];
  }
  return format_named(m.magnitude_quantity, *m.magnitude, sigma);
}

}  // namespace hem

namespace hem::diagnosis_stages {

std::string general(double value, int digits) {
  return display_number(value, digits);  // no C exponent in a text for people
}
std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

namespace {

std::string property_words(const std::string& property) {
  return property == "k" ? "k (in-phase)" : "k' (out-of-phase)";
}

std::vector<Finding> findings_of(std::span<const FrfPoint> points,
                                 std::span<const std::complex<double>> predicted,
                                 const std::vector<std::pair<double, double>>& bands,
                                 double fallback) {
  std::vector<Finding> out;
  const double f_max =
      std::accumulate(points.begin(), points.end(), 0.0,
                      [](double m, const FrfPoint& p) { return std::max(m, p.frequency_hz); });
  for (const std::string property : {"k", "k2"}) {
    for (const double a : distinct_amplitudes(points)) {
      for (const auto& [lo, hi] : bands) {
        Finding finding;
        finding.property = property;
        finding.amplitude_m = a;
        finding.lo_hz = lo;
        finding.hi_hz = std::min(hi, f_max);
        std::vector<double> f, r;
        double sum2 = 0;
        int n = 0;
        double lo_seen = 1e300, hi_seen = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const auto& p = points[i];
          if (p.amplitude_m != a || p.frequency_hz < lo || p.frequency_hz >= hi) continue;
          const auto [sk, sk2] = point_uncertainties(p, fallback);
          const auto d = predicted[i] - p.stiffness_n_per_m;
          const double v = property == "k" ? d.real() : d.imag();
          const double s = property == "k" ? sk : sk2;
          sum2 += (v / s) * (v / s);
          ++n;
          const double rel = v / std::abs(p.stiffness_n_per_m);
          if (std::abs(rel) > std::abs(finding.max_rel)) finding.max_rel = rel;
          f.push_back(p.frequency_hz);
          r.push_back(rel);
          lo_seen = std::min(lo_seen, p.frequency_hz);
          hi_seen = std::max(hi_seen, p.frequency_hz);
        }
        if (n < 3) continue;
        finding.lo_hz = lo_seen;
        finding.hi_hz = hi_seen;
        finding.rms_normalised = std::sqrt(sum2 / n);
        if (finding.rms_normalised < 3) continue;
        // |residual| ~ f^n where every residual has one sign and a power law fits.
        const bool one_sign =
            std::all_of(r.begin(), r.end(), [&](double v) { return v * finding.max_rel > 0; });
        if (one_sign && f.size() >= 4 && hi_seen > 1.5 * lo_seen) {
          double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
          const double m = static_cast<double>(f.size());
          for (std::size_t i = 0; i < f.size(); ++i) {
            const double x = std::log(f[i]), y = std::log(std::abs(r[i]));
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
          }
          const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
          const double r2 = (m * sxy - sx * sy) * (m * sxy - sx * sy) /
                            ((m * sxx - sx * sx) * (m * syy - sy * sy));
          if (r2 > 0.8 && slope > 0.5) finding.growth_exponent = slope;
        }
        finding.text =
            property_words(property) + " is " + (finding.max_rel > 0 ? "over" : "under") +
            "-predicted at " + general(units::m_to_mm(a), 3) + " mm in " + fixed(lo_seen, 0) + "-" +
            fixed(hi_seen, 0) + " Hz by up to " + general(100 * std::abs(finding.max_rel), 2) +
            " % (" + fixed(finding.rms_normalised, 1) + " sigma RMS)";
        if (finding.growth_exponent) {
          finding.text += ", growing like f^" + fixed(*finding.growth_exponent, 1);
        }
        out.push_back(std::move(finding));
      }
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Finding& x, const Finding& y) { return x.rms_normalised > y.rms_normalised; });
  if (out.size() > 6) out.resize(6);
  return out;
}

// The Q crossing's drift between amplitude pairs, which the paper's model cannot produce.
std::optional<std::string> q_drift_note(std::span<const FrfPoint> points) {
  try {
    const auto report = find_fixed_points(points);
    if (report.Q.empty()) return std::nullopt;
    const auto& q = *std::max_element(
        report.Q.begin(), report.Q.end(),
        [](const FixedPoint& a, const FixedPoint& b) { return a.crossings < b.crossings; });
    if (q.members.size() < 2) return std::nullopt;
    const auto [lo, hi] = std::minmax_element(
        q.members.begin(), q.members.end(),
        [](const Crossing& a, const Crossing& b) { return a.frequency_hz < b.frequency_hz; });
    const double moved = hi->frequency_hz - lo->frequency_hz;
    const double u = std::hypot(lo->frequency_uncertainty_hz, hi->frequency_uncertainty_hz);
    if (moved < 0.3 || moved < 4 * u) return std::nullopt;
    const auto pair = [](const Crossing& c) {
      return general(units::m_to_mm(c.amplitude_a_m), 3) + "/" +
             general(units::m_to_mm(c.amplitude_b_m), 3) + " mm";
    };
    return "The Q crossing moves " + fixed(moved, 2) + " Hz, from " + fixed(lo->frequency_hz, 2) +
           " Hz (" + pair(*lo) + ") to " + fixed(hi->frequency_hz, 2) + " Hz (" + pair(*hi) +
           "), which the paper's model cannot do: its Q is fixed at fn for every amplitude.";
  } catch (const Error&) {
    return std::nullopt;
  }
}

std::vector<DiagnosisSeries> series_of(std::span<const FrfPoint> points,
                                       std::span<const std::complex<double>> baseline,
                                       std::span<const std::complex<double>> extended,
                                       double fallback) {
  std::vector<DiagnosisSeries> out;
  for (const std::string property : {"k", "k2"}) {
    for (const double a : distinct_amplitudes(points)) {
      DiagnosisSeries s;
      s.property = property;
      s.amplitude_m = a;
      std::vector<std::size_t> idx;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (points[i].amplitude_m == a) idx.push_back(i);
      std::sort(idx.begin(), idx.end(), [&](std::size_t x, std::size_t y) {
        return points[x].frequency_hz < points[y].frequency_hz;
      });
      const auto part = [&](std::complex<double> z) {
        return property == "k" ? z.real() : z.imag();
      };
      for (const auto i : idx) {
        const auto [sk, sk2] = point_uncertainties(points[i], fallback);
        s.frequency_hz.push_back(points[i].frequency_hz);
        s.measured.push_back(part(points[i].stiffness_n_per_m));
        s.baseline.push_back(part(baseline[i]));
        s.extended.push_back(part(extended[i]));
        s.uncertainty.push_back(property == "k" ? sk : sk2);
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

// What the K* estimate took out of the dwells before the diagnosis saw them: how many carried a
// drift of the mean (fitted and removed), a distorted drive (modelled as driven), coloured
// noise is in each point's sigma already; and the dwells flagged for other reasons.
std::optional<std::string> dwell_quality_note(std::span<const FrfPoint> points) {
  std::size_t drifting = 0, distorted = 0, other = 0;
  std::vector<double> creeps;
  for (const auto& p : points) {
    const bool drift = std::find(p.flags.begin(), p.flags.end(), "drift") != p.flags.end();
    drifting += drift;
    if (drift && p.force_drift_n) creeps.push_back(std::abs(*p.force_drift_n));
    distorted += !p.drive_harmonics.empty();
    other += std::any_of(p.flags.begin(), p.flags.end(),
                         [](const std::string& f) { return f != "drift"; });
  }
  if (drifting + distorted + other == 0) return std::nullopt;
  std::string s = "The dwells: ";
  std::vector<std::string> parts;
  if (drifting) {
    std::string creep;
    if (!creeps.empty()) {
      std::sort(creeps.begin(), creeps.end());
      creep = " (the force creeping " + general(creeps[creeps.size() / 2], 2) +
              " N over a dwell, the median of those)";
    }
    parts.push_back(std::to_string(drifting) + " of " + std::to_string(points.size()) +
                    " drifted within the dwell" + creep + ", fitted and removed from K*");
  }
  if (distorted) {
    parts.push_back(std::to_string(distorted) +
                    " had a distorted drive (THD above 0.1 %), modelled as driven");
  }
  if (other) {
    parts.push_back(std::to_string(other) +
                    " carry other quality flags (clipping, few periods, amplitude off, high "
                    "distortion of the force, uneven sampling): see their flags");
  }
  for (std::size_t i = 0; i < parts.size(); ++i)
    s += (i ? "; " : "") + parts[i];
  return s + ".";
}

// ", with the nuisances the data carry (...)" for the nuisances kept in the baseline, or "".
std::string kept_nuisances_text(const DiagnosisReport& r) {
  std::string s;
  for (const auto& n : r.nuisances) {
    if (!n.significant || n.kept_with_cause) continue;
    const auto& describe = candidate_or_nuisance(n.effect).describe;
    s += std::string(s.empty() ? "" : "; ") +
         (describe ? describe(n.params) : n.effect + " " + magnitude_text(n));
  }
  return s.empty() ? s : " with the nuisances the data carry (" + s + ")";
}

// The residuals of the part-to-part prior: two a rubber part (they are neither points nor, with
// the parts' two ratios each, degrees of freedom).
int prior_residuals(const ModelFitResult& fit) {
  return fit.rubber_part ? 2 * fit.rubber_part->parts : 0;
}

std::string summary_of(const DiagnosisReport& r) {
  std::string s;
  const auto& base = r.baseline;
  if (r.cause == "none") {
    const int points = (base.fit.residuals - prior_residuals(base.fit)) / 2;  // two a point
    const double lo = r.reduced_chi2_band_lo, hi = r.reduced_chi2_band_hi;
    const double chi2 = base.fit.reduced_chi2;
    const std::string numbers = "held-out RMS " + fixed(base.heldout_rms, 2) +
                                " sigma, reduced chi-square " + fixed(chi2, 2) +
                                ", its 99 % band " + fixed(lo, 2) + "-" + fixed(hi, 2);
    s = "The paper's model" + kept_nuisances_text(r) + ", fitted to all " + std::to_string(points) +
        " points, ";
    if (chi2 > hi) {
      s += "leaves a misfit beyond the noise (" + numbers +
           "): an unexplained misfit, not attributable to an effect of the catalogue";
      if (!r.ranking.empty()) {
        s += " (the leading candidates";
        for (std::size_t i = 0; i < std::min<std::size_t>(2, r.ranking.size()); ++i) {
          s += std::string(i ? "," : "") + " " + r.ranking[i].effect + " (gain " +
               fixed(r.ranking[i].gain, 2) + ")";
        }
        s += " explain too little of it)";
      }
      s += ", so no cause is named. Read the findings: where the model is off is what the data "
           "show.";
    } else {
      s += chi2 < lo ? "fits the data closer than their stated uncertainties say (" + numbers +
                           ": the uncertainties may be overstated)"
                     : "explains the data to within their noise (" + numbers + ")";
      s += ". No effect of the catalogue predicts held-out data significantly better";
      if (!r.ranking.empty()) {
        s += " (the best, " + r.ranking.front().effect + ", has gain " +
             fixed(r.ranking.front().gain, 2) + ")";
      }
      s += ", so no cause is named.";
    }
  } else {
    s = "The paper's model" + kept_nuisances_text(r) + " misses the data (held-out RMS " +
        fixed(base.heldout_rms, 1) + " sigma)";
    if (!r.findings.empty()) {
      s += ": " + r.findings.front().text;
      if (r.findings.size() > 1) s += "; " + r.findings[1].text;
    }
    s += ". ";
    for (const auto& note : r.notes) {
      if (note.rfind("The Q crossing", 0) == 0) s += note + " ";
    }
    const auto& first = effect_candidate(r.causes.front());
    s += "The cause is " + r.causes.front() + ": " + std::string(first.what);
    if (r.causes.size() > 1) {
      s +=
          "; together with " + r.causes[1] + ": " + std::string(effect_candidate(r.causes[1]).what);
    }
    if (r.gain >= 1.05) {
      s += ". With it the held-out RMS falls to " + fixed(r.extended.heldout_rms, 2) +
           " sigma, a gain of " + fixed(r.gain, 1);
    } else {
      // Named on the rubber part's evidence (better_than): say so, not a gain of 1.0.
      s += ". The evidence is the rubber part: without the effect this mount's rubber must be " +
           fixed(std::sqrt(rubber_part_tension(base)), 1) + " sigma of the part-to-part " +
           "scatter away from the rubber part's, with it " +
           fixed(std::sqrt(rubber_part_tension(r.extended)), 1) + " sigma";
    }
    if (first.describe && r.causes.size() == 1) {
      s += " (fitted: " + first.describe(r.extended.params) + ")";
    } else if (r.extended.magnitude) {
      s += " (fitted " + magnitude_text(r.extended) + ")";
    }
    s += ".";
  }
  s += " The one-harmonic approximation itself differs from the time-domain model by up to " +
       fixed(100 * r.describing_function.max_rel, 2) + " % (at " +
       general(r.describing_function.at_frequency_hz, 3) + " Hz, " +
       general(units::m_to_mm(r.describing_function.at_amplitude_m), 3) +
       " mm); that part was taken out before the comparison, so it is not mistaken for a cause.";
  return s;
}

}  // namespace

namespace {

// "kr of this mount is 1.9 % above the rubber part's, br 4.2 % below: within the 3 %
// part-to-part scatter" (or "outside it: kr by 2.4 sigma"), in the model named (the baseline
// when none is).
std::optional<std::string> rubber_part_note(const ModelScore& base, double tension_limit,
                                            const std::string& origin) {
  if (!base.fit.rubber_part) return std::nullopt;
  const auto& part = *base.fit.rubber_part;
  const auto difference = [](double ratio) {
    const double percent = 100 * (ratio - 1);
    return fixed(std::abs(percent), 1) + " % " + (percent >= 0 ? "above" : "below");
  };
  const double kr_sigmas = std::abs(std::log(part.kr_ratio)) / part.scatter;
  const double br_sigmas = std::abs(std::log(part.br_ratio)) / part.scatter;
  const std::string parts =
      part.parts > 1 ? "the " + std::to_string(part.parts) + " rubber parts'" : "the rubber part's";
  std::string note = "kr of this mount is " + difference(part.kr_ratio) + " " + parts + ", br " +
                     difference(part.br_ratio) + ": ";
  const std::string scatter =
      general(100 * part.scatter, 3) + " % part-to-part scatter (" + origin + ")";
  if (std::max(kr_sigmas, br_sigmas) <= 2) {
    note += "within the " + scatter + ".";
  } else {
    note +=
        "outside the " + scatter + " (" +
        (kr_sigmas >= br_sigmas ? "kr by " + fixed(kr_sigmas, 1) : "br by " + fixed(br_sigmas, 1)) +
        " sigma): the rubber part may not be this mount's rubber.";
  }
  // The detection limit this sets for what only the rubber part shows.
  std::string seen_by_part;
  for (const auto& c : effect_candidates()) {
    if (!c.needs_rubber_part.empty()) {
      seen_by_part += (seen_by_part.empty() ? "" : ", ") + std::string(c.id);
    }
  }
  if (!seen_by_part.empty()) {
    // The mount's kr off every part by the same d: a tension of parts (d / scatter)^2.
    const double sigmas = std::sqrt(tension_limit / part.parts);
    note += " What only the rubber part shows (" + seen_by_part +
            ") is named when it accounts for kr more than " +
            fixed(100 * (std::exp(sigmas * part.scatter) - 1), 1) + " % away from " + parts + " (" +
            fixed(sigmas, 1) + " sigma of the scatter).";
  }
  return note;
}

}  // namespace

void write_report(DiagnosisReport& report, const DiagnosisInput& input,
                  const DiagnosisOptions& options) {
  const auto& base = report.baseline;
  const double fallback = options.fit.fallback_relative_uncertainty;
  const auto bands = frequency_bands(input.points, 3);
  const auto base_pred = predict(base.params, input.points, base.correction);
  const auto ext_pred = predict(report.extended.params, input.points, report.extended.correction);
  report.findings = findings_of(input.points, base_pred, bands, fallback);
  if (auto note = q_drift_note(input.points)) report.notes.push_back(*note);
  for (const auto& nuisance : report.nuisances) {
    if (!nuisance.significant) continue;
    std::string note = std::string(nuisance.kept_with_cause
                                       ? "A nuisance, kept in the cause's model and not a cause: "
                                       : "A nuisance, kept in the baseline and not a cause: ") +
                       nuisance.effect + " (" + std::string(effect_info(nuisance.effect).summary) +
                       ")";
    if (const auto& describe = candidate_or_nuisance(nuisance.effect).describe)
      note += ": " + describe(nuisance.params);
    else if (nuisance.magnitude)
      note += "; " + magnitude_text(nuisance);
    note += "; it lowers the held-out RMS by a factor " + fixed(nuisance.gain, 2) + ".";
    report.notes.push_back(note);
  }
  if (auto note = dwell_quality_note(input.points)) report.notes.push_back(*note);
  for (const auto& advice : report.plan_advice)
    report.notes.push_back("On the test plan: " + advice);
  if (!report.detection_limits.empty()) {
    std::string note =
        "What these data would have named (detection limits at their noise and "
        "plan, against the " +
        std::string(report.causes.empty() ? "paper's model" : "named model") + "): ";
    for (std::size_t i = 0; i < report.detection_limits.size(); ++i)
      note += (i ? "; " : "") + report.detection_limits[i].text;
    report.notes.push_back(note + ".");
  }
  if (auto note = rubber_part_note(report.extended, options.rubber_part_tension_chi2,
                                   options.part_scatter_origin)) {
    report.notes.push_back(*note);
  }
  for (const auto& m : report.ranking) {
    if (!m.identifiable && !m.note.empty()) report.notes.push_back(m.effect + ": " + m.note);
  }
  report.series = series_of(input.points, base_pred, ext_pred, fallback);
  // The degrees of freedom: the residuals less the fitted parameters, the parts' ratios among
  // them (as many as the prior's residuals).
  std::tie(report.reduced_chi2_band_lo, report.reduced_chi2_band_hi) = reduced_chi_square_band_99(
      base.fit.residuals - static_cast<int>(base.fit.keys.size()) - prior_residuals(base.fit));
  report.within_noise = base.fit.reduced_chi2 >= report.reduced_chi2_band_lo &&
                        base.fit.reduced_chi2 <= report.reduced_chi2_band_hi;
  report.summary = summary_of(report);
}

}  // namespace hem::diagnosis_stages
