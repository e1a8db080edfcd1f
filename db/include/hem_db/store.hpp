#pragma once
// The repository of hem serve: samples, runs with their dwells, and computed results, over one
// SQLite connection. Opening runs the schema migrations. Every write is one transaction: an
// upload that fails anywhere (a bad 3rd dwell, an exception) stores nothing.
//
// Errors: hem::NotFound for an unknown id, hem::InvalidInput for values the schema refuses (the
// message names the entity and the constraint), DatabaseError for the rest.
// Like its Connection, a Store is used by one thread at a time; open one per thread.

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem_db/connection.hpp"
#include "hem_db/records.hpp"

namespace hem::db {

class Store {
 public:
  // Opens (creating if missing) and migrates the database at `path`.
  explicit Store(const std::filesystem::path& path, const ConnectionOptions& options = {});
  // Migrates the database of an open connection and takes it over.
  explicit Store(Connection connection);

  // ---- samples
  Sample create_sample(const NewSample& sample);
  std::vector<SampleSummary> list_samples();  // by id, all of them (tests, small stores)
  // One page of the samples that match the query, in its order (store_lists.cpp).
  Page<SampleSummary> list_samples(const SampleQuery& query);
  Sample sample(Id id);
  // Returns the sample as stored after the patch.
  Sample update_sample(Id id, const SamplePatch& patch);
  // Deletes the sample with its runs, dwells, identifications, models and diagnoses.
  void delete_sample(Id id);

  // ---- runs
  // Stores the run with all its dwells in one transaction; returns its summary.
  RunSummary add_run(Id sample_id, const NewRun& run);
  std::vector<RunSummary> runs_of_sample(Id sample_id);  // by id (upload order)
  Page<RunSummary> runs_of_sample(Id sample_id, const PageRequest& page);
  Run run(Id run_id, SignalsWanted signals = SignalsWanted::omit);
  // Every dwell's point of every run of the sample, by run then position.
  std::vector<FrfPoint> frf_points_of_sample(Id sample_id);

  // ---- computed results (lists by id: oldest first)
  Identification add_identification(Id sample_id, const NewIdentification& identification);
  std::vector<Identification> identifications_of_sample(Id sample_id);
  Page<Identification> identifications_of_sample(Id sample_id, const PageRequest& page);
  Identification identification(Id id);

  Model add_model(Id sample_id, const NewModel& model);
  std::vector<Model> models_of_sample(Id sample_id);
  Page<Model> models_of_sample(Id sample_id, const PageRequest& page);
  std::optional<Model> latest_model_of_sample(Id sample_id);
  Model model(Id id);

  Diagnosis add_diagnosis(Id sample_id, const NewDiagnosis& diagnosis);
  std::vector<Diagnosis> diagnoses_of_sample(Id sample_id);
  Page<Diagnosis> diagnoses_of_sample(Id sample_id, const PageRequest& page);
  Diagnosis diagnosis(Id id);

  // ---- jobs (store_jobs.cpp)
  // A new job, queued; its id is never given to another job (nor after a restart).
  JobRecord add_job(Id sample_id, std::string_view kind);
  JobRecord job(Id id);  // NotFound if unknown (or pruned)
  Page<JobRecord> jobs_of_sample(Id sample_id, const PageRequest& page);
  // Returns false if the job is gone (its sample was deleted meanwhile).
  bool update_job(Id id, const JobUpdate& update);
  // Every job still queued or running becomes failed with `error_code` and `error_message`:
  // at start-up, for the jobs of a server that stopped without finishing them. Returns how many.
  std::int64_t fail_unfinished_jobs(std::string_view error_code, std::string_view error_message);
  // Deletes the finished jobs but the newest `kept` of them.
  void prune_finished_jobs(std::int64_t kept);

  // ---- rig profiles (store_rig_profiles.cpp), by name
  std::vector<RigProfileRecord> rig_profiles();  // by name, the first 1000
  std::optional<RigProfileRecord> find_rig_profile(std::string_view name);
  // Stores a new profile; nullopt (and nothing stored) if one of that name exists.
  std::optional<RigProfileRecord> create_rig_profile(std::string_view name,
                                                     std::string_view profile_json);
  // Stores the profile under `name`, replacing one of that name (its created time kept);
  // `created` says which it was.
  RigProfileRecord put_rig_profile(std::string_view name, std::string_view profile_json,
                                   bool* created = nullptr);
  // NotFound if there is none of that name.
  void delete_rig_profile(std::string_view name);

  // For what the repository does not cover (and for tests that count rows).
  Connection& connection() noexcept { return connection_; }

 private:
  void require_sample(Id sample_id);

  Connection connection_;
};

}  // namespace hem::db
