// hem-frf v1 reader: any bytes give points or a hem::InvalidInput, and the points obey the
// format (interfaces.md): positive finite amplitude and frequency, finite stiffness, thd and
// uncertainties not negative, at least two periods, UTF-8 metadata.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/text.hpp"

using hem::fuzz::check;
using hem::fuzz::check_finite;

namespace {

void check_non_negative(const std::optional<double>& value, std::string_view what) {
  if (value) check(std::isfinite(*value) && *value >= 0, what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  hem::FrfCsv csv;
  hem::FrfCsvReadOptions options;
  options.csv.chunk_bytes = 64;  // rows across chunk boundaries, the buffer's growth
  if (!hem::fuzz::accepts([&] { csv = hem::read_frf_csv(in, options); })) return 0;
  for (const auto& [key, value] : csv.header.metadata)
    check(hem::is_valid_utf8(key) && hem::is_valid_utf8(value), "metadata UTF-8");
  for (const auto& point : csv.points) {
    check(std::isfinite(point.amplitude_m) && point.amplitude_m > 0, "amplitude positive");
    check(std::isfinite(point.frequency_hz) && point.frequency_hz > 0, "frequency positive");
    check_finite(point.stiffness_n_per_m.real(), "k finite");
    check_finite(point.stiffness_n_per_m.imag(), "k2 finite");
    check_non_negative(point.thd, "thd finite, not negative");
    check_non_negative(point.k_uncertainty_n_per_m, "k uncertainty finite, not negative");
    check_non_negative(point.k2_uncertainty_n_per_m, "k2 uncertainty finite, not negative");
    if (point.n_periods) check(std::isfinite(*point.n_periods) && *point.n_periods >= 2, "periods");
  }
  return 0;
}
