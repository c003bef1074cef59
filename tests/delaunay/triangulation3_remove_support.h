// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Shared helpers of the removal / move tests: test scale, validation, the geometric cell set of a
/// triangulation (cells as sorted tuples of weighted points, so that two triangulations with
/// different vertex ids compare equal when they are the same triangulation: the perturbed
/// Delaunay / regular triangulation of a point set is unique) and an observer that mirrors the
/// cell set from the callbacks alone.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "tessera/delaunay/triangulation3.h"

namespace remove_test {

using namespace tessera;
using namespace tessera::delaunay;

inline double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  return s ? std::max(0.01, std::atof(s)) : 1.0;
}
inline std::size_t scaled(std::size_t n) {
  return std::max<std::size_t>(16, std::size_t(double(n) * scale()));
}

inline void check_valid(const Triangulation3& t) {
  Triangulation3Report r;
  const bool ok = t.validate(&r);
  INFO(r.message);
  CHECK(ok);
}

using Key = std::tuple<double, double, double, double>;  // x, y, z, w; INF = all +inf
inline Key key_of(const Triangulation3& t, Index u) {
  if (u == INFINITE_VERTEX) return {1e308 * 10, 0, 0, 0};
  const Point3& p = t.point(u);
  return {p.x, p.y, p.z, t.weight(u)};
}
using CellKey = std::array<Key, 4>;

/// Every alive cell (finite and infinite) as a sorted tuple of its weighted points.
inline std::set<CellKey> cell_set(const Triangulation3& t) {
  std::set<CellKey> s;
  for (Index c = 0; c < t.cell_capacity(); ++c) {
    if (!t.is_cell_alive(c)) continue;
    CellKey k;
    for (int j = 0; j < 4; ++j) k[std::size_t(j)] = key_of(t, t.vertex(c, j));
    std::sort(k.begin(), k.end());
    s.insert(k);
  }
  return s;
}

/// Weighted points of the hidden vertices, sorted.
inline std::vector<Key> hidden_set(const Triangulation3& t) {
  std::vector<Key> h;
  for (Index v = 0; v < t.vertex_capacity(); ++v)
    if (t.is_hidden(v)) h.push_back(key_of(t, v));
  std::sort(h.begin(), h.end());
  return h;
}

/// The triangulation built from scratch from the alive and hidden points of `t`.
inline Triangulation3 rebuilt(const Triangulation3& t) {
  Triangulation3 r(t.kind());
  std::vector<WeightedPoint3> pts;
  for (Index v = 0; v < t.vertex_capacity(); ++v)
    if (t.is_vertex(v) || t.is_hidden(v)) pts.push_back({t.point(v), t.weight(v)});
  if (t.is_regular()) r.insert(pts);
  else {
    std::vector<Point3> p;
    for (const auto& q : pts) p.push_back(q.p);
    r.insert(p);
  }
  return r;
}

/// Checks that t is the unique triangulation of its point set (same cells, same hidden points).
inline void check_same_as_rebuilt(const Triangulation3& t) {
  const Triangulation3 r = rebuilt(t);
  CHECK(r.number_of_vertices() == t.number_of_vertices());
  CHECK(r.number_of_hidden_points() == t.number_of_hidden_points());
  CHECK(cell_set(r) == cell_set(t));
  CHECK(hidden_set(r) == hidden_set(t));
}

/// Mirrors the cell set (id -> vertex ids) from the observer callbacks only.
class MirrorObserver : public Triangulation3Observer {
 public:
  explicit MirrorObserver(const Triangulation3& t) : t_(t) {
    for (Index c = 0; c < t.cell_capacity(); ++c)
      if (t.is_cell_alive(c)) cells_[c] = vertices(c);
  }
  void cells_destroyed(std::span<const Index> cells) override {
    ++destroyed_calls_;
    for (const Index c : cells) {
      auto it = cells_.find(c);
      if (it == cells_.end() || it->second != vertices(c)) ++errors_;  // unknown or changed
      else cells_.erase(it);
    }
  }
  void cells_created(std::span<const Index> cells) override {
    ++created_calls_;
    for (const Index c : cells) {
      if (cells_.count(c) || !t_.is_cell_alive(c)) ++errors_;
      cells_[c] = vertices(c);
    }
  }
  void vertex_hidden(Index v) override { hidden_.push_back(v); }
  /// True when the mirrored set equals the triangulation's cells.
  bool agrees() const {
    std::size_t alive = 0;
    for (Index c = 0; c < t_.cell_capacity(); ++c) {
      if (!t_.is_cell_alive(c)) continue;
      ++alive;
      auto it = cells_.find(c);
      if (it == cells_.end() || it->second != vertices(c)) return false;
    }
    return alive == cells_.size();
  }
  int errors_ = 0, destroyed_calls_ = 0, created_calls_ = 0;
  std::vector<Index> hidden_;

 private:
  std::array<Index, 4> vertices(Index c) const {
    return {t_.vertex(c, 0), t_.vertex(c, 1), t_.vertex(c, 2), t_.vertex(c, 3)};
  }
  const Triangulation3& t_;
  std::map<Index, std::array<Index, 4>> cells_;
};

}  // namespace remove_test
