#pragma once
// Which rig profile a file was written for, where the file tells: the profile's column names on
// one of its first lines, split by the profile's delimiter, the metadata it reads there, and a
// first data row that reads with its decimal separator and units. A profile that maps columns
// by position only is never detected (nothing in the file names it).

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/io/rig_profile.hpp"

namespace hem {

// How a profile fares on the start of a file (its first MiB): it reads its header and first row;
// or it finds its header row there and then fails (`error` says where: the file is nearly the
// profile's, a wrong unit, a bad first row); or it finds no header row of its own.
struct RigProfileTrial {
  bool reads = false;
  bool header_found = false;
  std::string error;
};
std::vector<RigProfileTrial> try_rig_profiles(std::string_view text,
                                              std::span<const RigProfile> profiles);

// The indices of the profiles that read the start of `text` (its first MiB) without an error,
// in the order given.
std::vector<std::size_t> matching_rig_profiles(std::string_view text,
                                               std::span<const RigProfile> profiles);

// The index of the one profile that matches; nullopt when none does or several do.
std::optional<std::size_t> detect_profile(std::string_view text,
                                          std::span<const RigProfile> profiles);

}  // namespace hem
