#include "hem/measurement/dynamic_properties.hpp"

#include <cmath>

#include "hem/support/units.hpp"

namespace hem {

DynamicProperties dynamic_properties(std::complex<double> stiffness_n_per_m, double frequency_hz) {
  const double omega = units::hz_to_rad_per_s(frequency_hz);
  return {
      .modulus_n_per_m = std::abs(stiffness_n_per_m),
      .inphase_n_per_m = stiffness_n_per_m.real(),
      .quadrature_n_per_m = stiffness_n_per_m.imag(),
      .loss_angle_rad = std::arg(stiffness_n_per_m),
      .damping_ns_per_m = stiffness_n_per_m.imag() / omega,
  };
}

}  // namespace hem
