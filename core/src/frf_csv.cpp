#include "hem/frf_csv.hpp"

#include <charconv>
#include <cmath>

#include "hem/dynamic_properties.hpp"
#include "hem/error.hpp"
#include "hem/units.hpp"

namespace hem {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc{}) throw NumericalFailure("cannot format a number");
  return {buffer, end};
}

void write_frf_csv(std::ostream& out, const std::vector<FrfPoint>& rows,
                   const FrfCsvOptions& options) {
  out << "# hem-frf v1\n";
  for (const auto& [key, value] : options.metadata)
    out << "# " << key << ": " << value << '\n';
  out << "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm";
  if (options.derived_properties) out << ",modulus_n_per_mm,loss_angle_deg,damping_ns_per_mm";
  for (const auto& column : options.extra_columns)
    out << ',' << column;
  out << '\n';
  for (const auto& row : rows) {
    const auto props = dynamic_properties(row.stiffness_n_per_m, row.frequency_hz);
    out << format_number(units::m_to_mm(row.amplitude_m)) << ',' << format_number(row.frequency_hz)
        << ',' << format_number(units::n_per_m_to_n_per_mm(props.inphase_n_per_m)) << ','
        << format_number(units::n_per_m_to_n_per_mm(props.quadrature_n_per_m));
    if (options.derived_properties) {
      out << ',' << format_number(units::n_per_m_to_n_per_mm(props.modulus_n_per_m)) << ','
          << format_number(units::rad_to_deg(props.loss_angle_rad)) << ','
          << format_number(units::ns_per_m_to_ns_per_mm(props.damping_ns_per_m));
    }
    for (const auto& column : options.extra_columns) {
      const auto it = row.extra.find(column);
      if (it == row.extra.end()) {
        throw InvalidInput("row at " + format_number(row.frequency_hz) + " Hz has no value for " +
                           column);
      }
      out << ',' << format_number(it->second);
    }
    out << '\n';
  }
}

}  // namespace hem
