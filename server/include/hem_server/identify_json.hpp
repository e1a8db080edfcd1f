#pragma once
// JSON of an identification (docs/formats.md, `hem identify --json`): the stable keys
// fn_hz, Ku_n_per_m5, Ap_m2, kr_n_per_m, br_ns_per_m, k_inf_n_per_m, Df, li_equivalent_m and
// `uncertainty`, with the pim, pim_corrected and global_fit sections. Shared by the command line
// and POST /api/samples/{id}/identify, so both give the same document.

#include <nlohmann/json.hpp>

#include "hem/identification/decoupler_fit.hpp"
#include "hem/identification/identify.hpp"

namespace hem::server {

nlohmann::json identification_json(const SampleIdentification& sample,
                                   const IdentificationReport& report);

// `units` (each stable key's SI unit) and `display` (each as a person reads it, "kr = 217.84 ±
// 0.52 N/mm", what `hem identify` prints) from the stable keys' values and `uncertainty`; called
// again wherever those are replaced (a decoupler fit's).
void add_units_and_display(nlohmann::json& out);

// The `decoupler` section: the membrane's parameters (value, uncertainty, fitted, determined,
// note), its resonance, the chi-square with and without it, and where the type 1 parameters
// came from (`type1_source`: "type1_params", "track_sample" or "this_sample").
nlohmann::json decoupler_json(const DecouplerIdentification& fit, const std::string& type1_source);

}  // namespace hem::server
