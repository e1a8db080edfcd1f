// The rig profiles a lab reads its rigs' files with (docs/formats.md, "Rig profiles"): hem's
// built-in ones, read-only, and the lab's own, stored by name (services/import_service.hpp).

#include "api_common.hpp"
#include "hem/io/builtin_rig_profiles.hpp"
#include "hem/support/error.hpp"
#include "services/import_service.hpp"

namespace hem::server::http {
namespace {

bool profiles_is_builtin(std::string_view name) {
  const auto builtins = builtin_rig_profiles();
  return std::any_of(builtins.begin(), builtins.end(),
                     [&](const RigProfile& p) { return p.name == name; });
}

void profiles_refuse_builtin(std::string_view name, std::string_view action) {
  if (!profiles_is_builtin(name)) return;
  throw HttpError(409, "built_in_profile",
                  "profile '" + std::string(name) + "' is built in and cannot be " +
                      std::string(action) + "; store a copy under another name");
}

}  // namespace

void register_profile_routes(ApiRoutes& routes, ApiContext& context) {
  const std::vector<PathParameter> name{
      matching("name", "[A-Za-z0-9][A-Za-z0-9._-]{0,63}", "mts-testsuite-timeseries")};
  routes.add(Method::get, "/api/profiles", {},
             {.summary = "the rig profiles: hem's built-in ones, then the lab's by name",
              .success = "{profiles: [{name, built_in, kind, description, files_make_one_run, "
                         "profile, created_at, updated_at}], total, limit, offset, next}",
              .query = {{"limit", "profiles a page, 1-1000 (default 100)"},
                        {"offset", "profiles skipped"}}},
             [&context](const httplib::Request& req, httplib::Response& res) {
               auto store = context.stores.lease();
               send_json(res, services::rig_profile_list_json(&*store, req.params, req.path));
             });
  routes.add(
      Method::post, "/api/profiles", {},
      {.summary = "store a new rig profile (its JSON form, docs/formats.md); 409 if the "
                  "name is taken",
       .success = "the profile",
       .success_status = 201,
       .request_body = "a rig profile (application/json)"},
      [&context](const httplib::Request& req, httplib::Response& res) {
        const nlohmann::json body = json_body(req);
        if (!body.is_object() || !body.contains("name") || !body["name"].is_string()) {
          throw InvalidInput("request body: missing name (a string)");
        }
        const std::string profile_name = body["name"].get<std::string>();
        profiles_refuse_builtin(profile_name, "replaced");
        const RigProfile profile =
            services::rig_profile_to_store(body, profile_name, "request body");
        auto store = context.stores.lease();
        const auto record =
            store->create_rig_profile(profile.name, services::stored_rig_profile_text(profile));
        if (!record) {
          throw HttpError(409, "profile_exists",
                          "a profile '" + profile.name + "' is stored already: PUT /api/profiles/" +
                              profile.name + " replaces it");
        }
        send_json(res, services::rig_profile_entry_json({profile, false, record}), 201);
      });
  routes.add(Method::get, "/api/profiles/{name}", name,
             {.summary = "one rig profile", .success = "the profile"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               auto store = context.stores.lease();
               send_json(res, services::rig_profile_entry_json(
                                  services::find_rig_profile(&*store, req.matches[1].str())));
             });
  routes.add(Method::put, "/api/profiles/{name}", name,
             {.summary = "store a rig profile under this name, replacing the lab's own of that "
                         "name (201 when new); a built-in one cannot be (409)",
              .success = "the profile",
              .request_body = "a rig profile (application/json); its name, if given, the path's"},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const std::string profile_name = req.matches[1].str();
               profiles_refuse_builtin(profile_name, "replaced");
               const RigProfile profile =
                   services::rig_profile_to_store(json_body(req), profile_name, "request body");
               auto store = context.stores.lease();
               bool created = false;
               const db::RigProfileRecord record = store->put_rig_profile(
                   profile.name, services::stored_rig_profile_text(profile), &created);
               send_json(res, services::rig_profile_entry_json({profile, false, record}),
                         created ? 201 : 200);
             });
  routes.add(Method::delete_, "/api/profiles/{name}", name,
             {.summary = "delete one of the lab's rig profiles (runs read with it stay)",
              .success = "no content",
              .success_status = 204},
             [&context](const httplib::Request& req, httplib::Response& res) {
               const std::string profile_name = req.matches[1].str();
               profiles_refuse_builtin(profile_name, "deleted");
               auto store = context.stores.lease();
               store->delete_rig_profile(profile_name);
               res.status = 204;
             });
}

}  // namespace hem::server::http
