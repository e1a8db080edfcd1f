#pragma once
// JSON of an identification (docs/formats.md, `hem identify --json`): the stable keys
// fn_hz, Ku_n_per_m5, Ap_m2, kr_n_per_m, br_ns_per_m, k_inf_n_per_m, Df, li_equivalent_m and
// `uncertainty`, with the pim, pim_corrected and global_fit sections. Shared by the command line
// and POST /api/samples/{id}/identify, so both give the same document.

#include <nlohmann/json.hpp>

#include "hem/identification/identify.hpp"

namespace hem::server {

nlohmann::json identification_json(const SampleIdentification& sample,
                                   const IdentificationReport& report);

}  // namespace hem::server
