#pragma once
// The five dynamic properties of Eq. (1): K* = K (cos phi + j sin phi) = k + j k' = k + j w b.

#include <complex>

namespace hem {

struct DynamicProperties {
  double modulus_n_per_m = 0;     // K = |K*|
  double inphase_n_per_m = 0;     // k = Re K* (storage stiffness)
  double quadrature_n_per_m = 0;  // k' = Im K* (loss stiffness)
  double loss_angle_rad = 0;      // phi = arg K*, in (-pi, pi]; exceeds pi/2 where k < 0
  double damping_ns_per_m = 0;    // b = k' / w (equivalent viscous damping)
};

DynamicProperties dynamic_properties(std::complex<double> stiffness_n_per_m, double frequency_hz);

}  // namespace hem
