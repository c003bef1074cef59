// SPDX-License-Identifier: MIT
// Triangulation3::remove(): exact vertex removal from a 3D Delaunay or regular triangulation.
// Anatomy (numbering, orientation, facet names): delaunay/anatomy.h. Relocation and weight
// changes, which reuse removal: triangulation3_move.cpp.
//
// Method (Devillers, "On deletion in Delaunay triangulations", IJCGA 2002; Devillers & Teillaud,
// "Perturbations for Delaunay and weighted Delaunay 3D triangulations", CGTA 2011; the scheme of
// CGAL's Triangulation_3::remove): the cells that replace the star of v in the triangulation of
// P \ {v} have their vertices among the link vertices L of v (regular: plus the hidden points H
// attached to the star's cells, which may reappear) and are Delaunay (regular) with respect to
// every subset X of P \ {v} that contains their vertices. So they are cells of the triangulation
// of X = L u H, built as a small auxiliary Triangulation3 of the same kind with the same
// symbolically perturbed predicates: the perturbed triangulation is unique, so no degeneracy
// (cospherical link, grid) can make the auxiliary triangulation disagree with the big one. In the
// auxiliary triangulation the boundary facets of the star (triangles of L, the infinite vertex
// included for a hull vertex) are facets too; the cell on v's side of one of them is a seed and a
// flood fill that never crosses a boundary triangle collects exactly the cells filling the hole,
// which are glued in place of the star through the saved outer facets.
//
// When L u H has fewer than 4 affinely independent points (a hull vertex whose link is planar),
// the first alive vertices of P \ {v} that raise the affine rank are added to X (a linear scan,
// only in that degenerate case); if there are none, fewer than 4 affinely independent vertices
// would remain and remove() throws InvalidInput, leaving the triangulation unchanged.
//
// Cost (uniform points, ~13 link vertices, ~27 star cells): about 10 insertions into the
// auxiliary triangulation, which is reused per thread (reset keeping capacities, its first
// tetrahedron written from a precomputed pattern); the star is collected with an L1 hash set and
// the big -> aux vertex map is an L1 hash map, so that the big triangulation's arrays are only
// touched where the star lives. tessera-bench remove3 measures it against CGAL.
//
// Observer: cells_destroyed(star) before anything changes, cells_created(new cells) at the end.
// Hidden points that reappear get no callback (the observer interface has none).
#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"

namespace tessera::delaunay {

namespace kp = tessera::kernel;

namespace {

/// Code of the infinite vertex inside a packed triple key (aux vertex ids stay below it).
constexpr std::uint64_t INF_CODE = (std::uint64_t(1) << 21) - 1;
constexpr std::uint64_t EMPTY_KEY = ~std::uint64_t(0);

inline std::uint64_t code_of(Index u) { return u == INFINITE_VERTEX ? INF_CODE : std::uint64_t(u); }

/// Order-independent key of a vertex triple (aux ids or INFINITE_VERTEX).
inline std::uint64_t triple_key(Index a, Index b, Index c) {
  std::uint64_t x = code_of(a), y = code_of(b), z = code_of(c);
  if (x > y) std::swap(x, y);
  if (y > z) std::swap(y, z);
  if (x > y) std::swap(x, y);
  return (x << 42) | (y << 21) | z;
}

inline std::size_t key_hash(std::uint64_t key) {
  return std::size_t((key * 0x9E3779B97F4A7C15ull) >> 29);
}

/// True when (t0, t1, t2) is a rotation of (x0, x1, x2) (same set assumed): same orientation.
inline bool same_rotation(const Index x[3], Index t0, Index t1, Index t2) {
  return (x[0] == t0 && x[1] == t1 && x[2] == t2) || (x[1] == t0 && x[2] == t1 && x[0] == t2) ||
         (x[2] == t0 && x[0] == t1 && x[1] == t2);
}

/// Small open-addressing map big vertex id -> aux vertex id (stays in L1; a per-vertex array
/// would cost a cache miss per link vertex). Emptied after each removal by `clear()`, which only
/// touches the slots in use.
class LinkMap {
 public:
  Index find(Index u) const {
    if (slots_.empty()) return NONE;
    for (std::size_t h = hash(u);; h = (h + 1) & mask_) {
      if (slots_[h].first == u) return slots_[h].second;
      if (slots_[h].first == NONE) return NONE;
    }
  }
  /// Inserts u -> a (u not present).
  void insert(Index u, Index a) {
    if (4 * (used_.size() + 1) > slots_.size()) grow();
    std::size_t h = hash(u);
    while (slots_[h].first != NONE) h = (h + 1) & mask_;
    slots_[h] = {u, a};
    used_.push_back(h);
  }
  void clear() {
    for (const std::size_t h : used_) slots_[h] = {NONE, NONE};
    used_.clear();
  }

 private:
  std::size_t hash(Index u) const { return std::size_t((std::uint64_t(u) * 0x9E3779B97F4A7C15ull) >> 40) & mask_; }
  void grow() {
    std::vector<std::pair<Index, Index>> old;
    for (const std::size_t h : used_) old.push_back(slots_[h]);
    slots_.assign(std::max<std::size_t>(256, 2 * slots_.size()), {NONE, NONE});
    mask_ = slots_.size() - 1;
    used_.clear();
    for (const auto& e : old) insert(e.first, e.second);
  }
  std::vector<std::pair<Index, Index>> slots_;
  std::vector<std::size_t> used_;
  std::size_t mask_ = 0;
};

/// Per-thread scratch of removal, reused (never shrunk) so that removal does not allocate in
/// steady state.
struct RemovalScratch {
  std::vector<Index> star;        ///< cells incident to v
  std::vector<Index> visited;     ///< open-addressing set of star cells (NONE = empty slot)
  LinkMap to_aux;                 ///< big vertex id -> aux vertex id
  std::vector<Index> to_big;      ///< aux vertex id -> big vertex id
  std::vector<Index> hidden;      ///< regular: hidden points of the star's cells
  std::vector<Index> bnd_facet;   ///< boundary facet i of the star: 4c+k, k = v's index in c
  std::vector<Index> bnd_outer;   ///< its mirror (outer) facet
  std::vector<std::pair<std::uint64_t, Index>> table;  ///< triple key -> boundary facet index
  std::vector<Index> fill;        ///< aux cells filling the hole
  std::vector<Index> fill_pos;    ///< aux cell -> position in `fill` (NONE otherwise)
  struct Glue { Index pos; int j; Index bnd; };
  std::vector<Glue> glue;         ///< facet j of fill[pos] rests on boundary facet `bnd`
  std::vector<int> matched;       ///< per boundary facet: how many fill facets rest on it
  std::vector<Index> created;     ///< big ids of the new cells
};

/// The five cells of a first tetrahedron (a, b, c, d) positively oriented, in the layout of
/// Triangulation3::build_first_cell_: cell 0 = (a, b, c, d); cell k + 1 = cell 0 with v_k := the
/// infinite vertex and local vertices (k+1)&3, (k+2)&3 swapped (opposite induced orientations).
/// v: 0..3 = a..d, 4 = infinite; nb: neighbour as 4 * cell + facet. Computed once.
struct FirstCellPattern {
  int v[5][4];
  Index nb[5][4];
};

const FirstCellPattern& first_cell_pattern() {
  static const FirstCellPattern pattern = [] {
    FirstCellPattern p{};
    for (int j = 0; j < 4; ++j) p.v[0][j] = j;
    for (int k = 0; k < 4; ++k) {
      for (int j = 0; j < 4; ++j) p.v[k + 1][j] = j;
      p.v[k + 1][k] = 4;
      std::swap(p.v[k + 1][(k + 1) & 3], p.v[k + 1][(k + 2) & 3]);
    }
    auto facet = [&](int x, int k) {
      std::array<int, 3> f{p.v[x][FACET_VERTEX[k][0]], p.v[x][FACET_VERTEX[k][1]],
                           p.v[x][FACET_VERTEX[k][2]]};
      std::sort(f.begin(), f.end());
      return f;
    };
    for (int x = 0; x < 5; ++x)
      for (int kx = 0; kx < 4; ++kx)
        for (int y = 0; y < 5; ++y)
          for (int ky = 0; ky < 4; ++ky)
            if (y != x && facet(x, kx) == facet(y, ky)) p.nb[x][kx] = Index(4 * y + ky);
    return p;
  }();
  return pattern;
}

/// Nesting depth of remove() on this thread: an observer callback of one triangulation may
/// remove vertices of another one; the nested call then gets its own scratch and auxiliary
/// triangulation instead of the shared per-thread ones.
thread_local int removal_depth = 0;
struct DepthGuard {
  DepthGuard() { ++removal_depth; }
  ~DepthGuard() { --removal_depth; }
};

}  // namespace

void Triangulation3::remove(Index v) {
  if (v == INFINITE_VERTEX || v >= points_.size())
    throw InvalidInput("Triangulation3::remove: vertex " + std::to_string(v) + " does not exist");
  const VertexState state = vertex_state_[v];
  if (state == VertexState::dead)
    throw InvalidInput("Triangulation3::remove: vertex " + std::to_string(v) +
                       " was already removed or merged into another vertex");
  if (state == VertexState::pending) {
    pending_.erase(std::find(pending_.begin(), pending_.end(), v));
    vertex_state_[v] = VertexState::dead;
    vertex_cell_[v] = NONE;
    return;
  }
  if (state == VertexState::hidden) {
    // Unlink v from the hidden list of its cell; nothing else changes.
    const Index c = vertex_cell_[v];
    Index* const head = hidden_head_.find(c);
    TESSERA_ASSERT(head != nullptr);
    if (*head == v) {
      *head = hidden_next_(v);
      if (*head == NONE) {
        hidden_head_.erase(c);
        cell_mark_[c] &= std::uint8_t(~MARK_HIDDEN);
      }
    } else {
      Index h = *head;
      while (hidden_next_(h) != v) h = hidden_next_(h);
      hidden_next_(h) = hidden_next_(v);
    }
    hidden_next_(v) = NONE;
    vertex_state_[v] = VertexState::dead;
    vertex_cell_[v] = NONE;
    --hidden_count_;
    return;
  }

  static thread_local RemovalScratch shared_scratch;
  static thread_local Triangulation3 shared_aux;
  std::unique_ptr<RemovalScratch> own_scratch;
  std::unique_ptr<Triangulation3> own_aux;
  if (removal_depth > 0) {
    own_scratch = std::make_unique<RemovalScratch>();
    own_aux = std::make_unique<Triangulation3>(kind_);
  }
  const DepthGuard depth_guard;
  RemovalScratch& s = own_scratch ? *own_scratch : shared_scratch;
  Triangulation3& aux = own_aux ? *own_aux : shared_aux;

  // ---- (1) the star, its link and boundary, the hidden points that may reappear -------------
  // Breadth-first over the cells around v through the facets that contain v. Visited cells go
  // into a small hash set (kept in L1, unlike the cells' mark bytes); the cells' arrays are
  // prefetched as soon as a cell is discovered, and the outer facets (written when gluing) too.
  s.star.clear();
  s.to_big.clear();
  s.hidden.clear();
  s.bnd_facet.clear();
  s.bnd_outer.clear();
  if (s.visited.size() < 256) s.visited.assign(256, NONE);
  std::size_t vmask = s.visited.size() - 1;
  auto visit = [&](Index c) {  // true if c was not yet in the set
    for (std::size_t h = (std::size_t(c) * 0x9E3779B1u) >> 7 & vmask;; h = (h + 1) & vmask) {
      if (s.visited[h] == c) return false;
      if (s.visited[h] == NONE) {
        s.visited[h] = c;
        return true;
      }
    }
  };
  s.star.push_back(vertex_cell_[v]);
  visit(vertex_cell_[v]);
  for (std::size_t i = 0; i < s.star.size(); ++i) {
    const Index c = s.star[i];
    if (4 * s.star.size() > vmask) {  // a huge star (a hull vertex of a sphere): grow the set
      // (every visited cell is in s.star)
      std::fill(s.visited.begin(), s.visited.end(), NONE);
      s.visited.resize(2 * s.visited.size(), NONE);
      vmask = s.visited.size() - 1;
      for (const Index x : s.star) visit(x);
    }
    const Index* cv = &cell_vertex_[4 * c];
    for (int k = 0; k < 4; ++k) {
      const Index u = cv[k];
      const Index g = cell_neighbor_[4 * c + Index(k)];
      if (u == v) {
        s.bnd_facet.push_back(4 * c + Index(k));
        s.bnd_outer.push_back(g);
        __builtin_prefetch(&cell_neighbor_[g], 1);
        continue;
      }
      const Index n = g >> 2;
      if (visit(n)) {
        __builtin_prefetch(&cell_vertex_[4 * n]);
        __builtin_prefetch(&cell_neighbor_[4 * n]);
        s.star.push_back(n);
      }
      if (u == INFINITE_VERTEX || s.to_aux.find(u) != NONE) continue;
      s.to_aux.insert(u, Index(s.to_big.size()));
      s.to_big.push_back(u);
      __builtin_prefetch(&points_[u]);
    }
  }
  for (const Index c : s.star) {  // empty the visited set again
    std::size_t h = (std::size_t(c) * 0x9E3779B1u) >> 7 & vmask;
    while (s.visited[h] != c) h = (h + 1) & vmask;
    s.visited[h] = NONE;
  }
  const Index n_link = Index(s.to_big.size());
  if (is_regular())
    for (const Index c : s.star) {
      if (!(cell_mark_[c] & MARK_HIDDEN)) continue;
      for (Index h = *hidden_head_.find(c); h != NONE; h = hidden_next_(h)) {
        s.hidden.push_back(h);
        s.to_aux.insert(h, Index(s.to_big.size()));
        s.to_big.push_back(h);
      }
    }
  auto clear_map = [&] {
    s.to_aux.clear();
  };

  // ---- (2) the auxiliary triangulation of L u H (same kind, same perturbed predicates) ------
  // Reset by hand, keeping capacities (every per-slot / per-cell array of triangulation3.h must
  // be listed here; a reset_() member owned by the class is requested, see the report).
  aux.kind_ = kind_;
  aux.built_ = false;
  aux.observer_ = nullptr;
  aux.points_.clear();
  aux.weights_.clear();
  aux.vertex_cell_.clear();
  aux.vertex_state_.clear();
  aux.infinite_cell_ = NONE;
  // Cells: the slots of the previous removal (at most AUX_KEEP_CELLS) all become free cells, so
  // that new_cell_() pops them instead of growing three arrays one cell at a time.
  {
    constexpr Index AUX_KEEP_CELLS = 256;
    const Index keep = std::min(aux.cell_capacity(), AUX_KEEP_CELLS);
    aux.cell_vertex_.resize(4 * std::size_t(keep));
    aux.cell_neighbor_.resize(4 * std::size_t(keep));
    aux.cell_mark_.assign(keep, 0);
    aux.free_cells_.resize(keep);
    for (Index c = 0; c < keep; ++c) {
      aux.cell_vertex_[4 * c] = NONE;
      aux.free_cells_[c] = keep - 1 - c;  // a stack: cell 0 comes out first
    }
  }
  aux.hidden_head_.clear();
  aux.pending_.clear();
  aux.vertex_tag_.assign(2, NONE);  // (also the hidden points' links)
  aux.lazy_vertex_cells_ = false;
  aux.tagged_.clear();
  aux.alive_vertices_ = aux.hidden_count_ = aux.duplicate_count_ = 0;
  aux.last_cell_ = NONE;
  for (const Index u : s.to_big) {
    aux.pending_.push_back(aux.add_vertex_(points_[u], weight(u), VertexState::pending));
  }
  // First tetrahedron: the three vertices of a finite boundary facet of the star and the first
  // link vertex off its plane; built from a precomputed pattern (the layout of
  // build_first_cell_, without its facet matching), then the other points are inserted.
  {
    Index simplex[4] = {NONE, NONE, NONE, NONE};
    for (const Index f : s.bnd_facet) {
      const Index* cv = &cell_vertex_[4 * (f >> 2)];
      const int k = int(f & 3u);
      const Index a = cv[FACET_VERTEX[k][0]], b = cv[FACET_VERTEX[k][1]], c = cv[FACET_VERTEX[k][2]];
      if (a == INFINITE_VERTEX || b == INFINITE_VERTEX || c == INFINITE_VERTEX) continue;
      for (Index i = 0; i < n_link; ++i) {
        const Index u = s.to_big[i];
        if (u == a || u == b || u == c) continue;
        const Sign o = kp::orient3d(points_[a], points_[b], points_[c], points_[u]);
        if (o == Sign::ZERO) continue;
        simplex[0] = s.to_aux.find(a);
        simplex[1] = s.to_aux.find(b);
        simplex[2] = s.to_aux.find(c);
        simplex[3] = i;
        if (o == Sign::NEGATIVE) std::swap(simplex[0], simplex[1]);
        break;
      }
      break;
    }
    if (simplex[3] != NONE) {
      const FirstCellPattern& pat = first_cell_pattern();
      Index ids[5];
      for (Index& id : ids) id = aux.new_cell_();
      for (int x = 0; x < 5; ++x)
        for (int j = 0; j < 4; ++j) {
          const int l = pat.v[x][j];
          aux.cell_vertex_[4 * ids[x] + Index(j)] = l == 4 ? INFINITE_VERTEX : simplex[l];
          aux.cell_neighbor_[4 * ids[x] + Index(j)] = 4 * ids[pat.nb[x][j] >> 2] + (pat.nb[x][j] & 3u);
        }
      for (const Index id : ids) aux.cell_mark_[id] = 0;
      for (const Index a : simplex) {
        aux.vertex_cell_[a] = ids[0];
        aux.vertex_state_[a] = VertexState::alive;
      }
      aux.infinite_cell_ = ids[1];
      aux.alive_vertices_ = 4;
      aux.last_cell_ = ids[0];
      aux.built_ = true;
      aux.pending_.clear();
      for (Index i = 0; i < Index(s.to_big.size()); ++i)
        if (aux.vertex_state_[i] == VertexState::pending) aux.insert_vertex_(i, aux.last_cell_);
    } else {
      aux.try_build_();
    }
  }
  if (!aux.built_) {
    // Degenerate: L u H spans less than 3D. Add alive vertices that raise the affine rank.
    std::vector<Index> basis;  // aux ids
    auto raises = [&](const Point3& q) {
      switch (basis.size()) {
        case 0: return true;
        case 1: return !(aux.points_[basis[0]] == q);
        case 2: return kp::coplanar_orient(aux.points_[basis[0]], aux.points_[basis[1]], q) != Sign::ZERO;
        default:
          return kp::orient3d(aux.points_[basis[0]], aux.points_[basis[1]], aux.points_[basis[2]],
                              q) != Sign::ZERO;
      }
    };
    for (Index i = 0; i < aux.points_.size() && basis.size() < 4; ++i)
      if (raises(aux.points_[i])) basis.push_back(i);
    for (Index u = 0; u < points_.size() && basis.size() < 4; ++u) {
      if (u == v || vertex_state_[u] != VertexState::alive || s.to_aux.find(u) != NONE) continue;
      if (!raises(points_[u])) continue;
      s.to_aux.insert(u, Index(s.to_big.size()));
      s.to_big.push_back(u);
      const Index a = aux.add_vertex_(points_[u], weight(u), VertexState::pending);
      aux.pending_.push_back(a);
      basis.push_back(a);
    }
    if (basis.size() < 4) {
      clear_map();
      throw InvalidInput("Triangulation3::remove: removing vertex " + std::to_string(v) +
                         " would leave fewer than 4 affinely independent vertices");
    }
    aux.try_build_();
    TESSERA_ASSERT_MSG(aux.built_, "Triangulation3::remove: auxiliary triangulation not built");
  }

  // ---- (3) the cells of aux that fill the hole ----------------------------------------------
  const Index nb = Index(s.bnd_facet.size());
  auto aux_id = [&](Index u) { return u == INFINITE_VERTEX ? INFINITE_VERTEX : s.to_aux.find(u); };
  std::size_t tsize = 16;
  while (tsize < 2 * std::size_t(nb)) tsize <<= 1;
  s.table.assign(tsize, {EMPTY_KEY, NONE});
  const std::size_t tmask = tsize - 1;
  for (Index i = 0; i < nb; ++i) {
    const Index c = s.bnd_facet[i] >> 2;
    const int k = int(s.bnd_facet[i] & 3u);
    const Index* cv = &cell_vertex_[4 * c];
    const std::uint64_t key = triple_key(aux_id(cv[FACET_VERTEX[k][0]]),
                                         aux_id(cv[FACET_VERTEX[k][1]]),
                                         aux_id(cv[FACET_VERTEX[k][2]]));
    std::size_t h = key_hash(key) & tmask;
    while (s.table[h].first != EMPTY_KEY) h = (h + 1) & tmask;
    s.table[h] = {key, i};
  }
  auto find_boundary = [&](std::uint64_t key) -> Index {
    for (std::size_t h = key_hash(key) & tmask;; h = (h + 1) & tmask) {
      if (s.table[h].first == key) return s.table[h].second;
      if (s.table[h].first == EMPTY_KEY) return NONE;
    }
  };

  // Seed: the aux cell on v's side of boundary facet 0. FACET_VERTEX order of facet k of the star
  // cell orients the triangle towards v; an aux cell lies on v's side iff its own FACET_VERTEX
  // order of that facet is a rotation of it (two cells on a facet induce opposite orientations).
  Index seed = NONE;
  {
    const Index c = s.bnd_facet[0] >> 2;
    const int k = int(s.bnd_facet[0] & 3u);
    const Index* cv = &cell_vertex_[4 * c];
    const Index t0 = aux_id(cv[FACET_VERTEX[k][0]]), t1 = aux_id(cv[FACET_VERTEX[k][1]]),
                t2 = aux_id(cv[FACET_VERTEX[k][2]]);
    const Index nac = aux.cell_capacity();
    for (Index x = 0; x < nac && seed == NONE; ++x) {
      if (!aux.is_cell_alive(x)) continue;
      const Index* w = &aux.cell_vertex_[4 * x];
      int hits = 0, other = -1;
      for (int j = 0; j < 4; ++j) {
        if (w[j] == t0 || w[j] == t1 || w[j] == t2) ++hits;
        else other = j;
      }
      if (hits != 3) continue;
      const Index f[3] = {w[FACET_VERTEX[other][0]], w[FACET_VERTEX[other][1]],
                          w[FACET_VERTEX[other][2]]};
      seed = same_rotation(f, t0, t1, t2) ? x : (aux.cell_neighbor_[4 * x + Index(other)] >> 2);
    }
    if (seed == NONE) clear_map();
    TESSERA_ASSERT_MSG(seed != NONE,
                       "Triangulation3::remove: a boundary facet of the star is missing from "
                       "the auxiliary triangulation");
  }

  if (s.fill_pos.size() < aux.cell_capacity()) s.fill_pos.resize(aux.cell_capacity(), NONE);
  s.fill.clear();
  s.glue.clear();
  s.matched.assign(nb, 0);
  s.fill.push_back(seed);
  s.fill_pos[seed] = 0;
  for (std::size_t i = 0; i < s.fill.size(); ++i) {
    const Index x = s.fill[i];
    const Index* w = &aux.cell_vertex_[4 * x];
    for (int j = 0; j < 4; ++j) {
      const Index b = find_boundary(
          triple_key(w[FACET_VERTEX[j][0]], w[FACET_VERTEX[j][1]], w[FACET_VERTEX[j][2]]));
      if (b != NONE) {
        s.glue.push_back({Index(i), j, b});
        ++s.matched[b];
        continue;
      }
      const Index y = aux.cell_neighbor_[4 * x + Index(j)] >> 2;
      if (s.fill_pos[y] != NONE) continue;
      s.fill_pos[y] = Index(s.fill.size());
      s.fill.push_back(y);
    }
  }
  bool glue_ok = s.glue.size() == nb;
  for (Index b = 0; b < nb && glue_ok; ++b) glue_ok = s.matched[b] == 1;
  if (!glue_ok) {
    for (const Index x : s.fill) s.fill_pos[x] = NONE;
    clear_map();
  }
  TESSERA_ASSERT_MSG(glue_ok, "Triangulation3::remove: the auxiliary cells do not close the hole");

  // ---- (4) replace the star: from here on the big triangulation changes ---------------------
  if (observer_ != nullptr) observer_->cells_destroyed(s.star);
  if (is_regular())
    for (const Index c : s.star)
      if (cell_mark_[c] & MARK_HIDDEN) {
        hidden_head_.erase(c);
        cell_mark_[c] &= std::uint8_t(~MARK_HIDDEN);
      }
  const std::size_t m = s.fill.size(), ns = s.star.size();
  s.created.resize(m);
  for (std::size_t i = 0; i < m; ++i) s.created[i] = i < ns ? s.star[i] : new_cell_();
  for (std::size_t i = m; i < ns; ++i) free_cell_(s.star[i]);

  auto big_id = [&](Index a) { return a == INFINITE_VERTEX ? INFINITE_VERTEX : s.to_big[a]; };
  for (std::size_t i = 0; i < m; ++i) {
    const Index x = s.fill[i];
    const Index id = s.created[i];
    cell_mark_[id] = 0;
    for (int j = 0; j < 4; ++j) {
      const Index u = big_id(aux.cell_vertex_[4 * x + Index(j)]);
      cell_vertex_[4 * id + Index(j)] = u;
      if (u == INFINITE_VERTEX) infinite_cell_ = id;
      else vertex_cell_[u] = id;
      const Index g = aux.cell_neighbor_[4 * x + Index(j)];
      const Index p = s.fill_pos[g >> 2];
      if (p != NONE) cell_neighbor_[4 * id + Index(j)] = 4 * s.created[p] + (g & 3u);
    }
  }
  for (const RemovalScratch::Glue& gl : s.glue) {
    const Index f = 4 * s.created[gl.pos] + Index(gl.j);
    const Index outer = s.bnd_outer[gl.bnd];
    cell_neighbor_[f] = outer;
    cell_neighbor_[outer] = f;
  }
  for (const Index x : s.fill) s.fill_pos[x] = NONE;

  vertex_state_[v] = VertexState::dead;
  vertex_cell_[v] = NONE;
  --alive_vertices_;
  last_cell_ = s.created[0];

  // ---- (5) regular: hidden points of the star reappear, stay hidden, or merge ----------------
  for (Index a = n_link; a < n_link + Index(s.hidden.size()); ++a) {
    const Index h = s.to_big[a];
    hidden_next_(h) = NONE;
    switch (aux.vertex_state_[a]) {
      case VertexState::alive:  // vertex_cell_[h] was set by the gluing loop
        vertex_state_[h] = VertexState::alive;
        ++alive_vertices_;
        --hidden_count_;
        break;
      case VertexState::hidden:
        attach_hidden_(h, last_cell_);
        break;
      default:  // an exact duplicate of another point of the star (same point and weight)
        vertex_state_[h] = VertexState::dead;
        vertex_cell_[h] = big_id(aux.vertex_cell_[a]);
        --hidden_count_;
        ++duplicate_count_;
        break;
    }
  }
  clear_map();
  if (observer_ != nullptr) observer_->cells_created(s.created);
}

}  // namespace tessera::delaunay
