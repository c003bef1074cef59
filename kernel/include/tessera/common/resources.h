// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Process resource measurements for statistics and benchmarks: wall-clock timer, peak resident
/// set size.

#include <chrono>
#include <cstdint>

namespace tessera {

/// Peak resident set size of this process in bytes (Linux: VmHWM), 0 when unknown.
std::uint64_t peak_rss_bytes();

/// Current resident set size of this process in bytes (Linux: VmRSS), 0 when unknown.
std::uint64_t current_rss_bytes();

/// Memory this process may use in bytes: the physical memory, or the cgroup (v2 memory.max, v1
/// memory.limit_in_bytes) limit when that is lower (containers); 0 when unknown.
std::uint64_t usable_memory_bytes();

/// A wall-clock stopwatch started at construction.
class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  /// Seconds since construction or the last reset().
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace tessera
