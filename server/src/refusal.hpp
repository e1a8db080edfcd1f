#pragma once
// A request the server will not serve: the status, and the code and message of the API's error
// {"error": {"code", "message"}}.

#include <string>

namespace hem::server::http {

struct Refusal {
  int status;
  std::string code;
  std::string message;
};

}  // namespace hem::server::http
