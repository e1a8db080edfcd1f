// `hem effects [ID] [--json | --markdown]`: the catalogue of what the paper's model leaves out,
// with each parameter's units and typical range, so that a user writing the `effects` of a
// hem-params file, or reading a diagnosis's cause, has it at hand.

#include <array>
#include <ostream>
#include <string>

#include "hem/model/display_quantity.hpp"
#include "hem/model/effect_catalogue.hpp"
#include "hem/support/error.hpp"
#include "hem_server/cli.hpp"
#include "hem_server/cli_args.hpp"
#include "hem_server/effect_catalogue_json.hpp"
#include "hem_server/text_table.hpp"

namespace hem::server {
namespace {

constexpr std::array<OptionSpec, 3> kEffectsOptions{{
    {"json", false, "print the catalogue (or the one effect) as JSON, as GET /api/effects"},
    {"markdown", false, "print the catalogue as the Markdown of docs/effects.md"},
    {"help", false, "this text"},
}};

constexpr std::string_view kEffectsUsage =
    "usage: hem effects [ID] [--json | --markdown]\n"
    "Lists the effects that the paper's model leaves out, by the ids that hem-params files\n"
    "(`\"effects\": {ID: {...}}`), the virtual rig and a diagnosis's cause use. With ID: the\n"
    "effect's physics, where it shows, and its parameters with units and typical ranges.\n"
    "Also in docs/effects.md and on the dashboard's Help page.\n";

// Three significant digits: enough to type, short enough to read (and no exponent: "1000", not
// "1e+03"; display_quantity.hpp).
std::string display(double si, const EffectParameterInfo& p) {
  return display_number(si / p.display_scale, 3);
}

std::string typical(const EffectParameterInfo& p) {
  return display(p.typical_low_si, p) + "-" + display(p.typical_high_si, p) + " " +
         std::string(p.unit_display);
}

std::string key_path(const EffectParameterInfo& p) {
  return p.element < 0 ? std::string(p.key)
                       : "elements[" + std::to_string(p.element) + "]." + std::string(p.key);
}

// A paragraph broken at spaces into lines of at most `width` bytes, for a terminal.
std::string wrapped(std::string_view text, std::size_t width = 96) {
  std::string out, line;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    const auto word = text.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + '\n';
      line.clear();
    }
    if (!line.empty()) line += ' ';
    line.append(word);
    start = end + 1;
  }
  return out + line;
}

void print_list(std::ostream& out) {
  TextTable table({TextTable::Align::left, TextTable::Align::left, TextTable::Align::left});
  table.row({"id", "kind", "where it shows"});
  for (const auto& e : effect_catalogue())
    table.row({std::string(e.id), std::string(to_string(e.kind)), std::string(e.summary)});
  table.print(out);
  out << "\nhem effects ID for one effect's physics, parameters, units and ranges.\n";
}

void print_one(const EffectInfo& e, std::ostream& out) {
  out << e.id << ": " << e.label << " (" << to_string(e.kind) << ")\n\n"
      << wrapped(e.text) << "\n\n"
      << "law added:       " << e.equation << '\n'
      << "realistic range: " << e.range << '\n'
      << "where it shows:  " << e.shows << "\n\nparameters (hem-params key, SI unit; typed in; "
      << "typical for the paper's mounts; default):\n";
  TextTable parameters({TextTable::Align::left, TextTable::Align::left, TextTable::Align::left});
  for (const auto& p : e.parameters) {
    parameters.row({key_path(p), std::string(p.unit_si),
                    std::string(p.label) + " in " + std::string(p.unit_display) + ", " +
                        typical(p) +
                        (p.optional ? ", optional" : ", default " + display(p.default_si, p))});
  }
  parameters.print(out, "  ");
  out << "\nin a hem-params file: \"effects\": {\"" << e.id
      << "\": " << effect_example_params(e).dump() << "}\n";
}

void print_markdown(std::ostream& out) {
  for (const auto& e : effect_catalogue()) {
    out << "### `" << e.id << "`: " << e.label << "\n\n"
        << "*" << to_string(e.kind) << "*: " << e.summary << ".\n\n"
        << e.text << "\n\n"
        << "- law added to the time-domain model: `" << e.equation << "`\n"
        << "- realistic range: " << e.range << "\n"
        << "- where it shows: " << e.shows << "\n\n"
        << "| key | symbol | SI unit | typed in | typical | default |\n"
        << "|---|---|---|---|---|---|\n";
    for (const auto& p : e.parameters) {
      out << "| `" << key_path(p) << "` | " << p.label << " | " << p.unit_si << " | "
          << p.unit_display << " | " << display(p.typical_low_si, p) << "-"
          << display(p.typical_high_si, p) << " | "
          << (p.optional ? std::string("optional") : display(p.default_si, p)) << " |\n";
    }
    out << "\n```json\n\"effects\": {\"" << e.id << "\": " << effect_example_params(e).dump()
        << "}\n```\n\n";
  }
}

}  // namespace

int effects_command(std::span<const std::string> raw, std::ostream& out, std::ostream&) {
  const Arguments args(raw, kEffectsOptions);
  if (args.has("help")) {
    out << kEffectsUsage << options_help(kEffectsOptions);
    return kExitOk;
  }
  if (args.positional().size() > 1) throw InvalidInput("give at most one effect id");
  if (args.has("json") && args.has("markdown"))
    throw InvalidInput("--json and --markdown exclude each other");
  if (args.has("markdown")) {
    if (!args.positional().empty()) throw InvalidInput("--markdown prints the whole catalogue");
    print_markdown(out);
    return kExitOk;
  }
  if (args.positional().empty()) {
    if (args.has("json")) {
      out << effect_catalogue_to_json().dump(2) << '\n';
    } else {
      print_list(out);
    }
    return kExitOk;
  }
  const EffectInfo& effect = effect_info(args.positional().front());
  if (args.has("json")) {
    out << effect_info_to_json(effect).dump(2) << '\n';
  } else {
    print_one(effect, out);
  }
  return kExitOk;
}

}  // namespace hem::server
