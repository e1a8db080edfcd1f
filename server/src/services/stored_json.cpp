#include "stored_json.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "hem/model/params.hpp"

namespace hem::server::services {
namespace {

nlohmann::json geometry_json(const PartialMountParams& geometry) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto key : params_keys()) {
    if (const auto& v = field_by_key(geometry, key)) out[std::string(key)] = *v;
  }
  return out;
}

}  // namespace

std::string iso_time(db::Timestamp t) {
  const auto seconds = std::chrono::time_point_cast<std::chrono::seconds>(t);
  const std::time_t tt = std::chrono::system_clock::to_time_t(seconds);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  const auto ms = (t - seconds).count();
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03lldZ", buffer, static_cast<long long>(ms));
  return out;
}

nlohmann::json sample_json(const db::Sample& s) {
  nlohmann::json out = {{"id", s.id},
                        {"name", s.name},
                        {"kind", to_string(s.kind)},
                        {"notes", s.notes},
                        {"geometry", geometry_json(s.geometry)},
                        {"created_at", iso_time(s.created_at)},
                        {"updated_at", iso_time(s.updated_at)}};
  if (!s.effects_json.empty()) out["effects"] = nlohmann::json::parse(s.effects_json);
  return out;
}

nlohmann::json sample_summary_json(const db::SampleSummary& summary) {
  nlohmann::json entry = sample_json(summary.sample);
  entry["run_count"] = summary.run_count;
  entry["last_change_at"] = iso_time(summary.last_change_at);
  return entry;
}

nlohmann::json run_summary_json(const db::RunSummary& r) {
  return {{"id", r.id},
          {"sample_id", r.sample_id},
          {"protocol", r.protocol},
          {"source", to_string(r.source)},
          {"format", r.format},
          {"file_name", r.file_name},
          {"file_sha256", r.file_sha256_hex},
          {"file_size_bytes", r.file_size_bytes},
          {"metadata", r.metadata},
          {"dwell_count", r.dwell_count},
          {"created_at", iso_time(r.created_at)}};
}

}  // namespace hem::server::services
