// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4: counters, cell lists and the Voronoi (power diagram) dual: circumcenters and
/// dual edges of 3-facets. Centers come from kernel/constructions.h (certified double, exact
/// fallback); the hull normal of a dual ray is a plain double generalized cross product.

#include <cmath>
#include <utility>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/constructions.h"

namespace tessera::delaunay {

namespace {

double det3(const double m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

}  // namespace

Triangulation4Stats Triangulation4::stats() const {
  Triangulation4Stats s;
  s.input_points = pts_.size();
  s.vertices = num_live_;
  s.hidden_points = num_hidden_;
  s.duplicates = num_duplicates_;
  s.pending = built_ ? 0 : pts_.size();
  s.cells = num_cells_;
  s.finite_cells = num_cells_ - num_infinite_cells_;
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  s.memory_bytes = bytes(pts_) + bytes(wts_) + bytes(vertex_cell_) + bytes(status_) +
                   bytes(ext_of_) + bytes(int_of_) + bytes(cells_) +
                   bytes(free_cells_) + bytes(conflict_) + bytes(neighbours_) +
                   bytes(boundary_) + bytes(created_) +
                   bytes(vertex_tag_) + bytes(glue_scratch_) + bytes(glue_ops_) +
                   bytes(glue_bucket_) + bytes(glue_count_) + bytes(glue_matrix_) +
                   bytes(glue_cube_) + bytes(basis_) + bytes(pending_);
  return s;
}

std::vector<std::array<Index, 5>> Triangulation4::finite_cells() const {
  std::vector<std::array<Index, 5>> out;
  out.reserve(num_cells_ - num_infinite_cells_);
  for_each_finite_cell([&](Index c) { out.push_back(cell(c)); });
  return out;
}

Point4 Triangulation4::circumcenter(Index c) const {
  TESSERA_ASSERT_MSG(!is_free(c) && !is_infinite(c),
                     "Triangulation4::circumcenter: needs a finite live cell");
  const Index* cv = cell_ptr(c);
  if (!options_.weighted)
    return kernel::circumcenter(pts_[cv[0]], pts_[cv[1]], pts_[cv[2]], pts_[cv[3]], pts_[cv[4]]);
  auto w = [&](Index u) { return WeightedPoint4{pts_[u], wts_[u]}; };
  return kernel::orthosphere(w(cv[0]), w(cv[1]), w(cv[2]), w(cv[3]), w(cv[4])).center;
}

DualEdge4 Triangulation4::dual(const Facet4& facet) const {
  Index c = facet.cell;
  int f = facet.index;
  TESSERA_ASSERT_MSG(!is_free(c), "Triangulation4::dual: free cell");
  if (is_infinite(c)) {
    TESSERA_ASSERT_MSG(vertex(c, f) == INFINITE_VERTEX4,
                       "Triangulation4::dual: the facet contains the infinite vertex");
    const Index n = neighbor(c, f);
    f = mirror_index(c, f);
    c = n;
  }
  DualEdge4 e;
  e.source = circumcenter(c);
  const Index n = neighbor(c, f);
  if (!is_infinite(n)) {
    e.target = circumcenter(n);
    return e;
  }
  // Hull facet: the ray leaves along the outward normal of the facet's 3-flat, i.e. the
  // generalized cross product of three edge vectors, turned away from the cell's own vertex f.
  e.is_ray = true;
  const Index* cv = cell_ptr(c);
  Index fv[4];
  int m = 0;
  for (int k = 0; k < 5; ++k)
    if (k != f) fv[m++] = cv[k];
  const Point4& o = pts_[fv[0]];
  double r[3][4];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) r[i][k] = pts_[fv[i + 1]][k] - o[k];
  Point4 nrm;
  for (int col = 0; col < 4; ++col) {
    double minor[3][3];
    for (int i = 0; i < 3; ++i) {
      int mk = 0;
      for (int k = 0; k < 4; ++k)
        if (k != col) minor[i][mk++] = r[i][k];
    }
    nrm[col] = ((col % 2) ? -1.0 : 1.0) * det3(minor);
  }
  const Point4& apex = pts_[cv[f]];
  double side = 0, len = 0;
  for (int k = 0; k < 4; ++k) {
    side += nrm[k] * (apex[k] - o[k]);
    len += nrm[k] * nrm[k];
  }
  len = std::sqrt(len);
  const double s = (side > 0 ? -1.0 : 1.0) / (len > 0 ? len : 1.0);
  for (int k = 0; k < 4; ++k) e.target[k] = s * nrm[k];
  return e;
}

}  // namespace tessera::delaunay
