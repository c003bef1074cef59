// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// An allocator that starts big arrays on a 2 MiB boundary, for the triangulations' arrays that
/// are backed by transparent huge pages (tessera/delaunay/huge_pages.h).

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace tessera::delaunay::detail {

/// std::allocator, except that blocks of at least 2 MiB start on a 2 MiB boundary. A huge page
/// covers an aligned 2 MiB only, so an array that starts anywhere else has up to 2 MiB at its
/// front (and as much at its back) in 4 KiB pages, a page fault each when first touched: about
/// 500 faults per array and batch, the better part of what is left with huge pages. The
/// alignment costs address space only (the skipped front is never touched).
template <class T>
struct HugePageAllocator {
  using value_type = T;
  /// Size and alignment from which blocks are aligned (one huge page).
  static constexpr std::size_t kAlign = std::size_t(1) << 21;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  /// n elements; aligned to kAlign when they take at least kAlign bytes.
  T* allocate(std::size_t n) {
    if (n * sizeof(T) < kAlign) return std::allocator<T>().allocate(n);
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kAlign)));
  }
  /// Frees a block of allocate(n) (the same n).
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kAlign) std::allocator<T>().deallocate(p, n);
    else ::operator delete(p, n * sizeof(T), std::align_val_t(kAlign));
  }
  template <class U>
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator<U>&) noexcept {
    return true;
  }
};

/// A std::vector on HugePageAllocator.
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

/// HugePageAllocator whose value-less construction leaves the element uninitialized (default
/// initialization): `resize(n)` on a vector of it only moves the end, for arrays whose new
/// elements are all written before they are read (the write of a fill is saved).
template <class T>
struct DefaultInitHugePageAllocator : HugePageAllocator<T> {
  DefaultInitHugePageAllocator() = default;
  template <class U>
  DefaultInitHugePageAllocator(const DefaultInitHugePageAllocator<U>&) noexcept {}

  /// Default-initializes *p without arguments, else constructs it from them.
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) ::new (static_cast<void*>(p)) U;
    else ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  friend bool operator==(const DefaultInitHugePageAllocator&,
                         const DefaultInitHugePageAllocator<U>&) noexcept {
    return true;
  }
};

}  // namespace tessera::delaunay::detail
