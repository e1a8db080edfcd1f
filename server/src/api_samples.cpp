// Stored data: samples, runs (CSV uploads), their FRF points, fixed points and plots.

#include <algorithm>
#include <chrono>
#include <sstream>

#include "api_common.hpp"
#include "hem/fixed_points/fixed_points.hpp"
#include "hem/io/csv_reader.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_db/sha256.hpp"
#include "hem_server/core_json.hpp"
#include "hem_server/effects_json.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/json_text.hpp"
#include "hem_server/params_json.hpp"
#include "hem_server/property_plot.hpp"
#include "hem_server/svg_plot.hpp"
#include "hem_server/text_fields.hpp"
#include "import_request.hpp"
#include "services/fixed_points_service.hpp"
#include "services/import_service.hpp"
#include "services/list_service.hpp"
#include "services/measured_run.hpp"
#include "services/sample_plot.hpp"
#include "services/sample_report.hpp"

namespace hem::server::http {

namespace {

// Splits a sample body into its own fields and hem-params fields (flat, or under "geometry").
struct SampleFields {
  std::optional<std::string> name, kind, notes;
  PartialMountParams geometry;
  std::vector<std::string> cleared;  // geometry keys given as null (PATCH)
  std::optional<std::string> effects_json;
};

SampleFields sample_fields(const nlohmann::json& body, bool allow_null) {
  if (!body.is_object()) throw InvalidInput("request body must be a JSON object");
  SampleFields fields;
  nlohmann::json params = nlohmann::json::object();
  const auto take_params = [&](const nlohmann::json& object) {
    for (const auto& [key, value] : object.items()) {
      if (value.is_null() && allow_null && key != "effects") {
        (void)field_by_key(fields.geometry, key);  // names an unknown key
        fields.cleared.push_back(key);
      } else {
        params[key] = value;
      }
    }
  };
  for (const auto& [key, value] : body.items()) {
    if (key == "name" || key == "kind" || key == "notes") {
      if (!value.is_string()) throw InvalidInput("request body: " + key + " must be a string");
      check_text_field(value.get_ref<const std::string&>(), "request body", key,
                       key == "notes" ? kNotesLimit : kNameLimit);
      (key == "name"   ? fields.name
       : key == "kind" ? fields.kind
                       : fields.notes) = value.get<std::string>();
    } else if (key == "geometry") {
      if (!value.is_object()) throw InvalidInput("request body: geometry must be a JSON object");
      take_params(value);
    } else if (key == "id" || key == "created_at" || key == "updated_at") {
      throw InvalidInput("request body: " + key + " is set by the server");
    } else {
      take_params(nlohmann::json{{key, value}});
    }
  }
  if (params.contains("effects")) {
    (void)effects_from_json(params["effects"], "request body");
    fields.effects_json = dump_json(params["effects"]);
    params.erase("effects");
  }
  fields.geometry = params_from_json(params, "request body").params;
  return fields;
}

// A plot of the stored sample: its measured curves, their fixed points and the model overlaid.
std::string plot_body(db::Store& store, long long id, Property property, bool log_x, bool svg) {
  db::Sample sample = store.sample(id);
  std::vector<FrfPoint> points = store.frf_points_of_sample(id);
  if (points.empty()) throw NotFound("sample " + std::to_string(id) + " has no dwells yet");
  const services::SamplePlots plots = services::sample_plots(std::move(sample), std::move(points),
                                                             store.latest_model_of_sample(id));
  const PropertyPlotInput input = services::property_plot_input(plots, property, log_x);
  return svg ? render_svg(property_plot_spec(input)) : dump_json(property_plot_json(input));
}

}  // namespace

db::NewSample new_sample_from(const nlohmann::json& body) {
  const SampleFields fields = sample_fields(body, false);
  if (!fields.name || fields.name->empty()) throw InvalidInput("request body: missing name");
  db::NewSample sample;
  sample.name = *fields.name;
  sample.kind = mount_kind_from_string(fields.kind.value_or("inertia_track"));
  sample.notes = fields.notes.value_or("");
  sample.geometry = fields.geometry;
  sample.effects_json = fields.effects_json.value_or("");
  return sample;
}

void register_sample_routes(ApiRoutes& routes, ApiContext& context) {
  const std::vector<PathParameter> sample_id{integer_parameter("id")};
  routes.add(Method::get, "/api/samples", {},
             {.summary = "samples a page at a time (kind, run count, last change), filtered and "
                         "sorted",
              .success = "{samples: [...], total, limit, offset, next_cursor, next}",
              .query = page_query(true)},
             // The home page's read: served from context.responses, as the FRF points and the
             // plots are, until the database changes (a page of 50 rows is 35 kB of JSON).
             [&context](const httplib::Request& req, httplib::Response& res) {
               std::string key = "samples";
               for (const auto& [name, value] : req.params)
                 key.append(1, '\n').append(name).append(1, '=').append(value);
               auto store = context.stores.lease();
               const auto body = context.responses.get_or_make(key, store.generation(), [&] {
                 return dump_json(services::sample_list_json(*store, req.params));
               });
               send_shared(res, body, "application/json");
             });
  routes.add(Method::post, "/api/samples", {},
             {.summary = "create a sample: name, kind (rubber, inertia_track, orifice, "
                         "orifice_plate, track_decoupler, track_decoupler_plate), notes, geometry "
                         "as hem-params fields",
              .success = "the sample",
              .success_status = 201,
              .request_body = "{name, kind, notes, geometry}"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const db::NewSample sample = new_sample_from(json_body(req));
               auto store = context.stores.lease();
               send_json(res, sample_json(store->create_sample(sample)), 201);
             });
  routes.add(Method::get, "/api/samples/{id}", sample_id,
             {.summary = "one sample with the first page of its runs (runs_total, runs_next: "
                         "GET /api/samples/{id}/runs pages on)",
              .success = "the sample"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               auto store = context.stores.lease();
               const db::Sample sample = store->sample(path_id(req));
               nlohmann::json out = sample_json(sample);
               const std::string runs_path = "/api/samples/" + std::to_string(sample.id) + "/runs";
               const db::PageRequest first_page;
               nlohmann::json runs =
                   services::page_json("runs", store->runs_of_sample(sample.id, first_page),
                                       run_summary_json, first_page, {}, runs_path);
               out["runs"] = std::move(runs["runs"]);
               out["runs_total"] = runs["total"];
               out["runs_next"] = runs["next"];
               send_json(res, out);
             });
  routes.add(Method::patch, "/api/samples/{id}", sample_id,
             {.summary = "change name, kind, notes, geometry (null clears a key)",
              .success = "the sample",
              .request_body = "{name, kind, notes, geometry}"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const SampleFields fields = sample_fields(json_body(req), true);
               db::SamplePatch patch;
               patch.name = fields.name;
               if (fields.name && fields.name->empty())
                 throw InvalidInput("request body: name may not be empty");
               if (fields.kind) patch.kind = mount_kind_from_string(*fields.kind);
               patch.notes = fields.notes;
               patch.geometry = fields.geometry;
               patch.geometry_keys_to_clear = fields.cleared;
               patch.effects_json = fields.effects_json;
               auto store = context.stores.lease();
               send_json(res, sample_json(store->update_sample(path_id(req), patch)));
             });
  routes.add(Method::delete_, "/api/samples/{id}", sample_id,
             {.summary = "delete a sample and everything of it",
              .success = "no content",
              .success_status = 204},
             [&context](const httplib::Request& req, httplib::Response& res) {
               auto store = context.stores.lease();
               store->delete_sample(path_id(req));
               res.status = 204;
             });

  routes.add(
      Method::post, "/api/samples/{id}/runs", sample_id,
      {.summary = "upload a run: hem-timeseries v1 or hem-frf v1, or a rig's file read with a "
                  "rig profile (named, or detected), as text/csv; several files of one run as "
                  "application/json {files: [{name, text}]}; a bad file stores nothing",
       .success = "the run",
       .success_status = 201,
       .query = {{"file_name", "the file's name, kept with the run (a text/csv body)"},
                 {"protocol", "the test plan's name (else the file's protocol metadata)"},
                 {"profile",
                  "a rig profile's name, or hem for hem's own formats; absent: "
                  "detected"}},
       .request_body = "the file (text/csv), or several as application/json {files: [{name, "
                       "text}]}"},
      [&context](const httplib::Request& req, httplib::Response& res) {
        const long long id = path_id(req);
        const std::string protocol = req.get_param_value("protocol");
        check_text_field(protocol, "query", "protocol", kNameLimit);
        const ImportRequest request = import_request_of(req);
        {
          auto store = context.stores.lease();
          (void)store->sample(id);  // 404 before the work of parsing
        }
        const services::ChosenProfile profile =
            choose_import_profile(context, req, request.files.front().text);
        db::NewRun run;
        if (answered_import_error(res, profile, [&] {
              run = services::new_run_from(services::import_files(request.files, profile),
                                           request.files, protocol);
            })) {
          return;
        }
        auto store = context.stores.lease();
        send_json(res, run_summary_json(store->add_run(id, run)), 201);
      });
  routes.add(Method::get, "/api/samples/{id}/runs", sample_id,
             {.summary = "runs of a sample, a page at a time",
              .success = "{runs: [...], total, limit, offset, next_cursor, next}",
              .query = page_query()},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               const db::PageRequest page = services::id_page_from(req.params);
               auto store = context.stores.lease();
               send_json(res, services::page_json("runs", store->runs_of_sample(id, page),
                                                  run_summary_json, page, req.params, req.path));
             });
  routes.add(Method::get, "/api/runs/{id}", sample_id,
             {.summary = "a run and its dwells",
              .success = "the run",
              .query = {{"signals", "1: the dwells' time signals too"}}},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const bool signals = req.get_param_value("signals") == "1";
               auto store = context.stores.lease();
               const db::Run run = store->run(
                   path_id(req), signals ? db::SignalsWanted::include : db::SignalsWanted::omit);
               nlohmann::json dwells = nlohmann::json::array();
               for (const auto& dwell : run.dwells) {
                 nlohmann::json entry = frf_point_to_json(dwell.point);
                 entry["id"] = dwell.id;
                 entry["samples"] = dwell.sample_count;
                 if (dwell.signals) {
                   nlohmann::json displacement = nlohmann::json::array(),
                                  force = nlohmann::json::array();
                   for (const double y : dwell.signals->displacement_m)
                     displacement.push_back(units::m_to_mm(y));
                   for (const double f : dwell.signals->force_n)
                     force.push_back(f);
                   entry["time_s"] = dwell.signals->time_s;
                   entry["displacement_mm"] = displacement;
                   entry["force_n"] = force;
                 }
                 dwells.push_back(std::move(entry));
               }
               nlohmann::json out = run_summary_json(run.summary);
               out["dwells"] = dwells;
               send_json(res, out);
             });

  // The FRF points and the plots are the dashboard's heaviest reads: served from
  // context.responses until the database changes.
  routes.add(
      Method::get, "/api/samples/{id}/frf", sample_id,
      {.summary = "all dynamic-stiffness points of the sample", .success = "{points: [...]}"},
      [&context](const httplib::Request& req, httplib::Response& res) {
        const long long id = path_id(req);
        auto store = context.stores.lease();
        const auto body =
            context.responses.get_or_make("frf " + std::to_string(id), store.generation(), [&] {
              const auto points = store->frf_points_of_sample(id);
              return dump_json(nlohmann::json{{"points", frf_points_to_json(points)}});
            });
        send_shared(res, body, "application/json");
      });
  // Fixed points cost 0.1-0.7 s for a sample of 200 runs: cached like the FRF points (the
  // p99 of such reads under load was 8.7 s when each request computed them anew).
  routes.add(Method::get, "/api/samples/{id}/fixed-points", sample_id,
             {.summary = "fixed points P, Q, R, S, T (as hem fixed-points --json)",
              .success = "{P, Q, R, S, T}"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               auto store = context.stores.lease();
               const auto body = context.responses.get_or_make(
                   "fixed-points " + std::to_string(id), store.generation(), [&] {
                     const auto points = store->frf_points_of_sample(id);
                     return dump_json(services::find_fixed_points_of(points).json);
                   });
               send_shared(res, body, "application/json");
             });
  const std::vector<PathParameter> plot_parameters{
      integer_parameter("id"), one_of("property", {"K", "k", "phi", "k2", "b"})};
  const auto plot = [&context](bool svg) {
    return [&context, svg](const httplib::Request& req, httplib::Response& res) {
      const long long id = path_id(req);
      const Property property = property_from_string(req.matches[2].str());
      const bool log_x = req.get_param_value("log") == "1";
      const std::string key = "plot " + std::to_string(id) + ' ' + req.matches[2].str() +
                              (log_x ? " log." : " lin.") + (svg ? "svg" : "json");
      auto store = context.stores.lease();
      const auto body = context.responses.get_or_make(
          key, store.generation(), [&] { return plot_body(*store, id, property, log_x, svg); });
      send_shared(res, body, svg ? "image/svg+xml" : "application/json");
    };
  };
  // The report: as `hem report` writes it, cached like the plots it holds (it draws seven).
  routes.add(Method::get, "/api/samples/{id}/report.html", sample_id,
             {.summary = "the sample's printable report (one HTML page, A4 when printed): the "
                         "sample, the provenance of its data, its curves with the latest model, "
                         "the fixed points, the latest identification and diagnosis with its "
                         "residual plots, findings marked; the same bytes as hem report",
              .success = "text/html"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               auto store = context.stores.lease();
               const auto body = context.responses.get_or_make(
                   "report " + std::to_string(id), store.generation(),
                   [&] { return services::sample_report_html(*store, id); });
               // Its own policy instead of the dashboard's: nothing loaded, no script, its one
               // inline style by hash (a policy of 'self' would refuse that style).
               res.headers.erase("Content-Security-Policy");
               res.set_header("Content-Security-Policy",
                              services::sample_report_content_security_policy(*body));
               send_shared(res, body, "text/html; charset=utf-8");
             });
  const std::vector<QueryParameter> log_query{{"log", "1: logarithmic frequency axis"}};
  routes.add(Method::get, "/api/samples/{id}/plots/{property}.svg", plot_parameters,
             {.summary = "the property against frequency, a curve per amplitude, fixed points, "
                         "model overlaid",
              .success = "image/svg+xml",
              .query = log_query},
             plot(true));
  routes.add(Method::get, "/api/samples/{id}/plots/{property}.json", plot_parameters,
             {.summary = "the same series as JSON, for the page",
              .success = "{series, fixed_points}",
              .query = log_query},
             plot(false));
}

}  // namespace hem::server::http
