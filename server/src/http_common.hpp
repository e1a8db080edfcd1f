#pragma once
// Internal to the HTTP server: the pieces every handler file shares. Includes httplib, so
// never include Eigen after this header (the _res macro trap of docs/development.md).

#include <httplib.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "hem_server/http_server.hpp"

namespace hem::server::http {

// The nice value of the server's computing threads (thread pool, job worker): 10 below the
// request threads, which then preempt them (CFS weight 110 against 1024).
inline constexpr int kComputeNice = 10;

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

// Sent with every answer (Content-Security-Policy, X-Frame-Options, X-Content-Type-Options,
// Referrer-Policy).
httplib::Headers security_headers();

// An error with an HTTP status, for the cases hem's exception hierarchy does not cover.
class HttpError : public std::runtime_error {
 public:
  // `retry_after_s` > 0: sent as Retry-After (a 503 that passes).
  HttpError(int status, std::string code, const std::string& message, int retry_after_s = 0)
      : std::runtime_error(message),
        status_(status),
        retry_after_s_(retry_after_s),
        code_(std::move(code)) {}
  int status() const { return status_; }
  int retry_after_s() const { return retry_after_s_; }
  const std::string& code() const { return code_; }

 private:
  int status_;
  int retry_after_s_;
  std::string code_;
};

class ApiRoutes;

// Routes of each area, registered with their descriptions (api_routes.hpp).
void register_model_routes(ApiRoutes& routes);
void register_effects_routes(ApiRoutes& routes);
void register_paper_routes(ApiRoutes& routes);
// docs/ beside the web folder (docs_folder), for the Help view.
std::filesystem::path docs_folder(const std::filesystem::path& web_root);
void register_docs_routes(ApiRoutes& routes, const std::filesystem::path& web_root);
// GET /api/openapi.json, describing every route added before it: register it last.
void register_openapi_route(ApiRoutes& routes);

}  // namespace hem::server::http
