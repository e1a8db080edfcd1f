// Import of a rig's files: what an import request's body holds, the preview of what a profile
// reads from it before anything is stored (POST /api/import/preview), and the errors of either
// with the profile that read (services/import_service.hpp; the upload itself is
// POST /api/samples/{id}/runs, api_samples.cpp).

#include <algorithm>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/text_fields.hpp"
#include "import_request.hpp"
#include "services/import_service.hpp"

namespace hem::server::http {

ImportRequest import_request_of(const httplib::Request& req) {
  const std::string type = req.get_header_value("Content-Type");
  ImportRequest request;
  if (type.rfind("text/csv", 0) == 0) {
    const std::string name = req.get_param_value("file_name");
    check_text_field(name, "query", "file_name", kFileNameLimit);
    request.files.push_back({name, req.body});
    return request;
  }
  if (type.rfind("application/json", 0) != 0) {
    throw HttpError(415, "unsupported_media_type",
                    "send the file as text/csv, or several as application/json {\"files\": "
                    "[{\"name\", \"text\"}, ...]}; got '" +
                        excerpt(type, 60) + "'");
  }
  if (req.has_param("file_name")) {
    throw InvalidInput(
        "query parameter file_name names a text/csv body; the files of a JSON "
        "body carry their own names");
  }
  request.body = json_body(req);
  JsonObjectReader reader(request.body, "request body");
  const nlohmann::json* files = reader.raw("files");
  reader.finish();
  if (files == nullptr || !files->is_array() || files->empty()) {
    throw InvalidInput("request body: files must be a list of {\"name\", \"text\"}, one or more");
  }
  if (files->size() > services::kMaxImportFiles) {
    throw InvalidInput("request body: files holds " + std::to_string(files->size()) +
                       " files, at most " + std::to_string(services::kMaxImportFiles));
  }
  for (std::size_t i = 0; i < files->size(); ++i) {
    const std::string where = "request body: files[" + std::to_string(i) + "]";
    JsonObjectReader file(files->at(i), where);
    const auto name = file.optional_string("name").value_or("");
    const nlohmann::json* text = file.raw("text");
    if (text == nullptr || !text->is_string())
      throw InvalidInput(where + ": text must be a string");
    file.finish();
    check_text_field(name, where, "name", kFileNameLimit);
    request.files.push_back({name, text->get_ref<const std::string&>()});
  }
  return request;
}

services::ChosenProfile choose_import_profile(ApiContext& context, const httplib::Request& req,
                                              std::string_view first_text) {
  const std::string requested = req.get_param_value("profile");
  auto store = context.stores.lease();
  try {
    return services::choose_profile(requested, first_text, &*store);
  } catch (const NotFound& e) {
    // The query names it: the request is wrong, nothing in the path is missing.
    throw InvalidInput(std::string("query parameter profile: ") + e.what());
  } catch (const services::ProfileCannotRead& e) {
    // The file has that profile's header: read with it, its error (line, column) is the answer,
    // with its name.
    return {services::find_rig_profile(&*store, e.profile()), true};
  }
}

bool answered_import_error(httplib::Response& res, const services::ChosenProfile& profile,
                           const std::function<void()>& work) {
  try {
    work();
    return false;
  } catch (const InvalidInput& e) {
    send_json(res,
              {{"error",
                {{"code", "invalid_input"}, {"message", e.what()}, {"profile", profile.name()}}}},
              400);
    return true;
  }
}

void register_import_routes(ApiRoutes& routes, ApiContext& context) {
  routes.add(
      Method::post, "/api/import/preview", {},
      {.summary = "what a profile reads from a file, before anything is stored: the profile "
                  "(named, or detected), where it read each quantity, the first rows in SI, "
                  "the dwells' points; the error with line and column otherwise",
       .success = "{profile, kind, format, columns, row_columns, rows, row_count, dwell_count, "
                  "flagged, points, metadata, files}",
       .query = {{"profile", "a profile's name, or hem for hem's own formats; absent: detected"},
                 {"file_name", "the file's name (a text/csv body)"}},
       .request_body = "the file (text/csv), or several as application/json {files: [{name, "
                       "text}]} (one run)"},
      [&context](const httplib::Request& req, httplib::Response& res) {
        const ImportRequest request = import_request_of(req);
        const services::ChosenProfile profile =
            choose_import_profile(context, req, request.files.front().text);
        answered_import_error(res, profile, [&] {
          send_json(res,
                    services::import_preview_json(services::import_files(request.files, profile)));
        });
      });
}

}  // namespace hem::server::http
