#include "services/identification_service.hpp"

#include <cmath>
#include <span>

#include "hem/model/equivalent_linear.hpp"
#include "hem/support/error.hpp"
#include "hem_server/identify_json.hpp"
#include "services/not_identifiable.hpp"

namespace hem::server::services {
namespace {

// A decoupler sample the paper's method cannot take (its membrane short-circuits the chamber at
// the small amplitudes of the high band, so k_inf falls to kr): its type 1 values are the type 1
// mount's, held, and the PIM says why it was not used.
SampleIdentification held_type1(const std::string& name, const MountParams& type1,
                                const std::string& source, const std::string& reason) {
  SampleIdentification s;
  s.name = name;
  s.kr_source = s.br_source = "type 1 mount";
  s.pim.fn_hz = {natural_frequency_hz(type1), 0};
  s.pim.Ku_n_per_m5 = {type1.Ku_n_per_m5, 0};
  s.pim.k_inf_n_per_m = {type1.kr_n_per_m + type1.Ap_m2 * type1.Ap_m2 * type1.Ku_n_per_m5, 0};
  s.pim.Ap_m2 = {type1.Ap_m2, 0};
  s.pim.li_equivalent_m = {type1.li_m, 0};
  s.pim.Df.Df = type1.Df;
  s.pim.params = type1;
  s.pim.untrusted_reason = "the paper's method cannot take this sample (" + reason +
                           "); its type 1 parameters are held from " + source;
  s.pim_corrected.Ap_m2 = s.pim.Ap_m2;
  s.pim_corrected.Df.Df = type1.Df;
  s.pim_corrected.params = type1;
  s.fq_hz = natural_frequency_hz(type1);
  s.best = type1;
  s.best_source = "type1";
  return s;
}

// The values hem reports of a sample whose membrane was fitted are that fit's: its own kr, br,
// Ap, Ku and Df with their uncertainties, the track's length held (source "decoupler_fit").
void report_decoupler_fit(nlohmann::json& out, const DecouplerIdentification& fit) {
  const MountParams& p = fit.params;
  const auto sigma = [&](const char* key) {
    for (const auto& parameter : fit.parameters)
      if (parameter.key == key) return parameter.uncertainty;
    return 0.0;
  };
  const double u_kr = sigma("kr_n_per_m"), u_Ap = sigma("Ap_m2"), u_Ku = sigma("Ku_n_per_m5");
  const double fn = natural_frequency_hz(p);
  out["source"] = "decoupler_fit";
  out["route"] = "decoupler";
  out["fn_hz"] = fn;
  out["Ku_n_per_m5"] = p.Ku_n_per_m5;
  out["Ap_m2"] = p.Ap_m2;
  out["kr_n_per_m"] = p.kr_n_per_m;
  out["br_ns_per_m"] = p.br_ns_per_m;
  out["k_inf_n_per_m"] = p.kr_n_per_m + p.Ap_m2 * p.Ap_m2 * p.Ku_n_per_m5;  // Eq. (30)
  out["Df"] = p.Df;
  out["li_equivalent_m"] = p.li_m;
  out["uncertainty"] = {
      {"fn_hz", 0.5 * fn * u_Ku / p.Ku_n_per_m5},  // fn^2 proportional to Ku (Eq. 18), li held
      {"Ku_n_per_m5", u_Ku},
      {"Ap_m2", u_Ap},
      {"kr_n_per_m", u_kr},
      {"br_ns_per_m", sigma("br_ns_per_m")},
      {"k_inf_n_per_m", std::sqrt(u_kr * u_kr + std::pow(2 * p.Ap_m2 * p.Ku_n_per_m5 * u_Ap, 2) +
                                  std::pow(p.Ap_m2 * p.Ap_m2 * u_Ku, 2))},
      {"Df", sigma("Df")},
      {"li_equivalent_m", 0.0},
  };
  add_units_and_display(out);
}

}  // namespace

IdentificationOutcome identify_measurement(IdentificationRequest request) {
  if (request.points.empty()) throw InvalidInput(request.name + ": no data points");
  if (request.type1 && request.type1->effects.decoupler) {
    throw InvalidInput(request.name +
                       ": the type 1 parameters already hold a decoupler (give the mount of the "
                       "same track and chamber without one)");
  }
  IdentificationSample sample;
  sample.name = request.name;
  sample.known = request.known;
  sample.points = average_repeated_points(request.points);
  const std::vector<FrfPoint> rubber = average_repeated_points(request.rubber_points);
  IdentifyOptions options;
  options.global_fit = request.global_fit;
  if (!request.describing_function_correction) options.time_domain_passes = 0;
  for (auto& track : request.tracks) {
    if (track.points.empty()) throw InvalidInput(track.name + ": no data points");
    track.points = average_repeated_points(track.points);
  }
  const auto run = [&](auto&& identify_call) {
    try {
      return identify_call();
    } catch (const NotFound& e) {  // no fixed point Q in the data
      throw NotIdentifiable(e.what());
    } catch (const NumericalFailure& e) {
      throw NotIdentifiable(e.what());
    }
  };
  IdentificationOutcome outcome;
  // The type 1 mount a decoupler sits on, when the lab has it: given, or the first track (the
  // same track and chamber: the paper's types 2 and 3 are its type 1 with a decoupler).
  std::optional<MountParams> type1 = request.type1;
  std::string type1_source = request.type1 ? "type1_params" : "this_sample";
  try {
    outcome.report = run([&] {
      return request.tracks.empty() ? identify(std::span(&sample, 1), rubber, options)
                                    : identify_with_track(request.tracks, sample, rubber, options);
    });
  } catch (const NotIdentifiable& e) {
    if (!request.fit_decoupler) throw;
    if (!type1 && request.tracks.empty()) {
      throw NotIdentifiable(std::string(e.what()) +
                            "; a decoupler sample is fitted on its type 1 mount: give that "
                            "inertia-track sample (track_sample_id, --track) or its parameters "
                            "(type1_model_id, --type1)");
    }
    if (!type1) outcome.report = run([&] { return identify(request.tracks, rubber, options); });
    // (not value_or: its argument is evaluated, and without tracks there is no front())
    const MountParams held = type1 ? *type1 : outcome.report.samples.front().best;
    outcome.report.samples.push_back(held_type1(
        sample.name, held, type1 ? type1_source : std::string("track_sample"), e.what()));
  }
  if (!type1 && !request.tracks.empty()) {
    type1 = outcome.report.samples.front().best;
    type1_source = "track_sample";
  }
  outcome.json = identification_json(outcome.report.samples.back(), outcome.report);
  outcome.point_count = sample.points.size();
  outcome.best = outcome.report.samples.back().best;
  outcome.best_label = "identified (" + outcome.report.samples.back().best_source + ")";
  outcome.json["decoupler"] = nullptr;
  if (request.fit_decoupler) {
    // Without the lab's type 1 or a track, this sample's own identification (from its
    // large-amplitude dwells, where the membrane is seated).
    const MountParams base = type1.value_or(outcome.report.samples.back().best);
    DecouplerFitOptions decoupler_options;
    decoupler_options.form = request.decoupler_form;
    if (!request.describing_function_correction) decoupler_options.correction_passes = 0;
    outcome.decoupler =
        run([&] { return identify_decoupler(sample.points, base, decoupler_options); });
    outcome.json["decoupler"] = decoupler_json(*outcome.decoupler, type1_source);
    report_decoupler_fit(outcome.json, *outcome.decoupler);
    outcome.best = outcome.decoupler->params;
    outcome.best_label = "identified (decoupler fit)";
  }
  return outcome;
}

}  // namespace hem::server::services
