#pragma once
// Every model term's definition (internal to hem_core): one function per file of this folder.
// registry.cpp lists them in catalogue order.

#include "hem/model/model_term.hpp"

namespace hem::effects {

const ModelTerm& rubber_viscoelasticity_term();
const ModelTerm& drive_point_mass_term();
const ModelTerm& lower_chamber_compliance_term();
const ModelTerm& turbulent_track_flow_term();
const ModelTerm& chamber_wall_damping_term();
const ModelTerm& decoupler_term();
const ModelTerm& entrained_air_term();
const ModelTerm& force_sensor_lag_term();
const ModelTerm& channel_filter_term();
const ModelTerm& rubber_amplitude_softening_term();
const ModelTerm& test_drift_term();

}  // namespace hem::effects
