// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Transparent huge pages for the triangulations' big arrays (internal to delaunay/).

#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tessera::delaunay::detail {

/// Asks the kernel (Linux, transparent huge pages in "always" or "madvise" mode) to back the
/// 2 MiB-aligned interior of the bytes [from, to) of the buffer at `data` with huge pages. The
/// conflict searches, the stars and the walks read the cell and point arrays at scattered places,
/// a TLB miss per access with 4 KiB pages, and each 4 KiB page of a growing array costs a page
/// fault when first touched (a 10^5-point 4D run spent about a sixth of its CPU time there, as
/// system time). A huge page is faulted in whole at the first touch of its 2 MiB (a partly used
/// one is resident in full; pages touched before the advice keep their 4 KiB pages), so callers
/// pass the range they are about to fill from the front. Advice only: ignored where unsupported
/// or refused, no effect on any result. Ranges under `min_bytes` (default 4 MiB) are left alone
/// (no system call for small batches); callers that fill the whole range (so that no advised
/// huge page is left partly used) pass kHugePageBytes: a range of 2 to 4 MiB usually holds one.
inline constexpr std::size_t kHugePageBytes = std::size_t(1) << 21;
inline void advise_huge_pages_bytes(const void* data, std::size_t from, std::size_t to,
                                    std::size_t min_bytes = 2 * kHugePageBytes) {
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

/// advise_huge_pages_bytes() on elements [from, to) of a vector's reserved buffer (to is clamped to
/// its capacity).
template <class Vector>
void advise_huge_pages(const Vector& v, std::size_t from, std::size_t to,
                       std::size_t min_bytes = 2 * kHugePageBytes) {
  using T = typename Vector::value_type;
  if (to > v.capacity()) to = v.capacity();
  if (to > from) advise_huge_pages_bytes(v.data(), from * sizeof(T), to * sizeof(T), min_bytes);
}

}  // namespace tessera::delaunay::detail
