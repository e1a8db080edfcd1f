#include "migration_steps.hpp"

#include <string_view>
#include <utility>
#include <vector>

#include "hem_db/signal_blob.hpp"
#include "hem_db/time_codec.hpp"

namespace hem::db {
namespace {

// 003_lab_scale: every dwell's float64 times packed (time_codec.hpp), where that is smaller. In
// batches by id, so that a file of many runs is never read into memory at once.
void pack_stored_times(Connection& connection) {
  auto blobs = connection.prepare(
      "SELECT id, time_s FROM dwells WHERE id > ? AND time_s IS NOT NULL ORDER BY id LIMIT 256");
  auto to_packed =
      connection.prepare("UPDATE dwells SET time_s = NULL, time_s_packed = ? WHERE id = ?");
  std::int64_t last_id = 0;
  for (bool more = true; more;) {
    more = false;
    blobs.reset();
    blobs.bind_int64(1, last_id);
    std::vector<std::pair<std::int64_t, std::vector<std::byte>>> packed;
    while (blobs.step()) {
      more = true;
      last_id = blobs.column_int64(0);
      const auto raw = blobs.column_blob_view(1);
      auto times = pack_times(decode_float64_le(raw));
      if (times.size() < raw.size()) packed.emplace_back(last_id, std::move(times));
    }
    for (const auto& [id, times] : packed) {
      to_packed.reset();
      to_packed.bind_blob(1, times).bind_int64(2, id);
      to_packed.run();
    }
  }
}

}  // namespace

void run_data_step(Connection& connection, const Migration& migration) {
  if (migration.version == 3 && migration.name == std::string_view("lab_scale"))
    pack_stored_times(connection);
}

}  // namespace hem::db
