// SPDX-License-Identifier: MIT
// advise_huge_pages_bytes(): the one system call behind huge_pages.h (out of line, so that the
// public header does not pull in <sys/mman.h>).
#include "tessera/delaunay/huge_pages.h"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tessera::delaunay::detail {

void advise_huge_pages_bytes(const void* data, std::size_t from, std::size_t to, std::size_t min_bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHugePage = kHugePageBytes;
  if (to <= from || to - from < min_bytes || to - from < kHugePage) return;
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t lo = (b + from + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t hi = (b + to) & ~(kHugePage - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)data;
  (void)from;
  (void)to;
  (void)min_bytes;
#endif
}

}  // namespace tessera::delaunay::detail
