#pragma once
// Command-line parsing for the `hem` subcommands: `--name value`, `--name=value` and flags,
// checked against the options a subcommand declares, with messages that name the option.

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hem::server {

struct OptionSpec {
  std::string_view name;  // without the leading dashes
  bool takes_value;
  std::string_view help;
};

class Arguments {
 public:
  // Throws InvalidInput on an unknown option or a missing value.
  Arguments(std::span<const std::string> args, std::span<const OptionSpec> spec);

  bool has(std::string_view name) const;
  std::optional<std::string> value(std::string_view name) const;  // the last one given
  std::vector<std::string> values(std::string_view name) const;   // every one, in order
  std::string required(std::string_view name) const;              // throws InvalidInput when absent
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>, std::less<>> values_;
  std::vector<std::string> positional_;
};

// A finite number; `what` names it in the message.
double parse_number(std::string_view text, std::string_view what);
// "A" or "A,B,C": finite numbers.
std::vector<double> parse_number_list(std::string_view text, std::string_view what);
// "LO:HI:STEP" (inclusive, LO <= HI, STEP > 0), or a comma list, or one number.
std::vector<double> parse_range(std::string_view text, std::string_view what);
// How many values parse_range(text, what) gives, found without making them (a grid is checked
// by its size before it is built). Throws as parse_range does for a range that is not one.
std::size_t range_point_count(std::string_view text, std::string_view what);

// The option table as help text.
std::string options_help(std::span<const OptionSpec> spec);

}  // namespace hem::server
