// `hem diagnose DATA.csv --geometry G.json [--rubber RUBBER.csv] --json`: what the paper's model
// gets wrong on the data, the cause among the effects (`hem effects`), the extended model and its
// gain on held-out data (docs/formats.md).

#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "hem/diagnosis/diagnosis.hpp"
#include "hem/identification/identify.hpp"
#include "hem/support/error.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/cli_common.hpp"
#include "hem_server/diagnosis_json.hpp"
#include "hem_server/params_json.hpp"
#include "services/diagnosis_service.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

constexpr std::array<OptionSpec, 8> kDiagnoseOptions{{
    {"geometry", true,
     "hem-params JSON: known geometry and fluid (Ai, li, di, rho, mu); "
     "any further key is held fixed"},
    {"rubber", true,
     "data of a main-rubber-only part (kr, br and what only it resolves); repeat it for several "
     "parts, whose spread then gives the part-to-part scatter"},
    {"part-scatter", true,
     "part-to-part scatter of kr, br between the rubber parts and the mount's rubber, a "
     "fraction (default: estimated from two or more --rubber parts, else 0.03; 0: the same "
     "rubber, as the paper assumes)"},
    {"candidates", true, "comma-separated effect ids to try (default: every effect)"},
    {"extended-params", true, "write the extended model as a hem-params file here"},
    {"json", false, "print the report as JSON (the default output is the summary)"},
    {"no-pairs", false, "do not try pairs of effects"},
    {"help", false, "this text"},
}};

constexpr std::string_view kDiagnoseUsage =
    "usage: hem diagnose DATA.csv --geometry G.json [--rubber RUBBER.csv ...] [--part-scatter "
    "REL]\n"
    "                    [--json]\n"
    "Fits the paper's model to DATA.csv, shows what it gets wrong (per property, amplitude and\n"
    "band, against the noise), fits every effect as an extension (`hem effects` lists them,\n"
    "docs/effects.md explains them), scores each on held-out amplitudes and bands, and names\n"
    "the cause only when its gain is significant (otherwise `none`). The extended model is a\n"
    "hem-params file `hem simulate` accepts. The method, its rates and limits: "
    "docs/diagnosis.md.\n";

std::vector<std::string> split_ids(const std::string& list) {
  std::vector<std::string> ids;
  std::size_t start = 0;
  while (start <= list.size()) {
    const auto comma = list.find(',', start);
    const auto id =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!id.empty()) ids.push_back(id);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return ids;
}

}  // namespace

int diagnose_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kDiagnoseOptions);
  if (args.has("help")) {
    out << kDiagnoseUsage << options_help(kDiagnoseOptions);
    return kExitOk;
  }
  if (args.positional().size() != 1) {
    throw InvalidInput("give one DATA.csv (see hem diagnose --help)");
  }
  services::DiagnosisRequest request;
  request.name = args.positional().front();
  request.known = load_params_file(args.required("geometry")).params;
  request.points = read_nonempty_frf_points(args.positional().front(), err, "diagnose");
  for (const auto& path : args.values("rubber"))
    request.rubber_parts.push_back(read_nonempty_frf_points(path, err, "diagnose"));
  if (const auto list = args.value("candidates")) request.candidates = split_ids(*list);
  request.pairs = !args.has("no-pairs");
  if (const auto scatter = args.value("part-scatter")) {
    request.part_scatter = parse_number(*scatter, "--part-scatter");
  }

  const services::PreparedDiagnosis prepared = services::prepare_diagnosis(std::move(request));
  const services::DiagnosisOutcome outcome = services::run_diagnosis(prepared);
  const DiagnosisReport& report = outcome.report;
  const json& j = outcome.json;
  if (const auto path = args.value("extended-params")) {
    std::ofstream file(*path);
    file << params_to_json(report.extended.params).dump(2) << '\n';
    if (!file) throw InvalidInput(*path + ": cannot write the extended model");
  }
  if (args.has("json")) {
    out << j.dump(2) << '\n';
  } else {
    // Every cause named (a pair is two), "none" when none is.
    std::string causes;
    for (const auto& cause : report.causes)
      causes += (causes.empty() ? "" : " + ") + cause;
    out << "cause: " << (causes.empty() ? report.cause : causes) << " (gain " << report.gain
        << ")\n"
        << report.summary << '\n';
  }
  err << "hem diagnose: " << prepared.input.points.size() << " points, " << report.ranking.size()
      << " candidates, " << report.fold_names.size() << " folds, " << report.seconds << " s\n";
  return kExitOk;
}

}  // namespace hem::server
