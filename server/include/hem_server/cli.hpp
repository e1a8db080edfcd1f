#pragma once
// The `hem` command line: one executable with subcommands (docs/formats.md).
// Exit 0 on success, 2 on bad usage or bad input, 1 on internal failure; data to `out`,
// messages to `err`.

#include <iosfwd>
#include <span>
#include <string>

namespace hem::server {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

int run_cli(std::span<const std::string> args, std::ostream& out, std::ostream& err);

// Subcommands (args without the subcommand name). They throw hem::InvalidInput for bad input;
// run_cli maps exceptions to exit codes.
int simulate_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int rig_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int frf_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int identify_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int effects_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int diagnose_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int fixed_points_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int import_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int profiles_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int samples_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int report_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);
int serve_command(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace hem::server
