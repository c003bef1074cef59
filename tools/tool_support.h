// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What every tool shares: the exit-code contract, error reporting, stats-JSON helpers. No
/// algorithm lives here (design guide, "tools/ holds no algorithm").

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

namespace tessera::tools {

/// Exit codes of every tool (design guide, "Tools: the stable contract").
enum ExitCode : int { kOk = 0, kInternal = 1, kBadInput = 2, kInvalidResult = 3 };

/// Thrown by a tool for a bad flag combination or value (exit 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs `body`, mapping exceptions to the exit-code contract with a one-line message on stderr
/// prefixed by the tool name: InvalidInput / UsageError -> 2, anything else -> 1.
int run_tool(const char* tool, const std::function<int()>& body);

/// Parses the command line with `app`. Returns nothing when the tool should run; otherwise the
/// exit status: 0 after --help (printed by CLI11), kBadInput after a parse error, reported on
/// stderr as "<tool>: error: <what>".
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* tool);

/// CLI11 check for counts: the value must be a positive decimal integer ("" when it is, else the
/// message; at most 2^64 - 1). Needed because CLI11 converts "-5" into a size_t by wrapping it.
std::string positive_integer(const std::string& value);

/// CLI11 check for seeds: a decimal integer in [0, 2^64 - 1] ("" when it is, else the message).
/// CLI11 wraps "-1" and saturates "99999999999999999999" into a uint64_t silently.
std::string nonnegative_integer(const std::string& value);

/// Per-predicate counters as JSON: {"orient3d": {"calls":..,"filter_failures":..,"exact":..,
/// "perturbed":..}, ...}, predicates with zero calls omitted.
nlohmann::json predicate_stats_json();

/// Writes `j` (pretty-printed) to `path`; throws InvalidInput if the file cannot be written.
void write_json(const std::string& path, const nlohmann::json& j);

/// Sets the logger for a tool: stderr sink, Level::Warning when quiet, else Level::Progress.
void configure_logging(bool quiet);

}  // namespace tessera::tools
