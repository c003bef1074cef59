// SPDX-License-Identifier: MIT
// Several closed surfaces as several labels: a forest of SurfaceOracles (see the header).
#include "tessera/oracles/nested_surface_oracle.h"

#include <algorithm>
#include <string>

#include "tessera/common/error.h"
#include "tessera/oracles/triangle_tests.h"

namespace tessera::oracles {

namespace {
Box3 triangle_box(const TriangleSurface& s, Index t) {
  Box3 b{s.vertices[s.triangles[t][0]], s.vertices[s.triangles[t][0]]};
  for (Index v : s.triangles[t])
    for (std::size_t i = 0; i < 3; ++i) {
      b.lo[i] = std::min(b.lo[i], s.vertices[v][i]);
      b.hi[i] = std::max(b.hi[i], s.vertices[v][i]);
    }
  return b;
}
bool boxes_overlap(const Box3& a, const Box3& b) {
  for (std::size_t i = 0; i < 3; ++i)
    if (a.lo[i] > b.hi[i] || b.lo[i] > a.hi[i]) return false;
  return true;
}
constexpr std::size_t kMaxSurfaces = 64;
}  // namespace

std::string NestedSurfaceOracle::name(int i) const {
  if (std::size_t(i) < options_.names.size()) return options_.names[std::size_t(i)];
  return "surface " + std::to_string(i);
}

NestedSurfaceOracle::NestedSurfaceOracle(std::vector<TriangleSurface> surfaces,
                                         const NestedSurfaceOptions& options)
    : options_(options) {
  const std::size_t k = surfaces.size();
  if (k == 0) throw InvalidInput("nested surfaces: no surface given");
  if (k > kMaxSurfaces)
    throw InvalidInput("nested surfaces: " + std::to_string(k) + " surfaces given, at most " +
                       std::to_string(kMaxSurfaces) + " are supported");
  s_.reserve(k);
  for (std::size_t i = 0; i < k; ++i) {
    try {
      s_.emplace_back(std::move(surfaces[i]), options_.surface);
    } catch (const InvalidInput& e) {
      throw InvalidInput(name(int(i)) + ": " + e.what());
    }
  }
  // No two surfaces meet (exact triangle tests on the pairs the AABB tree proposes).
  if (options_.check_crossings)
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j) {
        if (!boxes_overlap(s_[i].bbox(), s_[j].bbox())) continue;
        // Walk the smaller surface's triangles against the other's tree.
        const bool i_small = s_[i].surface().triangles.size() <= s_[j].surface().triangles.size();
        const SurfaceOracle& small = i_small ? s_[i] : s_[j];
        const SurfaceOracle& big = i_small ? s_[j] : s_[i];
        const TriangleSurface& A = small.surface();
        const TriangleSurface& B = big.surface();
        for (Index t = 0; t < A.triangles.size(); ++t) {
          const Box3 box = triangle_box(A, t);
          if (!boxes_overlap(box, big.bbox())) continue;
          const Point3 &a0 = A.vertices[A.triangles[t][0]], &a1 = A.vertices[A.triangles[t][1]],
                       &a2 = A.vertices[A.triangles[t][2]];
          big.tree().query_box(box, [&](Index u) {
            const auto& tu = B.triangles[u];
            if (triangles_meet(a0, a1, a2, B.vertices[tu[0]], B.vertices[tu[1]], B.vertices[tu[2]])) {
              const Index ti = i_small ? t : u, tj = i_small ? u : t;
              throw InvalidInput(name(int(i)) + " and " + name(int(j)) +
                                 " intersect (triangle " + std::to_string(ti) + " of the first meets triangle " +
                                 std::to_string(tj) + " of the second); nested surfaces must be disjoint");
            }
            return true;
          });
        }
      }
  // Containment: one vertex per component decides, since no two surfaces meet.
  std::vector<std::vector<char>> in(k, std::vector<char>(k, 0));  // in[i][j]: S_i in solid j
  for (std::size_t i = 0; i < k; ++i) {
    const TriangleSurface& S = s_[i].surface();
    std::vector<Index> rep(std::size_t(s_[i].components()), NONE);
    for (Index t = 0; t < S.triangles.size(); ++t) {
      Index& r = rep[std::size_t(s_[i].component_of(t))];
      if (r == NONE) r = S.triangles[t][0];
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (j == i) continue;
      int count = 0;
      for (Index v : rep) count += contains(int(j), S.vertices[v]) ? 1 : 0;
      if (count != 0 && count != int(rep.size()))
        throw InvalidInput(name(int(i)) + " and " + name(int(j)) + " interleave: " +
                           std::to_string(count) + " of the " + std::to_string(rep.size()) +
                           " components of the first are inside the second, the others outside");
      in[i][j] = count > 0 ? 1 : 0;
    }
  }
  parent_.assign(k, -1);
  depth_.assign(k, 0);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      if (in[i][j]) {
        if (in[j][i])
          throw InvalidInput(name(int(i)) + " and " + name(int(j)) +
                             " interleave: each has components inside the other");
        ++depth_[i];
      }
  children_.assign(k + 1, {});
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j)
      if (in[i][j] && (parent_[i] < 0 || depth_[j] > depth_[std::size_t(parent_[i])]))
        parent_[i] = int(j);
    children_[std::size_t(parent_[i] + 1)].push_back(int(i));
  }
  box_ = s_[0].bbox();
  for (const auto& s : s_)
    for (std::size_t i = 0; i < 3; ++i) {
      box_.lo[i] = std::min(box_.lo[i], s.bbox().lo[i]);
      box_.hi[i] = std::max(box_.hi[i], s.bbox().hi[i]);
    }
  sphere_ = {0.5 * (box_.lo + box_.hi), 0.5 * distance(box_.lo, box_.hi) * (1 + 1e-12)};
}

bool NestedSurfaceOracle::contains(int j, const Point3& p) const {
  return (s_[std::size_t(j)].label(p) & 1) != 0;
}

int NestedSurfaceOracle::label_walk(const Point3& p, std::uint64_t& inside,
                                    std::uint64_t& known) const {
  int result = 0;
  const std::vector<int>* level = &children_[0];
  for (;;) {
    const std::vector<int>* next = nullptr;
    for (int c : *level) {
      const std::uint64_t bit = std::uint64_t(1) << c;
      if (!(known & bit)) {
        known |= bit;
        if (contains(c, p)) inside |= bit;
      }
      if (inside & bit) {
        // Siblings' solids are disjoint: p is in at most one of them.
        result = c + 1;
        next = &children_[std::size_t(c) + 1];
        break;
      }
    }
    if (!next) return result;
    level = next;
  }
}

int NestedSurfaceOracle::label(const Point3& p) const {
  std::uint64_t inside = 0, known = 0;
  return label_walk(p, inside, known);
}

int NestedSurfaceOracle::label_near(const Point3& p, const Point3& q, int label_q) const {
  if (!is_finite(q)) return label(p);
  for (const SurfaceOracle& s : s_)
    if (s.segment_meets_surface(q, p)) return label(p);
  return label_q;
}

std::optional<Intersection> NestedSurfaceOracle::intersect(const Point3& a, const Point3& b) const {
  std::optional<Intersection> best;
  int best_surface = -1;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (!clip_to_box(a, b, s_[i].bbox(), 0.0, 1.0)) continue;
    auto h = s_[i].intersect(a, b);
    if (h && (!best || h->t < best->t)) {
      best = h;
      best_surface = int(i);
    }
  }
  if (!best) return std::nullopt;
  // Every surface other than the one crossed keeps the side it has at a (nothing else is
  // crossed before the first hit).
  std::uint64_t inside = 0, known = 0;
  best->label_before = label_walk(a, inside, known);
  const std::uint64_t bit = std::uint64_t(1) << best_surface;
  known |= bit;
  inside = (best->label_after & 1) ? (inside | bit) : (inside & ~bit);
  best->label_after = label_walk(a, inside, known);
  best->patch = best_surface;
  return best;
}

std::size_t NestedSurfaceOracle::intersect_all(const Point3& a, const Point3& b, Intersection* out,
                                               std::size_t capacity) const {
  constexpr std::size_t kPer = 64, kAll = 256;
  struct Tagged {
    Intersection h;
    int surface;
  };
  Tagged all[kAll];
  Intersection buf[kPer];
  std::size_t n = 0, total = 0;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (!clip_to_box(a, b, s_[i].bbox(), 0.0, 1.0)) continue;
    const std::size_t m = s_[i].intersect_all(a, b, buf, kPer);
    total += m;
    for (std::size_t q = 0; q < std::min(m, kPer) && n < kAll; ++q) all[n++] = {buf[q], int(i)};
  }
  std::stable_sort(all, all + n, [](const Tagged& x, const Tagged& y) { return x.h.t < y.h.t; });
  const std::size_t written = std::min(n, capacity);
  std::uint64_t inside = 0, known = 0;
  int before = written > 0 ? label_walk(a, inside, known) : 0;
  for (std::size_t q = 0; q < written; ++q) {
    Intersection r = all[q].h;
    const std::uint64_t bit = std::uint64_t(1) << all[q].surface;
    known |= bit;
    inside = (r.label_after & 1) ? (inside | bit) : (inside & ~bit);
    r.label_before = before;
    r.label_after = label_walk(a, inside, known);
    r.patch = all[q].surface;
    before = r.label_after;
    out[q] = r;
  }
  return total;
}

std::vector<InitialPoint> NestedSurfaceOracle::initial_points(std::size_t n_hint) const {
  std::vector<InitialPoint> out;
  int offset = 0;
  const std::size_t each = std::max<std::size_t>(1, n_hint / s_.size());
  for (const auto& s : s_) {
    for (InitialPoint p : s.initial_points(each)) {
      p.component += offset;
      out.push_back(p);
    }
    offset += s.components();
  }
  return out;
}

}  // namespace tessera::oracles
