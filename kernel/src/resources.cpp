// SPDX-License-Identifier: MIT
#include "tessera/common/resources.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace tessera {
namespace {
std::uint64_t read_status_kib(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  std::uint64_t kib = 0;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, key, n) == 0 && line[n] == ':') {
      unsigned long long v = 0;
      if (std::sscanf(line + n + 1, "%llu", &v) == 1) kib = v;
      break;
    }
  }
  std::fclose(f);
  return kib * 1024;
}
// First unsigned integer of a one-line file ("max" or a missing file give 0).
std::uint64_t read_limit(const char* path) {
  std::FILE* f = std::fopen(path, "r");
  if (!f) return 0;
  unsigned long long v = 0;
  const bool ok = std::fscanf(f, "%llu", &v) == 1;
  std::fclose(f);
  return ok ? v : 0;
}
}  // namespace

std::uint64_t usable_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  std::uint64_t m = pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const std::uint64_t limit = read_limit(path);  // v1 reports ~2^63 when unlimited
    if (limit > 0 && (m == 0 || limit < m)) m = limit;
  }
  return m;
}

std::uint64_t peak_rss_bytes() { return read_status_kib("VmHWM"); }
std::uint64_t current_rss_bytes() { return read_status_kib("VmRSS"); }

}  // namespace tessera
