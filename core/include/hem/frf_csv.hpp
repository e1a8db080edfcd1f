#pragma once
// Writing hem-frf v1 (interfaces.md): dynamic-stiffness points in display units, numbers in
// the shortest form that reads back to the same double.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "hem/measurement.hpp"

namespace hem {

struct FrfCsvOptions {
  // `# key: value` metadata lines written after `# hem-frf v1`.
  std::vector<std::pair<std::string, std::string>> metadata;
  // Also write modulus_n_per_mm, loss_angle_deg and damping_ns_per_mm.
  bool derived_properties = true;
  // Extra columns from FrfPoint::extra, in this order (each point must have them all).
  std::vector<std::string> extra_columns;
};

void write_frf_csv(std::ostream& out, const std::vector<FrfPoint>& points,
                   const FrfCsvOptions& options = {});

// Shortest decimal text that parses back to exactly `value` (C locale).
std::string format_number(double value);

}  // namespace hem
