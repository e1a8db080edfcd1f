#include "hem_server/cli_args.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "hem/support/error.hpp"

namespace hem::server {
namespace {

const OptionSpec* find_option(std::span<const OptionSpec> spec, std::string_view name) {
  for (const auto& option : spec) {
    if (option.name == name) return &option;
  }
  return nullptr;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
    text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

}  // namespace

Arguments::Arguments(std::span<const std::string> args, std::span<const OptionSpec> spec) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg.size() < 3 || !arg.starts_with("--")) {
      positional_.emplace_back(arg);
      continue;
    }
    std::string_view name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string_view::npos) {
      inline_value = std::string(name.substr(eq + 1));
      name = name.substr(0, eq);
    }
    const OptionSpec* option = find_option(spec, name);
    if (option == nullptr) throw InvalidInput("unknown option --" + std::string(name));
    if (!option->takes_value) {
      if (inline_value) throw InvalidInput("option --" + std::string(name) + " takes no value");
      values_[std::string(name)].emplace_back();
      continue;
    }
    if (inline_value) {
      values_[std::string(name)].push_back(*inline_value);
    } else if (i + 1 < args.size()) {
      values_[std::string(name)].push_back(args[++i]);
    } else {
      throw InvalidInput("option --" + std::string(name) + " needs a value");
    }
  }
}

bool Arguments::has(std::string_view name) const {
  return values_.find(name) != values_.end();
}

std::optional<std::string> Arguments::value(std::string_view name) const {
  if (const auto it = values_.find(name); it != values_.end()) return it->second.back();
  return std::nullopt;
}

std::vector<std::string> Arguments::values(std::string_view name) const {
  if (const auto it = values_.find(name); it != values_.end()) return it->second;
  return {};
}

std::string Arguments::required(std::string_view name) const {
  if (auto v = value(name)) return *v;
  throw InvalidInput("missing required option --" + std::string(name));
}

double parse_number(std::string_view text, std::string_view what) {
  const std::string_view t = trim(text);
  double value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size()) {
    throw InvalidInput(std::string(what) + ": '" + std::string(text) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw InvalidInput(std::string(what) + ": '" + std::string(text) + "' is not finite");
  }
  return value;
}

std::vector<double> parse_number_list(std::string_view text, std::string_view what) {
  std::vector<double> values;
  for (const auto part : split(text, ','))
    values.push_back(parse_number(part, what));
  return values;
}

namespace {

// LO:HI:STEP taken apart, its point count found without making the points.
struct RangeSpec {
  double lo = 0;
  double step = 0;
  double count = 0;
};

RangeSpec parse_range_spec(std::string_view text, std::string_view what) {
  const auto parts = split(text, ':');
  if (parts.size() != 3) {
    throw InvalidInput(std::string(what) + ": '" + std::string(text) +
                       "' is not a range LO:HI:STEP");
  }
  const double lo = parse_number(parts[0], std::string(what) + " LO");
  const double hi = parse_number(parts[1], std::string(what) + " HI");
  const double step = parse_number(parts[2], std::string(what) + " STEP");
  if (!(step > 0)) throw InvalidInput(std::string(what) + ": STEP must be positive");
  if (hi < lo) throw InvalidInput(std::string(what) + ": HI must not be below LO");
  return {lo, step, std::floor((hi - lo) / step * (1 + 1e-12) + 1e-9) + 1};
}

}  // namespace

std::size_t range_point_count(std::string_view text, std::string_view what) {
  if (text.find(':') == std::string_view::npos) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), ',')) + 1;
  }
  const double count = parse_range_spec(text, what).count;
  constexpr double kSaturated = 1e18;  // "more than any limit", as an integer
  return static_cast<std::size_t>(std::min(count, kSaturated));
}

std::vector<double> parse_range(std::string_view text, std::string_view what) {
  if (text.find(':') == std::string_view::npos) return parse_number_list(text, what);
  const RangeSpec range = parse_range_spec(text, what);
  if (range.count > 1e6) throw InvalidInput(std::string(what) + ": more than a million points");
  std::vector<double> values;
  for (int i = 0; i < static_cast<int>(range.count); ++i)
    values.push_back(range.lo + i * range.step);
  return values;
}

std::string options_help(std::span<const OptionSpec> spec) {
  std::ostringstream text;
  for (const auto& option : spec) {
    std::string left = "  --" + std::string(option.name) + (option.takes_value ? " VALUE" : "");
    if (left.size() < 28) left.resize(28, ' ');
    text << left << ' ' << option.help << '\n';
  }
  return text.str();
}

}  // namespace hem::server
