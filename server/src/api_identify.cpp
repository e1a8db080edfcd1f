// POST /api/samples/{id}/identify: the PIM and the global fit on the sample's stored points,
// stored as an identification with the identified model.

#include <algorithm>
#include <cmath>

#include "api_common.hpp"
#include "hem/identification/identify.hpp"
#include "hem/support/error.hpp"
#include "hem_server/identify_json.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/params_json.hpp"
#include "services/identification_service.hpp"
#include "services/list_service.hpp"

namespace hem::server::http {
namespace {

void identify_sample(ApiContext& context, const httplib::Request& req, httplib::Response& res) {
  const long long id = path_id(req);
  std::optional<long long> rubber_id;
  std::vector<long long> track_ids;
  bool global_fit = true;
  std::optional<bool> decoupler;
  std::optional<long long> type1_model_id;
  std::optional<std::string> membrane;
  if (!req.body.empty()) {
    const nlohmann::json request_json = json_body(req);
    JsonObjectReader body(request_json, "request body");
    rubber_id = body.optional_integer("rubber_sample_id");
    if (const auto one = body.optional_integer("track_sample_id")) track_ids.push_back(*one);
    if (const auto several =
            body.optional_id_list("track_sample_ids", services::kMaxTrackSamples)) {
      if (!track_ids.empty() &&
          std::find(several->begin(), several->end(), track_ids[0]) != several->end()) {
        throw InvalidInput("request body: track_sample_ids names " + std::to_string(track_ids[0]) +
                           ", the track_sample_id, again; give each once");
      }
      track_ids.insert(track_ids.end(), several->begin(), several->end());
    }
    global_fit = body.optional_boolean("global_fit").value_or(true);
    decoupler = body.optional_boolean("decoupler");
    type1_model_id = body.optional_integer("type1_model_id");
    membrane = body.optional_string("decoupler_membrane");
    body.finish();
  }
  services::IdentificationRequest request;
  request.global_fit = global_fit;
  if (membrane) {
    try {
      request.decoupler_form = parse_membrane_form(*membrane);
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string("request body: decoupler_membrane: ") + e.what());
    }
  }
  {
    auto store = context.stores.lease();
    const db::Sample stored = store->sample(id);
    request.name = stored.name;
    request.known = stored.geometry;
    request.points = store->frf_points_of_sample(id);
    // A type 2 or 3 sample gets its decoupler fitted unless the body says otherwise.
    request.fit_decoupler = decoupler.value_or(stored.kind == MountKind::track_decoupler ||
                                               stored.kind == MountKind::track_decoupler_plate) ||
                            type1_model_id.has_value() || membrane.has_value();
    if (type1_model_id) {
      const db::Model type1 = store->model(*type1_model_id);
      request.type1 = params_from_json(nlohmann::json::parse(type1.params_json),
                                       "model " + std::to_string(*type1_model_id))
                          .params.complete();
    }
    if (rubber_id) request.rubber_points = store->frf_points_of_sample(*rubber_id);
    for (const long long track_id : track_ids) {
      const db::Sample stored_track = store->sample(track_id);
      request.tracks.push_back(
          {stored_track.name, store->frf_points_of_sample(track_id), stored_track.geometry});
      if (request.tracks.back().points.empty()) {
        throw InvalidInput("track sample " + std::to_string(track_id) + " has no dwells");
      }
    }
  }
  if (request.points.empty())
    throw InvalidInput("sample " + std::to_string(id) + " has no dwells yet");
  if (rubber_id && request.rubber_points.empty()) {
    throw InvalidInput("rubber sample " + std::to_string(*rubber_id) + " has no dwells");
  }
  // Data the paper's method cannot take (no Q crossing, a high band below kr) are the caller's
  // data, not the server's failure: NotIdentifiable, 422 with the reason.
  const services::IdentificationOutcome outcome = services::identify_measurement(request);
  nlohmann::json result = outcome.json;
  auto store = context.stores.lease();
  const db::Identification identification =
      store->add_identification(id, {global_fit ? "pim+global-fit" : "pim", result.dump()});
  const db::Model model = store->add_model(
      id, {outcome.best_label, params_to_json(outcome.best).dump(), identification.id});
  result["identification_id"] = identification.id;
  result["model_id"] = model.id;
  send_json(res, result, 201);
}

}  // namespace

void register_identify_routes(ApiRoutes& routes, ApiContext& context) {
  const std::vector<PathParameter> sample_id{integer_parameter("id")};
  routes.add(Method::get, "/api/samples/{id}/identifications", sample_id,
             {.summary = "stored identifications of a sample, oldest first (sort=-id: newest "
                         "first), a page at a time",
              .success = "{identifications: [...], total, limit, offset, next_cursor, next}",
              .query = page_query()},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               const db::PageRequest page = services::id_page_from(req.params);
               auto store = context.stores.lease();
               const auto to_json = [](const db::Identification& i) {
                 nlohmann::json result = nlohmann::json::parse(i.result_json);
                 result["identification_id"] = i.id;
                 result["created"] = iso_time(i.created_at);
                 return result;
               };
               send_json(res, services::page_json("identifications",
                                                  store->identifications_of_sample(id, page),
                                                  to_json, page, req.params, req.path));
             });
  routes.add(Method::post, "/api/samples/{id}/identify", sample_id,
             {.summary = "the paper's PIM and the global fit; body may name rubber_sample_id (kr, "
                         "br from it), track_sample_id or track_sample_ids (Ku and Ap from those "
                         "inertia-track samples, averaged: the paper's way for an orifice), "
                         "global_fit, decoupler (also fit a decoupler membrane; default for a "
                         "track_decoupler(_plate) sample), decoupler_membrane (any, rigid or "
                         "compliant: the membrane's forms tried; implies decoupler), "
                         "type1_model_id (a stored model: the "
                         "type 1 parameters the membrane sits on)",
              .success = "as hem identify --json",
              .success_status = 201,
              .request_body = "{rubber_sample_id, track_sample_ids, global_fit, decoupler, "
                              "decoupler_membrane, type1_model_id}"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               identify_sample(context, req, res);
             });
}

}  // namespace hem::server::http
