#pragma once
// The API's error shape {"error": {"code", "message"}} of an answer, with its status, for the
// server tests.

#include <httplib.h>

#include <nlohmann/json.hpp>
#include <string>

namespace hem::test {

struct ApiErrorReply {
  int status = 0;
  std::string code, message;
};

inline ApiErrorReply api_error(const httplib::Result& r) {
  if (!r) return {-1, "no response", ""};
  const auto body = nlohmann::json::parse(r->body);
  return {r->status, body["error"]["code"], body["error"]["message"]};
}

}  // namespace hem::test
