#pragma once
// Pieces shared by the `hem` subcommands: where the mount's parameters come from, and the
// amplitude and frequency lists.

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "hem/io/csv_reader.hpp"
#include "hem/measurement/measurement.hpp"
#include "hem/model/params.hpp"
#include "hem_server/cli_args.hpp"

namespace hem::server {

// The two ways of naming the mount, shared by every subcommand's option table.
inline constexpr OptionSpec kParamsOption{"params", true,
                                          "hem-params v1 JSON file (its `effects` included)"};
inline constexpr OptionSpec kPresetOption{
    "preset", true, "one of the paper's samples instead of --params (see `hem presets`)"};

struct ParamsSource {
  MountParams params;
  std::string name;  // the preset's name or the file's path
};

// From --params P.json or --preset NAME (exactly one); throws InvalidInput naming the problem.
ParamsSource load_params_source(const Arguments& args);

// --amplitude-mm A[,B...] in metres and --freq-hz LO:HI:STEP in Hz, every value positive.
std::vector<double> amplitudes_m_option(const Arguments& args);
std::vector<double> frequencies_hz_option(const Arguments& args);

// --max-steps N: the RK4 steps a time-domain run may take (StepBudget's default without it).
double max_steps_option(const Arguments& args);

// The dynamic-stiffness points of a file in either CSV format ("-": stdin): hem-frf as it is,
// hem-timeseries reduced dwell by dwell (a count of flagged dwells goes to `err`, prefixed by
// "hem <command>:"). Errors name the file, line and column.
std::vector<FrfPoint> read_frf_points(const std::string& path, const CsvReaderOptions& csv,
                                      std::ostream& err, std::string_view command);

// read_frf_points with the default CSV options, refusing a file without data points: what the
// identification and the diagnosis read (the service averages repeated dwells).
std::vector<FrfPoint> read_nonempty_frf_points(const std::string& path, std::ostream& err,
                                               std::string_view command);

}  // namespace hem::server
