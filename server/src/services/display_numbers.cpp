#include "services/display_numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hem::server::services {
namespace {

// printf's %.*f and %.*e (C locale: hem never sets another).
std::string fixed_digits(int decimals, double v) {
  char buffer[400];  // the widest double in fixed notation has 309 digits before the point
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}
std::string exponent_digits(int decimals, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", decimals, v);
  return buffer;
}

}  // namespace

std::string significant(double v, int digits) {
  if (!std::isfinite(v)) return "\u2013";
  if (v == 0) return "0";
  const int magnitude = static_cast<int>(std::floor(std::log10(std::abs(v))));
  if (magnitude >= 6 || magnitude < -4) return exponent_digits(digits - 1, v);
  return fixed_digits(std::min(std::max(0, digits - 1 - magnitude), 10), v);
}

std::string compact(double v, int digits) {
  if (!std::isfinite(v)) return "\u2013";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string with_uncertainty(double value, double sigma) {
  if (!std::isfinite(value)) return "\u2013";
  if (!std::isfinite(sigma) || sigma <= 0) return significant(value, 5);
  // The uncertainty's second significant digit is the last one written.
  const int place = static_cast<int>(std::floor(std::log10(sigma))) - 1;
  const int decimals = std::max(0, -place);
  if (decimals > 10) return significant(value, 5) + " \u00b1 " + significant(sigma, 2);
  const auto round = [&](double x) {
    if (place > 0) {
      const double unit = std::pow(10.0, place);
      return fixed_digits(0, std::round(x / unit) * unit);
    }
    return fixed_digits(decimals, x);
  };
  return round(value) + " \u00b1 " + round(sigma);
}

}  // namespace hem::server::services
