#include "hem/io/rig_import.hpp"

#include <charconv>
#include <cmath>
#include <complex>
#include <string>
#include <utility>

#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "rig_file_reader.hpp"

namespace hem {
namespace {

using rig_reading::ResolvedValue;
using rig_reading::RigFileReader;

// Periods a dwell spans, as hem-timeseries counts them (timeseries_csv.cpp): n samples of a
// uniform clock stand for n sampling intervals.
double rig_periods_spanned(const DwellSignals& dwell) {
  const std::size_t n = dwell.time_s.size();
  if (n < 2) return 0;
  const double span_s = dwell.time_s.back() - dwell.time_s.front();
  return span_s * static_cast<double>(n) / static_cast<double>(n - 1) * dwell.frequency_hz;
}

std::string rig_four_digits(double value) {
  char buffer[32];
  const auto end =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 4).ptr;
  return {buffer, end};
}

// The loss angle in radians from the loss column's value in its unit.
double rig_loss_angle_rad(double value, RigUnit unit) {
  switch (unit) {
    case RigUnit::deg:
      return units::deg_to_rad(value);
    case RigUnit::tan_delta:
      return std::atan(value);  // tan δ = k'/k, so δ = atan(tan δ) and k' = |K| sin δ
    default:
      return value;  // rad
  }
}

void rig_keep_row(RigFileReader& reader, const RigReadOptions& options,
                  std::vector<double> values) {
  auto& rows = reader.read().first_rows;
  if (rows.size() < options.first_rows) rows.push_back({reader.line(), std::move(values)});
}

void rig_require_kind(const RigProfile& profile, CsvFormat kind) {
  validate_rig_profile(profile);
  if (profile.kind != kind) {
    throw InvalidInput("profile " + quoted(profile.name) + " reads " +
                       (profile.kind == CsvFormat::timeseries ? "time series" : "FRF points") +
                       ", not " + (kind == CsvFormat::timeseries ? "time series" : "FRF points"));
  }
}

}  // namespace

std::vector<std::string_view> rig_row_columns(CsvFormat kind) {
  if (kind == CsvFormat::timeseries) {
    return {"amplitude_m", "frequency_hz", "time_s", "displacement_m", "force_n"};
  }
  return {"amplitude_m", "frequency_hz", "k_n_per_m", "k2_n_per_m"};
}

RigFileRead stream_rig_timeseries(std::istream& in, const RigProfile& profile,
                                  const DwellCallback& on_dwell, const RigReadOptions& options) {
  rig_require_kind(profile, CsvFormat::timeseries);
  RigFileReader reader(in, profile, options);
  const ResolvedValue& time = reader.value_of("time");
  const ResolvedValue& displacement = reader.value_of("displacement");
  const ResolvedValue& force = reader.value_of("force");
  const ResolvedValue& amplitude = reader.value_of("amplitude");
  const ResolvedValue& frequency = reader.value_of("frequency");
  const auto dwell_column = reader.dwell_column();
  const int time_exponent = decimal_exponent(time.unit);
  const int displacement_exponent = decimal_exponent(displacement.unit);
  const int force_exponent = decimal_exponent(force.unit);

  DwellSignals dwell;
  bool dwell_open = false;
  std::size_t last_line = 0;
  std::string dwell_text;  // the dwell column's text of the open dwell

  const auto finish_dwell = [&] {
    const double periods = rig_periods_spanned(dwell);
    if (periods < options.min_periods * (1 - 1e-9)) {
      reader.fail_at(last_line, *time.column,
                     "the dwell of lines " + std::to_string(dwell.first_line) + "-" +
                         std::to_string(last_line) + " (" +
                         format_number_scaled(dwell.amplitude_m, kMmToM) + " mm, " +
                         format_number(dwell.frequency_hz) + " Hz) spans " +
                         rig_four_digits(periods) + " periods; at least " +
                         format_number(options.min_periods) + " are needed");
    }
    const std::size_t samples = dwell.time_s.size();
    on_dwell(std::move(dwell));
    dwell = DwellSignals{};
    dwell.time_s.reserve(samples);
    dwell.displacement_m.reserve(samples);
    dwell.force_n.reserve(samples);
  };

  while (reader.next_row()) {
    const double amplitude_m = reader.positive_value(amplitude);
    const double frequency_hz = reader.positive_value(frequency);
    bool new_dwell = !dwell_open;
    if (dwell_column) {
      const std::string_view text = reader.field(*dwell_column);
      if (dwell_open && text != dwell_text) new_dwell = true;
      if (!new_dwell && (amplitude_m != dwell.amplitude_m || frequency_hz != dwell.frequency_hz)) {
        const bool amplitude_changed = amplitude_m != dwell.amplitude_m;
        reader.fail(*(amplitude_changed ? amplitude : frequency).column,
                    std::string(amplitude_changed ? "the amplitude" : "the frequency") +
                        " changes within the dwell " + quoted(dwell_text) + " of " +
                        reader.column_label(*dwell_column) + " that began at line " +
                        std::to_string(dwell.first_line) +
                        " (a dwell's amplitude and frequency are its command: one each)");
      }
      if (new_dwell) dwell_text = text;
    } else if (dwell_open &&
               (amplitude_m != dwell.amplitude_m || frequency_hz != dwell.frequency_hz)) {
      new_dwell = true;
    }
    if (new_dwell) {
      if (dwell_open) finish_dwell();
      dwell.amplitude_m = amplitude_m;
      dwell.frequency_hz = frequency_hz;
      dwell.first_line = reader.line();
      dwell_open = true;
    }
    const double time_s = reader.number(*time.column, time_exponent);
    if (!dwell.time_s.empty() && !(time_s > dwell.time_s.back())) {
      reader.fail(*time.column, "time " + excerpt(reader.field(*time.column), 40) + " (" +
                                    format_number(time_s) + " s) is not after the previous row's " +
                                    format_number(dwell.time_s.back()) +
                                    " s (time must increase strictly within a dwell)");
    }
    const double displacement_m = reader.number(*displacement.column, displacement_exponent);
    const double force_n = reader.number(*force.column, force_exponent);
    dwell.time_s.push_back(time_s);
    dwell.displacement_m.push_back(displacement_m);
    dwell.force_n.push_back(force_n);
    last_line = reader.line();
    if (reader.read().first_rows.size() < options.first_rows) {
      rig_keep_row(reader, options, {amplitude_m, frequency_hz, time_s, displacement_m, force_n});
    }
  }
  if (dwell_open) finish_dwell();
  return std::move(reader.read());
}

RigFrf read_rig_frf(std::istream& in, const RigProfile& profile, const RigReadOptions& options) {
  rig_require_kind(profile, CsvFormat::frf);
  RigFileReader reader(in, profile, options);
  const ResolvedValue& amplitude = reader.value_of("amplitude");
  const ResolvedValue& frequency = reader.value_of("frequency");
  const bool polar = profile.modulus.has_value();
  const ResolvedValue& first = reader.value_of(polar ? "modulus" : "k");
  const ResolvedValue& second = reader.value_of(polar ? "loss" : "k2");

  RigFrf result;
  while (reader.next_row()) {
    FrfPoint point;
    point.amplitude_m = reader.positive_value(amplitude);
    point.frequency_hz = reader.positive_value(frequency);
    if (polar) {
      const double modulus = reader.value(first);
      if (modulus < 0)
        reader.fail(*first.column, quoted(reader.field(*first.column)) + " is negative");
      point.stiffness_n_per_m =
          std::polar(modulus, rig_loss_angle_rad(reader.value(second), second.unit));
    } else {
      point.stiffness_n_per_m = {reader.value(first), reader.value(second)};
    }
    if (reader.read().first_rows.size() < options.first_rows) {
      rig_keep_row(reader, options,
                   {point.amplitude_m, point.frequency_hz, point.stiffness_n_per_m.real(),
                    point.stiffness_n_per_m.imag()});
    }
    result.points.push_back(std::move(point));
  }
  result.file = std::move(reader.read());
  return result;
}

}  // namespace hem
