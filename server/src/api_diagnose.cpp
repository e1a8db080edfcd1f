// The diagnosis over REST: POST /api/samples/{id}/diagnose queues a job (202, poll
// GET /api/jobs/{id}); the finished report is stored as a diagnosis of the sample. Also the
// stored diagnoses, their residual plots (before and after), and adopting a model
// (POST /api/samples/{id}/models), e.g. the extended model of a diagnosis.

#include <algorithm>
#include <vector>

#include "api_common.hpp"
#include "hem/diagnosis/diagnosis.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/identification/identify.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"
#include "hem_server/diagnosis_json.hpp"
#include "hem_server/diagnosis_plot.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/json_text.hpp"
#include "hem_server/params_json.hpp"
#include "hem_server/svg_plot.hpp"
#include "hem_server/text_fields.hpp"
#include "services/diagnosis_service.hpp"
#include "services/list_service.hpp"

namespace hem::server::http {
namespace {

using nlohmann::json;

// Each rubber part is identified on its own and enters the fit: a part is work, and more than a
// handful adds nothing to the part-to-part scatter.
constexpr std::size_t kMaxRubberParts = 10;

void start_diagnosis(ApiContext& context, const httplib::Request& req, httplib::Response& res) {
  const long long id = path_id(req);
  std::vector<long long> rubber_ids;
  services::DiagnosisRequest request;
  request.name = "sample " + std::to_string(id);
  if (!req.body.empty()) {
    const json body_json = json_body(req);
    JsonObjectReader body(body_json, "request body");
    // One rubber part or several (their spread then gives the part-to-part scatter).
    if (const auto one = body.optional_integer("rubber_sample_id")) rubber_ids.push_back(*one);
    if (auto several = body.optional_id_list("rubber_sample_ids", kMaxRubberParts)) {
      if (!rubber_ids.empty()) {
        throw InvalidInput("request body: give rubber_sample_id or rubber_sample_ids, not both");
      }
      rubber_ids = std::move(*several);
    }
    request.candidates =
        body.optional_string_list("candidates").value_or(std::vector<std::string>{});
    request.pairs = body.optional_boolean("pairs").value_or(true);
    request.part_scatter = body.optional_number("part_scatter");
    body.finish();
  }
  // Read and check everything now, so that a bad request is answered at once, not in the job.
  {
    auto store = context.stores.lease();
    request.known = store->sample(id).geometry;
    request.points = store->frf_points_of_sample(id);
    for (const long long rubber_id : rubber_ids) {
      (void)store->sample(rubber_id);
      request.rubber_parts.push_back(store->frf_points_of_sample(rubber_id));
      if (request.rubber_parts.back().empty()) {
        throw InvalidInput("rubber sample " + std::to_string(rubber_id) + " has no dwells");
      }
    }
  }
  if (request.points.empty()) {
    throw InvalidInput("sample " + std::to_string(id) + " has no dwells yet");
  }
  services::PreparedDiagnosis prepared = services::prepare_diagnosis(std::move(request));

  json job = context.jobs.submit(
      id, [&context, id, prepared = std::move(prepared)](const JobProgress& progress) {
        const auto diagnosis = services::run_diagnosis(prepared, progress);
        const DiagnosisReport& report = diagnosis.report;
        JobOutcome outcome;
        outcome.result = diagnosis.json;
        auto store = context.stores.lease();
        const db::Diagnosis stored =
            store->add_diagnosis(id, {report.cause, dump_json(outcome.result), std::nullopt});
        outcome.result["diagnosis_id"] = stored.id;
        outcome.diagnosis_id = stored.id;
        return outcome;
      });
  res.set_header("Location", "/api/jobs/" + job["id"].get<std::string>());
  send_json(res, {{"job", job}}, 202);
}

json diagnosis_summary(const db::Diagnosis& d) {
  const json result = json::parse(d.result_json);
  return {{"id", d.id},
          {"sample_id", d.sample_id},
          {"created", iso_time(d.created_at)},
          {"cause", d.cause},
          {"gain", result.value("gain", 1.0)}};
}

void adopt_model(ApiContext& context, const httplib::Request& req, httplib::Response& res) {
  const long long id = path_id(req);
  const json body_json = json_body(req);
  JsonObjectReader body(body_json, "request body");
  const json* params = body.raw("params");
  if (!params) throw InvalidInput("request body: params (a hem-params object) is required");
  const std::string source = body.optional_string("source").value_or("adopted");
  const std::string label = body.optional_string("label").value_or(source);
  check_text_field(source, "request body", "source", kNameLimit);
  check_text_field(label, "request body", "label", kNameLimit);
  body.finish();
  const MountParams checked = params_from_json(*params, "params").params.complete();
  auto store = context.stores.lease();
  const db::Model model =
      store->add_model(id, {label, dump_json(params_to_json(checked)), std::nullopt});
  send_json(res,
            {{"model",
              {{"id", model.id},
               {"sample_id", model.sample_id},
               {"label", model.label},
               {"created", iso_time(model.created_at)},
               {"params", json::parse(model.params_json)}}}},
            201);
}

}  // namespace

void register_diagnose_routes(ApiRoutes& routes, ApiContext& context) {
  const std::vector<PathParameter> sample_id{integer_parameter("id")};
  routes.add(
      Method::post, "/api/samples/{id}/diagnose", sample_id,
      {.summary = "start a diagnosis: what the model gets wrong, its cause, the gain (as "
                  "hem diagnose --json); body may name rubber_sample_id, part_scatter "
                  "(the rubber part's part-to-part scatter, a fraction, default 0.03), "
                  "candidates (effect ids), pairs (boolean); answers 202 {job} with Location "
                  "/api/jobs/{job id}; 503 with Retry-After when the queue is full; "
                  "rubber_sample_ids at most 10, each id once",
       .success = "{job}",
       .success_status = 202,
       .request_body = "{rubber_sample_id, part_scatter, candidates, pairs}"},
      [&context](const httplib::Request& req, httplib::Response& res) {
        start_diagnosis(context, req, res);
      });
  const std::vector<PathParameter> job_id{matching("id", "[A-Za-z0-9]+", "j1")};
  routes.add(Method::get, "/api/jobs/{id}", job_id,
             {.summary = "a job: status (queued, running, done, failed), progress 0-1, stage; "
                         "when done diagnosis_id and result (the diagnosis); when failed error "
                         "(code interrupted: the server stopped before it finished; cancelled)",
              .success = "the job"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const auto job = context.jobs.find(req.matches[1].str());
               if (!job) throw NotFound("no job " + req.matches[1].str());
               send_json(res, *job);
             });
  routes.add(Method::delete_, "/api/jobs/{id}", job_id,
             {.summary = "cancel a job: a queued one fails at once (200, error cancelled), a "
                         "running one at its next progress report (202, cancel_requested); 409 "
                         "for a job that has finished",
              .success = "the job"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const auto cancellation = context.jobs.cancel(req.matches[1].str());
               send_json(res, cancellation.job, cancellation.stopped ? 200 : 202);
             });
  routes.add(Method::get, "/api/samples/{id}/jobs", sample_id,
             {.summary = "the jobs of a sample (its diagnoses being made or made), oldest first "
                         "(sort=-id: newest first), a page at a time; each without its result "
                         "(GET /api/jobs/{id} has it)",
              .success = "{jobs: [...], total, limit, offset, next_cursor, next}",
              .query = page_query()},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               const db::PageRequest page = services::id_page_from(req.params);
               db::Page<db::JobRecord> jobs;
               {
                 auto store = context.stores.lease();
                 jobs = store->jobs_of_sample(id, page);
               }
               send_json(res, services::page_json(
                                  "jobs", jobs,
                                  [&](const db::JobRecord& j) { return context.jobs.summary(j); },
                                  page, req.params, req.path));
             });
  routes.add(Method::get, "/api/samples/{id}/diagnoses", sample_id,
             {.summary = "stored diagnoses of a sample, oldest first (sort=-id: newest first), "
                         "a page at a time",
              .success = "{diagnoses: [{id, created, cause, gain}], total, limit, offset, "
                         "next_cursor, next}",
              .query = page_query()},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               const db::PageRequest page = services::id_page_from(req.params);
               auto store = context.stores.lease();
               send_json(res, services::page_json("diagnoses", store->diagnoses_of_sample(id, page),
                                                  diagnosis_summary, page, req.params, req.path));
             });
  routes.add(Method::get, "/api/diagnoses/{id}", sample_id,
             {.summary = "a stored diagnosis", .success = "the diagnosis"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               auto store = context.stores.lease();
               const db::Diagnosis d = store->diagnosis(path_id(req));
               json result = json::parse(d.result_json);
               result["id"] = d.id;
               result["sample_id"] = d.sample_id;
               result["created"] = iso_time(d.created_at);
               send_json(res, result);
             });
  routes.add(Method::get, "/api/diagnoses/{id}/plots/{property}.svg",
             {integer_parameter("id"), one_of("property", {"k", "k2"})},
             {.summary = "residuals over the uncertainty, before (the paper's model) and after "
                         "(extended), per amplitude; the findings located in the property as "
                         "shaded bands (F1, F2, ... as listed), dwells with quality flags as "
                         "crosses",
              .success = "image/svg+xml"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               std::string result;
               std::vector<FrfPoint> points;  // their flags mark the plotted points
               {
                 auto store = context.stores.lease();
                 const db::Diagnosis diagnosis = store->diagnosis(path_id(req));
                 result = diagnosis.result_json;
                 points = store->frf_points_of_sample(diagnosis.sample_id);
               }
               const PlotSpec spec =
                   diagnosis_residual_plot_spec(json::parse(result), req.matches[2].str(), points);
               res.set_content(render_svg(spec), "image/svg+xml");
             });
  routes.add(Method::post, "/api/samples/{id}/models", sample_id,
             {.summary = "adopt a model: params (hem-params with effects), label, source; the "
                         "plots overlay the latest model",
              .success = "{model}",
              .success_status = 201,
              .request_body = "{params, label, source}"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               adopt_model(context, req, res);
             });
  routes.add(Method::get, "/api/samples/{id}/models", sample_id,
             {.summary = "models of a sample, oldest first (sort=-id: newest first), a page at a "
                         "time",
              .success = "{models: [...], total, limit, offset, next_cursor, next}",
              .query = page_query()},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const long long id = path_id(req);
               const db::PageRequest page = services::id_page_from(req.params);
               auto store = context.stores.lease();
               const auto to_json = [](const db::Model& m) {
                 return json{{"id", m.id},
                             {"label", m.label},
                             {"created", iso_time(m.created_at)},
                             {"params", json::parse(m.params_json)}};
               };
               send_json(res, services::page_json("models", store->models_of_sample(id, page),
                                                  to_json, page, req.params, req.path));
             });
}

}  // namespace hem::server::http
