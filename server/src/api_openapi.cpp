// GET /api/openapi.json: every endpoint of the API, for scripts and for people.

#include "http_common.hpp"

namespace hem::server::http {
namespace {

using nlohmann::json;

json error_responses() {
  return {{"400",
           {{"description", "the caller's mistake: bad JSON, unknown key, bad CSV (line, column)"},
            {"content",
             {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}}},
          {"401", {{"description", "a write without the bearer token, where one is required"}}},
          {"404", {{"description", "unknown id or path"}}},
          {"413", {{"description", "body over the server's limit"}}},
          {"415", {{"description", "wrong Content-Type"}}}};
}

json operation(const std::string& summary, const std::string& success, bool with_errors = true) {
  json responses = with_errors ? error_responses() : json::object();
  responses["200"] = {{"description", success}};
  return {{"summary", summary}, {"responses", responses}};
}

json id_parameter(const std::string& name) {
  return {{"name", name}, {"in", "path"}, {"required", true}, {"schema", {{"type", "integer"}}}};
}

json build() {
  json paths;
  paths["/api/health"]["get"] = operation("liveness and version", "{status, version}", false);
  paths["/api/openapi.json"]["get"] = operation("this document", "OpenAPI 3.0", false);
  paths["/api/presets"]["get"] = operation("the paper's samples as hem-params", "{presets: [...]}");
  paths["/api/effects"]["get"] = operation(
      "what the paper's model leaves out: per effect id, label, kind, text, law, range and "
      "parameters (key, units SI and typed, display_scale, typical_si, default_si), as hem "
      "effects --json",
      "{effects: [...]}", false);
  const json effect_id = json::array(
      {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}});
  paths["/api/effects/{id}"]["parameters"] = effect_id;
  paths["/api/effects/{id}"]["get"] = operation("one effect of the catalogue", "the effect");
  paths["/api/paper/figures"]["get"] = operation(
      "the numbers the paper prints for its figures: per number figure, kind, label, property "
      "K, modulus_n_per_mm and frequency_hz (an extremum) or from_hz, to_hz (a mean level)",
      "{source, numbers: [...]}", false);
  paths["/api/docs"]["get"] =
      operation("the help pages (docs/ of the project)", "{pages: [{name, title}]}", false);
  paths["/api/docs/{page}"]["parameters"] = json::array(
      {{{"name", "page"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}});
  paths["/api/docs/{page}"]["get"] = operation("one help page as Markdown", "text/markdown");
  paths["/api/samples"]["get"] =
      operation("list samples (kind, run count, last change)", "{samples: [...]}");
  paths["/api/samples"]["post"] = operation(
      "create a sample: name, kind (rubber, inertia_track, orifice, orifice_plate, "
      "track_decoupler, track_decoupler_plate), notes, geometry as hem-params fields",
      "201: the sample");
  const json sample_id = json::array({id_parameter("id")});
  paths["/api/samples/{id}"]["parameters"] = sample_id;
  paths["/api/samples/{id}"]["get"] = operation("one sample with its runs", "the sample");
  paths["/api/samples/{id}"]["patch"] =
      operation("change name, kind, notes, geometry (null clears a key)", "the sample");
  paths["/api/samples/{id}"]["delete"] = operation("delete a sample and everything of it", "204");
  paths["/api/samples/{id}/runs"]["parameters"] = sample_id;
  paths["/api/samples/{id}/runs"]["get"] = operation("runs of a sample", "{runs: [...]}");
  paths["/api/samples/{id}/runs"]["post"] = operation(
      "upload a run: body hem-timeseries v1 or hem-frf v1 as text/csv; query file_name, protocol; "
      "a bad file stores nothing",
      "201: the run");
  paths["/api/runs/{id}"]["parameters"] = sample_id;
  paths["/api/runs/{id}"]["get"] =
      operation("a run and its dwells (?signals=1: the time signals)", "the run");
  paths["/api/samples/{id}/frf"]["parameters"] = sample_id;
  paths["/api/samples/{id}/frf"]["get"] =
      operation("all dynamic-stiffness points of the sample", "{points: [...]}");
  paths["/api/samples/{id}/fixed-points"]["parameters"] = sample_id;
  paths["/api/samples/{id}/fixed-points"]["get"] =
      operation("fixed points P, Q, R, S, T (as hem fixed-points --json)", "{P, Q, R, S, T}");
  paths["/api/samples/{id}/identify"]["parameters"] = sample_id;
  paths["/api/samples/{id}/identify"]["post"] = operation(
      "the paper's PIM and the global fit; body may name rubber_sample_id (kr, br "
      "from it), track_sample_id or track_sample_ids (Ku and Ap from those inertia-track "
      "samples, averaged: the paper's way for an orifice), global_fit",
      "as hem identify --json");
  paths["/api/samples/{id}/identifications"]["parameters"] = sample_id;
  paths["/api/samples/{id}/identifications"]["get"] =
      operation("stored identifications of a sample, newest last", "{identifications: [...]}");
  paths["/api/samples/{id}/diagnose"]["parameters"] = sample_id;
  paths["/api/samples/{id}/diagnose"]["post"] = operation(
      "start a diagnosis: what the model gets wrong, its cause, the gain (as hem diagnose "
      "--json); body may name rubber_sample_id, candidates (effect ids), pairs (boolean); "
      "answers 202 {job} with Location /api/jobs/{job id}; 503 when the queue is full",
      "202: {job}");
  const json job_id = json::array(
      {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}});
  paths["/api/jobs/{id}"]["parameters"] = job_id;
  paths["/api/jobs/{id}"]["get"] = operation(
      "a job: status (queued, running, done, failed), progress 0-1, stage; when done "
      "diagnosis_id and result (the diagnosis); when failed error",
      "the job");
  paths["/api/samples/{id}/diagnoses"]["parameters"] = sample_id;
  paths["/api/samples/{id}/diagnoses"]["get"] =
      operation("stored diagnoses of a sample", "{diagnoses: [{id, created, cause, gain}]}");
  paths["/api/diagnoses/{id}"]["parameters"] = sample_id;
  paths["/api/diagnoses/{id}"]["get"] = operation("a stored diagnosis", "the diagnosis");
  paths["/api/diagnoses/{id}/plots/{property}.svg"]["parameters"] =
      json::array({id_parameter("id"),
                   {{"name", "property"},
                    {"in", "path"},
                    {"required", true},
                    {"schema", {{"type", "string"}, {"enum", {"k", "k2"}}}}}});
  paths["/api/diagnoses/{id}/plots/{property}.svg"]["get"] = operation(
      "residuals over the uncertainty, before (the paper's model) and after (extended), per "
      "amplitude",
      "image/svg+xml");
  paths["/api/samples/{id}/models"]["parameters"] = sample_id;
  paths["/api/samples/{id}/models"]["get"] = operation("models of a sample", "{models: [...]}");
  paths["/api/samples/{id}/models"]["post"] = operation(
      "adopt a model: params (hem-params with effects), label, source; the plots overlay the "
      "latest model",
      "201: {model}");
  paths["/api/samples/{id}/plots/{property}.svg"]["parameters"] =
      json::array({id_parameter("id"),
                   {{"name", "property"},
                    {"in", "path"},
                    {"required", true},
                    {"schema", {{"type", "string"}, {"enum", {"K", "k", "phi", "k2", "b"}}}}}});
  paths["/api/samples/{id}/plots/{property}.svg"]["get"] = operation(
      "the property against frequency, a curve per amplitude, fixed points, model overlaid; ?log=1",
      "image/svg+xml");
  paths["/api/samples/{id}/plots/{property}.json"]["parameters"] =
      paths["/api/samples/{id}/plots/{property}.svg"]["parameters"];
  paths["/api/samples/{id}/plots/{property}.json"]["get"] =
      operation("the same series as JSON, for the page", "{series, fixed_points}");
  paths["/api/simulate"]["post"] = operation(
      "model FRF: params or preset, amplitudes_mm, frequencies_hz or freq_hz LO:HI:STEP, method",
      "{method, points}");
  paths["/api/rig"]["post"] = operation(
      "run the virtual rig (preset or params, effects, protocol, noise, scatter, seed) and store "
      "a new sample with its run",
      "201: {sample, run}");
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "hem REST API"},
            {"version", HEM_VERSION},
            {"description",
             "Hydraulic engine mounts: stored samples and runs, dynamic stiffness, "
             "fixed points, identification, simulation, the virtual rig."}}},
          {"paths", paths},
          {"components",
           {{"schemas",
             {{"Error",
               {{"type", "object"},
                {"properties",
                 {{"error",
                   {{"type", "object"},
                    {"properties",
                     {{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}}}}}}}}}}},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace

void register_openapi_route(httplib::Server& server) {
  server.Get("/api/openapi.json",
             [document = build().dump()](const httplib::Request&, httplib::Response& res) {
               res.set_content(document, "application/json");
             });
}

}  // namespace hem::server::http
