#pragma once
// SI inside, display units (mm, mm², N/mm, N·s/mm, degrees, GN/m⁵) only at the edges.
// These helpers are the only place the conversion factors are written.

#include <numbers>

namespace hem::units {

inline constexpr double kPi = std::numbers::pi;

constexpr double mm_to_m(double mm) {
  return mm * 1e-3;
}
constexpr double m_to_mm(double m) {
  return m * 1e3;
}
constexpr double mm2_to_m2(double mm2) {
  return mm2 * 1e-6;
}
constexpr double m2_to_mm2(double m2) {
  return m2 * 1e6;
}
constexpr double n_per_mm_to_n_per_m(double v) {
  return v * 1e3;
}
constexpr double n_per_m_to_n_per_mm(double v) {
  return v * 1e-3;
}
constexpr double ns_per_mm_to_ns_per_m(double v) {
  return v * 1e3;
}
constexpr double ns_per_m_to_ns_per_mm(double v) {
  return v * 1e-3;
}
constexpr double gn_per_m5_to_n_per_m5(double v) {
  return v * 1e9;
}
constexpr double n_per_m5_to_gn_per_m5(double v) {
  return v * 1e-9;
}
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}
constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double hz_to_rad_per_s(double hz) {
  return 2.0 * kPi * hz;
}
constexpr double rad_per_s_to_hz(double w) {
  return w / (2.0 * kPi);
}

}  // namespace hem::units
