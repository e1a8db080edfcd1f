#include "api_routes.hpp"

#include <algorithm>
#include <stdexcept>

#include "services/list_service.hpp"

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

json parameter_json(const PathParameter& p) {
  json schema = {{"type", p.type}};
  if (!p.values.empty()) schema["enum"] = p.values;
  return {{"name", p.name},
          {"in", "path"},
          {"required", true},
          {"schema", schema},
          {"example", p.type == "integer" ? json(std::stoll(p.example)) : json(p.example)}};
}

json operation_json(const Operation& o) {
  json responses = o.error_responses ? error_responses() : json::object();
  responses[std::to_string(o.success_status)] = {{"description", o.success}};
  json out = {{"summary", o.summary}, {"responses", responses}};
  if (!o.query.empty()) {
    json query = json::array();
    for (const auto& q : o.query) {
      query.push_back({{"name", q.name},
                       {"in", "query"},
                       {"required", false},
                       {"description", q.description},
                       {"schema", {{"type", "string"}}}});
    }
    out["parameters"] = query;
  }
  if (!o.request_body.empty()) {
    out["requestBody"] = {{"description", o.request_body}, {"required", true}};
  }
  return out;
}

bool is_regex_special(char c) {
  return std::string_view(R"(\^$.|?*+()[]{})").find(c) != std::string_view::npos;
}

}  // namespace

std::string_view to_string(Method method) {
  switch (method) {
    case Method::get:
      return "get";
    case Method::post:
      return "post";
    case Method::patch:
      return "patch";
    case Method::put:
      return "put";
    case Method::delete_:
      return "delete";
  }
  throw std::logic_error("unknown HTTP method");
}

std::vector<QueryParameter> page_query(bool samples) {
  std::vector<QueryParameter> query{
      {"limit", "rows a page, 1-1000 (default 100)"},
      {"offset", "rows skipped (or cursor)"},
      {"cursor", "the next_cursor of the previous page (or offset)"},
      {"sort", samples ? "id (default), name, created or changed; a leading - for descending"
                       : "id (oldest first, the default) or -id (newest first)"}};
  if (samples) {
    query.insert(query.end(),
                 {{"name_contains", "samples whose name contains this text (any case)"},
                  {"kind", "samples of this kind"},
                  {"created_from", "created at or after this ISO 8601 date or UTC time"},
                  {"created_before", "created before this date or time"},
                  {"changed_from", "last changed at or after this date or time"},
                  {"changed_before", "last changed before this date or time"},
                  {"min_runs", "samples with at least this many runs"}});
  }
  return query;
}

PathParameter integer_parameter(std::string name) {
  return {std::move(name), "integer", R"(\d+)", {}, "1"};
}

PathParameter one_of(std::string name, std::vector<std::string> values) {
  std::string pattern;
  for (const auto& v : values)
    pattern += (pattern.empty() ? "" : "|") + v;
  std::string example = values.empty() ? "" : values.front();
  return {std::move(name), "string", std::move(pattern), std::move(values), std::move(example)};
}

PathParameter matching(std::string name, std::string pattern, std::string example) {
  return {std::move(name), "string", std::move(pattern), {}, std::move(example)};
}

std::string ApiRoutes::pattern(const std::string& path,
                               const std::vector<PathParameter>& parameters) {
  std::string out;
  std::size_t used = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] != '{') {
      if (is_regex_special(path[i])) out += '\\';
      out += path[i];
      continue;
    }
    const auto close = path.find('}', i);
    if (close == std::string::npos) throw std::logic_error("route " + path + ": unclosed {");
    const std::string name = path.substr(i + 1, close - i - 1);
    const auto p = std::find_if(parameters.begin(), parameters.end(),
                                [&](const PathParameter& q) { return q.name == name; });
    if (p == parameters.end()) {
      throw std::logic_error("route " + path + ": path parameter {" + name + "} is not declared");
    }
    out += "(" + p->pattern + ")";
    ++used;
    i = close;
  }
  if (used != parameters.size()) {
    throw std::logic_error("route " + path + ": a declared parameter is not in the path");
  }
  return out;
}

void ApiRoutes::add(Method method, std::string path, std::vector<PathParameter> parameters,
                    Operation operation, httplib::Server::Handler handler) {
  for (const auto& r : routes_) {
    if (r.method == method && r.path == path) {
      throw std::logic_error("route " + std::string(to_string(method)) + " " + path +
                             " is registered twice");
    }
  }
  const std::string regex = pattern(path, parameters);
  // A query parameter the route does not take is refused, not ignored (a misspelt `limit`
  // would otherwise answer the default page as if it were the one asked for).
  std::vector<std::string> known;
  for (const auto& q : operation.query)
    known.push_back(q.name);
  std::string where(to_string(method));
  std::transform(where.begin(), where.end(), where.begin(), [](char c) { return c - 'a' + 'A'; });
  handler = [known = std::move(known), where = where + " " + path, handler = std::move(handler)](
                const httplib::Request& req, httplib::Response& res) {
    services::require_known_parameters(req.params, known, where);
    handler(req, res);
  };
  switch (method) {
    case Method::get:
      server_.Get(regex, std::move(handler));
      break;
    case Method::post:
      server_.Post(regex, std::move(handler));
      break;
    case Method::patch:
      server_.Patch(regex, std::move(handler));
      break;
    case Method::put:
      server_.Put(regex, std::move(handler));
      break;
    case Method::delete_:
      server_.Delete(regex, std::move(handler));
      break;
  }
  routes_.push_back({method, std::move(path), std::move(parameters), std::move(operation)});
}

json ApiRoutes::openapi_paths() const {
  json paths = json::object();
  for (const auto& r : routes_) {
    json& item = paths[r.path];
    if (!r.parameters.empty() && !item.contains("parameters")) {
      json list = json::array();
      for (const auto& p : r.parameters)
        list.push_back(parameter_json(p));
      item["parameters"] = list;
    }
    item[std::string(to_string(r.method))] = operation_json(r.operation);
  }
  return paths;
}

}  // namespace hem::server::http
