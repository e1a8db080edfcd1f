#include "hem_server/cli_common.hpp"

#include "hem/error.hpp"
#include "hem/frf_csv.hpp"
#include "hem/presets.hpp"
#include "hem/units.hpp"
#include "hem_server/params_json.hpp"

namespace hem::server {

ParamsSource load_params_source(const Arguments& args) {
  const auto file = args.value("params");
  const auto name = args.value("preset");
  if (file && name) throw InvalidInput("give either --params or --preset, not both");
  if (!file && !name) throw InvalidInput("missing --params P.json or --preset NAME");
  if (name) return {preset(*name).params, *name};
  const ParamsDocument document = load_params_file(*file);
  try {
    return {document.params.complete(), *file};
  } catch (const InvalidInput& e) {
    throw InvalidInput(*file + ": " + e.what());
  }
}

std::vector<double> amplitudes_m_option(const Arguments& args) {
  std::vector<double> amplitudes;
  for (const double a : parse_number_list(args.required("amplitude-mm"), "--amplitude-mm")) {
    if (!(a > 0)) {
      throw InvalidInput("--amplitude-mm: amplitudes must be positive, got " + format_number(a));
    }
    amplitudes.push_back(units::mm_to_m(a));
  }
  return amplitudes;
}

std::vector<double> frequencies_hz_option(const Arguments& args) {
  const auto frequencies = parse_range(args.required("freq-hz"), "--freq-hz");
  for (const double f : frequencies) {
    if (!(f > 0)) {
      throw InvalidInput("--freq-hz: frequencies must be positive, got " + format_number(f));
    }
  }
  return frequencies;
}

}  // namespace hem::server
