#pragma once
// Internal to the HTTP server: the pieces every handler file shares. Includes httplib, so
// never include Eigen after this header (the _res macro trap of docs/development.md).

#include <httplib.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "hem_server/http_server.hpp"

namespace hem::server::http {

// Sends `body` as JSON with `status`.
void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);
// Sends a shared body (a cached answer) with status 200, without copying it into the response.
void send_shared(httplib::Response& res, std::shared_ptr<const std::string> body,
                 const std::string& content_type);
// The API's error shape {"error": {"code", "message"}}.
void send_error(httplib::Response& res, int status, const std::string& code,
                const std::string& message);
// The request body as JSON: 415 unless Content-Type is application/json, 400 if it does not
// parse (both thrown as HttpError).
nlohmann::json json_body(const httplib::Request& req);
// The numeric id in path capture `index` (400 if it is not a positive whole number).
long long path_id(const httplib::Request& req, std::size_t index = 1);

// An error with an HTTP status, for the cases hem's exception hierarchy does not cover.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }

 private:
  int status_;
  std::string code_;
};

// Routes of each area, registered on the server.
void register_model_routes(httplib::Server& server);
void register_openapi_route(httplib::Server& server);
void register_effects_routes(httplib::Server& server);
void register_paper_routes(httplib::Server& server);
// docs/ beside the web folder (docs_folder), for the Help view.
std::filesystem::path docs_folder(const std::filesystem::path& web_root);
void register_docs_routes(httplib::Server& server, const std::filesystem::path& web_root);

}  // namespace hem::server::http
