// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Anatomy of a cell of Triangulation4 (a 4-simplex), drawn once; every 4D file refers to it.
/// It is the 4D twin of delaunay/anatomy.h (3D), with the same conventions one dimension up.
///
/// ```
///                          v4
///                        .'|'.
///                      .'  |  '.             a 4-simplex has 5 vertices, 10 edges {i,j},
///                    .'    |    '.           10 triangles (named by the complementary pair),
///                  v0------+------v3         5 tetrahedral facets and no faithful flat picture:
///                   \ '.   |   .' /          every pair of vertices is joined by an edge.
///                    \  '. | .'  /
///                     \   v2    /            facet f = the tetrahedron of the four vertices
///                      \  |    /                       other than v_f ("opposite v_f")
///                       \ |   /
///                        v1
/// ```
///
/// Storage (Triangulation4, flat arrays, HXT/Geogram style):
/// - a cell c owns 10 consecutive Index slots: vertices v0..v4 then neighbours n0..n4
///   (40 bytes per cell; during an insertion the conflict search keeps its marks in the top bits
///   of n0 and n1, neighbour references being below 2^31);
/// - neighbour n_f is the cell across facet f, encoded `5 * c' + f'` where f' is the facet of c'
///   that we cross (the mirror facet): n_{f'}(c') == 5 * c + f always holds (decoded by a
///   multiply-high division by 5; cell numbers are below kMaxCells4 = floor(2^31 / 5), so
///   references are below 2^31 and neighbour slot numbers 10 c + 5 + f below 2^32);
/// - one infinite vertex, INFINITE_VERTEX4, closes the triangulation: every hull facet has an
///   infinite cell behind it; a cell is infinite when one of its five vertices is infinite;
/// - a free cell has v0 == NONE; free cell slots are kept on a stack (the free list), nothing is
///   erased mid-array.
///
/// Orientation (sign conventions of kernel/predicates.h):
/// - a finite cell is positive: orient4d(p(v0), p(v1), p(v2), p(v3), p(v4)) == POSITIVE;
/// - replacing v_f by a point q: POSITIVE means q is on v_f's side of facet f (inside for that
///   facet), NEGATIVE means q sees facet f from outside (the visibility walk crosses it);
/// - an infinite cell is positive as if the infinite vertex were a point far beyond its hull
///   facet: replacing the infinite vertex by q gives POSITIVE exactly when q is strictly beyond
///   the hull facet, NEGATIVE when q is on the triangulation's side, ZERO when q is in the
///   facet's 3-flat.
///
/// Conflict (Bowyer-Watson, Delaunay or regular):
/// - finite cell: insphere4_perturbed (power_test4_perturbed when weighted) of the five vertices
///   and q is POSITIVE;
/// - infinite cell: orient4d with q in place of the infinite vertex is POSITIVE, or it is ZERO and
///   cohyperplanar_side_of_bounded_sphere_perturbed (cohyperplanar_power_test_perturbed) of the
///   four finite vertices and q is POSITIVE.

#include <cstddef>
#include <cstdint>

#include "tessera/kernel/point.h"

namespace tessera::delaunay {

/// The one infinite vertex of a Triangulation4 (not an index into the vertex arrays).
inline constexpr Index INFINITE_VERTEX4 = NONE - 1;

/// Cell numbers of a Triangulation4 are below this bound, floor(2^31 / 5) = 429496729: neighbour
/// references 5 c + f are then at most 2^31 - 4 (their top bit is free for the conflict search's
/// marks).
inline constexpr std::size_t kMaxCells4 = (std::size_t(1) << 31) / 5;

/// Neighbour reference `5 * cell + facet` (see the anatomy above).
constexpr Index encode_facet4(Index cell, int facet) { return 5 * cell + Index(facet); }
/// Cell of a neighbour reference: ref / 5 as a multiply-high by 0x66666667 = (2^33 + 3) / 5, exact
/// for ref < 2^33 / 3 (the error 3 ref / (5 * 2^33) stays below 1/5), which covers every reference
/// (< 2^31). The factor fits a 32-bit immediate (a three-operand multiply, no register copies),
/// and the result is known to be below 2^29 (no zero extension before it indexes the cells).
constexpr Index facet_cell4(Index ref) {
  return Index((std::uint64_t(ref) * 0x66666667u) >> 33);
}
/// Facet index (0..4) of a neighbour reference.
constexpr int facet_index4(Index ref) { return int(ref - 5 * facet_cell4(ref)); }
static_assert(facet_cell4(0x7fffffffu) == 0x7fffffffu / 5 && facet_index4(0x7fffffffu) == 2 &&
              facet_cell4(2147483644u) == 429496728u && facet_index4(2147483644u) == 4 &&
              facet_cell4(2863311530u) == 2863311530u / 5);

}  // namespace tessera::delaunay
