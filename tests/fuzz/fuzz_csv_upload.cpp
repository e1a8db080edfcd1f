// POST /api/samples/{id}/runs with a fuzzed body (Content-Type text/csv) to a real server on
// loopback: the answer is 201 or 4xx (never 5xx or none), and a rejected upload stores
// nothing: the sample's run count is 1 after a 201 and 0 after a refusal. Each input gets a
// fresh sample, so that inputs do not depend on each other and the database stays small.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "loopback_server.hpp"
#include "raw_http.hpp"

using hem::fuzz::check;
using hem::fuzz::violated;

namespace {

nlohmann::json json_answer(int port, std::string_view method, const std::string& target,
                           int expected_status, std::string_view body = {}) {
  const auto answer = hem::fuzz::exchange(
      port, hem::fuzz::http_request(method, target, body.empty() ? "" : "application/json", body));
  if (!answer.answered || answer.status != expected_status) {
    std::fprintf(stderr, "%.*s %s: HTTP %d %.300s\n", static_cast<int>(method.size()),
                 method.data(), target.c_str(), answer.status, answer.body.c_str());
    violated("a bookkeeping request of the upload target failed");
  }
  return answer.body.empty() ? nlohmann::json() : nlohmann::json::parse(answer.body);
}

long long new_sample(int port) {
  return json_answer(port, "POST", "/api/samples", 201, R"({"name": "fuzz"})")["id"];
}

std::size_t run_count(int port, long long sample) {
  const auto runs =
      json_answer(port, "GET", "/api/samples/" + std::to_string(sample) + "/runs", 200);
  return runs.at("runs").size();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto* const server = new hem::fuzz::LoopbackServer();
  static long long sample = new_sample(server->port());
  const int port = server->port();
  const std::string_view csv(reinterpret_cast<const char*>(data), size);
  const std::string target = "/api/samples/" + std::to_string(sample) + "/runs?file_name=fuzz.csv";
  const auto answer =
      hem::fuzz::exchange(port, hem::fuzz::http_request("POST", target, "text/csv", csv));
  if (!answer.answered) violated("the server sent no complete answer to the upload");
  if (answer.status == 201) {
    check(run_count(port, sample) == 1, "an accepted upload stores one run");
    json_answer(port, "DELETE", "/api/samples/" + std::to_string(sample), 204);
    sample = new_sample(port);
  } else if (answer.status >= 400 && answer.status < 500) {
    check(run_count(port, sample) == 0, "a refused upload stores nothing");
  } else {
    std::fprintf(stderr, "HTTP %d: %.300s\n", answer.status, answer.body.c_str());
    violated("the upload was answered neither 201 nor 4xx");
  }
  return 0;
}
