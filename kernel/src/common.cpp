// SPDX-License-Identifier: MIT
#include "tessera/common/error.h"
#include "tessera/common/log.h"

#include <cstdio>
#include <mutex>

namespace tessera {
namespace detail {
void assertion_failed(const char* expr, const char* file, int line, const char* msg) {
  std::string s = std::string("tessera internal error: assertion `") + expr + "` failed at " +
                  file + ":" + std::to_string(line);
  if (msg) s += std::string(": ") + msg;
  throw InternalError(s);
}
}  // namespace detail

namespace log {
namespace {
std::mutex g_mutex;
Sink g_sink;
Level g_level = Level::Info;

void default_sink(Level l, std::string_view m) {
  if (l == Level::Progress || l == Level::Info)
    std::fprintf(stderr, "%.*s\n", int(m.size()), m.data());
  else
    std::fprintf(stderr, "[%s] %.*s\n", level_name(l), int(m.size()), m.data());
}
}  // namespace

Sink set_sink(Sink sink) {
  std::lock_guard<std::mutex> lock(g_mutex);
  Sink old = std::move(g_sink);
  g_sink = std::move(sink);
  return old;
}
void set_level(Level l) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_level = l;
}
Level level() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_level;
}
bool enabled(Level l) { return l != Level::Off && int(l) >= int(level()); }
void write(Level l, std::string_view m) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (l == Level::Off || int(l) < int(g_level)) return;
  if (g_sink)
    g_sink(l, m);
  else
    default_sink(l, m);
}
const char* level_name(Level l) {
  switch (l) {
    case Level::Debug: return "debug";
    case Level::Info: return "info";
    case Level::Progress: return "progress";
    case Level::Warning: return "warning";
    case Level::Error: return "error";
    case Level::Off: return "off";
  }
  return "?";
}
}  // namespace log
}  // namespace tessera
