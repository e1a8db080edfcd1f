// The reader of either CSV format that hem fixed-points and hem identify use (cli_common): the
// header decides the format, a time series is reduced to K* dwell by dwell. Any bytes give
// points or a hem::InvalidInput; every number of a point is finite.

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "hem_server/cli_common.hpp"

using hem::fuzz::check;
using hem::fuzz::check_finite;

namespace {

// The reader takes a path (it opens the file twice: once for the header, once to stream it).
const std::string& input_path() {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("hem-fuzz-either-" + std::to_string(::getpid()) + ".csv"))
                                      .string();
  // Registered once `path` exists, so that it runs before `path` is destroyed.
  [[maybe_unused]] static const int removed_at_exit =
      std::atexit([] { std::filesystem::remove(input_path()); });
  return path;
}

void check_point(const hem::FrfPoint& point) {
  check(std::isfinite(point.amplitude_m) && point.amplitude_m > 0, "amplitude positive");
  check(std::isfinite(point.frequency_hz) && point.frequency_hz > 0, "frequency positive");
  check_finite(point.stiffness_n_per_m.real(), "k finite");
  check_finite(point.stiffness_n_per_m.imag(), "k2 finite");
  for (const auto* value : {&point.thd, &point.k_uncertainty_n_per_m, &point.k2_uncertainty_n_per_m,
                            &point.n_periods}) {
    if (*value) check_finite(**value, "thd, uncertainties and periods finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream file(input_path(), std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  std::ostringstream messages;
  std::vector<hem::FrfPoint> points;
  hem::CsvReaderOptions csv;
  csv.chunk_bytes = 64;  // rows across chunk boundaries, the buffer's growth
  if (!hem::fuzz::accepts(
          [&] { points = hem::server::read_frf_points(input_path(), csv, messages, "fuzz"); })) {
    return 0;
  }
  for (const auto& point : points)
    check_point(point);
  return 0;
}
