#pragma once
// The JSON form of a rig profile (core/include/hem/io/rig_profile.hpp; docs/formats.md, "Rig
// profiles"), as the REST API, the store and `hem import --profile-file` take it. Strict: an
// unknown key, a unit hem does not read, a mapping without its column, or a profile that cannot
// read a file (validate_rig_profile) is an InvalidInput naming the key.
//
//   {"name": "lab-rig-3", "description": "...", "kind": "timeseries" | "frf",
//    "delimiter": "," | ";" | "\t" (or "tab") | "|" | "whitespace", "decimal_separator": "." | ",",
//    "skip_lines": 0, "header_line": 0, "units_row": false,
//    "mapping": {"force": {"column": "Axial Force", "unit": "kN"},
//                "time": {"index": 1, "unit": "s"},
//                "amplitude": {"metadata": "Amplitude (mm)", "unit": "mm"}, ...},
//    "dwell_column": {"column": "Step"},
//    "metadata": {"Specimen Name": "sample"}}

#include <nlohmann/json.hpp>
#include <string_view>

#include "hem/io/rig_profile.hpp"

namespace hem::server {

// `where` names the document in messages ("request body", a file's name).
RigProfile rig_profile_from_json(const nlohmann::json& json, std::string_view where);

// Every key, defaults included; rig_profile_from_json reads it back to the same profile.
nlohmann::json rig_profile_to_json(const RigProfile& profile);

}  // namespace hem::server
