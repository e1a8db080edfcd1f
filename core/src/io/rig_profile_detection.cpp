#include "hem/io/rig_profile_detection.hpp"

#include <sstream>
#include <string>

#include "hem/support/error.hpp"
#include "rig_file_reader.hpp"

namespace hem {
namespace {

// A file's start is enough to tell its profile: the header block and a first row.
constexpr std::size_t kRigDetectionBytes = std::size_t{1} << 20;

bool rig_detection_names_a_column(const RigProfile& profile) {
  for (const auto& q : mapped_quantities(profile)) {
    if (*q.source && (*q.source)->column && !(*q.source)->column->name.empty()) return true;
  }
  return false;
}

// Whether the profile reads the header and the first data row of `start` without an error.
bool rig_detection_reads_the_start(std::string_view start, const RigProfile& profile) {
  if (!rig_detection_names_a_column(profile)) return false;
  try {
    validate_rig_profile(profile);
    std::istringstream in{std::string(start)};
    RigReadOptions options;
    rig_reading::RigFileReader reader(in, profile, options);
    if (!reader.next_row()) return false;
    for (const auto& q : mapped_quantities(profile)) {
      if (*q.source && (*q.source)->column) (void)reader.value(reader.value_of(q.key));
    }
    return true;
  } catch (const InvalidInput&) {
    return false;
  }
}

}  // namespace

std::vector<std::size_t> matching_rig_profiles(std::string_view text,
                                               std::span<const RigProfile> profiles) {
  std::string_view start = text;
  if (start.size() > kRigDetectionBytes) {
    start = start.substr(0, kRigDetectionBytes);
    // Whole lines only: a row cut in two would not read.
    if (const auto last = start.rfind('\n'); last != std::string_view::npos)
      start = start.substr(0, last + 1);
  }
  std::vector<std::size_t> matches;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    if (rig_detection_reads_the_start(start, profiles[i])) matches.push_back(i);
  }
  return matches;
}

std::optional<std::size_t> detect_profile(std::string_view text,
                                          std::span<const RigProfile> profiles) {
  const auto matches = matching_rig_profiles(text, profiles);
  if (matches.size() != 1) return std::nullopt;
  return matches.front();
}

}  // namespace hem
