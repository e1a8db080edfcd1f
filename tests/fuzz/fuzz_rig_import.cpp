// Rig profiles' reader (hem/io/rig_import.hpp): any bytes, read with each built-in profile, give
// dwells or points or a hem::InvalidInput, and what they give obeys hem's formats (positive
// finite amplitude and frequency, finite signals and stiffness, time increasing within a dwell,
// UTF-8 metadata); detection of a profile never fails otherwise.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "hem/io/builtin_rig_profiles.hpp"
#include "hem/io/rig_import.hpp"
#include "hem/io/rig_profile_detection.hpp"
#include "hem/io/text.hpp"

using hem::fuzz::check;
using hem::fuzz::check_finite;

namespace {

void check_header(const hem::RigFileRead& file) {
  for (const auto& [key, value] : file.header.metadata)
    check(hem::is_valid_utf8(key) && hem::is_valid_utf8(value), "metadata UTF-8");
  for (const auto& name : file.header.columns)
    check(hem::is_valid_utf8(name), "column names UTF-8");
}

void check_dwell(const hem::DwellSignals& dwell) {
  check(std::isfinite(dwell.amplitude_m) && dwell.amplitude_m > 0, "amplitude positive");
  check(std::isfinite(dwell.frequency_hz) && dwell.frequency_hz > 0, "frequency positive");
  check(dwell.time_s.size() == dwell.displacement_m.size() &&
            dwell.time_s.size() == dwell.force_n.size(),
        "signals of one length");
  for (std::size_t i = 0; i < dwell.time_s.size(); ++i) {
    check_finite(dwell.time_s[i], "time finite");
    check_finite(dwell.displacement_m[i], "displacement finite");
    check_finite(dwell.force_n[i], "force finite");
    if (i > 0) check(dwell.time_s[i] > dwell.time_s[i - 1], "time increasing");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto profiles = hem::builtin_rig_profiles();
  (void)hem::detect_profile(text, profiles);
  for (const auto& profile : profiles) {
    std::istringstream in(text);
    if (profile.kind == hem::CsvFormat::timeseries) {
      hem::RigFileRead file;
      if (hem::fuzz::accepts(
              [&] { file = hem::stream_rig_timeseries(in, profile, check_dwell); })) {
        check_header(file);
      }
      continue;
    }
    hem::RigFrf frf;
    if (!hem::fuzz::accepts([&] { frf = hem::read_rig_frf(in, profile); })) continue;
    check_header(frf.file);
    for (const auto& point : frf.points) {
      check(std::isfinite(point.amplitude_m) && point.amplitude_m > 0, "amplitude positive");
      check(std::isfinite(point.frequency_hz) && point.frequency_hz > 0, "frequency positive");
      check_finite(point.stiffness_n_per_m.real(), "k finite");
      check_finite(point.stiffness_n_per_m.imag(), "k2 finite");
    }
  }
  return 0;
}
