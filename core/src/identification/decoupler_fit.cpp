#include "hem/identification/decoupler_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/model/decoupler.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"

namespace hem {
namespace {

// The membrane's parameters in the order of DecouplerParameter::key, with the physical range a
// fit keeps them in (a membrane of 5-60 mm, a slug of 0.2-200 mm, a half-gap of 0.02-5 mm); the
// last four are the compliant membrane's (effects.hpp).
struct MembraneField {
  const char* key;
  double Decoupler::*member;
  double lower, upper;
};
constexpr MembraneField kMembraneFields[] = {
    {"Ad_m2", &Decoupler::Ad_m2, 20e-6, 3e-3},
    {"ld_m", &Decoupler::ld_m, 0.2e-3, 0.2},
    {"gap_m", &Decoupler::gap_m, 0.02e-3, 5e-3},
    {"kd_n_per_m", &Decoupler::kd_n_per_m, 1, 1e6},
    {"kc_n_per_m", &Decoupler::kc_n_per_m, 1e3, 1e8},
    {"xi", &Decoupler::xi, 0.05, 500},
    {"cb_m_per_n", &Decoupler::cb_m_per_n, 1e-7, 1e-2},
    {"mm_kg", &Decoupler::mm_kg, 1e-4, 1},
    {"cf_ns_per_m", &Decoupler::cf_ns_per_m, 1e-2, 1e3},
    {"cm_ns_per_m", &Decoupler::cm_ns_per_m, 1e-2, 1e3},
};
constexpr std::size_t kRigidFields = 6;  // the rigid membrane's: Ad_m2 .. xi
// Held, with the reason shown: kc always (the cage's stiffness shows only once the membrane is
// pressed into it, and there the data see the seated membrane's gap, not how hard the cage is:
// it trades with the gap); for the compliant membrane also Ad (with no quadratic loss the model
// sees only Ad h, rho ld / Ad and the others per Ad^2, so Ad is not a parameter of it) and the
// quadratic loss xi (its viscous losses cf and cm take the loss; the presets have none).
// The sample's own rubber, chamber and track loss: another part than the type 1 mount
// (part-to-part scatter of a few per cent), fitted with the membrane; the track's li and di are
// the type 1's.
constexpr std::array<const char*, 5> kOwnKeys{"kr_n_per_m", "br_ns_per_m", "Ap_m2", "Ku_n_per_m5",
                                              "Df"};
std::string_view held_because(std::string_view key, bool compliant) {
  if (key == "kc_n_per_m") {
    return "held at the start's value: the data see the seated membrane's gap, not how hard its "
           "cage is";
  }
  if (compliant && key == "Ad_m2") {
    return "held at the start's value: the compliant membrane's model sees only Ad h, rho ld / Ad "
           "and the others per Ad^2, not Ad itself";
  }
  if (compliant && key == "xi") {
    return "held at the start's value: the compliant membrane's viscous losses cf and cm take the "
           "loss";
  }
  return {};
}

// The fields a membrane of the form reports: the rigid one's six, or all.
std::span<const MembraneField> listed_fields(bool compliant) {
  return std::span<const MembraneField>(kMembraneFields)
      .first(compliant ? std::size(kMembraneFields) : kRigidFields);
}

std::vector<FreeParameter> membrane_parameters(bool compliant) {
  std::vector<FreeParameter> out;
  for (const auto& f : listed_fields(compliant)) {
    if (!held_because(f.key, compliant).empty()) continue;
    const auto member = f.member;
    out.push_back({std::string("decoupler.") + f.key,
                   [member](MountParams& p) -> double& { return (*p.effects.decoupler).*member; },
                   true, 1, f.lower, f.upper});
  }
  return out;
}

// The frequency of the largest |K*| above the track's band at the smallest amplitude measured
// there: the membrane's resonance shows as the second peak (the paper's 180 and 170 Hz).
double second_peak_hz(std::span<const FrfPoint> points, double fn_hz) {
  const double from = std::max(60.0, 2.5 * fn_hz);
  double amplitude = std::numeric_limits<double>::infinity();
  for (const auto& p : points)
    if (p.frequency_hz >= from) amplitude = std::min(amplitude, p.amplitude_m);
  double best_hz = 200, best = 0;
  for (const auto& p : points) {
    if (p.frequency_hz < from || std::abs(p.amplitude_m - amplitude) > 1e-3 * amplitude) continue;
    if (std::abs(p.stiffness_n_per_m) > best) {
      best = std::abs(p.stiffness_n_per_m);
      best_hz = p.frequency_hz;
    }
  }
  return best_hz;
}

// Membrane `d` with its inertias scaled for a resonance at `hz` against `type1`'s chamber
// (decoupler_tuned_to), the fluid length kept inside the fit's range.
Decoupler membrane_for(const MountParams& type1, const Decoupler& d, double hz) {
  Decoupler tuned = decoupler_tuned_to(type1, d, hz);
  if (!d.compliant()) tuned.ld_m = std::clamp(tuned.ld_m, 1.5e-3, 0.15);
  return tuned;
}

double reduced_chi2_of(const MountParams& params, std::span<const FrfPoint> points,
                       std::span<const std::complex<double>> correction, std::size_t free,
                       double fallback) {
  const auto model = predict(params, points, correction);
  double chi2 = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [uk, uk2] = point_uncertainties(points[i], fallback);
    const auto r = model[i] - points[i].stiffness_n_per_m;
    chi2 += std::pow(r.real() / uk, 2) + std::pow(r.imag() / uk2, 2);
  }
  const double dof = 2.0 * static_cast<double>(points.size()) - static_cast<double>(free);
  return chi2 / std::max(dof, 1.0);
}

// ", correlated 0.98 with ld" for the fitted parameter most correlated with parameter i,
// where that correlation exceeds 0.9 (what the data cannot tell it from); empty otherwise.
std::string most_correlated(const ModelFitResult& fit, std::size_t i) {
  std::size_t best = i;
  for (std::size_t j = 0; j < fit.keys.size(); ++j) {
    if (j != i &&
        (best == i || std::abs(fit.correlation[i][j]) > std::abs(fit.correlation[i][best])))
      best = j;
  }
  if (best == i || !(std::abs(fit.correlation[i][best]) > 0.9)) return "";
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", fit.correlation[i][best]);
  const auto quantity = find_display_quantity(fit.keys[best]);
  return ", correlated " + std::string(text) + " with " +
         (quantity ? std::string(quantity->label)
                   : fit.keys[best].substr(fit.keys[best].find('.') + 1));
}

// The model of `fit` with the nuisances of `subset` (indices into nuisance_candidates()) added
// and fitted with `free` and their parameters (returned in `subset_free`); nullopt where that
// fit fails or is not usable.
std::optional<ModelFitResult> fit_with(std::span<const FrfPoint> points,
                                       std::span<const std::complex<double>> correction,
                                       const std::vector<FreeParameter>& free,
                                       const ModelFitResult& fit,
                                       std::span<const std::size_t> subset,
                                       const ModelFitOptions& options,
                                       std::vector<FreeParameter>& subset_free) {
  const CandidateContext context = candidate_context(points);
  MountParams start = fit.params;
  subset_free = free;
  for (const std::size_t i : subset) {
    const auto& candidate = nuisance_candidates()[i];
    candidate.add(start, context, 0);
    for (auto& parameter : candidate.parameters(start))
      subset_free.push_back(std::move(parameter));
  }
  // A trial decides what is kept; the passes after it finish the fit. Bounded as the diagnosis's
  // starts are: on clean data the unbounded joint trial cost more than the membrane's own fit.
  ModelFitOptions trial = options;
  trial.max_iterations = std::min(trial.max_iterations, 25);
  try {
    auto result = fit_model({points, correction, {}}, start, subset_free, trial);
    if (result.summary.usable) return result;
  } catch (const Error&) {
    // a trial the model cannot take: not kept
  }
  return std::nullopt;
}

// "chi2 per dof 9.04 with it, 8.9 without" (`what`: "it", "every nuisance").
std::string chi2_text(double with, double without, const char* what = "it") {
  char text[128];
  std::snprintf(text, sizeof text, "chi2 per dof %.3g with %s, %.3g without", with, what, without);
  return text;
}

// Whether `with` explains the data better than a model of χ² `chi2_without` by the option's
// likelihood ratio: the fall of χ², in units of `with`'s misfit per degree of freedom where that
// exceeds the noise (the Birge ratio, as the uncertainties are scaled).
bool explains(const ModelFitResult& with, double chi2_without, const DecouplerFitOptions& options) {
  return (chi2_without - with.chi2) / std::max(1.0, with.reduced_chi2) >=
         options.nuisance_min_likelihood_ratio;
}

// The catalogue's nuisances tried on `fit` (free: `free`, the time-domain correction:
// `correction`): all of them at once, then each left out. They are kept where all of them
// explain the data better than none (explains()), and each one whose leaving out makes it
// worse by as much; the kept ones are then in `fit` and their parameters in `free`. Jointly,
// since a drift and a softening rubber in the same data may each explain little alone.
std::vector<DecouplerNuisance> fit_nuisances(std::span<const FrfPoint> points,
                                             std::span<const std::complex<double>> correction,
                                             std::vector<FreeParameter>& free, ModelFitResult& fit,
                                             const DecouplerFitOptions& options) {
  const auto candidates = nuisance_candidates();
  std::vector<DecouplerNuisance> out(candidates.size());
  std::vector<std::size_t> all(candidates.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i] = i;
    out[i].id = std::string(candidates[i].id);
    out[i].magnitude_name = std::string(candidates[i].magnitude_name);
    out[i].magnitude_unit = std::string(candidates[i].magnitude_quantity.unit_si);
    out[i].chi2_without = fit.reduced_chi2;
  }
  std::vector<FreeParameter> all_free;
  const auto joint = fit_with(points, correction, free, fit, all, options.fit, all_free);
  if (!joint || !explains(*joint, fit.chi2, options)) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i].reduced_chi2 = joint ? joint->reduced_chi2 : fit.reduced_chi2;
      if (joint) out[i].magnitude = candidates[i].magnitude(joint->params);
      out[i].note =
          joint ? "not kept: " + chi2_text(joint->reduced_chi2, fit.reduced_chi2, "every nuisance")
                : std::string("not kept: the fit with the nuisances failed");
    }
    return out;
  }
  // Each left out of the joint model: kept where that costs the fall.
  std::vector<std::size_t> kept;
  std::vector<std::optional<ModelFitResult>> without(candidates.size());
  std::vector<std::vector<FreeParameter>> without_free(candidates.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::vector<std::size_t> others;
    for (const std::size_t j : all)
      if (j != i) others.push_back(j);
    without[i] = fit_with(points, correction, free, fit, others, options.fit, without_free[i]);
    const double chi2_without = without[i] ? without[i]->reduced_chi2 : fit.reduced_chi2;
    out[i].chi2_without = chi2_without;
    if (explains(*joint, without[i] ? without[i]->chi2 : fit.chi2, options)) kept.push_back(i);
  }
  // What is kept: all, all but one (that fit is at hand), or, where each can stand in for the
  // others, the one whose fit alone is the best.
  std::optional<ModelFitResult> chosen;
  std::vector<FreeParameter> chosen_free;
  if (kept.size() == all.size()) {
    chosen = joint;
    chosen_free = all_free;
  } else if (kept.size() + 1 == all.size()) {
    const std::size_t dropped = [&] {
      for (const std::size_t i : all)
        if (std::find(kept.begin(), kept.end(), i) == kept.end()) return i;
      return all.front();
    }();
    chosen = without[dropped];
    chosen_free = without_free[dropped];
    if (!chosen) {  // cannot be: a failed fit without it counts as the model without any
      chosen = joint;
      chosen_free = all_free;
      kept = all;
    }
  } else {
    kept.clear();
    std::vector<FreeParameter> single_free;
    for (const std::size_t i : all) {
      const std::array<std::size_t, 1> one{i};
      auto single = fit_with(points, correction, free, fit, one, options.fit, single_free);
      if (single && (!chosen || single->reduced_chi2 < chosen->reduced_chi2)) {
        chosen = std::move(single);
        chosen_free = single_free;
        kept = {i};
      }
    }
    if (!chosen || !explains(*chosen, fit.chi2, options)) kept.clear();
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool is_kept = std::find(kept.begin(), kept.end(), i) != kept.end();
    const ModelFitResult& shown = is_kept ? *chosen : *joint;
    out[i].kept = is_kept;
    out[i].reduced_chi2 = shown.reduced_chi2;
    out[i].magnitude = candidates[i].magnitude(shown.params);
    if (is_kept) {
      out[i].note = (candidates[i].describe
                         ? candidates[i].describe(chosen->params)
                         : format_named(candidates[i].magnitude_quantity, out[i].magnitude)) +
                    " (" + chi2_text(chosen->reduced_chi2, out[i].chi2_without) + ")";
    } else {
      out[i].note = "not kept: the others explain as much (" +
                    chi2_text(joint->reduced_chi2, out[i].chi2_without) + ")";
    }
  }
  if (!kept.empty()) {
    fit = std::move(*chosen);
    free = std::move(chosen_free);
  }
  return out;
}

}  // namespace

std::string_view membrane_form_name(MembraneForm form) {
  switch (form) {
    case MembraneForm::rigid:
      return "rigid";
    case MembraneForm::compliant:
      return "compliant";
    case MembraneForm::any:
      break;
  }
  return "any";
}

MembraneForm parse_membrane_form(std::string_view text) {
  for (const auto form : {MembraneForm::any, MembraneForm::rigid, MembraneForm::compliant})
    if (text == membrane_form_name(form)) return form;
  throw InvalidInput("the membrane's form must be any, rigid or compliant, got '" +
                     std::string(text) + "'");
}

DecouplerIdentification identify_decoupler(std::span<const FrfPoint> measured,
                                           const MountParams& type1,
                                           const DecouplerFitOptions& options) {
  // In the order measured: the drift through the test (a nuisance) is fitted on the positions.
  const std::vector<FrfPoint> ordered = with_test_positions({measured.begin(), measured.end()});
  const std::span<const FrfPoint> points = ordered;
  if (type1.effects.decoupler) {
    throw InvalidInput(
        "decoupler fit: the type 1 parameters already hold a decoupler (give the mount "
        "without one: the same track and chamber)");
  }
  // The sample is another part than the type 1 mount: its own kr, br, Ap, Ku and Df are fitted
  // with the membrane (kOwnKeys; the large-amplitude dwells, membrane seated, pin them).
  const auto free_of = [&](bool compliant) {
    auto free = membrane_parameters(compliant);
    for (const char* key : kOwnKeys)
      free.push_back(base_parameter(key, type1));
    return free;
  };
  if (const auto most = free_of(true).size(); 2 * points.size() <= most) {
    throw InvalidInput("decoupler fit: " + std::to_string(points.size()) +
                       " points cannot determine " + std::to_string(most) +
                       " parameters (the membrane's and the sample's own)");
  }
  // Starts: the presets' compliant type 2 and type 3 membranes and the catalogue's rigid one,
  // each tuned to the data's second peak; the best fit decides the membrane's form.
  const double peak_hz = second_peak_hz(points, natural_frequency_hz(type1));
  const std::array<Decoupler, 3> membranes{
      *preset("track-decoupler").params.effects.decoupler,
      *preset("track-decoupler-plate").params.effects.decoupler, example_rigid_membrane()};
  std::array<std::optional<ModelFitResult>, 3> starts;
  parallel_for(membranes.size(), [&](std::size_t i) {
    if (options.form != MembraneForm::any &&
        membranes[i].compliant() != (options.form == MembraneForm::compliant))
      return;
    MountParams p = type1;
    p.effects.decoupler = membrane_for(type1, membranes[i], peak_hz);
    try {
      starts[i] = fit_model({points, {}, {}}, p, free_of(membranes[i].compliant()), options.fit);
    } catch (const Error&) {
      // a start the model cannot take: the others decide
    }
  });
  std::optional<ModelFitResult> fit;
  for (auto& s : starts)
    if (s && s->summary.usable && (!fit || s->chi2 < fit->chi2)) fit = std::move(s);
  if (!fit) throw NumericalFailure("decoupler fit: no start could be fitted");
  const bool compliant = fit->params.effects.decoupler->compliant();
  auto free = free_of(compliant);

  DecouplerIdentification out;
  std::vector<std::complex<double>> correction;
  // The time-domain correction, refreshed `passes` times, each followed by the fit, and then up to
  // `most` passes in all while a pass still lowers χ² per dof by a tenth.
  const auto refresh = [&](int passes, int most) {
    for (int pass = 0; pass < std::max(passes, most); ++pass) {
      correction = describing_function_correction(fit->params, points);
      auto again = fit_model({points, correction, {}}, fit->params, free, options.fit);
      if (!again.summary.usable) break;
      const bool improving = again.reduced_chi2 < 0.9 * fit->reduced_chi2;
      fit = std::move(again);
      ++out.correction_passes;
      if (pass + 1 >= passes && !improving) break;
    }
  };
  refresh(options.correction_passes,
          options.correction_passes > 0 ? options.max_correction_passes : 0);
  // The nuisances on the corrected fit (earlier, on a stale correction, the misfit it leaves
  // hides them); where any is kept, the correction is refreshed with it.
  if (options.fit_nuisances) {
    out.nuisances = fit_nuisances(points, correction, free, *fit, options);
    if (std::any_of(out.nuisances.begin(), out.nuisances.end(),
                    [](const DecouplerNuisance& n) { return n.kept; }))
      refresh(options.nuisance_passes, options.nuisance_passes);
  }
  // The type 1 model alone, with its own correction, at the same points.
  const auto type1_correction = describing_function_correction(type1, points);
  out.type1_reduced_chi2 = reduced_chi2_of(type1, points, type1_correction, 0,
                                           options.fit.fallback_relative_uncertainty);

  out.params = fit->params;
  out.summary = fit->summary;
  out.reduced_chi2 = fit->reduced_chi2;
  out.points = static_cast<int>(points.size());
  out.membrane_resonance_hz = decoupler_resonance_hz(out.params);
  out.correlation = fit->correlation;
  const bool describes = out.reduced_chi2 <= options.determined_max_reduced_chi2;
  // The misfit the model leaves beyond the noise (the correction's approximation, the part's own
  // nuisances) counts as noise: the uncertainties are scaled by sqrt(chi2 / dof) where that
  // exceeds 1 (the Birge ratio). On type 3 rig data (chi2/dof 4-6) the unscaled sigma of
  // about 1-2 % sat about 4 sigma from the truth; scaled, 1.2-1.6 sigma.
  const double birge = std::sqrt(std::max(1.0, out.reduced_chi2));
  char misfit[96];
  std::snprintf(misfit, sizeof misfit,
                "not determined: the fitted model misses these data (chi2 per dof %.3g)",
                out.reduced_chi2);
  const auto& d = *out.params.effects.decoupler;
  for (const auto& f : listed_fields(compliant)) {
    DecouplerParameter parameter;
    parameter.key = f.key;
    parameter.value = d.*f.member;
    const std::string key = std::string("decoupler.") + f.key;
    const auto at = std::find(fit->keys.begin(), fit->keys.end(), key);
    if (at == fit->keys.end()) {
      parameter.fitted = false;
      parameter.uncertainty = std::numeric_limits<double>::quiet_NaN();
      parameter.note = held_because(f.key, compliant);
    } else {
      const auto i = static_cast<std::size_t>(at - fit->keys.begin());
      out.correlation_keys.push_back(f.key);
      parameter.uncertainty = birge * fit->uncertainties[i];
      const double relative = parameter.uncertainty / std::abs(parameter.value);
      if (!describes) {
        parameter.note = misfit;
      } else if (std::isnan(parameter.uncertainty)) {
        parameter.note = "at the bound of its physical range: the data push it out";
      } else if (!std::isfinite(relative) || relative > options.determined_max_relative) {
        parameter.note =
            "not determined by these data (relative uncertainty " +
            (std::isfinite(relative) ? std::to_string(std::lround(100 * relative)) + " %"
                                     : std::string("unbounded")) +
            most_correlated(*fit, i) + ")";
      } else {
        parameter.determined = true;
      }
    }
    out.parameters.push_back(std::move(parameter));
  }
  for (const char* key : kOwnKeys) {
    const auto i = static_cast<std::size_t>(std::find(fit->keys.begin(), fit->keys.end(), key) -
                                            fit->keys.begin());
    DecouplerParameter parameter;
    parameter.key = key;
    parameter.value = fit->values[i];
    parameter.uncertainty = birge * fit->uncertainties[i];
    parameter.determined = describes && std::abs(parameter.uncertainty / parameter.value) <=
                                            options.determined_max_relative;
    if (!parameter.determined) parameter.note = describes ? "not determined by these data" : misfit;
    out.correlation_keys.push_back(key);
    out.parameters.push_back(std::move(parameter));
  }
  // The kept nuisances' parameters, last in the fit's keys.
  const auto own_end = membrane_parameters(compliant).size() + kOwnKeys.size();
  for (std::size_t i = own_end; i < fit->keys.size(); ++i)
    out.correlation_keys.push_back(fit->keys[i]);
  return out;
}

}  // namespace hem
