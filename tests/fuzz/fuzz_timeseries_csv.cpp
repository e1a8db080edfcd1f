// hem-timeseries v1 reader: any bytes give dwells or a hem::InvalidInput, and what it returns
// obeys the format (interfaces.md): UTF-8 metadata, positive finite keys, finite samples in
// strictly increasing time, at least two periods a dwell.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "hem/io/text.hpp"
#include "hem/io/timeseries_csv.hpp"

using hem::fuzz::check;
using hem::fuzz::check_finite;

namespace {

void check_dwell(const hem::DwellSignals& dwell) {
  check(std::isfinite(dwell.amplitude_m) && dwell.amplitude_m > 0, "amplitude positive, finite");
  check(std::isfinite(dwell.frequency_hz) && dwell.frequency_hz > 0, "frequency positive, finite");
  const std::size_t n = dwell.time_s.size();
  check(n >= 2 && dwell.displacement_m.size() == n && dwell.force_n.size() == n,
        "a dwell has at least two samples, as many of each signal");
  for (std::size_t i = 0; i < n; ++i) {
    check_finite(dwell.time_s[i], "time finite");
    check_finite(dwell.displacement_m[i], "displacement finite");
    check_finite(dwell.force_n[i], "force finite");
    if (i > 0) check(dwell.time_s[i] > dwell.time_s[i - 1], "time strictly increasing");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  hem::TimeseriesCsv csv;
  // A small chunk so that rows across chunk boundaries and the buffer's growth are exercised.
  hem::TimeseriesCsvReadOptions options;
  options.csv.chunk_bytes = 64;
  if (!hem::fuzz::accepts([&] { csv = hem::read_timeseries_csv(in, options); })) return 0;
  check(hem::is_valid_utf8(csv.header.format_line), "format line UTF-8");
  for (const auto& [key, value] : csv.header.metadata)
    check(hem::is_valid_utf8(key) && hem::is_valid_utf8(value), "metadata UTF-8");
  for (const auto& column : csv.header.columns)
    check(hem::is_valid_utf8(column), "column names UTF-8");
  for (const auto& dwell : csv.dwells)
    check_dwell(dwell);
  return 0;
}
