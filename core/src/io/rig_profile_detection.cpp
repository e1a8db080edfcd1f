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

RigProfileTrial rig_detection_try(std::string_view start, const RigProfile& profile) {
  RigProfileTrial trial;
  if (!rig_detection_names_a_column(profile)) return trial;
  try {
    validate_rig_profile(profile);
  } catch (const InvalidInput& e) {
    trial.error = e.what();
    return trial;
  }
  try {
    std::istringstream in{std::string(start)};
    RigReadOptions options;
    rig_reading::RigFileReader reader(in, profile, options, &trial.header_found);
    if (!reader.next_row()) {
      trial.error = "line " + std::to_string(reader.line() + 1) + ": no data row after the header";
      return trial;
    }
    for (const auto& q : mapped_quantities(profile)) {
      if (*q.source && (*q.source)->column) (void)reader.value(reader.value_of(q.key));
    }
    trial.reads = true;
  } catch (const InvalidInput& e) {
    trial.error = e.what();
  }
  return trial;
}

std::string_view rig_detection_start(std::string_view text) {
  if (text.size() <= kRigDetectionBytes) return text;
  std::string_view start = text.substr(0, kRigDetectionBytes);
  // Whole lines only: a row cut in two would not read.
  if (const auto last = start.rfind('\n'); last != std::string_view::npos)
    start = start.substr(0, last + 1);
  return start;
}

}  // namespace

std::vector<RigProfileTrial> try_rig_profiles(std::string_view text,
                                              std::span<const RigProfile> profiles) {
  const std::string_view start = rig_detection_start(text);
  std::vector<RigProfileTrial> trials;
  for (const auto& profile : profiles)
    trials.push_back(rig_detection_try(start, profile));
  return trials;
}

std::vector<std::size_t> matching_rig_profiles(std::string_view text,
                                               std::span<const RigProfile> profiles) {
  const auto trials = try_rig_profiles(text, profiles);
  std::vector<std::size_t> matches;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i].reads) matches.push_back(i);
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
