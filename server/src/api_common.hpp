#pragma once
// Internal to the HTTP server: what the stored-data handlers share.

#include <span>
#include <vector>

#include "api_routes.hpp"
#include "background_seeding.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem_db/records.hpp"
#include "http_common.hpp"
#include "job_queue.hpp"
#include "response_cache.hpp"
#include "services/stored_json.hpp"
#include "store_pool.hpp"

namespace hem::server::http {

struct ApiContext {
  explicit ApiContext(std::filesystem::path database) : stores(std::move(database)), jobs(stores) {}
  StorePool stores;
  // Bodies of GET /api/samples/{id}/frf and /plots/..., valid for one generation of `stores`.
  ResponseCache responses;
  // Diagnoses in progress; after the stores, so that it stops (and joins its worker) before
  // they go.
  JobQueue jobs;
  // The demo data being made, if they are; last, so that it stops first.
  BackgroundSeeding seeding;
};

using services::iso_time;
using services::run_summary_json;
using services::sample_json;
// A sample from a POST body: name, kind, notes and hem-params fields (flat or under geometry).
db::NewSample new_sample_from(const nlohmann::json& body);

void register_sample_routes(ApiRoutes& routes, ApiContext& context);
void register_rig_routes(ApiRoutes& routes, ApiContext& context);
void register_identify_routes(ApiRoutes& routes, ApiContext& context);
void register_diagnose_routes(ApiRoutes& routes, ApiContext& context);
void register_import_routes(ApiRoutes& routes, ApiContext& context);
void register_profile_routes(ApiRoutes& routes, ApiContext& context);
// Whether the database has no sample yet (then the demo data are made).
bool needs_demo_data(ApiContext& context);
// Stores the demo samples made by the virtual rig, one by one in Table 2's order, each as soon
// as it is made; stops after the sample it is making when `stop` is set.
void seed_demo_data(ApiContext& context, std::ostream* log, const std::atomic<bool>& stop,
                    const BackgroundSeeding::Progress& progress);

}  // namespace hem::server::http
