// SPDX-License-Identifier: MIT
#include "tessera/delaunay/spatial_sort.h"

#include "tessera/delaunay/huge_pages.h"
#include "tessera/delaunay/huge_page_allocator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

namespace tessera::delaunay {

namespace {

// ---- Hilbert index by a state table --------------------------------------------------------
//
// Hamilton's formulation of Butz's algorithm (C. H. Hamilton, "Compact Hilbert indices",
// Dalhousie TR CS-2006-07, Algorithm 2): walking from the most significant bit down, the D bits
// of the coordinates at one level (one per axis) are transformed by the current sub-cube's
// orientation T_(e,d)(b) = (b xor e) rotated right by d + 1, the inverse Gray code of the result
// is the next D-bit digit w of the index, and the orientation becomes
// e <- e xor (entry(w) rotated left by d + 1), d <- d + dir(w) + 1 (mod D). The orientation
// (e, d) takes 2^D * D values, so one level is one lookup in a table of (state, bits) ->
// (digit, next state), computed at compile time from those formulas.

constexpr unsigned rotate_right(unsigned b, int k, int D) {
  k %= D;
  const unsigned mask = (1u << D) - 1;
  return k == 0 ? b : ((b >> k) | (b << (D - k))) & mask;
}
constexpr unsigned rotate_left(unsigned b, int k, int D) {
  k %= D;
  const unsigned mask = (1u << D) - 1;
  return k == 0 ? b : ((b << k) | (b >> (D - k))) & mask;
}
constexpr unsigned gray(unsigned i) { return i ^ (i >> 1); }
constexpr unsigned gray_inverse(unsigned g) {
  unsigned i = g;
  for (int s = 1; s < 32; s <<= 1) i ^= i >> s;
  return i;
}
constexpr int trailing_ones(unsigned i) {
  int c = 0;
  while (i & 1u) {
    ++c;
    i >>= 1;
  }
  return c;
}
/// Entry corner of sub-cube w (Hamilton, Lemma 2.5).
constexpr unsigned entry_of(unsigned w) { return w == 0 ? 0 : gray(2 * ((w - 1) / 2)); }
/// Intra-sub-cube direction of sub-cube w (Hamilton, Lemma 2.8).
constexpr int direction_of(unsigned w, int D) {
  return w == 0 ? 0 : (w % 2 == 0 ? trailing_ones(w - 1) : trailing_ones(w)) % D;
}

/// table[(state << D) | bits] = (next_state << 2D) | (digit): `state` = e * D + d; the stored
/// next state is pre-shifted by D so that it is the next lookup's base.
template <int D>
struct HilbertTable {
  static constexpr int STATES = (1 << D) * D;
  std::array<std::uint16_t, STATES << D> entry{};
  constexpr HilbertTable() {
    for (int s = 0; s < STATES; ++s) {
      const unsigned e = unsigned(s / D);
      const int d = s % D;
      for (unsigned l = 0; l < (1u << D); ++l) {
        const unsigned w = gray_inverse(rotate_right(l ^ e, d + 1, D));
        const unsigned e2 = e ^ rotate_left(entry_of(w), d + 1, D);
        const int d2 = (d + direction_of(w, D) + 1) % D;
        const unsigned next = e2 * unsigned(D) + unsigned(d2);
        entry[(std::size_t(s) << D) | l] = std::uint16_t(((next << D) << D) | w);
      }
    }
  }
};
template <int D>
constexpr HilbertTable<D> hilbert_table{};

/// The Hilbert index of grid cell q on the order-`bits` curve (bits is a constant in the batch
/// loop below: the level loop unrolls).
template <int D>
[[gnu::always_inline]] inline std::uint64_t hilbert_key_impl(const std::uint32_t (&q)[D],
                                                             int bits) {
  const auto& table = hilbert_table<D>.entry;
  constexpr unsigned DIGIT = (1u << D) - 1;
  std::uint64_t key = 0;
  unsigned base = 0;  // (state << D) of the initial orientation e = 0, d = 0
  for (int b = bits - 1; b >= 0; --b) {
    unsigned l = 0;
    for (int i = 0; i < D; ++i) l |= ((q[i] >> b) & 1u) << i;
    const unsigned t = table[base | l];
    key = (key << D) | (t & DIGIT);
    base = t >> D;
  }
  return key;
}

}  // namespace

template <int D>
std::uint64_t hilbert_key(const std::uint32_t (&q)[D], int bits) {
  return hilbert_key_impl<D>(q, bits);
}

namespace {

template <int D>
struct Grid {
  double lo[D];
  double scale[D];
  int bits;
};

/// Bits per axis: about 2^(3D) grid cells per point, far fewer bits than 63 / D for
/// ordinary n, which makes the keys cheaper and the radix sort shorter. Points sharing a grid
/// cell keep their input order, which does not matter for locality.
template <int D>
int bits_for(std::size_t n) {
  int lg = 0;
  while (lg < 63 && (std::uint64_t(1) << lg) < n) ++lg;
  return std::clamp((lg + D - 1) / D + 3, 4, 63 / D);
}

template <int D>
Grid<D> make_grid(const double* coords, std::size_t n) {
  Grid<D> g{};
  g.bits = bits_for<D>(n);
  double lo[D], hi[D];
  for (int k = 0; k < D; ++k) {
    lo[k] = INFINITY;
    hi[k] = -INFINITY;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) {
      const double v = coords[D * i + k];
      if (!std::isfinite(v)) continue;
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  const double cells = double((std::uint64_t(1) << g.bits) - 1);
  for (int k = 0; k < D; ++k) {
    if (!(lo[k] <= hi[k])) lo[k] = hi[k] = 0;  // no finite value on this axis
    g.lo[k] = lo[k];
    // Halve both before subtracting so that the extent of a box spanning -DBL_MAX..DBL_MAX
    // does not overflow.
    const double half_extent = hi[k] / 2 - lo[k] / 2;
    g.scale[k] = half_extent > 0 ? cells / 2 / half_extent : 0.0;
  }
  return g;
}

/// Keys of n points (bits = BITS == g.bits, a constant: see hilbert_key_impl).
template <int D, int BITS>
void keys_of(const Grid<D>& g, const double* coords, std::size_t n, std::uint64_t* keys) {
  const double max_cell = double((std::uint64_t(1) << BITS) - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = coords + std::size_t(D) * i;
    std::uint32_t q[D];
    for (int k = 0; k < D; ++k) {
      double c = (p[k] / 2 - g.lo[k] / 2) * 2 * g.scale[k];
      if (!(c >= 0)) c = 0;  // also catches NaN
      if (c > max_cell) c = max_cell;
      q[k] = std::uint32_t(c);
    }
    keys[i] = hilbert_key_impl<D>(q, BITS);
  }
}

/// keys_of with the constant g.bits (bits_for's range is [4, 63 / D]).
template <int D, int... B>
void keys_dispatch(const Grid<D>& g, const double* coords, std::size_t n, std::uint64_t* keys,
                   std::integer_sequence<int, B...>) {
  ((g.bits == B + 4 ? keys_of<D, B + 4>(g, coords, n, keys) : void()), ...);
}

/// splitmix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014):
/// a hash of (seed, i), so that each point's round is drawn in input order, without a shuffle.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// One element of a round: the Hilbert key and the point's index, either packed into one word
/// (key << 32 | index, when the key has at most 32 bits: half the memory traffic) or as a pair.
struct Packed {
  std::uint64_t v;
  static Packed make(std::uint64_t key, Index i) { return {(key << 32) | i}; }
  std::uint64_t key() const { return v >> 32; }
  Index index() const { return Index(v); }
  bool operator<(const Packed& o) const { return v < o.v; }
};
struct Pair {
  std::uint64_t k;
  Index i;
  static Pair make(std::uint64_t key, Index i) { return {key, i}; }
  std::uint64_t key() const { return k; }
  Index index() const { return i; }
  bool operator<(const Pair& o) const { return k != o.k ? k < o.k : i < o.i; }
};

/// The caller's scratch memory (SpatialSortOptions::scratch), handed out from the front in
/// 64-byte aligned pieces; empty when the caller gave none or it is too small for the sort.
struct Arena {
  std::byte* next = nullptr;
  std::byte* end = nullptr;
};

/// Frees a scratch() array that was allocated (not carved from the arena).
template <class T>
struct ScratchDeleter {
  std::size_t n;
  bool owned;
  void operator()(T* p) const {
    if (owned) detail::HugePageAllocator<T>().deallocate(p, n);
  }
};

/// An uninitialized scratch array of n elements of a trivial type (every element is written
/// before it is read: no zeroing pass): from the arena when it has room, else allocated,
/// 2 MiB-aligned and on huge pages (huge_pages.h): freed before the triangulation's peak, so the
/// partly used last huge page costs no peak memory, and it saves a page fault per 4 KiB.
template <class T>
std::unique_ptr<T[], ScratchDeleter<T>> scratch(std::size_t n, Arena& arena) {
  static_assert(std::is_trivial_v<T> && alignof(T) <= 64);
  const std::size_t bytes = (n * sizeof(T) + 63) & ~std::size_t(63);
  if (arena.next != nullptr && std::size_t(arena.end - arena.next) >= bytes) {
    T* a = reinterpret_cast<T*>(arena.next);
    arena.next += bytes;
    return {a, ScratchDeleter<T>{n, false}};
  }
  T* a = detail::HugePageAllocator<T>().allocate(n);
  detail::advise_huge_pages_bytes(a, 0, n * sizeof(T), detail::kHugePageBytes);
  return {a, ScratchDeleter<T>{n, true}};
}

/// The arena of options.scratch when it holds spatial_sort_scratch_bytes(n), else empty.
Arena arena_of(const SpatialSortOptions& options, std::size_t n) {
  if (options.scratch == nullptr || options.scratch_bytes < spatial_sort_scratch_bytes(n))
    return {};
  std::byte* const b = static_cast<std::byte*>(options.scratch);
  std::byte* const a = reinterpret_cast<std::byte*>(
      (reinterpret_cast<std::uintptr_t>(b) + 63) & ~std::uintptr_t(63));
  return {a, b + options.scratch_bytes};
}

/// Stable LSD radix sort of [a, a + m) on the low `key_bits` bits of the keys (11-bit digits),
/// through tmp (same size); equal keys keep their (input) order.
template <class E>
void radix_sort(E* a, E* tmp, std::size_t m, int key_bits) {
  constexpr int DIGIT = 11;
  constexpr std::size_t BUCKETS = std::size_t(1) << DIGIT;
  std::array<std::size_t, BUCKETS> count;
  E* src = a;
  E* dst = tmp;
  for (int shift = 0; shift < key_bits; shift += DIGIT) {
    count.fill(0);
    for (std::size_t i = 0; i < m; ++i) ++count[(src[i].key() >> shift) & (BUCKETS - 1)];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t t = c;
      c = sum;
      sum += t;
    }
    for (std::size_t i = 0; i < m; ++i)
      dst[count[(src[i].key() >> shift) & (BUCKETS - 1)]++] = src[i];
    std::swap(src, dst);
  }
  if (src != a) std::copy(src, src + m, a);
}

/// The rounds and the curve order: each point's round drawn from (seed, index); round k (the
/// last inserted is round 0) holds about ratio^k (1 - ratio) of the points, as the successive
/// prefixes [0, n ratio^k) of a shuffle would (Amenta–Choi–Rote); the first round is the rest
/// once a round would have at most min_round points. Points are grouped by round (first round
/// first) with a counting sort in input order, then each round is sorted by key.
template <class E>
std::vector<Index> order_rounds(const std::uint64_t* keys, std::size_t n, int key_bits,
                                const SpatialSortOptions& options, Arena& arena) {
  // Number of rounds, as the prefix scheme would make them.
  int rounds = 1;
  double ratio = 0;
  if (options.brio) {
    ratio = std::clamp(options.round_ratio, 0.0, 0.9);
    std::size_t end = n;
    while (end > options.min_round) {
      const std::size_t begin = std::size_t(double(end) * ratio);
      if (begin == 0 || begin >= end) break;
      end = begin;
      ++rounds;
    }
  }
  // P(round >= k) = ratio^k: thresholds on a uniform 53-bit draw.
  std::vector<std::uint64_t> threshold(std::size_t(rounds), 0);
  for (int k = 1; k < rounds; ++k)
    threshold[std::size_t(k)] = std::uint64_t(std::ldexp(std::pow(ratio, k), 53));
  // rounds <= 1 + log(2^32) / log(1 / 0.9) < 256 for any n of 32-bit indices.
  const auto round_of = scratch<std::uint8_t>(rounds > 1 ? n : 0, arena);
  std::vector<std::size_t> start(std::size_t(rounds) + 1, 0);
  if (rounds > 1) {
    const std::uint64_t seed = mix64(options.seed ^ 0x9e3779b97f4a7c15ULL);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t u = mix64(seed + i) >> 11;
      int r = 0;
      for (int k = 1; k < rounds; ++k) r += u < threshold[std::size_t(k)];
      round_of[i] = std::uint8_t(rounds - 1 - r);  // slot 0 = the first round inserted
      ++start[std::size_t(rounds - r)];
    }
  } else {
    start[1] = n;
  }
  for (int k = 0; k < rounds; ++k) start[std::size_t(k) + 1] += start[std::size_t(k)];
  const auto items = scratch<E>(n, arena);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      items[fill[rounds > 1 ? round_of[i] : 0]++] = E::make(keys[i], Index(i));
  }
  // The radix sort's buffer, allocated once for the largest round (no regrowth onto fresh pages).
  std::size_t largest = 0;
  for (int k = 0; k < rounds; ++k)
    largest = std::max(largest, start[std::size_t(k) + 1] - start[std::size_t(k)]);
  const auto tmp = scratch<E>(largest >= 4096 ? largest : 0, arena);
  for (int k = 0; k < rounds; ++k) {
    E* a = items.get() + start[std::size_t(k)];
    const std::size_t m = start[std::size_t(k) + 1] - start[std::size_t(k)];
    if (m < 4096) {
      std::sort(a, a + m);  // (key, index): the stable order
    } else {
      radix_sort(a, tmp.get(), m, key_bits);
    }
  }
  std::vector<Index> order;  // filled in full: huge pages waste nothing (the batch keeps it)
  order.reserve(n);
  detail::advise_huge_pages(order, 0, n, detail::kHugePageBytes);
  order.resize(n);
  if (options.ranks) {
    for (std::size_t i = 0; i < n; ++i) order[items[i].index()] = Index(i);
  } else {
    for (std::size_t i = 0; i < n; ++i) order[i] = items[i].index();
  }
  return order;
}

}  // namespace

template <int D>
std::vector<Index> spatial_sort(const double* coords, std::size_t n,
                                const SpatialSortOptions& options) {
  if (n < 2) return std::vector<Index>(n, Index(0));
  const Grid<D> g = make_grid<D>(coords, n);
  // Keys in input order (sequential reads of the coordinates).
  Arena arena = arena_of(options, n);
  const auto keys = scratch<std::uint64_t>(n, arena);
  keys_dispatch<D>(g, coords, n, keys.get(), std::make_integer_sequence<int, 63 / D - 3>{});
  const int key_bits = D * g.bits;
  return key_bits <= 32 ? order_rounds<Packed>(keys.get(), n, key_bits, options, arena)
                        : order_rounds<Pair>(keys.get(), n, key_bits, options, arena);
}

std::size_t spatial_sort_scratch_bytes(std::size_t n) {
  // keys, round_of, items and the radix buffer (at most n each, Pair elements at worst), each
  // rounded up to 64 bytes, and the alignment of the start (five roundings of < 64 bytes).
  return 8 * n + n + 2 * sizeof(Pair) * n + 5 * 64;
}

template std::uint64_t hilbert_key<2>(const std::uint32_t (&)[2], int);
template std::uint64_t hilbert_key<3>(const std::uint32_t (&)[3], int);
template std::uint64_t hilbert_key<4>(const std::uint32_t (&)[4], int);
template std::vector<Index> spatial_sort<2>(const double*, std::size_t, const SpatialSortOptions&);
template std::vector<Index> spatial_sort<3>(const double*, std::size_t, const SpatialSortOptions&);
template std::vector<Index> spatial_sort<4>(const double*, std::size_t, const SpatialSortOptions&);

}  // namespace tessera::delaunay
