// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A small levelled logger with a replaceable sink (design guide, "Errors, logging, progress").
/// The library logs through it; tools install a sink (stderr by default) and set the level
/// (`--quiet` -> Level::Warning). Thread-safe: the sink is called under a mutex.

#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace tessera::log {

/// Severity, lowest first.
enum class Level : int { Debug = 0, Info = 1, Progress = 2, Warning = 3, Error = 4, Off = 5 };

/// A sink receives every message at or above the current level.
using Sink = std::function<void(Level, std::string_view)>;

/// Replaces the sink (an empty function restores the default stderr sink). Returns the old one.
Sink set_sink(Sink sink);
/// Sets the minimum level that reaches the sink (default Level::Info).
void set_level(Level level);
/// Current minimum level.
Level level();
/// True when a message at `l` would reach the sink (use it to skip building costly messages).
bool enabled(Level l);
/// Sends one message to the sink if `l` is enabled.
void write(Level l, std::string_view message);
/// Name of a level ("debug", "info", ...).
const char* level_name(Level l);

/// Formats the arguments with operator<< and writes them at level `l`.
template <class... Args>
void message(Level l, const Args&... args) {
  if (!enabled(l)) return;
  std::ostringstream os;
  (os << ... << args);
  write(l, os.str());
}
template <class... Args> void debug(const Args&... a) { message(Level::Debug, a...); }
template <class... Args> void info(const Args&... a) { message(Level::Info, a...); }
template <class... Args> void progress(const Args&... a) { message(Level::Progress, a...); }
template <class... Args> void warning(const Args&... a) { message(Level::Warning, a...); }
template <class... Args> void error(const Args&... a) { message(Level::Error, a...); }

}  // namespace tessera::log
