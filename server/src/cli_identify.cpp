// `hem identify DATA.csv --geometry G.json [--rubber RUBBER.csv] --json`: the paper's PIM, the
// PIM corrected for the bias of its k_inf, and the global fit (interfaces.md section 3).

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "hem/identification/identify.hpp"
#include "hem/io/csv_reader.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/io/timeseries_csv.hpp"
#include "hem/measurement/signal.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/cli_common.hpp"
#include "hem_server/identify_json.hpp"
#include "hem_server/params_json.hpp"
#include "services/identification_service.hpp"
#include "services/not_identifiable.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

constexpr std::array<OptionSpec, 11> kIdentifyOptions{{
    {"geometry", true,
     "hem-params JSON: known geometry and fluid (Ai, li, di, rho, mu); "
     "any further key is held fixed"},
    {"rubber", true, "data of the main-rubber-only mount (kr, br from it)"},
    {"track", true,
     "data of inertia-track mounts of the same rubber and chamber, comma-separated: Ku and Ap "
     "from them, averaged (the paper's way for an orifice; needs --track-geometry)"},
    {"track-geometry", true,
     "hem-params JSON of each --track mount (Ai, li, di, rho, mu), comma-separated"},
    {"decoupler", false,
     "also fit a decoupler membrane (a type 2 or 3 mount: rigid Ad, ld, gap, kd, xi, or compliant "
     "ld, gap, kd, cb, mm, cf, cm) on top of the "
     "type 1 parameters (--type1, else the first --track, else this sample's own)"},
    {"membrane", true,
     "the decoupler membrane's forms tried: any (default; the best fit decides), rigid or "
     "compliant; implies --decoupler"},
    {"type1", true,
     "hem-params JSON of the type 1 mount (the same track and chamber, without the "
     "decoupler): the parameters the membrane sits on; implies --decoupler"},
    {"json", false, "print JSON (the default output is a short summary)"},
    {"no-fit", false, "skip the global fit"},
    {"no-time-domain", false,
     "fit the equivalent-linear model as it is (faster; biased where the describing function "
     "errs, near fn at large amplitude)"},
    {"help", false, "this text"},
}};

constexpr std::string_view kIdentifyUsage =
    "usage: hem identify DATA.csv --geometry G.json [--rubber RUBBER.csv]\n"
    "                    [--track T1.csv,T2.csv --track-geometry G1.json,G2.json] [--json]\n"
    "Identifies fn, Ku, Ap, kr, br, Df (and an orifice's equivalent length) by the paper's PIM\n"
    "(fixed point Q, Eqs. 2-5 and 47), the PIM with Ap corrected for the bias of its k_inf, and\n"
    "a global least-squares fit with parameter covariance. DATA.csv: hem-frf v1 or\n"
    "hem-timeseries v1. With Ku_n_per_m5 and Ap_m2 in G.json the sample is an orifice and li_m\n"
    "(if given) its physical length; with --track, Ku and Ap come from the identified track\n"
    "mounts (their average). Without --rubber, kr and br come from G.json or are fitted.\n"
    "With --decoupler (or --type1 P.json) a decoupler membrane is fitted as well, with the\n"
    "uncertainty of each of its parameters and whether the data determine it.\n";

// Core's texts (identify_json.cpp's `display`, the decoupler's `text`): the values in the units
// engineers read, ± one standard deviation, as the dashboard shows them.
void print_summary(std::ostream& out, const json& j) {
  // A value the methods could not give is null in the JSON (NaN has no JSON form): "n/a".
  const auto value = [](const json& v, std::string_view key, int digits = 4) {
    return v.is_number() ? format_value(display_quantity(key), v.get<double>(), digits)
                         : std::string("n/a");
  };
  const auto number = [](const json& v, int digits) {
    return v.is_number() ? display_number(v.get<double>(), digits) : std::string("n/a");
  };
  out << j["sample"].get<std::string>() << " (" << j["route"].get<std::string>()
      << ", best estimate: " << j["source"].get<std::string>() << ")\n";
  for (const char* key : {"fn_hz", "Ku_n_per_m5", "Ap_m2", "kr_n_per_m", "br_ns_per_m",
                          "k_inf_n_per_m", "Df", "li_equivalent_m"}) {
    out << "  " << j["display"][key].get<std::string>() << '\n';
  }
  if (j["pim"]["untrusted_reason"].is_string()) {
    out << "  paper's PIM untrusted: " << j["pim"]["untrusted_reason"].get<std::string>() << '\n';
  }
  out << "  paper's PIM: Ap = " << value(j["pim"]["Ap_m2"], "Ap_m2")
      << ", Df = " << number(j["pim"]["Df"], 4)
      << "; k_inf bias of the band mean = " << value(j["k_inf_bias_n_per_m"], "k_inf_n_per_m", 3)
      << '\n';
  if (!j["global_fit"].is_null()) {
    out << "  global fit: " << j["global_fit"]["termination"].get<std::string>()
        << ", reduced chi2 " << number(j["global_fit"]["reduced_chi2"], 4) << '\n';
  }
  if (const auto& d = j["decoupler"]; d.is_object()) {
    out << "  decoupler (on the type 1 parameters of " << d["type1_source"].get<std::string>()
        << "): reduced chi2 " << number(d["reduced_chi2"], 4) << " (type 1 alone "
        << number(d["type1_reduced_chi2"], 4) << "), membrane resonance "
        << number(d["membrane_resonance_hz"], 4) << " Hz\n";
    for (const char* key : {"Ad_m2", "ld_m", "gap_m", "kd_n_per_m", "kc_n_per_m", "xi",
                            "cb_m_per_n", "mm_kg", "cf_ns_per_m", "cm_ns_per_m"}) {
      if (!d["parameters"].contains(key)) continue;  // a rigid membrane's have no cb .. cm
      const auto& p = d["parameters"][key];
      out << "    " << p["text"].get<std::string>();
      if (p["note"].is_string()) out << "  (" << p["note"].get<std::string>() << ')';
      out << '\n';
    }
    for (const auto& n : d["nuisances"]) {
      out << "    nuisance " << n["id"].get<std::string>() << (n["kept"].get<bool>() ? ": " : " ")
          << n["note"].get<std::string>() << '\n';
    }
  }
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int identify_command(std::span<const std::string> raw, std::ostream& out, std::ostream& err) {
  const Arguments args(raw, kIdentifyOptions);
  if (args.has("help")) {
    out << kIdentifyUsage << options_help(kIdentifyOptions);
    return kExitOk;
  }
  if (args.positional().size() != 1) {
    throw InvalidInput("give one DATA.csv (see hem identify --help)");
  }
  const std::string data_path = args.positional().front();
  const std::string geometry_path = args.required("geometry");

  services::IdentificationRequest request;
  request.name = data_path;
  request.known = load_params_file(geometry_path).params;
  request.points = read_nonempty_frf_points(data_path, err, "identify");
  if (const auto path = args.value("rubber"))
    request.rubber_points = read_nonempty_frf_points(*path, err, "identify");
  request.global_fit = !args.has("no-fit");
  request.describing_function_correction = !args.has("no-time-domain");
  request.fit_decoupler = args.has("decoupler") || args.has("type1") || args.has("membrane");
  if (const auto form = args.value("membrane")) {
    try {
      request.decoupler_form = parse_membrane_form(*form);
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string("--membrane: ") + e.what());
    }
  }
  if (const auto path = args.value("type1"))
    request.type1 = load_params_file(*path).params.complete();
  // --track A.csv,B.csv with --track-geometry GA.json,GB.json: one geometry per track file.
  if (const auto paths = args.value("track")) {
    const auto files = split_list(*paths);
    // A track named twice would only weigh twice in the average (as REST refuses a repeated
    // track_sample_ids entry), and at most the REST bound of them.
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (std::find(files.begin(), files.begin() + static_cast<std::ptrdiff_t>(i), files[i]) !=
          files.begin() + static_cast<std::ptrdiff_t>(i))
        throw InvalidInput("--track names " + files[i] + " twice; give each file once");
    }
    if (files.size() > services::kMaxTrackSamples)
      throw InvalidInput("--track names " + std::to_string(files.size()) + " files, at most " +
                         std::to_string(services::kMaxTrackSamples));
    const auto geometries = split_list(args.required("track-geometry"));
    if (geometries.size() != files.size()) {
      throw InvalidInput("--track-geometry needs one file per --track file (" +
                         std::to_string(files.size()) + " tracks, " +
                         std::to_string(geometries.size()) + " geometries)");
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      request.tracks.push_back({files[i], read_nonempty_frf_points(files[i], err, "identify"),
                                load_params_file(geometries[i]).params});
    }
  } else if (args.has("track-geometry")) {
    throw InvalidInput("--track-geometry needs --track (the track mounts' data)");
  }
  // What the data cannot give (no hydraulic loss at fn, k_inf below kr) is said of the data.
  const services::IdentificationOutcome outcome = [&] {
    try {
      return services::identify_measurement(std::move(request));
    } catch (const services::NotIdentifiable& e) {
      throw services::NotIdentifiable(data_path + ": cannot identify: " + e.what());
    }
  }();
  const IdentificationReport& report = outcome.report;
  const json& j = outcome.json;
  if (args.has("json")) {
    out << j.dump(2) << '\n';
  } else {
    print_summary(out, j);
  }
  const auto& s = report.samples.back();
  err << "hem identify: " << outcome.point_count << " points, fq "
      << format_number(std::round(s.fq_hz * 1000) / 1000) << " Hz, kr from " << s.kr_source
      << ", br from " << s.br_source << '\n';
  return kExitOk;
}

}  // namespace hem::server
