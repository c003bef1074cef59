// SPDX-License-Identifier: MIT
#include "tool_support.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "tessera/common/error.h"
#include "tessera/common/log.h"
#include "tessera/kernel/predicate_stats.h"

namespace tessera::tools {

int run_tool(const char* tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kBadInput;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: internal error: out of memory\n", tool);
    return kInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", tool, e.what());
    return kInternal;
  }
}

namespace {
// "" when `value` is decimal digits of a number <= 2^64 - 1; else what is wrong ("" kind).
std::string unsigned_digits(const std::string& value, const char* kind) {
  const bool digits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) return std::string("expected a ") + kind + " integer, got '" + value + "'";
  // CLI11 saturates a larger number to 2^64 - 1 without a word: say so instead.
  const std::string max = "18446744073709551615";
  const std::size_t lead = std::min(value.find_first_not_of('0'), value.size());
  const std::string v = value.substr(lead);
  if (v.size() > max.size() || (v.size() == max.size() && v > max))
    return "'" + value + "' is out of range (at most " + max + ")";
  return {};
}
}  // namespace

std::string positive_integer(const std::string& value) {
  std::string why = unsigned_digits(value, "positive");
  if (why.empty() && value.find_first_not_of('0') == std::string::npos) why = "expected a positive integer, got '" + value + "'";
  return why;
}

std::string nonnegative_integer(const std::string& value) { return unsigned_digits(value, "non-negative"); }

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return int(kBadInput);
  }
  return std::nullopt;
}

nlohmann::json predicate_stats_json() {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < int(kernel::PredicateId::count); ++i) {
    const auto id = kernel::PredicateId(i);
    const auto c = kernel::predicate_stats(id);
    if (c.calls == 0) continue;
    j[kernel::predicate_name(id)] = {{"calls", c.calls},
                                     {"filter_failures", c.filter_failures},
                                     {"exact", c.exact},
                                     {"perturbed", c.perturbed}};
  }
  return j;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw InvalidInput("--stats-json " + path + ": cannot open for writing");
  out << j.dump(2) << "\n";
  if (!out) throw InvalidInput("--stats-json " + path + ": write failed");
}

void configure_logging(bool quiet) {
  log::set_sink({});
  log::set_level(quiet ? log::Level::Warning : log::Level::Progress);
}

}  // namespace tessera::tools
