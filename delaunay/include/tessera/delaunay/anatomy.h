// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Anatomy of a cell of Triangulation3 (a tetrahedron), drawn once; every 3D file refers to it.
///
/// ```
///                     v3
///                     /|\                 local vertices 0..3
///                    / | \                facet k = the triangle opposite v_k
///                 e2/  |  \e5             edge e = {i, j}, numbered
///                  /   |e4 \                e0 = {0,1}  e1 = {0,2}  e2 = {0,3}
///                 /    |    \               e3 = {1,2}  e4 = {1,3}  e5 = {2,3}
///               v0 - - | - - v2           (edge e and edge 5-e are opposite: they share no
///                  `.  |   .'               vertex)
///                 e0 `.| .' e3
///                      v1                  e1 = {0,2} is the dashed one behind
/// ```
///
/// Storage (Triangulation3, struct of arrays, HXT / Geogram style):
/// - `cell_vertex_[4*c + k]`   Index of local vertex k of cell c            16 bytes per cell
/// - `cell_neighbor_[4*c + k]` the cell across facet k, encoded `4*c' + k'`  16 bytes per cell
///   where k' is the facet of c' that is crossed (the mirror facet), so that
///   `cell_neighbor_[cell_neighbor_[4*c + k]] == 4*c + k` always holds;
/// - `cell_mark_[c]`          one byte of scratch flags (conflict, tested, has hidden points)
///   => 33 bytes per cell; no per-cell heap object. Vertices: `points_` (24 bytes), `weights_`
///   (8 bytes, regular triangulations only), `vertex_cell_` (4 bytes: one incident cell),
///   `vertex_state_` (1 byte).
/// - one infinite vertex, INFINITE_VERTEX (a named constant, not an array slot), closes the
///   triangulation into a triangulation of S^3: every hull facet has an infinite cell behind it.
///   A cell is infinite when one of its four vertices is INFINITE_VERTEX (at any position).
/// - a free cell has `cell_vertex_[4*c] == NONE`; free cells are listed in a free list and
///   recycled; nothing is erased mid-array.
/// - a facet is named `4*c + k`: the facet of cell c opposite its local vertex k. Each facet of
///   the triangulation has two names, one per incident cell.
///
/// Orientation (sign conventions of kernel/predicates.h):
/// - a finite cell is positive: orient3d(p(v0), p(v1), p(v2), p(v3)) == POSITIVE;
/// - replacing v_k by a point q in that call: POSITIVE means q is on v_k's side of facet k,
///   NEGATIVE means q sees facet k from outside (the visibility walk crosses it), ZERO means q is
///   in the plane of facet k;
/// - FACET_VERTEX[k] lists the local vertices of facet k in the order for which
///   orient3d(p(v[FACET_VERTEX[k][0]]), p(v[..[1]]), p(v[..[2]]), p(v_k)) == POSITIVE
///   (the facet's normal (b-a)x(c-a) points into the cell);
/// - an infinite cell is positive as if the infinite vertex were a point far beyond its hull
///   facet: replacing INFINITE_VERTEX by q (at its position) gives POSITIVE exactly when q is
///   strictly beyond the hull facet, NEGATIVE when q is on the triangulation's side, ZERO when q
///   is in the facet's plane. Two cells sharing a facet induce opposite orientations on it.
///
/// Conflict (Bowyer-Watson, Delaunay or regular):
/// - finite cell: insphere_perturbed (power_test3_perturbed when weighted) of the four vertices
///   and q is POSITIVE;
/// - infinite cell: orient3d with q in place of the infinite vertex is POSITIVE, or it is ZERO and
///   coplanar_side_of_bounded_circle_perturbed (coplanar_power_test_perturbed) of the three
///   finite vertices and q is POSITIVE (CGAL's convention; consistent with the finite test).

#include <cstdint>

#include "tessera/kernel/point.h"

namespace tessera::delaunay {

/// The one infinite vertex of every Triangulation3 (not an index into the point array).
inline constexpr Index INFINITE_VERTEX = NONE - 1;

/// FACET_VERTEX[k]: local vertices of facet k, ordered so that v_k is on their positive side.
inline constexpr int FACET_VERTEX[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

/// EDGE_VERTEX[e]: the two local vertices of edge e (see the picture).
inline constexpr int EDGE_VERTEX[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/// Facet name `4*c + k` from cell and local index.
constexpr Index facet_name(Index c, int k) { return 4 * c + Index(k); }
/// Cell of a facet name.
constexpr Index facet_cell(Index f) { return f >> 2; }
/// Local index (opposite vertex) of a facet name.
constexpr int facet_index(Index f) { return int(f & 3u); }

}  // namespace tessera::delaunay
