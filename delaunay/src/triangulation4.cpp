// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4: insertion (batch and single), degenerate starts, visibility walks and the
/// Bowyer-Watson cavity. Cell anatomy and orientation: anatomy4.h.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "tessera/common/error.h"
#include "tessera/delaunay/spatial_sort.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/predicates.h"

namespace tessera::delaunay {

namespace {

using kernel::orient3d;
using kernel::orient4d;

/// Floating-point orient4d (no guarantee): the determinant of [b-a; c-a; d-a; e-a] by 2x2 minors.
/// Only steers the first, inexact walk; every decision that matters is taken exactly afterwards.
double orient4d_inexact(const Point4& a, const Point4& b, const Point4& c, const Point4& d,
                        const Point4& e) {
  double r0[4], r1[4], r2[4], r3[4];
  for (int i = 0; i < 4; ++i) {
    r0[i] = b[i] - a[i];
    r1[i] = c[i] - a[i];
    r2[i] = d[i] - a[i];
    r3[i] = e[i] - a[i];
  }
  const double s0 = r0[0] * r1[1] - r0[1] * r1[0], s1 = r0[0] * r1[2] - r0[2] * r1[0];
  const double s2 = r0[0] * r1[3] - r0[3] * r1[0], s3 = r0[1] * r1[2] - r0[2] * r1[1];
  const double s4 = r0[1] * r1[3] - r0[3] * r1[1], s5 = r0[2] * r1[3] - r0[3] * r1[2];
  const double c5 = r2[2] * r3[3] - r2[3] * r3[2], c4 = r2[1] * r3[3] - r2[3] * r3[1];
  const double c3 = r2[1] * r3[2] - r2[2] * r3[1], c2 = r2[0] * r3[3] - r2[3] * r3[0];
  const double c1 = r2[0] * r3[2] - r2[2] * r3[0], c0 = r2[0] * r3[1] - r2[1] * r3[0];
  return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

/// Exact: are the distinct points a, b and p collinear in R^4? All 2x2 minors of [b-a; p-a]
/// vanish; each minor is an exact orient3d of the projection on two axes lifted to z = 0, with
/// the fourth point (a_i, a_j, 1).
bool collinear4(const Point4& a, const Point4& b, const Point4& p) {
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const Point3 a3{a[i], a[j], 0}, b3{b[i], b[j], 0}, p3{p[i], p[j], 0}, up{a[i], a[j], 1};
      if (orient3d(a3, b3, p3, up) != Sign::ZERO) return false;
    }
  return true;
}

/// Exact: do a, b, c (not collinear) and p span only a plane? All 3x3 minors of
/// [b-a; c-a; p-a] vanish; each is an exact orient3d of a projection on three axes.
bool coplanar4(const Point4& a, const Point4& b, const Point4& c, const Point4& p) {
  static constexpr int axes[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& ax : axes) {
    const Point3 a3{a[ax[0]], a[ax[1]], a[ax[2]]}, b3{b[ax[0]], b[ax[1]], b[ax[2]]};
    const Point3 c3{c[ax[0]], c[ax[1]], c[ax[2]]}, p3{p[ax[0]], p[ax[1]], p[ax[2]]};
    if (orient3d(a3, b3, c3, p3) != Sign::ZERO) return false;
  }
  return true;
}

/// Does p raise the affine rank of `basis` (k <= 4 affinely independent points)?
bool extends_basis(const std::vector<Point4>& basis, const Point4& p) {
  switch (basis.size()) {
    case 0: return true;
    case 1: return !(basis[0] == p);
    case 2: return !collinear4(basis[0], basis[1], p);
    case 3: return !coplanar4(basis[0], basis[1], basis[2], p);
    case 4: return orient4d(basis[0], basis[1], basis[2], basis[3], p) != Sign::ZERO;
    default: return false;
  }
}

inline std::uint64_t next_random(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}

}  // namespace

Triangulation4::Triangulation4(const Triangulation4Options& options) : options_(options) {
  rng_ ^= options.seed * 0xD1B54A32D192ED03ull;
  if (rng_ == 0) rng_ = 0x9E3779B97F4A7C15ull;
}

// ---- input checking and vertex bookkeeping ------------------------------------------------------

void Triangulation4::check_input(std::span<const Point4> points,
                                 std::span<const double> weights) const {
  if (!options_.weighted && !weights.empty())
    throw InvalidInput("Triangulation4::insert: weights given to an unweighted triangulation");
  if (!weights.empty() && weights.size() != points.size())
    throw InvalidInput("Triangulation4::insert: " + std::to_string(points.size()) + " points but " +
                       std::to_string(weights.size()) + " weights");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!is_finite(points[i]))
      throw InvalidInput("Triangulation4::insert: point " + std::to_string(i) +
                         " has a NaN or infinite coordinate");
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]))
      throw InvalidInput("Triangulation4::insert: weight " + std::to_string(i) +
                         " is NaN or infinite");
  if (pts_.size() + points.size() >= std::size_t(INFINITE_VERTEX4))
    throw InvalidInput("Triangulation4::insert: too many points for 32-bit vertex indices");
}

Index Triangulation4::append_vertex(const Point4& p, double w, Index ext) {
  const Index u = Index(pts_.size());
  pts_.push_back(p);
  if (options_.weighted) {
    wts_.push_back(w);
    vertex_stamp_.push_back(0);
  }
  vertex_cell_.push_back(NONE);
  status_.push_back(std::uint8_t(VertexStatus4::Pending));
  ext_of_.push_back(ext);
  if (int_of_.size() <= ext) int_of_.resize(std::size_t(ext) + 1, NONE);
  int_of_[ext] = u;
  return u;
}

Index Triangulation4::vertex_cell(Index v) const {
  if (v == INFINITE_VERTEX4) return infinite_cell_;
  const Index u = int_of_[v];
  if (status_[u] == std::uint8_t(VertexStatus4::Duplicate)) return ext_of_[vertex_cell_[u]];
  return vertex_cell_[u];
}

// ---- cells ------------------------------------------------------------------------------------

bool Triangulation4::is_infinite(Index c) const {
  const Index* p = cell_ptr(c);
  return p[0] == INFINITE_VERTEX4 || p[1] == INFINITE_VERTEX4 || p[2] == INFINITE_VERTEX4 ||
         p[3] == INFINITE_VERTEX4 || p[4] == INFINITE_VERTEX4;
}

std::array<Index, 5> Triangulation4::icell(Index c) const {
  const Index* p = cell_ptr(c);
  return {p[0], p[1], p[2], p[3], p[4]};
}

std::array<Index, 5> Triangulation4::cell(Index c) const {
  return {vertex(c, 0), vertex(c, 1), vertex(c, 2), vertex(c, 3), vertex(c, 4)};
}

Index Triangulation4::new_cell() {
  if (free_head_ != NONE) {
    const Index c = free_head_;
    free_head_ = cells_[10 * std::size_t(c) + 5];
    return c;
  }
  const Index c = Index(cells_.size() / 10);
  TESSERA_ASSERT_MSG(c < kBoundaryFlag / 5 - 1, "Triangulation4: cell index overflow");
  if (cells_.size() == cells_.capacity()) {
    // Grow by a quarter rather than doubling: this array is most of the memory.
    const std::size_t more = cells_.size() / 40 + 64;
    cells_.reserve(cells_.size() + 10 * more);
    mark_.reserve(mark_.size() + more);
  }
  cells_.resize(cells_.size() + 10, NONE);
  mark_.push_back(0);
  return c;
}

void Triangulation4::free_cell(Index c) {
  Index* p = cell_ptr(c);
  p[0] = NONE;
  p[5] = free_head_;
  free_head_ = c;
}

// ---- degenerate starts --------------------------------------------------------------------------

void Triangulation4::build_initial_simplex() {
  TESSERA_ASSERT(basis_.size() == 5 && !built_);
  Index b[5] = {basis_[0], basis_[1], basis_[2], basis_[3], basis_[4]};
  const Sign o = orient4d(pts_[b[0]], pts_[b[1]], pts_[b[2]], pts_[b[3]], pts_[b[4]]);
  TESSERA_ASSERT(o != Sign::ZERO);
  if (o == Sign::NEGATIVE) std::swap(b[0], b[1]);

  Index ids[6];
  ids[0] = new_cell();
  std::copy(b, b + 5, cell_ptr(ids[0]));
  for (int f = 0; f < 5; ++f) {
    // Infinity in place of b_f lies beyond facet f, i.e. on the negative side: swap two other
    // vertices to make the infinite cell positive (anatomy4.h).
    ids[f + 1] = new_cell();
    Index* p = cell_ptr(ids[f + 1]);
    std::copy(b, b + 5, p);
    p[f] = INFINITE_VERTEX4;
    std::swap(p[(f + 1) % 5], p[(f + 2) % 5]);
  }
  // Glue the six cells by brute force on sorted facet vertex sets.
  auto facet_key = [&](Index c, int f) {
    std::array<Index, 4> k{};
    int n = 0;
    for (int i = 0; i < 5; ++i)
      if (i != f) k[n++] = ivertex(c, i);
    std::sort(k.begin(), k.end());
    return k;
  };
  for (int x = 0; x < 6; ++x)
    for (int fx = 0; fx < 5; ++fx) {
      const auto kx = facet_key(ids[x], fx);
      int found = 0;
      for (int y = 0; y < 6; ++y)
        for (int fy = 0; fy < 5; ++fy)
          if (y != x && facet_key(ids[y], fy) == kx) {
            cell_ptr(ids[x])[5 + fx] = encode_facet4(ids[y], fy);
            ++found;
          }
      TESSERA_ASSERT(found == 1);
    }
  for (int k = 0; k < 5; ++k) {
    status_[b[k]] = std::uint8_t(VertexStatus4::Live);
    vertex_cell_[b[k]] = ids[0];
  }
  infinite_cell_ = ids[1];
  last_cell_ = ids[0];
  num_live_ = 5;
  num_cells_ = 6;
  num_infinite_cells_ = 5;
  built_ = true;
  basis_.clear();
}

void Triangulation4::insert_pending() {
  // Pending points are in internal order, which for a batch is already BRIO + Hilbert.
  std::vector<Index> todo;
  todo.swap(pending_);
  for (const Index u : todo) insert_vertex(u, NONE);
}

// ---- insertion API ------------------------------------------------------------------------------

void Triangulation4::insert(std::span<const Point4> points, std::span<const double> weights) {
  check_input(points, weights);
  const std::size_t n = points.size();
  const std::size_t base = pts_.size();

  // Find the points that complete the starting simplex before changing anything, so that an
  // entirely degenerate input leaves the triangulation untouched.
  std::vector<std::size_t> new_basis;
  if (!built_) {
    std::vector<Point4> bpts;
    for (const Index u : basis_) bpts.push_back(pts_[u]);
    for (std::size_t i = 0; i < n && bpts.size() < 5; ++i)
      if (extends_basis(bpts, points[i])) {
        bpts.push_back(points[i]);
        new_basis.push_back(i);
      }
    if (bpts.size() < 5)
      throw InvalidInput("Triangulation4::insert: all " + std::to_string(base + n) +
                         " points lie in one 3-flat (affine dimension " +
                         std::to_string(int(bpts.size()) - 1) +
                         "); a 4D triangulation needs 5 affinely independent points");
  }

  // Expected size for uniform points: ~31.8 cells per vertex in 4D; reserving avoids the
  // doubling of the largest array at its peak.
  if (!built_ || num_live_ < n) {
    cells_.reserve(cells_.size() + 10 * (32 * n + 64));
    mark_.reserve(mark_.size() + 32 * n + 64);
  }
  pts_.reserve(base + n);
  vertex_cell_.reserve(base + n);
  status_.reserve(base + n);
  ext_of_.reserve(base + n);
  int_of_.resize(base + n, NONE);
  if (options_.weighted) {
    wts_.reserve(base + n);
    vertex_stamp_.reserve(base + n);
  }

  // Internal numbers follow the insertion order.
  std::vector<Index> order;
  if (options_.spatial_sort && n > 1) {
    SpatialSortOptions so;
    so.seed = options_.seed;
    order = spatial_sort(points, so);
  } else {
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = Index(i);
  }
  for (const Index i : order)
    append_vertex(points[i], weights.empty() ? 0.0 : weights[i], Index(base + i));

  if (!built_) {
    std::vector<bool> in_basis(n, false);
    for (const std::size_t i : new_basis) {
      in_basis[i] = true;
      basis_.push_back(int_of_[base + i]);
    }
    for (const Index i : order)
      if (!in_basis[i]) pending_.push_back(int_of_[base + i]);
    build_initial_simplex();
    insert_pending();
    return;
  }
  for (std::size_t r = 0; r < n; ++r) insert_vertex(Index(base + r), NONE);
}

Index Triangulation4::insert(const Point4& p, double weight, Index hint_cell) {
  if (!is_finite(p))
    throw InvalidInput("Triangulation4::insert: point has a NaN or infinite coordinate");
  if (!std::isfinite(weight))
    throw InvalidInput("Triangulation4::insert: weight is NaN or infinite");
  if (pts_.size() + 1 >= std::size_t(INFINITE_VERTEX4))
    throw InvalidInput("Triangulation4::insert: too many points for 32-bit vertex indices");
  const Index ext = Index(pts_.size());
  const Index u = append_vertex(p, options_.weighted ? weight : 0.0, ext);
  if (built_) {
    insert_vertex(u, hint_cell);
    return ext;
  }
  std::vector<Point4> bpts;
  for (const Index b : basis_) bpts.push_back(pts_[b]);
  if (extends_basis(bpts, p)) {
    basis_.push_back(u);
    if (basis_.size() == 5) {
      build_initial_simplex();
      insert_pending();
    }
  } else {
    pending_.push_back(u);
  }
  return ext;
}

// ---- location -----------------------------------------------------------------------------------

Index Triangulation4::start_cell(Index hint) const {
  if (hint != NONE && std::size_t(hint) < cell_capacity() && !is_free(hint)) return hint;
  if (last_cell_ != NONE && !is_free(last_cell_)) return last_cell_;
  return infinite_cell_;
}

Index Triangulation4::walk_inexact(const Point4& q, Index c) const {
  // Bounded: rounding may make a floating-point walk cycle; the exact walk finishes the job.
  const std::size_t limit = 64 + 4 * std::size_t(std::sqrt(double(num_cells_ + 1)));
  Index from = NONE;
  for (std::size_t step = 0; step < limit; ++step) {
    const Index* cv = cell_ptr(c);
    const Point4* p[5];
    int inf = -1;
    for (int k = 0; k < 5; ++k) {
      if (cv[k] == INFINITE_VERTEX4) {
        inf = k;
        p[k] = &q;
      } else {
        p[k] = &pts_[cv[k]];
      }
    }
    if (inf >= 0) {
      if (from != NONE) return c;  // entered an infinite cell: q (probably) outside the hull
      if (orient4d_inexact(*p[0], *p[1], *p[2], *p[3], *p[4]) > 0) return c;
      from = c;
      c = facet_cell4(cv[5 + inf]);
      continue;
    }
    const int start = int(next_random(rng_) % 5);
    bool moved = false;
    for (int i = 0; i < 5; ++i) {
      const int f = (start + i) % 5;
      const Index nb = facet_cell4(cv[5 + f]);
      if (nb == from) continue;
      const Point4* keep = p[f];
      p[f] = &q;
      const double o = orient4d_inexact(*p[0], *p[1], *p[2], *p[3], *p[4]);
      p[f] = keep;
      if (o < 0) {
        from = c;
        c = nb;
        moved = true;
        break;
      }
    }
    if (!moved) return c;
  }
  return c;
}

Index Triangulation4::walk_exact(const Point4& q, Index c) const {
  // Visibility walk with exact orient4d: it cannot loop in a Delaunay or regular triangulation
  // (Edelsbrunner's acyclicity theorem), whatever visible facet is chosen.
  Index from = NONE;
  for (;;) {
    const Index* cv = cell_ptr(c);
    const Point4* p[5];
    int inf = -1;
    for (int k = 0; k < 5; ++k) {
      if (cv[k] == INFINITE_VERTEX4) {
        inf = k;
        p[k] = &q;
      } else {
        p[k] = &pts_[cv[k]];
      }
    }
    if (inf >= 0) {
      if (from != NONE) return c;  // crossed a hull facet that q sees: q is beyond it
      if (orient4d(*p[0], *p[1], *p[2], *p[3], *p[4]) == Sign::POSITIVE) return c;
      from = c;
      c = facet_cell4(cv[5 + inf]);
      continue;
    }
    const int start = int(next_random(rng_) % 5);
    bool moved = false;
    for (int i = 0; i < 5; ++i) {
      const int f = (start + i) % 5;
      const Index nb = facet_cell4(cv[5 + f]);
      if (nb == from) continue;  // q is strictly on this cell's side of the facet we crossed
      const Point4* keep = p[f];
      p[f] = &q;
      const Sign o = orient4d(*p[0], *p[1], *p[2], *p[3], *p[4]);
      p[f] = keep;
      if (o == Sign::NEGATIVE) {
        from = c;
        c = nb;
        moved = true;
        break;
      }
    }
    if (!moved) return c;
  }
}

Index Triangulation4::locate(const Point4& p, Index hint_cell) const {
  TESSERA_ASSERT_MSG(built_, "Triangulation4::locate: the triangulation is not 4-dimensional yet");
  if (!is_finite(p)) throw InvalidInput("Triangulation4::locate: NaN or infinite coordinate");
  return walk_exact(p, walk_inexact(p, start_cell(hint_cell)));
}

// ---- conflict test --------------------------------------------------------------------------------

bool Triangulation4::in_conflict(Index c, Index qv) const {
  const Index* cv = cell_ptr(c);
  if (replaced_ != NONE)
    for (int k = 0; k < 5; ++k)
      if (cv[k] == replaced_) return true;  // q is replaced_'s point with a larger weight
  const Point4& q = pts_[qv];
  int inf = -1;
  for (int k = 0; k < 5; ++k)
    if (cv[k] == INFINITE_VERTEX4) inf = k;
  if (inf < 0) {
    if (!options_.weighted)
      return kernel::insphere4_perturbed(pts_[cv[0]], pts_[cv[1]], pts_[cv[2]],
                                         pts_[cv[3]], pts_[cv[4]], q) == Sign::POSITIVE;
    auto w = [&](Index v) { return WeightedPoint4{pts_[v], wts_[v]}; };
    return kernel::power_test4_perturbed(w(cv[0]), w(cv[1]), w(cv[2]), w(cv[3]), w(cv[4]),
                                         w(qv)) == Sign::POSITIVE;
  }
  const Point4* p[5];
  for (int k = 0; k < 5; ++k) p[k] = k == inf ? &q : &pts_[cv[k]];
  const Sign o = orient4d(*p[0], *p[1], *p[2], *p[3], *p[4]);
  if (o != Sign::ZERO) return o == Sign::POSITIVE;
  const Index a = cv[(inf + 1) % 5], b = cv[(inf + 2) % 5], d = cv[(inf + 3) % 5],
              e = cv[(inf + 4) % 5];
  if (!options_.weighted)
    return kernel::cohyperplanar_side_of_bounded_sphere_perturbed(
               pts_[a], pts_[b], pts_[d], pts_[e], q) == Sign::POSITIVE;
  auto w = [&](Index v) { return WeightedPoint4{pts_[v], wts_[v]}; };
  return kernel::cohyperplanar_power_test_perturbed(w(a), w(b), w(d), w(e), w(qv)) ==
         Sign::POSITIVE;
}

// ---- Bowyer-Watson ----------------------------------------------------------------------------

void Triangulation4::insert_vertex(Index v, Index hint_cell) {
  const Point4& q = pts_[v];
  const Index c0 = walk_exact(q, walk_inexact(q, start_cell(hint_cell)));

  // A point equal to an existing vertex is in the closure of the located cell, so it is one of
  // that cell's vertices (a vertex lies in no other cell's closure).
  replaced_ = NONE;
  const Index* cv0 = cell_ptr(c0);
  for (int k = 0; k < 5; ++k) {
    const Index u = cv0[k];
    if (u == INFINITE_VERTEX4 || !(pts_[u] == q)) continue;
    if (!options_.weighted || wts_[v] == wts_[u]) {
      status_[v] = std::uint8_t(VertexStatus4::Duplicate);
      vertex_cell_[v] = u;
      ++num_duplicates_;
      return;
    }
    if (wts_[v] < wts_[u]) {
      status_[v] = std::uint8_t(VertexStatus4::Hidden);
      ++num_hidden_;
      return;
    }
    replaced_ = u;  // heavier point at the same place: u becomes hidden below
  }

  if (!in_conflict(c0, v)) {
    TESSERA_ASSERT_MSG(options_.weighted,
                       "Triangulation4: the cell containing an unweighted point is not in conflict");
    status_[v] = std::uint8_t(VertexStatus4::Hidden);
    ++num_hidden_;
    return;
  }

  // Grow the conflict region by adjacency; record its boundary facets.
  stack_.clear();
  conflict_.clear();
  outside_.clear();
  boundary_.clear();
  mark_[c0] = 1;
  stack_.push_back(c0);
  conflict_.push_back(c0);
  while (!stack_.empty()) {
    const Index c = stack_.back();
    stack_.pop_back();
    const Index* cv = cell_ptr(c);
    // The five neighbours are scattered in memory: start all their loads at once.
    for (int f = 0; f < 5; ++f) {
      const Index nb = facet_cell4(cv[5 + f]);
      __builtin_prefetch(cell_ptr(nb));
      __builtin_prefetch(cell_ptr(nb) + 9);
      __builtin_prefetch(&mark_[nb]);
    }
    for (int f = 0; f < 5; ++f) {
      const Index ref = cv[5 + f];
      const Index nb = facet_cell4(ref);
      const std::uint8_t m = mark_[nb];
      if (m == 1) continue;
      if (m == 0) {
        if (in_conflict(nb, v)) {
          mark_[nb] = 1;
          stack_.push_back(nb);
          conflict_.push_back(nb);
          continue;
        }
        mark_[nb] = 2;
        outside_.push_back(nb);
      }
      boundary_.push_back(BoundaryFacet{c, f, ref, NONE});
    }
  }
  for (const Index c : outside_) mark_[c] = 0;

  if (options_.weighted) {
    removed_vertices_.clear();
    for (const Index c : conflict_) {
      const Index* cv = cell_ptr(c);
      removed_vertices_.insert(removed_vertices_.end(), cv, cv + 5);
    }
  }

  // Star the cavity from v. New cells take fresh slots (the conflict cells stay intact until the
  // new cells are glued), one per boundary facet, with v in place of the facet's opposite vertex:
  // same orientation as the conflict cell they come from, hence positive (anatomy4.h).
  Index last = NONE;
  for (BoundaryFacet& b : boundary_) {
    const Index nc = new_cell();
    b.cell = nc;
    Index* p = cell_ptr(nc);
    const Index* cv = cell_ptr(b.inner);
    for (int k = 0; k < 5; ++k) {
      p[k] = cv[k];
      p[5 + k] = NONE;
    }
    p[b.f] = v;
    p[5 + b.f] = b.outer;
    cells_[10 * std::size_t(facet_cell4(b.outer)) + 5 + facet_index4(b.outer)] =
        encode_facet4(nc, b.f);
    bool inf = false;
    for (int k = 0; k < 5; ++k) {
      if (p[k] == INFINITE_VERTEX4) {
        inf = true;
        infinite_cell_ = nc;
      } else {
        vertex_cell_[p[k]] = nc;
      }
    }
    if (inf) ++num_infinite_cells_;
    last = nc;
  }
  // Each conflict cell's slot of a boundary facet now names its BoundaryFacet record.
  for (std::size_t i = 0; i < boundary_.size(); ++i)
    cells_[10 * std::size_t(boundary_[i].inner) + 5 + boundary_[i].f] = kBoundaryFlag | Index(i);

  // Glue the new cells among themselves. The facet of new cell N (from boundary facet (c, f))
  // opposite its vertex j contains v and the ridge triangle T = c minus {v_f, v_j}. Turning
  // around T through the conflict region, from c across its facet opposite v_j, ends at the other
  // boundary facet that contains T; the new cell built on it is N's neighbour. The cells around a
  // triangle of a triangulated 4-manifold form a cycle, so this walk is one-dimensional and short,
  // and it only touches conflict cells, which are still in cache.
  for (const BoundaryFacet& b : boundary_) {
    Index* p = cell_ptr(b.cell);
    for (int j = 0; j < 5; ++j) {
      if (j == b.f || p[5 + j] != NONE) continue;
      Index c = b.inner;
      int a = b.f, e = j;  // a: side we entered through, e: side we leave through
      for (;;) {
        const Index* cv = cell_ptr(c);
        const Index ref = cv[5 + e];
        if (ref & kBoundaryFlag) {
          // The new cell on (c, e) has v at e; its facet through v and T is opposite a.
          const Index other = boundary_[ref & ~kBoundaryFlag].cell;
          p[5 + j] = encode_facet4(other, a);
          cells_[10 * std::size_t(other) + 5 + a] = encode_facet4(b.cell, j);
          break;
        }
        const Index keep = cv[a];  // on T's far side in the next cell: the next exit
        c = facet_cell4(ref);
        a = facet_index4(ref);
        const Index* nv = cell_ptr(c);
        e = (nv[1] == keep) + 2 * (nv[2] == keep) + 3 * (nv[3] == keep) + 4 * (nv[4] == keep);
      }
    }
  }

  for (const Index c : conflict_) {
    mark_[c] = 0;
    if (is_infinite(c)) --num_infinite_cells_;
    free_cell(c);
  }
  num_cells_ += boundary_.size();
  num_cells_ -= conflict_.size();
  last_cell_ = last;
  status_[v] = std::uint8_t(VertexStatus4::Live);
  ++num_live_;

  if (options_.weighted) {
    // Vertices of the conflict region that no new cell uses are now hidden (regular
    // triangulations only: in the lifted picture the new point's lower-hull facets swallow them).
    if (++vstamp_ == 0) {
      std::fill(vertex_stamp_.begin(), vertex_stamp_.end(), 0);
      vstamp_ = 1;
    }
    for (const BoundaryFacet& b : boundary_) {
      const Index* p = cell_ptr(b.cell);
      for (int k = 0; k < 5; ++k)
        if (p[k] != INFINITE_VERTEX4) vertex_stamp_[p[k]] = vstamp_;
    }
    for (const Index u : removed_vertices_) {
      if (u == INFINITE_VERTEX4 || vertex_stamp_[u] == vstamp_) continue;
      if (status_[u] != std::uint8_t(VertexStatus4::Live)) continue;
      status_[u] = std::uint8_t(VertexStatus4::Hidden);
      vertex_cell_[u] = NONE;
      --num_live_;
      ++num_hidden_;
    }
  }
  replaced_ = NONE;
}

}  // namespace tessera::delaunay
