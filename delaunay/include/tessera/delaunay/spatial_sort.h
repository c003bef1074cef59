// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Spatial sorting for incremental insertion: Biased Randomized Insertion Order (BRIO) rounds,
/// each round ordered along a Hilbert curve.
///
/// Amenta, Choi, Rote, "Incremental constructions con BRIO" (SoCG 2003): insert a random ~1/4 of
/// the points first (recursively), then the rest, and inside each round follow a space-filling
/// curve so that consecutive points are close (the previous vertex is a good walk hint). The
/// randomness between rounds keeps the expected work of randomized incremental construction; the
/// curve order inside a round keeps point location short and memory access local.
///
/// The Hilbert index is computed on a 2^b grid over the bounding box, b = ceil(log2(n) / D) + 3
/// bits per axis (about 2^(3D) grid cells per point; at most 63 / D), one level per lookup in a
/// state table built from Hamilton's formulation of Butz's algorithm (C. H. Hamilton, "Compact
/// Hilbert indices", Dalhousie University TR CS-2006-07, 2006). Each point's round is drawn from a
/// hash of (seed, index) with the probabilities of the prefix scheme (round k from the end holds
/// about ratio^k (1 - ratio) of the points), the points are grouped by round with a counting sort
/// in input order, and each round is sorted by key (LSD radix sort, 11-bit digits): no shuffle,
/// no gather at random positions. Shared by Triangulation3 and Triangulation4.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::delaunay {

/// Options of spatial_sort(); the defaults are the ones the triangulations use.
struct SpatialSortOptions {
  std::uint64_t seed = 0;     ///< seed of the shuffle that makes the rounds (deterministic)
  bool brio = true;           ///< false: one Hilbert-sorted round, no shuffle
  double round_ratio = 0.25;  ///< fraction of a range that goes to the earlier rounds
  std::size_t min_round = 256;  ///< ranges smaller than this are one round
  /// Optional memory for the sort's temporary arrays (keys, rounds, radix buffers: at most
  /// spatial_sort_scratch_bytes() bytes), used instead of fresh allocations when it is that
  /// large: e.g. the reserved, still unused capacity of an array the caller fills next, which
  /// then finds those pages resident (no second page fault and zeroing). Its content is garbage
  /// afterwards. Null: the sort allocates (and frees) its own.
  void* scratch = nullptr;
  std::size_t scratch_bytes = 0;  ///< size of `scratch`
  /// Return the ranks instead of the order: result[i] = the position of point i in the
  /// insertion order (the inverse permutation), from the same sort, written by a scatter.
  bool ranks = false;
};

/// Bytes of SpatialSortOptions::scratch that spatial_sort() of n points (any dimension) may use.
std::size_t spatial_sort_scratch_bytes(std::size_t n);

/// Hilbert index of grid cell `q` (D coordinates, each < 2^bits) on the D-dimensional Hilbert
/// curve of order `bits`. Precondition: D * bits <= 64.
template <int D>
std::uint64_t hilbert_key(const std::uint32_t (&q)[D], int bits);

/// Insertion order for `n` points stored contiguously as D doubles each (`coords[D*i + k]`).
/// Returns a permutation of 0..n-1 (its inverse with options.ranks). Non-finite coordinates do
/// not crash it (such points get an arbitrary place); callers reject them before inserting.
template <int D>
std::vector<Index> spatial_sort(const double* coords, std::size_t n,
                                const SpatialSortOptions& options = {});

/// spatial_sort() for 3D points.
inline std::vector<Index> spatial_sort(std::span<const Point3> points,
                                       const SpatialSortOptions& options = {}) {
  return spatial_sort<3>(points.empty() ? nullptr : &points[0].x, points.size(), options);
}

/// spatial_sort() for 4D points.
inline std::vector<Index> spatial_sort(std::span<const Point4> points,
                                       const SpatialSortOptions& options = {}) {
  return spatial_sort<4>(points.empty() ? nullptr : points[0].c.data(), points.size(), options);
}

}  // namespace tessera::delaunay
