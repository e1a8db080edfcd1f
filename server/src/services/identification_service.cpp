#include "services/identification_service.hpp"

#include <span>

#include "hem/support/error.hpp"
#include "hem_server/identify_json.hpp"
#include "services/not_identifiable.hpp"

namespace hem::server::services {

IdentificationOutcome identify_measurement(IdentificationRequest request) {
  if (request.points.empty()) throw InvalidInput(request.name + ": no data points");
  IdentificationSample sample;
  sample.name = request.name;
  sample.known = request.known;
  sample.points = average_repeated_points(request.points);
  const std::vector<FrfPoint> rubber = average_repeated_points(request.rubber_points);
  IdentifyOptions options;
  options.global_fit = request.global_fit;
  if (!request.describing_function_correction) options.time_domain_passes = 0;
  for (auto& track : request.tracks) {
    if (track.points.empty()) throw InvalidInput(track.name + ": no data points");
    track.points = average_repeated_points(track.points);
  }
  IdentificationOutcome outcome;
  try {
    outcome.report = request.tracks.empty()
                         ? identify(std::span(&sample, 1), rubber, options)
                         : identify_with_track(request.tracks, sample, rubber, options);
  } catch (const NotFound& e) {  // no fixed point Q in the data
    throw NotIdentifiable(e.what());
  } catch (const NumericalFailure& e) {
    throw NotIdentifiable(e.what());
  }
  outcome.json = identification_json(outcome.report.samples.back(), outcome.report);
  outcome.point_count = sample.points.size();
  return outcome;
}

}  // namespace hem::server::services
