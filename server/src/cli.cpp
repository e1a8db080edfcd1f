#include "hem_server/cli.hpp"

#include <charconv>
#include <exception>
#include <iomanip>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "hem/io/frf_csv.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/presets.hpp"
#include "hem/support/error.hpp"
#include "hem/support/thread_pool.hpp"
#include "hem_server/params_json.hpp"
#include "hem_server/text_table.hpp"

namespace hem::server {
namespace {

constexpr std::string_view kHelp =
    "hem " HEM_VERSION
    " - hydraulic engine mount measurement, identification and modelling\n"
    "\n"
    "usage: hem <command> [options]    (hem <command> --help for its options)\n"
    "\n"
    "commands:\n"
    "  simulate   the model's dynamic stiffness (hem-frf v1 CSV)\n"
    "  rig        virtual sine-dwell test on the time-domain model (hem-timeseries v1 CSV)\n"
    "  frf        dynamic stiffness from time signals (hem-timeseries v1 in, hem-frf v1 out)\n"
    "  fixed-points  fixed points P Q R S T of measured curves (either CSV), --json\n"
    "  identify   fn, Ku, Ap, kr, br, Df by the paper's PIM, corrected, and a global fit\n"
    "  diagnose   what the model gets wrong, its cause (hem effects), the extended model, gain\n"
    "  effects    what the paper's model leaves out: ids, physics, parameters, units, ranges\n"
    "  samples    the samples of a hem database, a page at a time (as GET /api/samples)\n"
    "  import     a rig's files read with a rig profile: preview, hem's format, or a stored run\n"
    "  profiles   the rig profiles (built in, and a database's), one as JSON\n"
    "  report     a sample's printable report: one HTML page (as GET .../report.html)\n"
    "  serve      the web dashboard and REST API on SQLite\n"
    "  presets    list the paper's samples; `hem presets NAME` prints one as hem-params JSON\n"
    "\n"
    "every command: --compute-threads N  threads for independent work (dwells, folds,\n"
    "             candidates); default HEM_THREADS, else one a core; results do not depend on N\n"
    "\n"
    "exit status: 0 success, 2 bad usage or bad input (also input the numerical methods\n"
    "             cannot take, or a request over the cost limit), 1 internal failure\n";

int presets_command(std::span<const std::string> args, std::ostream& out) {
  if (args.size() > 1) throw InvalidInput("usage: hem presets [NAME]");
  if (args.size() == 1) {
    if (args[0] == "--help") {
      out << "usage: hem presets [NAME]\n";
      return kExitOk;
    }
    out << params_to_json(preset(args[0]).params).dump(2) << '\n';
    return kExitOk;
  }
  TextTable table({TextTable::Align::left, TextTable::Align::left, TextTable::Align::right,
                   TextTable::Align::left});
  table.row({"name", "kind", "fn_hz", "description"});
  for (const auto& p : presets()) {
    const std::string fn =
        p.params.Ap_m2 > 0 ? format_number(std::round(natural_frequency_hz(p.params) * 100) / 100)
                           : "-";
    table.row(
        {std::string(p.name), std::string(to_string(p.kind)), fn, std::string(p.description)});
  }
  table.print(out);
  return kExitOk;
}

// Takes `--compute-threads N` (or `--compute-threads=N`) out of a command's arguments, anywhere,
// and sizes the thread pool by it. Not `--threads`: `hem serve --threads` is the number of
// requests served at once.
std::vector<std::string> without_compute_threads_option(std::span<const std::string> args) {
  std::vector<std::string> kept;
  bool sized = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::optional<std::string> value;
    if (args[i] == "--compute-threads") {
      if (i + 1 == args.size()) {
        throw InvalidInput("--compute-threads needs a value (a thread count)");
      }
      value = args[++i];
    } else if (args[i].starts_with("--compute-threads=")) {
      value = args[i].substr(std::string_view("--compute-threads=").size());
    } else {
      kept.push_back(args[i]);
      continue;
    }
    unsigned threads = 0;
    const auto [end, error] =
        std::from_chars(value->data(), value->data() + value->size(), threads);
    if (error != std::errc() || end != value->data() + value->size() || threads < 1 ||
        threads > 1024) {
      throw InvalidInput("--compute-threads must be a whole number from 1 to 1024, got '" + *value +
                         "'");
    }
    set_thread_count(threads);
    sized = true;
  }
  // A bad HEM_THREADS is the caller's error at start, not inside the first request using it.
  if (!sized) (void)default_thread_count();
  return kept;
}

int dispatch(std::span<const std::string> all_args, std::ostream& out, std::ostream& err) {
  const std::vector<std::string> kept = without_compute_threads_option(all_args);
  const std::span<const std::string> args(kept);
  if (args.empty()) {
    err << kHelp;
    return kExitUsage;
  }
  const std::string& command = args.front();
  const auto rest = args.subspan(1);
  if (command == "--help" || command == "help" || command == "-h") {
    out << kHelp;
    return kExitOk;
  }
  if (command == "--version") {
    out << "hem " HEM_VERSION "\n";
    return kExitOk;
  }
  if (command == "simulate") return simulate_command(rest, out, err);
  if (command == "presets") return presets_command(rest, out);
  if (command == "rig") return rig_command(rest, out, err);
  if (command == "frf") return frf_command(rest, out, err);
  if (command == "fixed-points") return fixed_points_command(rest, out, err);
  if (command == "identify") return identify_command(rest, out, err);
  if (command == "diagnose") return diagnose_command(rest, out, err);
  if (command == "effects") return effects_command(rest, out, err);
  if (command == "samples") return samples_command(rest, out, err);
  if (command == "import") return import_command(rest, out, err);
  if (command == "profiles") return profiles_command(rest, out, err);
  if (command == "report") return report_command(rest, out, err);
  if (command == "serve") return serve_command(rest, out, err);
  throw InvalidInput("unknown command '" + command + "' (see hem --help)");
}

}  // namespace

int run_cli(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  const std::string name = args.empty() ? "hem" : "hem " + args.front();
  try {
    return dispatch(args, out, err);
  } catch (const InvalidInput& e) {
    err << name << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const NotFound& e) {
    err << name << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const NumericalFailure& e) {
    // hem throws these on purpose when a method cannot deliver for the input it was given (data
    // with no hydraulic loss, k_inf below kr, parameters that overflow): the input must change,
    // so it is the input's error, exit 2. Exit 1 is kept for hem's own bugs.
    err << name << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    err << name << ": internal error: " << e.what() << '\n';
    return kExitFailure;
  }
}

}  // namespace hem::server
