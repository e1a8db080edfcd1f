#pragma once
// Internal to the HTTP server: what an import request (POST /api/import/preview, POST
// /api/samples/{id}/runs) sends, and its errors with the profile that read (api_import.cpp).

#include <functional>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "api_common.hpp"
#include "services/import_service.hpp"

namespace hem::server::http {

// The files of an import, their texts where the request holds them: a text/csv body is one
// file, named by ?file_name=; an application/json body {"files": [{"name", "text"}, ...]}
// several, which make one run (the parsed body is kept here, the files' texts are in it).
struct ImportRequest {
  nlohmann::json body;
  std::vector<services::ImportFile> files;
};
// The request must outlive the answer (a text/csv body is read where httplib holds it). Throws
// HttpError 415 for a body of another type, InvalidInput for a JSON body that is not files.
ImportRequest import_request_of(const httplib::Request& req);

// The profile of ?profile= (a name, "hem", or absent: detected from the first file); an
// unknown name is the query's mistake (400); a file with a profile's header that the profile
// cannot read is read with it, so that its error is the answer.
services::ChosenProfile choose_import_profile(ApiContext& context, const httplib::Request& req,
                                              std::string_view first_text);

// Runs `work`; an InvalidInput it throws is answered 400 with the error's message and the
// profile that read the files (error.profile), and true returned.
bool answered_import_error(httplib::Response& res, const services::ChosenProfile& profile,
                           const std::function<void()>& work);

}  // namespace hem::server::http
