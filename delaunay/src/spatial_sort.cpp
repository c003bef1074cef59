// SPDX-License-Identifier: MIT
#include "tessera/delaunay/spatial_sort.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <utility>

namespace tessera::delaunay {

namespace {
/// hilbert_key's body, in line, so that the batch loop below can give `bits` as a constant
/// (fixed trip counts: the loops unroll and no loop exit is mispredicted).
template <int D>
[[gnu::always_inline]] inline std::uint64_t hilbert_key_impl(const std::uint32_t (&q)[D],
                                                           int bits) {
  // Skilling's AxesToTranspose: turn axis coordinates into the "transposed" Hilbert index, then
  // interleave its bits (most significant first) into one integer.
  std::uint32_t x[D];
  for (int i = 0; i < D; ++i) x[i] = q[i];
  const std::uint32_t m = std::uint32_t(1) << (bits - 1);
  // Branch-free (the tested bits are random: a branch per bit and axis would mispredict about
  // half the time); computes exactly Skilling's
  //   if (x[i] & qq) x[0] ^= p; else { t = (x[0] ^ x[i]) & p; x[0] ^= t; x[i] ^= t; }
  // (for i == 0 the else branch is a no-op, t being 0).
  for (std::uint32_t qq = m; qq > 1; qq >>= 1) {  // inverse undo
    const std::uint32_t p = qq - 1;
    for (int i = 0; i < D; ++i) {
      const std::uint32_t set = 0u - std::uint32_t((x[i] & qq) != 0);  // all ones if bit set
      const std::uint32_t t = (x[0] ^ x[i]) & p & ~set;
      x[0] ^= (p & set) | t;
      if (i != 0) x[i] ^= t;
    }
  }
  for (int i = 1; i < D; ++i) x[i] ^= x[i - 1];  // Gray encode
  std::uint32_t t = 0;
  for (std::uint32_t qq = m; qq > 1; qq >>= 1)
    t ^= (qq - 1) & (0u - std::uint32_t((x[D - 1] & qq) != 0));
  for (int i = 0; i < D; ++i) x[i] ^= t;
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < D; ++i) key = (key << 1) | ((x[i] >> b) & 1u);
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
/// cell keep an arbitrary order, which does not matter for locality.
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

/// LSD radix sort of (key, index) pairs on the low `key_bits` bits of the key (11-bit digits);
/// stable, so equal keys keep their (shuffled) order.
void radix_sort(std::vector<std::pair<std::uint64_t, Index>>& a,
                std::vector<std::pair<std::uint64_t, Index>>& tmp, int key_bits) {
  constexpr int DIGIT = 11;
  constexpr std::size_t BUCKETS = std::size_t(1) << DIGIT;
  tmp.resize(a.size());
  std::vector<std::size_t> count(BUCKETS);
  for (int shift = 0; shift < key_bits; shift += DIGIT) {
    std::fill(count.begin(), count.end(), 0);
    for (const auto& x : a) ++count[(x.first >> shift) & (BUCKETS - 1)];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t t = c;
      c = sum;
      sum += t;
    }
    for (const auto& x : a) tmp[count[(x.first >> shift) & (BUCKETS - 1)]++] = x;
    a.swap(tmp);
  }
}

/// Sorts the indices [begin, end) by their precomputed Hilbert keys.
void hilbert_sort_range(const std::vector<std::uint64_t>& keys, int key_bits, Index* begin,
                        Index* end, std::vector<std::pair<std::uint64_t, Index>>& scratch,
                        std::vector<std::pair<std::uint64_t, Index>>& tmp) {
  const std::size_t m = std::size_t(end - begin);
  scratch.resize(m);
  for (std::size_t i = 0; i < m; ++i) scratch[i] = {keys[begin[i]], begin[i]};
  if (m < 4096) std::sort(scratch.begin(), scratch.end());
  else radix_sort(scratch, tmp, key_bits);
  for (std::size_t i = 0; i < m; ++i) begin[i] = scratch[i].second;
}

}  // namespace

template <int D>
std::vector<Index> spatial_sort(const double* coords, std::size_t n, const SpatialSortOptions& options) {
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), Index(0));
  if (n < 2) return order;
  const Grid<D> g = make_grid<D>(coords, n);
  // Keys in input order (sequential reads of the coordinates); the rounds then gather 8-byte
  // keys instead of D doubles at shuffled positions.
  std::vector<std::uint64_t> keys(n);
  keys_dispatch<D>(g, coords, n, keys.data(), std::make_integer_sequence<int, 63 / D - 3>{});
  const int key_bits = D * g.bits;
  std::vector<std::pair<std::uint64_t, Index>> scratch, tmp;
  if (!options.brio) {
    hilbert_sort_range(keys, key_bits, order.data(), order.data() + n, scratch, tmp);
    return order;
  }
  std::mt19937_64 rng(options.seed);
  std::shuffle(order.begin(), order.end(), rng);
  // Rounds from the last (largest) to the first: [0, n*r^k) ... [n*r, n).
  const double ratio = std::clamp(options.round_ratio, 0.0, 0.9);
  std::size_t end = n;
  while (end > 0) {
    std::size_t begin = end > options.min_round ? std::size_t(double(end) * ratio) : 0;
    if (begin >= end) begin = 0;
    hilbert_sort_range(keys, key_bits, order.data() + begin, order.data() + end, scratch, tmp);
    end = begin;
  }
  return order;
}

template std::uint64_t hilbert_key<2>(const std::uint32_t (&)[2], int);
template std::uint64_t hilbert_key<3>(const std::uint32_t (&)[3], int);
template std::uint64_t hilbert_key<4>(const std::uint32_t (&)[4], int);
template std::vector<Index> spatial_sort<2>(const double*, std::size_t, const SpatialSortOptions&);
template std::vector<Index> spatial_sort<3>(const double*, std::size_t, const SpatialSortOptions&);
template std::vector<Index> spatial_sort<4>(const double*, std::size_t, const SpatialSortOptions&);

}  // namespace tessera::delaunay
