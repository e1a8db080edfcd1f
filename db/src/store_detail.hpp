#pragma once
// Helpers shared by the Store's source files.

#include <array>
#include <chrono>
#include <string>
#include <string_view>

#include "hem/model/params.hpp"
#include "hem_db/records.hpp"
#include "hem_db/statement.hpp"

namespace hem::db::detail {

inline Timestamp now() {
  return std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
}
inline std::int64_t to_unix_ms(Timestamp time) {
  return time.time_since_epoch().count();
}
inline Timestamp from_unix_ms(std::int64_t unix_ms) {
  return Timestamp(std::chrono::milliseconds(unix_ms));
}

// The hem-params fields with a column each in samples (001_measurements.sql). A field added to
// hem::MountParams needs a migration adding its column; a test compares this with params_keys().
inline constexpr std::array<std::string_view, 13> kGeometryColumns{
    "kr_n_per_m", "br_ns_per_m", "mr_kg",         "Ap_m2",   "Ku_n_per_m5", "Kl_n_per_m5", "Ai_m2",
    "li_m",       "di_m",        "rho_kg_per_m3", "mu_pa_s", "Df",          "xi_d"};

// The samples' columns as read_sample() reads them (`table_prefix` "s." or ""), their count, and
// the summary's two after them (run_count, last_change_at_unix_ms).
std::string sample_columns(std::string_view table_prefix);
inline constexpr int kSampleColumnCount = 4 + static_cast<int>(kGeometryColumns.size()) + 3;
Sample read_sample(const Statement& row);
SampleSummary read_sample_summary(const Statement& row);

// "context: message" as hem::InvalidInput.
[[noreturn]] void throw_invalid(std::string_view context, std::string_view message);

// Throws NotFound "<what> <id> not found".
[[noreturn]] void throw_not_found(std::string_view what, Id id);

}  // namespace hem::db::detail
