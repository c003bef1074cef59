// SPDX-License-Identifier: MIT
// ImplicitOracle::initial_points(): sign grid, crossing-edge groups, farthest-point extras and
// descents from discrete extrema (the method is documented on the declaration).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "tessera/common/error.h"
#include "tessera/oracles/implicit_oracle.h"

#include "farthest_point.h"

namespace tessera::oracles {

namespace {

/// Union-find with path halving.
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

std::vector<InitialPoint> ImplicitOracle::initial_points(std::size_t n_hint) const {
  const int N = options_.grid_resolution;
  const std::size_t M = std::size_t(N) + 1;  // nodes per axis
  const Sphere3& s = options_.bounding_sphere;
  const double h = 2.0 * s.radius / N;
  const Point3 origin = s.center - Point3{s.radius, s.radius, s.radius};
  auto node_point = [&](std::size_t i, std::size_t j, std::size_t k) {
    return origin + Point3{double(i) * h, double(j) * h, double(k) * h};
  };
  auto node_id = [&](std::size_t i, std::size_t j, std::size_t k) { return i + M * (j + M * k); };
  const double inf = std::numeric_limits<double>::infinity();

  // 1. Node values: +inf outside the ball (label 0 there), NaN read as +inf.
  // in_ball() written out with the row's y and z terms hoisted (the same operations in the same
  // order: ((dx dx + dy dy) + dz dz) <= R^2).
  std::vector<double> val(M * M * M);
  const double R2 = s.radius * s.radius;
  for (std::size_t k = 0, n = 0; k < M; ++k)
    for (std::size_t j = 0; j < M; ++j) {
      const Point3 row = node_point(0, j, k);
      const double dy = row.y - s.center.y, dz = row.z - s.center.z;
      const double dyy = dy * dy, dzz = dz * dz;
      for (std::size_t i = 0; i < M; ++i, ++n) {
        const Point3 p{origin.x + double(i) * h, row.y, row.z};
        const double dx = p.x - s.center.x;
        double v = (dx * dx + dyy) + dzz <= R2 ? f_(p) : inf;
        if (std::isnan(v)) v = inf;
        val[n] = v;
      }
    }

  // 2. Crossing edges and the cells around them.
  struct Edge {
    std::size_t node;
    int axis;
  };
  std::vector<Edge> edges;
  const std::size_t C = std::size_t(N);
  auto cell_id = [&](std::size_t i, std::size_t j, std::size_t k) { return i + C * (j + C * k); };
  DisjointSets cells(C * C * C);
  std::vector<char> active(C * C * C, 0);
  // The up to 4 cells containing the crossing edge (node (i, j, k), axis): vary the two other
  // axes by 0 / -1; they are merged into one group.
  auto add_edge = [&](std::size_t n0, std::size_t i, std::size_t j, std::size_t k, int axis) {
    edges.push_back({n0, axis});
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const std::size_t base[3] = {i, j, k};
    std::uint32_t first = UINT32_MAX;
    for (int du = 0; du < 2; ++du)
      for (int dw = 0; dw < 2; ++dw) {
        std::size_t cc[3] = {base[0], base[1], base[2]};
        if (du && cc[u] == 0) continue;
        if (dw && cc[w] == 0) continue;
        cc[u] -= std::size_t(du);
        cc[w] -= std::size_t(dw);
        if (cc[0] >= C || cc[1] >= C || cc[2] >= C) continue;
        const auto id = std::uint32_t(cell_id(cc[0], cc[1], cc[2]));
        active[id] = 1;
        if (first == UINT32_MAX)
          first = id;
        else
          cells.unite(first, id);
      }
  };
  {
    std::vector<std::uint8_t> neg(val.size());
    for (std::size_t n = 0; n < val.size(); ++n) neg[n] = val[n] < 0;
    const std::size_t MM = M * M;
    for (std::size_t k = 0, n0 = 0; k < M; ++k)
      for (std::size_t j = 0; j < M; ++j)
        for (std::size_t i = 0; i < M; ++i, ++n0) {
          const std::uint8_t s0 = neg[n0];
          if (i + 1 < M && neg[n0 + 1] != s0) add_edge(n0, i, j, k, 0);
          if (j + 1 < M && neg[n0 + M] != s0) add_edge(n0, i, j, k, 1);
          if (k + 1 < M && neg[n0 + MM] != s0) add_edge(n0, i, j, k, 2);
        }
  }
  auto edge_ends = [&](const Edge& e) {
    const std::size_t i = e.node % M, j = (e.node / M) % M, k = e.node / (M * M);
    // Both ends from node_point(), exactly the points whose values classified the edge: a + h
    // rounds differently, and on a node that lies on the surface (the sphere through the grid
    // node (0.6, 0.8, 0)) the sign could flip and the crossing vanish.
    const Point3 a = node_point(i, j, k);
    const Point3 b = node_point(i + (e.axis == 0), j + (e.axis == 1), k + (e.axis == 2));
    return std::make_pair(a, b);
  };
  auto edge_cell = [&](const Edge& e) {
    std::size_t i = e.node % M, j = (e.node / M) % M, k = e.node / (M * M);
    i = std::min(i, C - 1);
    j = std::min(j, C - 1);
    k = std::min(k, C - 1);
    return std::uint32_t(cell_id(i, j, k));
  };

  // 3. One representative edge per group, then farthest-point sampling for the extras.
  std::vector<InitialPoint> out;
  std::vector<int> group_of_root(C * C * C, -1);
  std::vector<std::size_t> chosen;
  std::vector<int> chosen_component;
  int groups = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::uint32_t root = cells.find(edge_cell(edges[e]));
    if (group_of_root[root] < 0) {
      group_of_root[root] = groups++;
      chosen.push_back(e);
      chosen_component.push_back(group_of_root[root]);
    }
  }
  if (!edges.empty() && chosen.size() < n_hint) {
    std::vector<Point3> mid(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto [a, b] = edge_ends(edges[e]);
      mid[e] = 0.5 * (a + b);
    }
    std::vector<double> dist(edges.size(), inf);
    for (std::size_t c : chosen)
      for (std::size_t e = 0; e < edges.size(); ++e)
        dist[e] = std::min(dist[e], squared_distance(mid[e], mid[c]));
    std::size_t far = detail::first_max(dist);
    while (chosen.size() < std::min(n_hint, edges.size())) {
      if (!(dist[far] > 0)) break;
      chosen.push_back(far);
      chosen_component.push_back(group_of_root[cells.find(edge_cell(edges[far]))]);
      far = detail::shrink_and_argmax(mid, mid[far], dist);
    }
  }
  // At least min_points_per_component points per group (a lone seed often has no restricted
  // facet around it, so the refiner would never see that component): FPS inside the group.
  const std::size_t kmin = std::size_t(std::max(1, options_.min_points_per_component));
  {
    std::vector<std::size_t> per_group(std::size_t(groups), 0);
    for (int g : chosen_component) ++per_group[std::size_t(g)];
    std::vector<std::vector<std::size_t>> group_edges;
    bool needed = false;
    for (int g = 0; g < groups; ++g) needed = needed || per_group[std::size_t(g)] < kmin;
    if (needed) {
      group_edges.resize(std::size_t(groups));
      for (std::size_t e = 0; e < edges.size(); ++e) {
        const int g = group_of_root[cells.find(edge_cell(edges[e]))];
        if (per_group[std::size_t(g)] < kmin) group_edges[std::size_t(g)].push_back(e);
      }
      for (int g = 0; g < groups; ++g) {
        auto& ge = group_edges[std::size_t(g)];
        if (ge.empty()) continue;
        auto mid_of = [&](std::size_t e) {
          const auto [a, b] = edge_ends(edges[e]);
          return 0.5 * (a + b);
        };
        std::vector<Point3> gm(ge.size());
        for (std::size_t m = 0; m < ge.size(); ++m) gm[m] = mid_of(ge[m]);
        std::vector<double> dist(ge.size(), inf);
        for (std::size_t c = 0; c < chosen.size(); ++c)
          if (chosen_component[c] == g) {
            const Point3 pc = mid_of(chosen[c]);
            for (std::size_t m = 0; m < ge.size(); ++m)
              dist[m] = std::min(dist[m], squared_distance(gm[m], pc));
          }
        std::size_t far = detail::first_max(dist);
        while (per_group[std::size_t(g)] < kmin) {
          if (!(dist[far] > 0)) break;
          chosen.push_back(ge[far]);
          chosen_component.push_back(g);
          ++per_group[std::size_t(g)];
          far = detail::shrink_and_argmax(gm, gm[far], dist);
        }
      }
    }
  }
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const auto [a, b] = edge_ends(edges[chosen[c]]);
    const auto x = find_crossing(a, b);
    TESSERA_ASSERT_MSG(x.has_value(), "implicit initial_points: sign change without a crossing");
    out.push_back({x->point, chosen_component[c]});
  }

  // 4. Small components between grid nodes: descend from discrete extrema.
  if (options_.extremum_search) {
    // f > 0 at the node and no neighbour lower (outside the ball counts as +inf: never lower),
    // or f < 0 and every neighbour finite and not higher (+inf is higher). Interior nodes test the 26 offsets
    // without bounds checks, face neighbours first (the usual early exit).
    long offsets[26];
    {
      int m = 0;
      for (int pass = 0; pass < 3; ++pass)
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int nz = (di != 0) + (dj != 0) + (dk != 0);
              if (nz != pass + 1) continue;
              offsets[m++] = long(di) + long(M) * (long(dj) + long(M) * long(dk));
            }
    }
    auto discrete_extremum = [&](std::size_t i, std::size_t j, std::size_t k, double v) {
      const bool up = v > 0;  // a minimum of f > 0, else a maximum of f < 0
      if (i > 0 && j > 0 && k > 0 && i + 1 < M && j + 1 < M && k + 1 < M) {
        const double* c = val.data() + node_id(i, j, k);
        if (up) {
          for (long off : offsets)
            if (!(v <= c[off])) return false;
        } else {
          for (long off : offsets)
            if (!(v >= c[off] && c[off] > -inf)) return false;
        }
        return true;
      }
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (!di && !dj && !dk) continue;
            const long ii = long(i) + di, jj = long(j) + dj, kk = long(k) + dk;
            if (ii < 0 || jj < 0 || kk < 0 || ii >= long(M) || jj >= long(M) || kk >= long(M))
              continue;
            const double w = val[node_id(std::size_t(ii), std::size_t(jj), std::size_t(kk))];
            if (up ? !(v <= w) : !(v >= w && w > -inf)) return false;
          }
      return true;
    };
    std::vector<Point3> extra, extra_inner;
    std::size_t starts = 0;
    const std::size_t max_starts = 4096;
    for (std::size_t k = 0; k < M && starts < max_starts; ++k)
      for (std::size_t j = 0; j < M && starts < max_starts; ++j)
        for (std::size_t i = 0; i < M && starts < max_starts; ++i) {
          const double v = val[node_id(i, j, k)];
          if (!std::isfinite(v) || v == 0) continue;
          const double sg = v > 0 ? 1.0 : -1.0;
          if (!discrete_extremum(i, j, k, v)) continue;
          ++starts;
          const auto found = descend(node_point(i, j, k), sg, h);
          if (!found) continue;
          const Point3* p = &found->first;
          // Skip points in cells the grid already saw, and duplicates of earlier descents.
          const Point3 q = (1.0 / h) * (*p - origin);
          const std::size_t ci = std::min(C - 1, std::size_t(std::max(0.0, q.x)));
          const std::size_t cj = std::min(C - 1, std::size_t(std::max(0.0, q.y)));
          const std::size_t ck = std::min(C - 1, std::size_t(std::max(0.0, q.z)));
          if (active[cell_id(ci, cj, ck)]) continue;
          bool dup = false;
          for (const Point3& e : extra)
            if (squared_distance(e, *p) < 0.25 * h * h) dup = true;
          if (!dup) {
            extra.push_back(*p);
            extra_inner.push_back(found->second);
          }
        }
    // Each new component: its point plus the first crossings of rays from the inner point found
    // by the descent in 14 directions (axes and diagonals), spread by FPS, up to kmin points.
    for (std::size_t e = 0; e < extra.size(); ++e) {
      const int g = groups++;
      out.push_back({extra[e], g});
      std::vector<Point3> hits;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int nz = (dx != 0) + (dy != 0) + (dz != 0);
            if (nz != 1 && nz != 3) continue;
            const Point3 dir =
                (1.0 / std::sqrt(double(nz))) * Point3{double(dx), double(dy), double(dz)};
            if (const auto x = find_crossing(extra_inner[e], extra_inner[e] + 2.0 * h * dir))
              hits.push_back(x->point);
          }
      std::vector<double> dist(hits.size());
      for (std::size_t m = 0; m < hits.size(); ++m) dist[m] = squared_distance(hits[m], extra[e]);
      std::size_t far = detail::first_max(dist);
      for (std::size_t added = 1; added < kmin && !hits.empty(); ++added) {
        if (!(dist[far] > 0)) break;
        out.push_back({hits[far], g});
        far = detail::shrink_and_argmax(hits, hits[far], dist);
      }
    }
  }
  if (out.empty())
    throw InvalidInput(
        "nothing to mesh: no point of the surface f = 0 found inside the bounding "
        "ball (f has one sign at every sample)");
  return out;
}

}  // namespace tessera::oracles
