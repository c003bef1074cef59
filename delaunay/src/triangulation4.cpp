// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4: insertion API (batch and single), vertex bookkeeping, cell slots and the
/// degenerate starts (pending points until a 4-simplex exists). Location:
/// triangulation4_locate.cpp; the Bowyer-Watson step: triangulation4_insert.cpp. Cell anatomy
/// and orientation: anatomy4.h.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "tessera/common/error.h"
#include "tessera/delaunay/huge_pages.h"
#include "triangulation4_filters.h"
#include "tessera/delaunay/spatial_sort.h"
#include "tessera/delaunay/triangulation4.h"
#include "tessera/kernel/predicates.h"

namespace tessera::delaunay {

namespace {


using kernel::orient3d;
using kernel::orient4d;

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
  check_size(points.size());
}

void Triangulation4::check_size(std::size_t more) const {
  // Cell numbers stay below kMaxCells4 = floor(2^31 / 5) (anatomy4.h), and random points make
  // about 31 cells per vertex: inputs that would come near it are refused here, before anything
  // changes (one that still reaches it, with many more cells per vertex, stops at new_cell()'s
  // check). This also keeps vertex numbers below 2^31, read as signed by the conflict search.
  if (pts_.size() + more > kMaxPoints)
    throw InvalidInput("Triangulation4::insert: more than " + std::to_string(kMaxPoints) +
                       " points (cell numbers must stay below 2^31 / 5)");
}

Index Triangulation4::append_vertex(const Point4& p, double w, Index ext) {
  const Index u = Index(pts_.size());
  pts_.push_back(p);
  for (int i = 0; i < 4; ++i) {
    box_lo_[i] = std::min(box_lo_[i], p.c[i]);
    box_hi_[i] = std::max(box_hi_[i], p.c[i]);
  }
  wbox_lo_ = std::min(wbox_lo_, w);
  wbox_hi_ = std::max(wbox_hi_, w);
  static_eps_ = detail::static_sphere4_eps(box_lo_, box_hi_, wbox_lo_, wbox_hi_, options_.weighted);
  if (options_.weighted) wts_.push_back(w);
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

void Triangulation4::reserve_cells(std::size_t k) {
  if (10 * k <= cells_.capacity()) return;
  cells_.reserve(10 * k);
  // The array is filled from the front: huge pages for all of it (huge_pages.h).
  detail::advise_huge_pages(cells_, 0, cells_.capacity());
}

Index Triangulation4::new_cell() {
  if (!free_cells_.empty()) {
    const Index c = free_cells_.back();
    free_cells_.pop_back();
    return c;
  }
  const Index c = Index(cells_.size() / 10);
  // Neighbour references 5 * c + f stay below 2^31 (the conflict search marks use the top bit).
  TESSERA_ASSERT_MSG(c < Index(kMaxCells4), "Triangulation4: cell index overflow");
  if (cells_.size() == cells_.capacity()) {
    // Grow by a quarter rather than doubling: this array is most of the memory.
    const std::size_t more = cells_.size() / 40 + 64;
    reserve_cells(cells_.size() / 10 + more);
  }
  cells_.resize(cells_.size() + 10, NONE);
  return c;
}

void Triangulation4::append_cells(std::size_t k, Index* out) {
  const std::size_t c0 = cells_.size() / 10;
  // Neighbour references 5 * c + f stay below 2^31 (the conflict search marks use the top bit).
  TESSERA_ASSERT_MSG(c0 + k <= kMaxCells4, "Triangulation4: cell index overflow");
  if (cells_.size() + 10 * k > cells_.capacity()) {
    // Grow by a quarter rather than doubling: this array is most of the memory.
    const std::size_t more = std::max(cells_.size() / 40 + 64, k);
    reserve_cells(cells_.size() / 10 + more);
  }
  cells_.resize(cells_.size() + 10 * k);  // uninitialized: star_conflicts() writes them whole
  for (std::size_t i = 0; i < k; ++i) out[i] = Index(c0 + i);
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
    reserve_cells(cells_.size() / 10 + 32 * n + 64);
  }
  pts_.reserve(base + n);
  vertex_cell_.reserve(base + n);
  status_.reserve(base + n);
  ext_of_.reserve(base + n);
  int_of_.resize(base + n, NONE);
  if (options_.weighted) wts_.reserve(base + n);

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
  // The input is read in that order, i.e. at random places: requested a few points ahead.
  constexpr std::size_t kLead = 16;
  for (std::size_t r = 0; r < n; ++r) {
    if (r + kLead < n) {
      const Index ahead = order[r + kLead];
      __builtin_prefetch(&points[ahead]);
      __builtin_prefetch(&int_of_[base + ahead], 1);
      if (!weights.empty()) __builtin_prefetch(&weights[ahead]);
    }
    const Index i = order[r];
    append_vertex(points[i], weights.empty() ? 0.0 : weights[i], Index(base + i));
  }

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
  check_size(1);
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

}  // namespace tessera::delaunay
