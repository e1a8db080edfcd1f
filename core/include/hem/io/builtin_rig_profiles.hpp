#pragma once
// The rig profiles hem ships, written after the exports of three programs test labs use
// (docs/formats.md, "Rig profiles", says which conventions each follows): an MTS TestSuite-style
// CSV export of one dwell, an Instron WaveMatrix-style CSV export of a whole test, an LMS
// Test.Lab-style FRF export with semicolons and decimal commas. They are modelled on public
// descriptions of those exports, not copies of them. A lab's own profiles are stored by name
// beside them (db); these are read-only, and a copy under another name can be changed.

#include <span>

#include "hem/io/rig_profile.hpp"

namespace hem {

std::span<const RigProfile> builtin_rig_profiles();

}  // namespace hem
