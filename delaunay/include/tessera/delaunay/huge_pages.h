// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Transparent huge pages for the big arrays of the triangulations and of the refiner's
/// restricted complex (with huge_page_allocator.h).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>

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
void advise_huge_pages_bytes(const void* data, std::size_t from, std::size_t to,
                             std::size_t min_bytes = 2 * kHugePageBytes);

/// advise_huge_pages_bytes() on elements [from, to) of a vector's reserved buffer (to is clamped to
/// its capacity).
template <class Vector>
void advise_huge_pages(const Vector& v, std::size_t from, std::size_t to,
                       std::size_t min_bytes = 2 * kHugePageBytes) {
  using T = typename Vector::value_type;
  if (to > v.capacity()) to = v.capacity();
  if (to > from) advise_huge_pages_bytes(v.data(), from * sizeof(T), to * sizeof(T), min_bytes);
}

/// `end` (an address, or a byte count from a 2 MiB-aligned start) moved to the end of its huge
/// page when at least 3/4 of that page lies before it, else `end` itself: the rule of
/// advise_huge_pages_filled() and reserve_huge_pages().
constexpr std::uintptr_t filled_huge_page_end(std::uintptr_t end) {
  return (end & (kHugePageBytes - 1)) >= kHugePageBytes / 4 * 3 ? (end | (kHugePageBytes - 1)) + 1
                                                                 : end;
}

/// advise_huge_pages() on elements [from, to) of `v`, which the caller fills up to `to`, with
/// the last, partly filled huge page too when at least 3/4 of it is filled (and it is within the
/// capacity): then at most 512 KiB of it is resident unused, against at least 384 page faults of
/// 4 KiB saved (about 9 us each in a virtual machine: 2.2 ms per MiB of 4 KiB pages against
/// 0.06 for huge pages, measured). A last huge page filled less stays in 4 KiB pages.
template <class Vector>
void advise_huge_pages_filled(const Vector& v, std::size_t from, std::size_t to,
                              std::size_t min_bytes = kHugePageBytes) {
  using T = typename Vector::value_type;
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t end = filled_huge_page_end(b + to * sizeof(T));
  advise_huge_pages(v, from, std::size_t((end - b + sizeof(T) - 1) / sizeof(T)), min_bytes);
}

/// Reserves room for n elements in `v` (a HugePageVector: blocks of at least 2 MiB start on a
/// 2 MiB boundary), with the capacity rounded up to the end of the last huge page when
/// advise_huge_pages_filled() takes it, and advises huge pages for the elements from size() to
/// n, which the caller is about to fill from the front.
template <class Vector>
void reserve_huge_pages(Vector& v, std::size_t n) {
  using T = typename Vector::value_type;
  const std::size_t bytes = n * sizeof(T);
  const std::size_t cap =
      bytes >= kHugePageBytes ? (filled_huge_page_end(bytes) + sizeof(T) - 1) / sizeof(T) : n;
  if (v.capacity() >= n) {  // (no reallocation for the rounding alone)
    advise_huge_pages_filled(v, v.size(), n);
    return;
  }
  // A new block, advised before the old elements are copied in: the copy would fault its first
  // pages in as 4 KiB pages, and with them its first huge page. (Moved: elements may own memory.)
  Vector fresh;
  fresh.reserve(cap);
  advise_huge_pages_filled(fresh, 0, n);
  fresh.assign(std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  v.swap(fresh);
}

/// Room for n elements in `v` (a HugePageVector filled from the front a little at a time, as the
/// cell arrays of single insertions), in place of std::vector's own growth, which copies into a
/// block of 4 KiB pages (a fault per page for the copy and another per page of the fills after
/// it): when the capacity is short, reserve_huge_pages() of twice it (at least n), advised whole.
/// A huge page is faulted in at its first touch only, so the reserved tail costs nothing until
/// the fills reach it; the huge page they end in is resident in full (at most 2 MiB per array).
template <class Vector>
void grow_huge_pages(Vector& v, std::size_t n) {
  if (v.capacity() < n) reserve_huge_pages(v, std::max(n, 2 * v.capacity()));
}

}  // namespace tessera::delaunay::detail
