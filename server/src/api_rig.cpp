// POST /api/rig (a virtual test stored as a new sample with its run) and the demo data.

#include <algorithm>
#include <optional>
#include <ostream>

#include "api_common.hpp"
#include "api_errors.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/measurement/rig.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/finite_output.hpp"
#include "hem/support/step_budget.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem/support/units.hpp"
#include "hem_db/sha256.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/effects_json.hpp"
#include "hem_server/json_body.hpp"
#include "hem_server/params_json.hpp"
#include "hem_server/text_fields.hpp"

namespace hem::server::http {
namespace {

// Dwells one rig run may have (a dwell's simulation costs milliseconds to seconds).
constexpr std::size_t kMaxRigDwells = 400;

struct RigRequest {
  std::string name;
  MountKind kind = MountKind::inertia_track;
  std::string notes;
  MountParams params;
  std::string protocol = "paper-table3";
  std::vector<DwellPlan> plan;
  RigOptions options;
};

// What an engineer knows of a sample before testing it: the geometry and the fluid.
PartialMountParams known_geometry(const MountParams& p) {
  PartialMountParams g;
  g.Ai_m2 = p.Ai_m2;
  g.li_m = p.li_m;
  g.di_m = p.di_m;
  g.rho_kg_per_m3 = p.rho_kg_per_m3;
  g.mu_pa_s = p.mu_pa_s;
  return g;
}

// Stores sample + run in one go; returns both as JSON.
nlohmann::json store_rig_run(ApiContext& context, const RigRequest& request, const RigRun& run) {
  db::NewRun stored;
  stored.protocol = request.protocol;
  stored.source = db::RunSource::rig;
  stored.format = "hem-timeseries v1";
  stored.file_name = "rig-seed-" + std::to_string(request.options.seed) + ".csv";
  const std::string truth = params_to_json(run.truth).dump();
  stored.file_sha256_hex = db::sha256_hex(truth + std::to_string(request.options.seed));
  stored.metadata = {{"truth", truth},
                     {"noise_rel", format_number(request.options.noise_rel)},
                     {"scatter_rel", format_number(request.options.scatter_rel)},
                     {"seed", std::to_string(request.options.seed)}};
  for (const auto& dwell : run.dwells)
    stored.dwells.push_back({estimate_dwell(dwell).point, dwell});
  db::NewSample sample;
  sample.name = request.name;
  sample.kind = request.kind;
  sample.notes = request.notes;
  sample.geometry = known_geometry(run.truth);
  auto store = context.stores.lease();
  const db::Sample created = store->create_sample(sample);
  try {
    const db::RunSummary summary = store->add_run(created.id, stored);
    return {{"sample", sample_json(created)}, {"run", run_summary_json(summary)}};
  } catch (...) {
    store->delete_sample(created.id);  // the pair is stored whole or not at all
    throw;
  }
}

void rig(ApiContext& context, const httplib::Request& req, httplib::Response& res) {
  const nlohmann::json request_json = json_body(req);
  JsonObjectReader body(request_json, "request body");
  RigRequest request;
  const auto* params = body.raw("params");
  const auto preset_name = body.optional_string("preset");
  if ((params != nullptr) == preset_name.has_value()) {
    throw InvalidInput("request body: give either params (hem-params v1) or preset");
  }
  if (preset_name) {
    const Preset& p = preset(*preset_name);
    request.params = p.params;
    request.kind = p.kind;
  } else {
    request.params = params_from_json(*params, "params").params.complete();
  }
  if (const auto* effects = body.raw("effects")) {
    request.params.effects = effects_from_json(*effects, "effects");
  }
  if (const auto kind = body.optional_string("kind")) request.kind = mount_kind_from_string(*kind);
  request.name = body.optional_string("name").value_or(preset_name.value_or("rig sample"));
  check_text_field(request.name, "request body", "name", kNameLimit);
  if (request.name.empty()) throw InvalidInput("request body: name may not be empty");
  request.notes = body.optional_string("notes").value_or("");
  check_text_field(request.notes, "request body", "notes", kNotesLimit);
  request.protocol = body.optional_string("protocol").value_or("paper-table3");
  const auto amplitudes = body.optional_number_list("amplitudes_mm", kMaxRigDwells);
  const auto range = body.optional_string("freq_hz");
  if (request.protocol == "custom") {
    if (!amplitudes || !range)
      throw InvalidInput("request body: custom needs amplitudes_mm and freq_hz");
    if (amplitudes->empty()) throw InvalidInput("request body: amplitudes_mm may not be empty");
    // Counted before the plan is made: 300 amplitudes by 10^6 frequencies made 4.8 GB of it.
    const std::size_t frequency_count = range_point_count(*range, "freq_hz");
    if (amplitudes->size() > kMaxRigDwells ||
        frequency_count > kMaxRigDwells / amplitudes->size()) {
      throw TooCostly("request body: at most " + std::to_string(kMaxRigDwells) +
                      " dwells per rig run, and amplitudes_mm (" +
                      std::to_string(amplitudes->size()) + ") by freq_hz (" +
                      std::to_string(frequency_count) + ") ask for more");
    }
    std::vector<double> a_m;
    for (const double a : *amplitudes) {
      if (!(a > 0)) throw InvalidInput("request body: amplitudes_mm must be positive");
      a_m.push_back(units::mm_to_m(a));
    }
    const auto frequencies = parse_range(*range, "freq_hz");
    for (const double f : frequencies) {
      if (!(f > 0)) throw InvalidInput("request body: frequencies must be positive");
    }
    request.plan = protocol_grid(a_m, frequencies);
  } else {
    if (amplitudes || range)
      throw InvalidInput("request body: amplitudes_mm and freq_hz go with protocol custom");
    request.plan = protocol(request.protocol);
  }
  request.options.noise_rel = body.optional_number("noise").value_or(0.01);
  request.options.scatter_rel = body.optional_number("scatter").value_or(0.0);
  const auto seed = body.optional_integer("seed").value_or(1);
  if (seed < 0) throw InvalidInput("request body: seed must not be negative");
  request.options.seed = static_cast<std::uint64_t>(seed);
  body.finish();
  // The same budget as POST /api/simulate: the protocol estimated first, every dwell charged.
  StepBudget budget(StepBudget::kDefaultLimitSteps, "fewer dwells (protocol custom)");
  const RigRun run = answer_model_errors_as_422([&] {
    double estimate = 0;
    for (const auto& dwell : request.plan) {
      estimate += estimated_dwell_steps(request.params, dwell.frequency_hz, dwell.amplitude_m,
                                        request.options.time_domain);
    }
    budget.require_estimate_within(estimate);
    RigOptions options = request.options;
    options.time_domain.budget = &budget;
    RigRun done = run_rig(request.params, request.plan, options);
    require_finite(done.dwells);
    return done;
  });
  send_json(res, store_rig_run(context, request, run), 201);
}

}  // namespace

void register_rig_routes(ApiRoutes& routes, ApiContext& context) {
  routes.add(
      Method::post, "/api/rig", {},
      {.summary = "run the virtual rig (preset or params, effects, protocol, noise, "
                  "scatter, seed) and store a new sample with its run",
       .success = "{sample, run}",
       .success_status = 201,
       .request_body = "{preset | params, effects, protocol, noise, scatter, seed, name}"},
      [&context](const httplib::Request& req, httplib::Response& res) { rig(context, req, res); });
}

bool needs_demo_data(ApiContext& context) {
  auto store = context.stores.lease();
  db::SampleQuery any;
  any.page.limit = 1;
  return store->list_samples(any).total == 0;
}

void seed_demo_data(ApiContext& context, std::ostream* log, const std::atomic<bool>& stop,
                    const BackgroundSeeding::Progress& progress) {
  // The paper's Table 2: two samples of every configuration, a few percent apart.
  struct Configuration {
    const char* preset;
    int first_sample;
  };
  const Configuration table2[] = {
      {"inertia-track-216", 1},     {"track-decoupler", 3},
      {"track-decoupler-plate", 5}, {"rubber", 7},
      {"inertia-track-121", 9},     {"inertia-track-76", 11},
      {"orifice-144", 13},          {"orifice-785", 15},
      {"orifice-785-plate", 17},
  };
  std::vector<RigRequest> requests;
  for (const auto& configuration : table2) {
    const Preset& p = preset(configuration.preset);
    for (int i = 0; i < 2; ++i) {
      RigRequest request;
      request.params = p.params;
      request.kind = p.kind;
      const int number = configuration.first_sample + i;
      request.name = "sample " + std::to_string(number) + " (" + std::string(p.name) + ")";
      request.notes = "demo data from the virtual rig: " + std::string(p.description);
      request.plan = protocol("paper-table3");
      request.options.noise_rel = 0.01;
      request.options.scatter_rel = 0.02;
      request.options.seed = static_cast<std::uint64_t>(number);
      requests.push_back(std::move(request));
    }
  }
  // One sample after the other, each stored as soon as it is made (the dashboard shows them
  // as they come); the rig runs each sample's dwells on every core (the thread pool).
  const int total = static_cast<int>(requests.size());
  progress(0, total);
  for (int i = 0; i < total && !stop; ++i) {
    const RigRequest& request = requests[static_cast<std::size_t>(i)];
    store_rig_run(context, request, run_rig(request.params, request.plan, request.options));
    progress(i + 1, total);
    if (log != nullptr) *log << "hem serve: demo " << request.name << " stored\n" << std::flush;
  }
}

}  // namespace hem::server::http
