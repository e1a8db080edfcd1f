#include "hem/diagnosis/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numeric>
#include <set>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/fixed_points/fixed_points.hpp"
#include "hem/identification/identify.hpp"
#include "hem/identification/pim.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// value with `digits` significant digits (%g) or decimals (%f), for the report's sentences.
std::string general(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}
std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

// One held-out fold: the points fitted and the points predicted.
struct Fold {
  std::string name;
  std::vector<std::size_t> train, held;
  bool used = true;  // false when, without its points, the paper's model is not determined
};

// Frequency bands for folds and findings: `count` blocks of consecutive distinct frequencies.
// Six, not three: without a third of the band the base parameters themselves are not
// determined (without 2-35 Hz nothing fixes Df), and every extension then "wins" that fold by
// lending the base model a freedom, which is no evidence of its physics.
std::vector<std::pair<double, double>> frequency_bands(std::span<const FrfPoint> points,
                                                       std::size_t count) {
  std::set<double> distinct;
  for (const auto& p : points)
    distinct.insert(p.frequency_hz);
  const std::vector<double> f(distinct.begin(), distinct.end());
  const std::size_t n = f.size();
  if (n < 2 * count) return {{0, 1e300}};
  std::vector<std::pair<double, double>> bands;
  for (std::size_t b = 0; b < count; ++b) {
    const double lo = b == 0 ? 0.0 : 0.5 * (f[b * n / count - 1] + f[b * n / count]);
    const double hi =
        b + 1 == count ? 1e300 : 0.5 * (f[(b + 1) * n / count - 1] + f[(b + 1) * n / count]);
    bands.emplace_back(lo, hi);
  }
  return bands;
}

std::vector<Fold> make_folds(std::span<const FrfPoint> points,
                             const std::vector<std::pair<double, double>>& bands) {
  std::vector<Fold> folds;
  const auto add = [&](std::string name, auto held_out) {
    Fold fold{std::move(name), {}, {}};
    for (std::size_t i = 0; i < points.size(); ++i)
      (held_out(points[i]) ? fold.held : fold.train).push_back(i);
    if (!fold.held.empty() && fold.train.size() > 10) folds.push_back(std::move(fold));
  };
  for (const double a : distinct_amplitudes(points)) {
    add("amplitude " + general(units::m_to_mm(a), 3) + " mm",
        [a](const FrfPoint& p) { return p.amplitude_m == a; });
  }
  if (bands.size() > 1) {
    for (const auto& [lo, hi] : bands) {
      add("band " + general(lo, 4) + "-" + general(std::min(hi, 1e6), 4) + " Hz",
          [lo = lo, hi = hi](const FrfPoint& p) {
            return p.frequency_hz >= lo && p.frequency_hz < hi;
          });
    }
  }
  return folds;
}

template <class T>
std::vector<T> subset(std::span<const T> all, const std::vector<std::size_t>& indices) {
  std::vector<T> out;
  out.reserve(indices.size());
  for (const auto i : indices)
    out.push_back(all[i]);
  return out;
}

// Chi-square of predictions against points.
double chi_square(std::span<const FrfPoint> points, std::span<const std::complex<double>> predicted,
                  double fallback) {
  double sum = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [sk, sk2] = point_uncertainties(points[i], fallback);
    const auto d = predicted[i] - points[i].stiffness_n_per_m;
    sum += (d.real() / sk) * (d.real() / sk) + (d.imag() / sk2) * (d.imag() / sk2);
  }
  return sum;
}

// The context every model is fitted in.
struct Problem {
  std::span<const FrfPoint> points;  // folds are decided by the baseline, the first scored
  std::span<const FrfPoint> rubber;
  std::vector<Fold> folds;
  const DiagnosisOptions* options;
};

// Every effect present in `from` set in `into` as well (with from's values).
void add_effects(Effects& into, const Effects& from) {
  for (const auto* term : model_terms())
    term->copy(from, into);
}

// Whether a fold's fit determines the base parameters: none of its uncertainties more than 10
// times the all-data one. A fold without the band around fn leaves Df free, say; scoring on it
// would measure the extrapolation of an undetermined parameter, not the model.
bool fold_determines(const ModelFitResult& fold, const ModelFitResult& all) {
  if (!fold.summary.usable || !fold.summary.covariance_ok) return false;
  for (std::size_t i = 0; i < all.uncertainties.size(); ++i) {
    if (!std::isfinite(all.uncertainties[i])) continue;  // held by a bound on all data
    if (std::isnan(fold.uncertainties[i])) continue;     // held by a bound in the fold
    if (!(fold.uncertainties[i] <= 10 * all.uncertainties[i])) return false;
  }
  return true;
}

// Fits a model on all data and on every fold; fills the score's fit, held-out and BIC fields.
// A model that was not scored (or could not be fitted) carries `from`'s held-out numbers, so
// that its gain is 1 and it ranks with it.
void take_heldout(ModelScore& model, const ModelScore& from) {
  model.heldout_rms = from.heldout_rms;
  model.heldout_chi2 = from.heldout_chi2;
  model.heldout_residuals = from.heldout_residuals;
}

// Fits `model` on all data, then scores it on every fold. The folds are the dearest part (a
// refit each); a model whose all-data BIC is not below `rival`'s by the margin cannot be
// significant against it, so it is not scored on them and keeps the rival's held-out numbers
// (gain 1) with a note: an entrained-air fit under a hidden mass took 4.4 s for nothing.
void score(Problem& problem, ModelScore& model, const MountParams& start,
           const std::vector<FreeParameter>& free, const ModelScore* rival = nullptr) {
  const auto& options = *problem.options;
  const double fallback = options.fit.fallback_relative_uncertainty;
  ModelFitData all{problem.points, model.correction, problem.rubber};
  model.note.clear();  // of a previous scoring (before the model's own correction)
  model.fit = fit_model(all, start, free, options.fit);
  // A fit with no accepted point is no model: the caller (candidate or pair) catches this as
  // it catches a model that cannot be evaluated.
  if (!model.fit.summary.usable) {
    throw NumericalFailure("the fit found no usable solution (" + model.fit.summary.termination +
                           ": " + model.fit.summary.message + ")");
  }
  model.params = model.fit.params;
  model.bic = model.fit.chi2 + static_cast<double>(free.size()) * std::log(model.fit.residuals);
  model.scored = !rival || rival->bic - model.bic > options.bic_margin;
  if (!model.fit.summary.converged) {
    model.note = "its fit stopped after " + std::to_string(model.fit.summary.iterations) +
                 " iterations before converging (" + model.fit.summary.termination + ")";
  }
  if (!model.scored) {
    take_heldout(model, *rival);
    model.fold_chi2 = rival->fold_chi2;
    model.note += std::string(model.note.empty() ? "" : "; ") +
                  "not scored on held-out data: on all data it fits no better than the " +
                  std::string(rival->effect == "baseline" ? "paper's model" : rival->effect) +
                  " (BIC " + (model.bic >= rival->bic ? "+" : "") +
                  std::to_string(static_cast<long long>(std::lround(model.bic - rival->bic))) + ")";
    return;
  }
  // The folds are independent refits: each on a core, into its own slot, summed in fold order
  // afterwards (the same sum for any number of threads).
  struct FoldScore {
    bool scored = false;
    double chi2 = std::nan("");
    int residuals = 0;
    std::string note;
  };
  std::vector<FoldScore> scores(problem.folds.size());
  parallel_for(problem.folds.size(), [&](std::size_t k) {
    auto& fold = problem.folds[k];
    auto& out = scores[k];
    if (!fold.used) return;
    const auto train = subset(problem.points, fold.train);
    const auto held = subset(problem.points, fold.held);
    std::vector<std::complex<double>> train_c, held_c;
    if (!model.correction.empty()) {
      train_c = subset(std::span<const std::complex<double>>(model.correction), fold.train);
      held_c = subset(std::span<const std::complex<double>>(model.correction), fold.held);
    }
    const ModelFitData data{train, train_c, problem.rubber};
    // From the all-data optimum a fold's optimum is a short walk away.
    ModelFitOptions fold_options = options.fit;
    fold_options.max_iterations = std::min(fold_options.max_iterations, 12);
    try {
      const auto fit = fit_model(data, model.params, free, fold_options);
      if (!fit.summary.usable) {
        throw NumericalFailure("no usable solution (" + fit.summary.termination + ")");
      }
      if (model.effect == "baseline" && !fold_determines(fit, model.fit)) {
        // Decided once, on the baseline, and then the same folds score every model.
        fold.used = false;
        return;
      }
      out.chi2 = chi_square(held, predict(fit.params, held, held_c), fallback);
    } catch (const NumericalFailure& e) {
      // The refit without the fold, or its prediction, failed numerically (a membrane that
      // bottoms where the harmonic balance does not converge): the fold is predicted by the
      // all-data fit instead, which is kinder to the model, and the note says so.
      out.chi2 = chi_square(held, predict(model.params, held, held_c), fallback);
      out.note = "fold '" + fold.name +
                 "' scored with the all-data fit (its refit failed: " + e.what() + ")";
    }
    out.residuals = 2 * static_cast<int>(held.size());
    out.scored = true;
  });
  model.heldout_chi2 = 0;
  model.heldout_residuals = 0;
  model.fold_chi2.clear();
  for (const auto& fold : scores) {
    model.fold_chi2.push_back(fold.chi2);
    if (!fold.scored) continue;
    model.heldout_chi2 += fold.chi2;
    model.heldout_residuals += fold.residuals;
    if (!fold.note.empty()) model.note += (model.note.empty() ? "" : "; ") + fold.note;
  }
  model.heldout_rms =
      model.heldout_residuals > 0 ? std::sqrt(model.heldout_chi2 / model.heldout_residuals) : 0;
}

std::vector<FreeParameter> base_free_parameters(const PartialMountParams& known,
                                                const MountParams& start, bool orifice) {
  std::vector<FreeParameter> free;
  for (const auto* key : {"kr_n_per_m", "br_ns_per_m", "Ap_m2", "Ku_n_per_m5", "Df"}) {
    if (!field_by_key(known, key)) free.push_back(base_parameter(key, start));
  }
  if (orifice) free.push_back(base_parameter("li_m", start));
  return free;
}

bool better_than(const ModelScore& a, const ModelScore& b, const DiagnosisOptions& options) {
  const double threshold = options.heldout_sigmas * std::sqrt(2.0 * b.heldout_residuals);
  return b.heldout_chi2 - a.heldout_chi2 > threshold && b.bic - a.bic > options.bic_margin &&
         a.heldout_rms * options.min_heldout_gain < b.heldout_rms;
}

// Whether the effect's own parameters were determined by the data: the covariance of the
// parameters inside their bounds exists, and one of the effect's parameters at least is inside
// them. One held by its bound is set by the bound, not left undetermined (a membrane's damping
// at its floor); an effect held entirely by its bounds is no effect (a lag at 0).
bool effect_parameters_identified(const ModelScore& model, std::size_t base_count) {
  if (!model.fit.summary.usable || !model.fit.summary.covariance_ok) return false;
  for (std::size_t i = base_count; i < model.fit.values.size(); ++i) {
    if (std::isfinite(model.fit.uncertainties[i])) return true;
  }
  return false;
}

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

std::string magnitude_text(const ModelScore& m) {
  if (!m.magnitude) return "";
  return m.magnitude_name + " = " + general(*m.magnitude, 4);
}

std::string summary_of(const DiagnosisReport& r) {
  std::string s;
  const auto& base = r.baseline;
  if (r.cause == "none") {
    s = "The paper's model, fitted to all " + std::to_string(base.fit.residuals / 2) +
        " points, explains the data to within their noise (held-out RMS " +
        fixed(base.heldout_rms, 2) + " sigma, reduced chi-square " +
        fixed(base.fit.reduced_chi2, 2) + "). No effect of the catalogue predicts held-out " +
        "data significantly better";
    if (!r.ranking.empty()) {
      s += " (the best, " + r.ranking.front().effect + ", has gain " +
           fixed(r.ranking.front().gain, 2) + ")";
    }
    s += ", so no cause is named.";
  } else {
    s = "The paper's model misses the data (held-out RMS " + fixed(base.heldout_rms, 1) + " sigma)";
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
    s += ". With it the held-out RMS falls to " + fixed(r.extended.heldout_rms, 2) +
         " sigma, a gain of " + fixed(r.gain, 1);
    if (r.extended.magnitude) s += " (fitted " + magnitude_text(r.extended) + ")";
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

DiagnosisReport diagnose(const DiagnosisInput& input, const DiagnosisOptions& options) {
  const auto started = Clock::now();
  const auto progress = [&](double fraction, const std::string& stage) {
    if (options.progress) options.progress(fraction, stage);
  };
  if (input.points.size() < 12) {
    throw InvalidInput("diagnose: " + std::to_string(input.points.size()) +
                       " points; at least 12 (several amplitudes) are needed");
  }
  std::vector<std::string> ids = options.candidates;
  if (ids.empty()) {
    for (const auto& c : effect_candidates())
      ids.emplace_back(c.id);
  }
  for (const auto& id : ids)
    (void)effect_candidate(id);  // throws on an unknown id

  // Start: the paper's method (corrected PIM).
  progress(0.0, "identifying the paper's parameters (PIM)");
  IdentificationSample sample{"diagnosed", input.points, input.known};
  IdentifyOptions identify_options;
  identify_options.global_fit = false;
  std::optional<IdentificationReport> identified;
  std::string start_note;
  try {
    identified = identify(std::span(&sample, 1), input.rubber_points, identify_options);
  } catch (const NumericalFailure& e) {
    // The paper's k_inf (the 50-200 Hz mean) fails where something else shapes the high band (a
    // decoupler's dip and peak): start from the band below it instead; the fit does the rest.
    identify_options.high_band_lo_hz = 30;
    identify_options.high_band_hi_hz = 90;
    identified = identify(std::span(&sample, 1), input.rubber_points, identify_options);
    start_note = std::string("The paper's method failed on these data (") + e.what() +
                 "); the fit started from k_inf as the 30-90 Hz mean instead.";
  }
  const auto& sample_id = identified->samples.front();
  MountParams start = sample_id.best;
  // The fit works in log units, bounded to 1e-6..1e6 times the start: a PIM value at or near
  // zero (br where a lagging force sensor makes k' small; the PIM floors it at 1e-6) starts it
  // from a typical value instead - a rubber loss factor of 0.1 at 50 Hz - or the bound would
  // hold br below its truth (br <= 1 N s/m under a 300 us lag: tau fitted at half its value).
  const double br_typical = 0.1 * start.kr_n_per_m / (2 * units::kPi * 50);
  if (!(start.br_ns_per_m > 1e-2 * br_typical)) start.br_ns_per_m = br_typical;
  if (!(start.Df > 1e-3)) start.Df = 1;
  const bool orifice = sample_id.route == IdentificationRoute::orifice;
  const auto base_free = base_free_parameters(input.known, start, orifice);

  const auto bands = frequency_bands(input.points, 3);
  Problem problem{input.points, input.rubber_points,
                  make_folds(input.points, frequency_bands(input.points, 6)), &options};
  const double fallback = options.fit.fallback_relative_uncertainty;

  DiagnosisReport report;
  for (const auto& fold : problem.folds)
    report.fold_names.push_back(fold.name);
  if (!start_note.empty()) report.notes.push_back(start_note);

  // 1. The baseline, with the describing function's error taken out (twice, to converge).
  progress(0.02, "fitting the paper's model");
  const auto t0 = Clock::now();
  ModelScore& base = report.baseline;
  base.effect = "baseline";
  {
    const auto usable = [](ModelFitResult fit) {
      if (!fit.summary.usable) {
        throw NumericalFailure("the paper's model could not be fitted to these data (" +
                               fit.summary.termination + ": " + fit.summary.message + ")");
      }
      return fit.params;
    };
    MountParams p =
        usable(fit_model({input.points, {}, input.rubber_points}, start, base_free, options.fit));
    if (options.describing_function_correction) {
      for (int pass = 0; pass < 2; ++pass) {
        base.correction = describing_function_correction(p, input.points);
        p = usable(fit_model({input.points, base.correction, input.rubber_points}, p, base_free,
                             options.fit));
      }
    }
    score(problem, base, p, base_free);
  }
  base.seconds = seconds_since(t0);
  for (const auto& fold : problem.folds) {
    if (!fold.used) {
      report.notes.push_back("Fold '" + fold.name +
                             "' is not scored: without its points the paper's model is not "
                             "determined (a parameter's uncertainty grows more than tenfold).");
    }
  }
  for (std::size_t i = 0; i < base.correction.size(); ++i) {
    const double d = std::abs(base.correction[i] - 1.0);
    report.describing_function.rms_rel += d * d;
    if (d > report.describing_function.max_rel) {
      report.describing_function.max_rel = d;
      report.describing_function.at_frequency_hz = input.points[i].frequency_hz;
      report.describing_function.at_amplitude_m = input.points[i].amplitude_m;
    }
  }
  if (!base.correction.empty()) {
    report.describing_function.rms_rel =
        std::sqrt(report.describing_function.rms_rel / base.correction.size());
  }

  CandidateContext context;
  for (const auto& p : input.points) {
    context.largest_amplitude_m = std::max(context.largest_amplitude_m, p.amplitude_m);
    context.highest_frequency_hz = std::max(context.highest_frequency_hz, p.frequency_hz);
  }

  // 2. Every candidate, fitted with the base parameters, then scored on the folds.
  const double total_steps = static_cast<double>(ids.size()) + (options.pairs ? 3.0 : 0.0) + 1.0;
  // The candidates are independent given the baseline: each on a core, into its own slot of
  // the ranking (the folds and the starts within a candidate take the idle cores). Progress
  // is reported as candidates start, one report at a time.
  std::mutex progress_mutex;
  std::size_t candidates_started = 0;
  report.ranking.resize(ids.size());
  // Started dearest first, so that the last to finish is a cheap one and the cores stay busy to
  // the end: the decoupler (a harmonic balance with the membrane's contact, 60 % of a hidden
  // mass's diagnosis), then the candidates with more start values. Only the order of work.
  std::vector<std::size_t> order(ids.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto cost_rank = [&](std::size_t c) {
    const auto& candidate = effect_candidate(ids[c]);
    return std::pair(ids[c] == "decoupler" ? 0 : 1, -candidate.starts);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost_rank(a) < cost_rank(b); });
  parallel_for(ids.size(), [&](std::size_t k) {
    const std::size_t c = order[k];
    const auto& candidate = effect_candidate(ids[c]);
    {
      const std::lock_guard lock(progress_mutex);
      ++candidates_started;
      progress(static_cast<double>(candidates_started) / total_steps,
               "fitting candidate " + ids[c] + " (" + std::to_string(candidates_started) + " of " +
                   std::to_string(ids.size()) + ")");
    }
    const auto t = Clock::now();
    ModelScore& model = report.ranking[c];
    model.effect = ids[c];
    model.magnitude_name = std::string(candidate.magnitude_name);
    // Every start is fitted (each on a core), the best kept; the first of equals, as in order.
    struct Start {
      std::optional<ModelFitResult> fit;
      std::vector<FreeParameter> free;
    };
    std::vector<Start> starts(static_cast<std::size_t>(std::max(candidate.starts, 0)));
    parallel_for(starts.size(), [&](std::size_t variant) {
      MountParams p = base.params;
      // A base parameter the paper's model pushed to its floor (br under a lagging force
      // sensor) restarts from the PIM: in log units its gradient there is nil.
      if (p.br_ns_per_m < 1e-3 * start.br_ns_per_m) p.br_ns_per_m = start.br_ns_per_m;
      candidate.add(p, context, static_cast<int>(variant));
      auto all_free = base_free;
      for (auto& f : candidate.parameters(p))
        all_free.push_back(std::move(f));
      try {
        ModelFitOptions start_options = options.fit;
        start_options.max_iterations = std::min(start_options.max_iterations, 25);
        starts[variant].fit = fit_model({input.points, base.correction, input.rubber_points}, p,
                                        all_free, start_options);
        starts[variant].free = std::move(all_free);
      } catch (const Error&) {
        // a start outside the model's valid range: the others decide
      }
    });
    std::optional<ModelFitResult> best;
    std::vector<FreeParameter> free = base_free;
    for (auto& s : starts) {
      if (s.fit && s.fit->summary.usable && (!best || s.fit->chi2 < best->chi2)) {
        best = std::move(s.fit);
        free = std::move(s.free);
      }
    }
    if (!best) {
      model.note = "no start value could be fitted";
      model.identifiable = false;
      model.params = base.params;
      take_heldout(model, base);
      model.bic = base.bic;
      model.seconds = seconds_since(t);
      return;
    }
    try {
      // Scored first with the baseline's correction; a candidate that then beats the baseline
      // gets its own (the time-domain model with its effect) and is scored again, so that the
      // winner's gain is not the one-harmonic error of its effect. The others keep the first
      // score: the time domain is the dearest step (1.4 s for a decoupler on Table 3).
      model.correction = base.correction;
      score(problem, model, best->params, free, &base);
      if (options.describing_function_correction && better_than(model, base, options)) {
        model.correction = describing_function_correction(model.params, input.points);
        const auto refit = fit_model({input.points, model.correction, input.rubber_points},
                                     model.params, free, options.fit);
        score(problem, model, refit.params, free);
      }
      model.identifiable = effect_parameters_identified(model, base_free.size());
      model.magnitude = candidate.magnitude(model.params);
      if (!model.identifiable) {
        std::string why =
            "its parameters cannot be told apart from the base parameters with these data";
        if (ids[c] == "lower_chamber_compliance" && input.rubber_points.empty()) {
          why +=
              " (Kl trades against kr, Ku and Ap exactly; the main-rubber-only mount resolves "
              "it: give its data as the rubber sample)";
        }
        model.note = model.note.empty() ? why : why + "; " + model.note;
      }
    } catch (const Error& e) {
      model.identifiable = false;
      model.note = std::string("the fit failed: ") + e.what();
      model.params = best->params;
      take_heldout(model, base);
      model.bic = base.bic;
    }
    model.gain = model.heldout_rms > 0 ? base.heldout_rms / model.heldout_rms : 1.0;
    model.significant = model.identifiable && better_than(model, base, options);
    model.seconds = seconds_since(t);
  });
  std::stable_sort(report.ranking.begin(), report.ranking.end(),
                   [](const ModelScore& a, const ModelScore& b) {
                     if (a.significant != b.significant) return a.significant;
                     return a.heldout_rms < b.heldout_rms;
                   });

  // 3. Pairs: the leading effect with each other one, and any two of the next `pair_leaders`
  // - 1 that fit all data better than the paper's model, where the leading effect leaves more than
  // the noise (a second effect has nothing to explain when one brings the held-out RMS to the
  // noise). The second effect need not win alone: under a dominant first effect it may not (a
  // force-sensor lag under a drive-point mass). Nor need the leader be one of the two: a third
  // effect can imitate the sum of two better than either does alone (a lag in place of rubber and
  // entrained air in the orifice). Every pair is fitted on all data (cheap); the best
  // `pair_candidates` by BIC are scored on the folds with their own correction.
  const ModelScore* leader = !report.ranking.empty() && report.ranking.front().significant
                                 ? &report.ranking.front()
                                 : nullptr;
  if (options.pairs && leader && leader->heldout_rms > options.pair_trigger_heldout_rms) {
    progress((1.0 + static_cast<double>(ids.size())) / total_steps, "fitting pairs of effects");
    std::vector<std::pair<const ModelScore*, const ModelScore*>> combinations;
    // Not only effects identified alone: under a dominant first effect a second one may sit at
    // its bound when fitted alone (a lag at 0 under a mass); the pair's own fit decides.
    for (std::size_t j = 1; j < report.ranking.size(); ++j)
      combinations.emplace_back(leader, &report.ranking[j]);
    const std::size_t leaders = std::min<std::size_t>(
        static_cast<std::size_t>(std::max(options.pair_leaders, 0)), report.ranking.size());
    for (std::size_t i = 1; i < leaders; ++i) {
      for (std::size_t j = i + 1; j < leaders; ++j) {
        // Each fits all data better than the paper's model (BIC), not necessarily by enough
        // alone (entrained air under rubber in the orifice: gain 1.03).
        if (report.ranking[i].scored && report.ranking[j].scored)
          combinations.emplace_back(&report.ranking[i], &report.ranking[j]);
      }
    }
    struct Trial {
      ModelScore score;
      std::vector<FreeParameter> free;
      ModelFitResult fit;
      const ModelScore* first = nullptr;
      double seconds = 0;
    };
    // Every pair fitted on all data, each on a core, into its own slot; the kept ones in order.
    std::vector<std::optional<Trial>> fitted(combinations.size());
    parallel_for(combinations.size(), [&](std::size_t k) {
      const auto [first, second] = combinations[k];
      const auto t = Clock::now();
      const auto& a = effect_candidate(first->effect);
      const auto& b = effect_candidate(second->effect);
      MountParams p = first->params;
      // The second effect as fitted alone (a candidate's fit carries only its own effect).
      add_effects(p.effects, second->params.effects);
      Trial trial;
      trial.first = first;
      trial.free = base_free;
      for (auto& f : a.parameters(p))
        trial.free.push_back(std::move(f));
      for (auto& f : b.parameters(p))
        trial.free.push_back(std::move(f));
      trial.score.effect = std::string(a.id) + "+" + std::string(b.id);
      try {
        ModelFitOptions pair_options = options.fit;
        pair_options.max_iterations = std::min(pair_options.max_iterations, 25);
        trial.fit = fit_model({input.points, first->correction, input.rubber_points}, p, trial.free,
                              pair_options);
      } catch (const Error&) {
        return;
      }
      if (!trial.fit.summary.usable) return;
      trial.score.bic =
          trial.fit.chi2 + static_cast<double>(trial.free.size()) * std::log(trial.fit.residuals);
      trial.seconds = seconds_since(t);
      if (leader->bic - trial.score.bic > options.bic_margin) fitted[k] = std::move(trial);
    });
    std::vector<Trial> trials;
    for (auto& trial : fitted) {
      if (trial) trials.push_back(std::move(*trial));
    }
    std::sort(trials.begin(), trials.end(),
              [](const Trial& x, const Trial& y) { return x.score.bic < y.score.bic; });
    if (static_cast<int>(trials.size()) > options.pair_candidates) {
      trials.resize(static_cast<std::size_t>(options.pair_candidates));
    }
    // The kept pairs scored on the folds, each on a core, into its own slot.
    std::vector<std::optional<ModelScore>> scored(trials.size());
    parallel_for(trials.size(), [&](std::size_t k) {
      auto& trial = trials[k];
      const auto t = Clock::now();
      ModelScore pair = std::move(trial.score);
      try {
        pair.correction = options.describing_function_correction
                              ? describing_function_correction(trial.fit.params, input.points)
                              : std::vector<std::complex<double>>{};
        score(problem, pair, trial.fit.params, trial.free);
        pair.identifiable = effect_parameters_identified(pair, base_free.size());
      } catch (const Error&) {
        return;
      }
      const auto& first = effect_candidate(trial.first->effect);
      pair.magnitude = first.magnitude(pair.params);  // the first effect's size
      pair.magnitude_name = std::string(first.magnitude_name);
      pair.gain = pair.heldout_rms > 0 ? base.heldout_rms / pair.heldout_rms : 1.0;
      pair.significant = pair.identifiable && better_than(pair, *leader, options);
      pair.seconds = trial.seconds + seconds_since(t);
      scored[k] = std::move(pair);
    });
    for (auto& pair : scored) {
      if (pair) report.pairs.push_back(std::move(*pair));
    }
    std::sort(
        report.pairs.begin(), report.pairs.end(),
        [](const ModelScore& x, const ModelScore& y) { return x.heldout_rms < y.heldout_rms; });
  }

  // 4. The decision and the report.
  progress(0.97, "writing the report");
  const ModelScore* chosen = &base;
  if (!report.ranking.empty() && report.ranking.front().significant) {
    chosen = &report.ranking.front();
    report.causes = {report.ranking.front().effect};
    for (const auto& pair : report.pairs) {
      if (pair.significant && better_than(pair, *chosen, options)) {
        const auto plus = pair.effect.find('+');
        report.causes = {pair.effect.substr(0, plus), pair.effect.substr(plus + 1)};
        chosen = &pair;
        break;
      }
    }
  }
  report.cause = report.causes.empty() ? "none" : report.causes.front();
  if (report.causes.size() == 2) {
    // The ranking shows both effects of the named pair first, in the pair's order.
    std::stable_sort(
        report.ranking.begin(), report.ranking.end(),
        [&](const ModelScore& x, const ModelScore& y) {
          const auto place = [&](const ModelScore& m) {
            return m.effect == report.causes[0] ? 0 : m.effect == report.causes[1] ? 1 : 2;
          };
          return place(x) < place(y);
        });
  }
  report.extended = *chosen;
  report.gain =
      report.extended.heldout_rms > 0 ? base.heldout_rms / report.extended.heldout_rms : 1;

  const auto base_pred = predict(base.params, input.points, base.correction);
  const auto ext_pred = predict(report.extended.params, input.points, report.extended.correction);
  report.findings = findings_of(input.points, base_pred, bands, fallback);
  if (auto note = q_drift_note(input.points)) report.notes.push_back(*note);
  for (const auto& m : report.ranking) {
    if (!m.identifiable && !m.note.empty()) report.notes.push_back(m.effect + ": " + m.note);
  }
  report.series = series_of(input.points, base_pred, ext_pred, fallback);
  report.summary = summary_of(report);
  report.seconds = seconds_since(started);
  progress(1.0, "done");
  return report;
}

}  // namespace hem
