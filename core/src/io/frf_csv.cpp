#include "hem/io/frf_csv.hpp"

#include <charconv>
#include <cmath>
#include <complex>
#include <optional>

#include "hem/io/csv_safety.hpp"
#include "hem/io/text.hpp"
#include "hem/measurement/dynamic_properties.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

static_assert(units::mm_to_m(1.0) == 1e-3 && units::n_per_mm_to_n_per_m(1.0) == 1e3 &&
              units::ns_per_mm_to_ns_per_m(1.0) == 1e3);

double required(const std::optional<double>& value, const FrfPoint& point, const char* column) {
  if (!value) {
    throw InvalidInput("the point at " + format_number(units::m_to_mm(point.amplitude_m)) +
                       " mm, " + format_number(point.frequency_hz) + " Hz has no value for " +
                       column);
  }
  return *value;
}

}  // namespace

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc{}) throw NumericalFailure("cannot format a number");
  return {buffer, end};
}

std::string format_number_scaled(double value, int decimal_exponent) {
  if (decimal_exponent == 0 || !std::isfinite(value) || value == 0) return format_number(value);
  // The shortest round-trip digits of `value`, "-d.ddde+XX"; only the exponent changes.
  char buffer[32];
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific);
  if (ec != std::errc{}) throw NumericalFailure("cannot format a number");
  std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
  const std::string_view sign = text.front() == '-' ? "-" : "";
  text.remove_prefix(sign.size());
  const auto e = text.find('e');
  const std::string_view first_digit = text.substr(0, 1);
  const std::string_view more_digits = e > 1 ? text.substr(2, e - 2) : std::string_view{};
  std::string_view exponent_text = text.substr(e + 1);
  if (exponent_text.front() == '+') exponent_text.remove_prefix(1);
  int exponent = 0;
  std::from_chars(exponent_text.data(), exponent_text.data() + exponent_text.size(), exponent);
  exponent -= decimal_exponent;
  const auto more_count = static_cast<int>(more_digits.size());

  // Plain decimal: the decimal point lands `exponent` digits after the first digit.
  std::string fixed(sign);
  if (exponent >= more_count) {
    fixed.append(first_digit).append(more_digits);
    fixed.append(static_cast<std::size_t>(exponent - more_count), '0');
  } else if (exponent >= 0) {
    const auto split = static_cast<std::size_t>(exponent);
    fixed.append(first_digit).append(more_digits.substr(0, split));
    fixed.push_back('.');
    fixed.append(more_digits.substr(split));
  } else {
    fixed.append("0.");
    fixed.append(static_cast<std::size_t>(-exponent - 1), '0');
    fixed.append(first_digit).append(more_digits);
  }
  // The same scientific form as std::to_chars: at least two exponent digits.
  std::string scientific(sign);
  scientific.append(first_digit);
  if (!more_digits.empty()) scientific.append(".").append(more_digits);
  scientific.append(exponent < 0 ? "e-" : "e+");
  char magnitude[16];
  const int absolute = exponent < 0 ? -exponent : exponent;
  if (absolute < 10) scientific.push_back('0');
  scientific.append(magnitude,
                    std::to_chars(magnitude, magnitude + sizeof magnitude, absolute).ptr);
  // std::to_chars prefers the plain form on a tie, and so do we.
  return fixed.size() <= scientific.size() ? fixed : scientific;
}

void write_frf_csv(std::ostream& out, const std::vector<FrfPoint>& rows,
                   const FrfCsvOptions& options) {
  out << "# hem-frf v1\n";
  for (const auto& [key, value] : options.metadata)
    out << csv_safe_line("# " + key + ": " + value) << '\n';
  out << "amplitude_mm,frequency_hz,k_n_per_mm,k2_n_per_mm";
  if (options.derived_properties) out << ",modulus_n_per_mm,loss_angle_deg,damping_ns_per_mm";
  if (options.uncertainty_columns) out << ",k_uncertainty_n_per_mm,k2_uncertainty_n_per_mm";
  if (options.thd_column) out << ",thd";
  if (options.n_periods_column) out << ",n_periods";
  for (const auto& column : options.extra_columns)
    out << ',' << csv_safe_cell(column);
  out << '\n';
  for (const auto& row : rows) {
    const auto props = dynamic_properties(row.stiffness_n_per_m, row.frequency_hz);
    out << format_number_scaled(row.amplitude_m, kMmToM) << ',' << format_number(row.frequency_hz)
        << ',' << format_number_scaled(props.inphase_n_per_m, kNPerMmToNPerM) << ','
        << format_number_scaled(props.quadrature_n_per_m, kNPerMmToNPerM);
    if (options.derived_properties) {
      out << ',' << format_number_scaled(props.modulus_n_per_m, kNPerMmToNPerM) << ','
          << format_number(units::rad_to_deg(props.loss_angle_rad)) << ','
          << format_number_scaled(props.damping_ns_per_m, kNPerMmToNPerM);
    }
    if (options.uncertainty_columns) {
      out << ','
          << format_number_scaled(
                 required(row.k_uncertainty_n_per_m, row, "k_uncertainty_n_per_mm"), kNPerMmToNPerM)
          << ','
          << format_number_scaled(
                 required(row.k2_uncertainty_n_per_m, row, "k2_uncertainty_n_per_mm"),
                 kNPerMmToNPerM);
    }
    if (options.thd_column) out << ',' << format_number(required(row.thd, row, "thd"));
    if (options.n_periods_column) {
      out << ',' << format_number(required(row.n_periods, row, "n_periods"));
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

FrfCsv read_frf_csv(std::istream& in, const FrfCsvReadOptions& options) {
  CsvReader reader(in, options.csv);
  const std::size_t amplitude = reader.require_column("amplitude_mm");
  const std::size_t frequency = reader.require_column("frequency_hz");
  const auto k = reader.find_column("k_n_per_mm");
  const auto k2 = reader.find_column("k2_n_per_mm");
  const auto modulus = reader.find_column("modulus_n_per_mm");
  const auto loss_angle = reader.find_column("loss_angle_deg");
  const bool polar_form = !(k && k2);
  if (polar_form && !(modulus && loss_angle)) {
    const char* missing = !k ? "k_n_per_mm" : "k2_n_per_mm";
    if (!k && !k2 && (modulus || loss_angle)) {
      missing = !modulus ? "modulus_n_per_mm" : "loss_angle_deg";
    }
    throw InvalidInput("line " + std::to_string(reader.header().line) +
                       " (header row): missing column '" + missing +
                       "' (a hem-frf file gives k_n_per_mm and k2_n_per_mm, or "
                       "modulus_n_per_mm and loss_angle_deg)");
  }
  const auto thd = reader.find_column("thd");
  const auto n_periods = reader.find_column("n_periods");
  const auto k_uncertainty = reader.find_column("k_uncertainty_n_per_mm");
  const auto k2_uncertainty = reader.find_column("k2_uncertainty_n_per_mm");
  std::vector<std::pair<std::string, std::size_t>> extra;
  for (const auto& name : options.extra_columns) {
    extra.emplace_back(name, reader.require_column(name));
  }

  const auto non_negative = [&reader](std::size_t column, int decimal_exponent) {
    const double value = reader.number(column, decimal_exponent);
    if (value < 0) reader.fail(column, quoted(reader.field(column)).append(" is negative"));
    return value;
  };

  FrfCsv result{.header = reader.header(), .points = {}};
  while (reader.next_row()) {
    FrfPoint point;
    point.amplitude_m = reader.positive_number(amplitude, kMmToM);
    point.frequency_hz = reader.positive_number(frequency);
    if (polar_form) {
      point.stiffness_n_per_m = std::polar(non_negative(*modulus, kNPerMmToNPerM),
                                           units::deg_to_rad(reader.number(*loss_angle)));
    } else {
      point.stiffness_n_per_m = {reader.number(*k, kNPerMmToNPerM),
                                 reader.number(*k2, kNPerMmToNPerM)};
    }
    if (thd) point.thd = non_negative(*thd, 0);
    if (n_periods) {
      point.n_periods = reader.number(*n_periods);
      if (*point.n_periods < 2) {
        reader.fail(*n_periods,
                    quoted(reader.field(*n_periods)).append(" periods: a point needs at least 2"));
      }
    }
    if (k_uncertainty) point.k_uncertainty_n_per_m = non_negative(*k_uncertainty, kNPerMmToNPerM);
    if (k2_uncertainty) {
      point.k2_uncertainty_n_per_m = non_negative(*k2_uncertainty, kNPerMmToNPerM);
    }
    for (const auto& [name, column] : extra)
      point.extra[name] = reader.number(column);
    result.points.push_back(std::move(point));
  }
  return result;
}

}  // namespace hem
