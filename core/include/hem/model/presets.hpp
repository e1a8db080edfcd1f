#pragma once
// The paper's samples (Fan & Lu 2007, Tables 1, 2 and 4) as ready-made parameter sets.
// Values are the paper's printed ones; tests check them against tests/data/fan-lu-2007.json.

#include <span>
#include <string_view>

#include "hem/model/params.hpp"

namespace hem {

// Sample kinds of the paper's Table 2 (ids as in docs/effects.md).
enum class MountKind {
  rubber,
  inertia_track,
  orifice,
  orifice_plate,
  track_decoupler,
  track_decoupler_plate
};

std::string_view to_string(MountKind kind);
MountKind mount_kind_from_string(std::string_view id);  // throws InvalidInput

struct Preset {
  std::string_view name;         // e.g. "inertia-track-216"
  std::string_view description;  // what sample of the paper it is
  MountKind kind;
  MountParams params;
};

// Every preset, in a stable order.
std::span<const Preset> presets();

// The preset called `name` (aliases: "sample1" for "inertia-track-216"); throws NotFound with
// the list of valid names.
const Preset& preset(std::string_view name);

}  // namespace hem
