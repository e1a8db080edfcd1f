#pragma once
// Identifying one sample, for `hem identify` and POST /api/samples/{id}/identify alike: the
// faces read their inputs (a file, the store) and print the outcome; what is computed, and from
// which points, is decided here once.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hem/identification/decoupler_fit.hpp"
#include "hem/identification/identify.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"

namespace hem::server::services {

// The inertia-track samples an identification may average (REST track_sample_ids, hem identify
// --track): the paper's three, with room; each is identified whole.
inline constexpr std::size_t kMaxTrackSamples = 10;

struct IdentificationRequest {
  std::string name;  // the sample's name or file: in the report
  PartialMountParams known;
  std::vector<FrfPoint> points;         // as measured: repeated dwells are averaged here
  std::vector<FrfPoint> rubber_points;  // the main-rubber-only mount's, or empty
  // Identified inertia-track mounts of the same rubber and chamber: an orifice then takes Ku and
  // Ap from them, the paper's way (identify_with_track); empty: the sample alone.
  std::vector<IdentificationSample> tracks;
  bool global_fit = true;
  // The describing-function correction of the global fit (`hem identify --no-time-domain`
  // turns it off).
  bool describing_function_correction = true;
  // Also fit a decoupler membrane (a type 2 or 3 mount) on top of the type 1 parameters: those
  // in `type1` when the lab has them, else the first track's identification, else the sample's
  // own.
  bool fit_decoupler = false;
  MembraneForm decoupler_form = MembraneForm::any;  // the membrane's forms tried
  std::optional<MountParams> type1;
};

struct IdentificationOutcome {
  IdentificationReport report;  // with tracks: the tracks first, the sample last
  nlohmann::json json;          // the sample's, as `hem identify --json` prints it
  std::size_t point_count = 0;  // after averaging
  std::optional<DecouplerIdentification> decoupler;  // with fit_decoupler
  // The model to store: the decoupler fit's where there is one, else the sample's best.
  MountParams best;
  std::string best_label;  // "identified (global_fit)", "identified (decoupler fit)", ...
};

// Throws InvalidInput for missing data or geometry, NotIdentifiable (with the method's reason)
// where the paper's method cannot take the data.
IdentificationOutcome identify_measurement(IdentificationRequest request);

}  // namespace hem::server::services
