#include "hem/io/timeseries_csv.hpp"

#include <charconv>
#include <string>
#include <string_view>
#include <utility>

#include "hem/io/csv_safety.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

static_assert(units::mm_to_m(1.0) == 1e-3);

constexpr std::string_view kColumns = "amplitude_mm,frequency_hz,time_s,displacement_mm,force_n";

// Periods a dwell spans. Each of the n samples stands for one sampling interval, so n samples
// of 32 per period cover n/32 periods: the span from first to last sample is stretched by
// n/(n-1). A single sample spans nothing.
double periods_spanned(const DwellSignals& dwell) {
  const std::size_t n = dwell.time_s.size();
  if (n < 2) return 0;
  const double span_s = dwell.time_s.back() - dwell.time_s.front();
  return span_s * static_cast<double>(n) / static_cast<double>(n - 1) * dwell.frequency_hz;
}

// A number for a message: four significant digits hide the rounding of the time column.
std::string four_digits(double value) {
  char buffer[32];
  const auto end =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 4).ptr;
  return {buffer, end};
}

}  // namespace

CsvHeader stream_timeseries_csv(std::istream& in, const DwellCallback& on_dwell,
                                const TimeseriesCsvReadOptions& options) {
  CsvReader reader(in, options.csv);
  const std::size_t amplitude = reader.require_column("amplitude_mm");
  const std::size_t frequency = reader.require_column("frequency_hz");
  const std::size_t time = reader.require_column("time_s");
  const std::size_t displacement = reader.require_column("displacement_mm");
  const std::size_t force = reader.require_column("force_n");

  DwellSignals dwell;
  bool dwell_open = false;
  std::size_t last_line = 0;
  std::size_t expected_samples = 0;  // of the previous dwell: dwells of one file are alike
  // The key text of the previous row: equal text is an equal key, without parsing it again.
  std::string amplitude_text, frequency_text;

  const auto finish_dwell = [&] {
    const double periods = periods_spanned(dwell);
    // The relative tolerance keeps an exact 2-period dwell (time rounded in the file) valid.
    if (periods < options.min_periods * (1 - 1e-9)) {
      reader.fail_at(
          last_line, time,
          "the dwell of lines " + std::to_string(dwell.first_line) + "-" +
              std::to_string(last_line) + " (" + format_number_scaled(dwell.amplitude_m, kMmToM) +
              " mm, " + format_number(dwell.frequency_hz) + " Hz) spans " + four_digits(periods) +
              " periods; at least " + format_number(options.min_periods) + " are needed");
    }
    expected_samples = dwell.time_s.size();
    on_dwell(std::move(dwell));
    dwell = DwellSignals{};
  };

  while (reader.next_row()) {
    const std::string_view amplitude_field = reader.field(amplitude);
    const std::string_view frequency_field = reader.field(frequency);
    if (!dwell_open || amplitude_field != amplitude_text || frequency_field != frequency_text) {
      const double amplitude_m = reader.positive_number(amplitude, kMmToM);
      const double frequency_hz = reader.positive_number(frequency);
      amplitude_text = amplitude_field;
      frequency_text = frequency_field;
      if (!dwell_open || amplitude_m != dwell.amplitude_m || frequency_hz != dwell.frequency_hz) {
        if (dwell_open) finish_dwell();
        dwell.amplitude_m = amplitude_m;
        dwell.frequency_hz = frequency_hz;
        dwell.first_line = reader.line();
        dwell.time_s.reserve(expected_samples);
        dwell.displacement_m.reserve(expected_samples);
        dwell.force_n.reserve(expected_samples);
        dwell_open = true;
      }
    }
    const double time_s = reader.number(time);
    if (!dwell.time_s.empty() && !(time_s > dwell.time_s.back())) {
      reader.fail(time, "time " + excerpt(reader.field(time), 40) +
                            " s is not after the previous row's " +
                            format_number(dwell.time_s.back()) +
                            " s (time must increase strictly within a dwell)");
    }
    dwell.time_s.push_back(time_s);
    dwell.displacement_m.push_back(reader.number(displacement, kMmToM));
    dwell.force_n.push_back(reader.number(force));
    last_line = reader.line();
  }
  if (dwell_open) finish_dwell();
  return reader.header();
}

TimeseriesCsv read_timeseries_csv(std::istream& in, const TimeseriesCsvReadOptions& options) {
  TimeseriesCsv result;
  result.header = stream_timeseries_csv(
      in, [&result](DwellSignals&& dwell) { result.dwells.push_back(std::move(dwell)); }, options);
  return result;
}

void write_timeseries_csv_header(std::ostream& out, const TimeseriesCsvOptions& options) {
  out << "# hem-timeseries v1\n";
  for (const auto& [key, value] : options.metadata)
    out << csv_safe_line("# " + key + ": " + value) << '\n';
  out << kColumns << '\n';
}

void write_timeseries_csv_dwell(std::ostream& out, const DwellSignals& dwell) {
  const std::size_t n = dwell.time_s.size();
  if (dwell.displacement_m.size() != n || dwell.force_n.size() != n) {
    throw InvalidInput("the dwell at " + format_number(dwell.frequency_hz) + " Hz has " +
                       std::to_string(n) + " times, " +
                       std::to_string(dwell.displacement_m.size()) + " displacements and " +
                       std::to_string(dwell.force_n.size()) + " forces");
  }
  const std::string key = format_number_scaled(dwell.amplitude_m, kMmToM) + ',' +
                          format_number(dwell.frequency_hz) + ',';
  std::string row;
  for (std::size_t i = 0; i < n; ++i) {
    row = key;
    row += format_number(dwell.time_s[i]);
    row += ',';
    row += format_number_scaled(dwell.displacement_m[i], kMmToM);
    row += ',';
    row += format_number(dwell.force_n[i]);
    row += '\n';
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
}

void write_timeseries_csv(std::ostream& out, std::span<const DwellSignals> dwells,
                          const TimeseriesCsvOptions& options) {
  for (std::size_t i = 1; i < dwells.size(); ++i) {
    if (dwells[i].amplitude_m == dwells[i - 1].amplitude_m &&
        dwells[i].frequency_hz == dwells[i - 1].frequency_hz) {
      throw InvalidInput("dwells " + std::to_string(i) + " and " + std::to_string(i + 1) +
                         " have the same amplitude and frequency; a reader would join them");
    }
  }
  write_timeseries_csv_header(out, options);
  for (const auto& dwell : dwells)
    write_timeseries_csv_dwell(out, dwell);
}

}  // namespace hem
