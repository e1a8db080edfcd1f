#pragma once
// The virtual test rig: the paper's sine-dwell protocol (Table 3) run on the time-domain model
// with whatever effects the parameters carry, transducer noise and sample-to-sample scatter.
// Every run is reproducible from its seed.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"
#include "hem/model/time_domain.hpp"

namespace hem {

struct DwellPlan {
  double amplitude_m = 0;
  double frequency_hz = 0;
};

// "paper-table3" (Case 1 then Case 2), "case1" (2-50 Hz step 2 at 0.4, 0.6, 0.8, 1.0 mm),
// "case2" (20-200 Hz step 5 at 0.05, 0.10 mm). Throws InvalidInput naming the valid ones.
std::vector<DwellPlan> protocol(std::string_view name);

// Every (amplitude, frequency) pair of two lists, amplitude-major like the paper's protocol.
std::vector<DwellPlan> protocol_grid(std::span<const double> amplitudes_m,
                                     std::span<const double> frequencies_hz);

struct RigOptions {
  // White noise on force and on displacement, as a fraction of each signal's RMS (0.1-2 % is
  // typical of an elastomer test rig).
  double noise_rel = 0;
  // Correlation of that noise from sample to sample, an AR(1) coefficient in [0, 1) (0: white;
  // an anti-alias filter or a bridge amplifier's bandwidth makes it coloured).
  double noise_ar1 = 0;
  // The force channel's offset and its linear drift over each dwell, N (a load cell's zero and
  // its warming; the estimate of K* fits and removes both).
  double force_offset_n = 0;
  double force_drift_n = 0;
  // The drive's distortion: harmonics in the displacement are time_domain.drive_harmonics; a
  // drift of the mount through the test is the parameters' test_drift (each dwell is run on
  // the mount as it is at its place in the plan).
  // Sample-to-sample scatter: kr, br, Ap, Ku and Df each multiplied by (1 + scatter_rel N(0,1))
  // once per run (the paper tested two samples of every configuration).
  double scatter_rel = 0;
  // Seeds the scatter and the noise; dwell i draws from its own stream, so a dwell's noise does
  // not depend on the dwells before it.
  std::uint64_t seed = 1;
  // Settling, sampling (samples_per_period = points per period, recorded_periods = periods)
  // and integration of each dwell.
  TimeDomainOptions time_domain;
};

struct RigRun {
  MountParams truth;  // the parameters the dwells were made with (after scatter)
  std::vector<DwellSignals> dwells;
  std::vector<TimeDomainSummary> settling;  // one per dwell
  int unsettled_dwells = 0;                 // dwells whose steady state missed the tolerance
};

RigRun run_rig(const MountParams& params, std::span<const DwellPlan> plan,
               const RigOptions& options = {});

// The scatter step alone: the parameters of one sample drawn around `params`.
MountParams scattered(const MountParams& params, double scatter_rel, std::uint64_t seed);

}  // namespace hem
