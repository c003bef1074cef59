// SPDX-License-Identifier: MIT
#include "tessera/refine/mesher.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <queue>
#include <sstream>

#include "extract.h"
#include "tessera/common/error.h"
#include "tessera/common/log.h"
#include "tessera/refine/mesh_complex.h"
#include "tessera/refine/restricted_complex.h"
#include "tessera/delaunay/triangulation3.h"

namespace tessera::refine {

const char* to_string(MeshStatus status) {
  switch (status) {
    case MeshStatus::Done: return "done";
    case MeshStatus::VertexBudget: return "vertex budget";
    case MeshStatus::TimeBudget: return "time budget";
    case MeshStatus::NotManifold: return "not manifold";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Queue entries; larger `key` first. Lazy deletion: an entry is dropped when its facet record
// generation or its cell stamp no longer matches.
struct FacetItem {
  int cls;       // 1: a vertex off the surface (refined first), 0: a criterion
  double key;    // r_f^2
  Index id;
  std::uint32_t gen;
  bool operator<(const FacetItem& o) const { return cls != o.cls ? cls < o.cls : key < o.key; }
};
struct CellItem {
  double key;  // circumradius^2
  Index cell;
  std::uint32_t stamp;
};

// Approximate max-priority queue of bad cells: buckets by quarter octaves of the key (the
// squared circumradius), LIFO inside a bucket. O(1) push and amortized O(1) pop; cells are
// refined largest first up to a factor 2^(1/4) in r^2, which is all the ordering the size-driven
// refinement needs (a binary heap of all bad cells cost a quarter of the volume phase).
// A bucket is a stack of fixed-size chunks from one pool: a chunk that a pop empties goes back
// to the pool for the next bucket to grow (the refinement empties the large buckets as it fills
// the smaller ones), and no push copies a bucket (a vector per bucket grew by copies into fresh
// pages, a page fault per 4 KiB, and kept the capacity of every emptied bucket).
class CellQueue {
 public:
  CellQueue() : buckets_(kBuckets) {}
  void push(const CellItem& it) {
    const int b = bucket(it.key);
    Bucket& bk = buckets_[b];
    if (bk.chunks.empty() || bk.last == kChunk) {
      bk.chunks.push_back(take_chunk());
      bk.last = 0;
    }
    (*chunks_[bk.chunks.back()])[bk.last++] = it;
    top_ = std::max(top_, b);
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  CellItem pop() {
    while (buckets_[top_].chunks.empty()) --top_;
    Bucket& bk = buckets_[top_];
    const CellItem it = (*chunks_[bk.chunks.back()])[--bk.last];
    if (bk.last == 0) {  // (every chunk below the last is full)
      free_chunks_.push_back(bk.chunks.back());
      bk.chunks.pop_back();
      bk.last = bk.chunks.empty() ? 0 : kChunk;
    }
    --size_;
    return it;
  }

 private:
  static constexpr int kBuckets = 4 * 2100;
  static constexpr std::size_t kChunk = 1024;  // items (16 KiB)
  using Chunk = std::array<CellItem, kChunk>;
  struct Bucket {
    std::vector<std::uint32_t> chunks;  // pool ids, bottom first; all but the last full
    std::size_t last = 0;               // items in the last chunk
  };
  static int bucket(double key) {
    if (!(key > 0)) return 0;
    if (!std::isfinite(key)) return kBuckets - 1;
    int e = 0;
    const double m = std::frexp(key, &e);  // key = m 2^e, m in [0.5, 1)
    const int b = 4 * (e + 1075) + int((m - 0.5) * 8.0);
    return std::clamp(b, 0, kBuckets - 1);
  }
  std::uint32_t take_chunk() {
    if (free_chunks_.empty()) {
      chunks_.emplace_back(new Chunk);  // (default-initialized: written before read)
      return std::uint32_t(chunks_.size() - 1);
    }
    const std::uint32_t id = free_chunks_.back();
    free_chunks_.pop_back();
    return id;
  }
  std::vector<Bucket> buckets_;
  std::vector<std::unique_ptr<Chunk>> chunks_;  // the pool
  std::vector<std::uint32_t> free_chunks_;
  int top_ = 0;
  std::size_t size_ = 0;
};

/// True when some dihedral angle of the tetrahedron q is below the angle whose squared sine is
/// s2 (or is flat). At the edge ij shared by the faces opposite k and l: sin = 6V |ij| / (|n_k|
/// |n_l|), n the face normals (twice the areas), compared squared (no root).
bool min_dihedral_below(const Point3 q[4], double s2) {
  const Point3 n[4] = {cross(q[2] - q[1], q[3] - q[1]), cross(q[3] - q[0], q[2] - q[0]),
                       cross(q[1] - q[0], q[3] - q[0]), cross(q[2] - q[0], q[1] - q[0])};
  double a2[4];
  for (int k = 0; k < 4; ++k) a2[k] = squared_norm(n[k]);
  const double v6 = dot(q[1] - q[0], cross(q[2] - q[0], q[3] - q[0]));
  const double v36 = v6 * v6;
  static constexpr int kEdge[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                      {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (const auto& e : kEdge) {
    const double l2 = squared_distance(q[e[0]], q[e[1]]);
    if (!(v36 * l2 >= s2 * a2[e[2]] * a2[e[3]])) return true;
  }
  return false;
}

class Refiner {
 public:
  Refiner(MeshComplex& mc, const MeshOptions& opt)
      : oracle_(mc.oracle()), opt_(opt), mc_(mc), dt_(mc.triangulation()), rc_(mc.complex()),
        changes_(mc.changes()) {
    const double s = std::sin(opt_.cell.min_dihedral_deg * M_PI / 180.0);
    sliver_sin2_ = s * s;
  }

  MeshResult run();

 private:
  void bootstrap();
  // Inserts p and absorbs the changes; NONE for a duplicate or when `veto` refused it.
  Index insert(const Point3& p, Index hint, VertexKind kind,
               const delaunay::ConflictVeto* veto = nullptr);
  void absorb();
  // 0 = good, 1 = bad by a size/shape/distance criterion, 2 = bad: a vertex off the surface.
  int facet_badness(const SurfaceFacet& f) const;
  /// 0: good; 1: too large or radius-edge ratio too big; 2: only a sliver (min dihedral).
  int cell_badness(Index c) const;
  bool cell_is_bad(Index c) const { return cell_badness(c) != 0; }
  bool refine_facet(Index id);
  void refine_cell(Index c);
  bool out_of_budget();
  void report(const char* phase);

  const oracles::Oracle& oracle_;
  const MeshOptions& opt_;
  MeshComplex& mc_;
  const delaunay::Triangulation3& dt_;
  const RestrictedComplex& rc_;
  const ComplexChanges& changes_;
  std::priority_queue<FacetItem> facet_queue_;
  CellQueue cell_queue_;
  std::vector<Index> dirty_vertices_;
  std::vector<Index> given_up_;  // non-manifold vertices whose refinement point was a vertex
  std::vector<char> dirty_flag_;
  Clock::time_point t0_;
  double last_report_ = 0;
  MeshStatus status_ = MeshStatus::Done;
  std::size_t far_count_ = 0, surface_inserted_ = 0, volume_inserted_ = 0, encroachments_ = 0,
              manifold_steps_ = 0, duplicates_ = 0, sliver_steps_ = 0;
  bool sliver_off_ = false;  // the dihedral bound's insertion budget is spent
  double sliver_sin2_ = 0;   // sin^2 of CellCriteria::min_dihedral_deg
  std::size_t iterations_ = 0;
};

Index Refiner::insert(const Point3& p, Index hint, VertexKind kind,
                      const delaunay::ConflictVeto* veto) {
  delaunay::InsertOutcome outcome = delaunay::InsertOutcome::inserted;
  const Index v = veto ? mc_.insert_unless(p, hint, kind, *veto, &outcome)
                       : mc_.insert(p, hint, kind, &outcome);
  if (outcome == delaunay::InsertOutcome::vetoed) return NONE;
  if (outcome != delaunay::InsertOutcome::inserted) {
    ++duplicates_;
    return NONE;
  }
  absorb();
  if (kind == VertexKind::Surface) ++surface_inserted_;
  if (kind == VertexKind::Volume) ++volume_inserted_;
  return v;
}

void Refiner::absorb() {
  for (Index id : changes_.new_facets) {
    const SurfaceFacet& f = rc_.facet(id);
    const int bad = facet_badness(f);
    if (bad) facet_queue_.push({bad == 2 ? 1 : 0, f.radius2, id, f.gen});
  }
  if (opt_.facet.manifold)
    for (Index v : changes_.touched_vertices) {
      if (v >= dirty_flag_.size()) dirty_flag_.resize(std::max<std::size_t>(v + 1, 2 * dirty_flag_.size()), 0);
      if (!dirty_flag_[v]) {
        dirty_flag_[v] = 1;
        dirty_vertices_.push_back(v);
      }
    }
  if (!opt_.surface_only)
    for (Index c : changes_.new_cells)
      if (cell_is_bad(c)) cell_queue_.push({rc_.circumradius2(c), c, rc_.stamp(c)});
}

int Refiner::facet_badness(const SurfaceFacet& f) const {
  for (Index v : f.v)
    if (rc_.vertex_kind(v) != VertexKind::Surface) return 2;
  const FacetCriteria& fc = opt_.facet;
  const double size = facet_size_at(fc, f.center);
  if (size > 0 && f.radius2 > size * size) return 1;
  const Point3 &a = dt_.point(f.v[0]), &b = dt_.point(f.v[1]), &c = dt_.point(f.v[2]);
  if (fc.angle_deg > 0) {
    // min angle < bound  <=>  shortest edge < 2 R sin(bound), R the circumradius:
    // R^2 = |ab|^2 |bc|^2 |ca|^2 / (4 |ab x ac|^2).
    const double l0 = squared_distance(a, b), l1 = squared_distance(b, c), l2 = squared_distance(c, a);
    const double n2 = squared_norm(cross(b - a, c - a));
    const double s = std::sin(fc.angle_deg * M_PI / 180.0);
    const double lmin = std::min({l0, l1, l2});
    // lmin < 4 R^2 s^2  <=>  lmin * n2 < l0 l1 l2 s^2
    if (lmin * n2 < l0 * l1 * l2 * s * s) return 1;
  }
  if (fc.distance > 0) {
    const Point3 cc = triangle_circumcenter(a, b, c);
    if (!(squared_distance(cc, f.center) <= fc.distance * fc.distance)) return 1;
  }
  return 0;
}

int Refiner::cell_badness(Index c) const {
  const CellCriteria& cc = opt_.cell;
  const double r2 = rc_.circumradius2(c);
  const double size = cell_size_at(cc, rc_.circumcenter(c));
  if (size > 0 && r2 > size * size) return 1;
  Point3 q[4];
  for (int k = 0; k < 4; ++k) q[k] = dt_.point(dt_.vertex(c, k));
  if (cc.radius_edge_ratio > 0) {
    double lmin = INFINITY;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) lmin = std::min(lmin, squared_distance(q[i], q[j]));
    if (r2 > cc.radius_edge_ratio * cc.radius_edge_ratio * lmin) return 1;
  }
  if (cc.min_dihedral_deg > 0 && !sliver_off_ && min_dihedral_below(q, sliver_sin2_)) return 2;
  return 0;
}

bool Refiner::refine_facet(Index id) {
  const SurfaceFacet& f = rc_.facet(id);
  const Point3 p = f.center;
  const Index hint = f.cell[0];
  return insert(p, hint, VertexKind::Surface) != NONE;
}

void Refiner::refine_cell(Index c) {
  const int bad = cell_badness(c);
  if (bad == 0) return;  // a sliver queued before the dihedral bound was dropped
  if (bad == 2) {
    // No termination guarantee for the dihedral bound: at most as many cells refined for it as
    // insertions for everything else (and at least 1000), then it is dropped.
    const std::size_t inserted = surface_inserted_ + volume_inserted_;
    const std::size_t others = inserted - std::min(sliver_steps_, inserted);
    if (sliver_steps_ >= std::max<std::size_t>(1000, others)) {
      sliver_off_ = true;
      return;
    }
    ++sliver_steps_;
  }
  const Point3 p = rc_.circumcenter(c);
  // Encroachment (Oudot-Rineau-Yvinec): the restricted facets whose surface Delaunay ball holds
  // p are facets of cells whose circumball holds p (a surface ball is in the union of the
  // circumballs of the facet's two cells), i.e. of p's conflict region: the insertion shows it
  // to the veto before changing anything (one conflict search, not a second one of our own).
  Index worst = NONE;
  double worst_r2 = -1;
  const delaunay::ConflictVeto veto = [&](std::span<const Index> cells) {
    for (const Index x : cells)
      for (int k = 0; k < 4; ++k) {
        const Index id = rc_.facet_of(x, k);
        if (id == NONE) continue;
        const SurfaceFacet& f = rc_.facet(id);
        if (squared_distance(p, f.center) < f.radius2 && f.radius2 > worst_r2) {
          worst = id;
          worst_r2 = f.radius2;
        }
      }
    return worst != NONE;
  };
  const std::uint32_t stamp = rc_.stamp(c);
  insert(p, c, VertexKind::Volume, &veto);
  if (worst != NONE) {  // vetoed: refine the encroached facet instead
    ++encroachments_;
    if (refine_facet(worst) && dt_.is_cell_alive(c) && rc_.stamp(c) == stamp)
      cell_queue_.push({rc_.circumradius2(c), c, stamp});  // still bad: try again later
  }
}

bool Refiner::out_of_budget() {
  // Far vertices are not counted (compared as a difference, so that a huge budget cannot wrap).
  const std::size_t n = dt_.number_of_vertices();
  if (n >= far_count_ && n - far_count_ >= opt_.budget.max_vertices) {
    status_ = MeshStatus::VertexBudget;
    return true;
  }
  if ((++iterations_ & 63) == 0) {
    const double t = seconds_since(t0_);
    if (opt_.budget.max_seconds > 0 && t > opt_.budget.max_seconds) {
      status_ = MeshStatus::TimeBudget;
      return true;
    }
  }
  return false;
}

void Refiner::report(const char* phase) {
  // The clock is read every 64 steps, as for the time budget (once per step was 2% of a run),
  // unless every step was asked for.
  if (!opt_.progress || (opt_.progress_seconds > 0 && (iterations_ & 63) != 0)) return;
  const double t = seconds_since(t0_);
  if (t - last_report_ < opt_.progress_seconds) return;
  last_report_ = t;
  MeshProgress p;
  p.phase = phase;
  p.vertices = dt_.number_of_vertices() - far_count_;
  p.surface_facets = rc_.number_of_facets();
  p.bad_facets = facet_queue_.size();
  p.bad_cells = cell_queue_.size();
  p.seconds = t;
  opt_.progress(p);
}

void Refiner::bootstrap() {
  if (dt_.number_of_vertices() != 0)
    throw InvalidInput("mesh_domain: the MeshComplex given must be empty");
  mc_.insert_far_points();
  far_count_ = mc_.far_vertices();
  absorb();
  const auto init = oracle_.initial_points(std::max<std::size_t>(opt_.initial_points, 1));
  if (init.empty()) throw InvalidInput("mesh_domain: the oracle returned no initial point");
  for (const auto& ip : init) insert(ip.point, NONE, VertexKind::Surface);
}

MeshResult Refiner::run() {
  t0_ = Clock::now();
  MeshResult res;
  bootstrap();
  const char* phase = "surface";
  while (true) {
    if (out_of_budget()) break;
    report(phase);
    if (!facet_queue_.empty()) {
      const FacetItem it = facet_queue_.top();
      facet_queue_.pop();
      const SurfaceFacet& f = rc_.facet(it.id);
      if (!f.alive || f.gen != it.gen) continue;
      refine_facet(it.id);
      continue;
    }
    if (!dirty_vertices_.empty()) {
      // Most checks pass and the next vertex comes right after: its facet list, ids and records
      // are three dependent cache misses, fetched ahead in a pipeline.
      const std::size_t nd = dirty_vertices_.size();
      if (nd >= 2) rc_.prefetch_vertex(dirty_vertices_[nd - 2], 2);
      if (nd >= 3) rc_.prefetch_vertex(dirty_vertices_[nd - 3], 1);
      if (nd >= 4) rc_.prefetch_vertex(dirty_vertices_[nd - 4], 0);
      const Index v = dirty_vertices_.back();
      dirty_vertices_.pop_back();
      dirty_flag_[v] = 0;
      // Junction vertices (three or more subdomains meet) cannot have a disk star: the criterion
      // applies to vertices of one interface only, as CGAL Mesh_3's does without protected
      // features (protecting junction curves with weighted points, Dey-Levine, is future work).
      if (rc_.vertex_is_manifold(v) || rc_.vertex_on_junction(v)) continue;
      // Refine the largest surface ball around the singular vertex.
      Index best = NONE;
      double best_r2 = -1;
      for (Index id : rc_.vertex_facets(v))
        if (rc_.facet(id).radius2 > best_r2) {
          best = id;
          best_r2 = rc_.facet(id).radius2;
        }
      ++manifold_steps_;
      if (!refine_facet(best)) {
        // Could not refine (the centre is already a vertex): give up on this vertex.
        log::warning("mesh_domain: a non-manifold vertex could not be refined");
        given_up_.push_back(v);
      }
      continue;
    }
    if (!cell_queue_.empty()) {
      if (res.seconds_surface == 0) res.seconds_surface = seconds_since(t0_);
      phase = "volume";
      const CellItem it = cell_queue_.pop();
      if (!dt_.is_cell_alive(it.cell) || rc_.stamp(it.cell) != it.stamp) continue;
      refine_cell(it.cell);
      continue;
    }
    break;
  }
  // A vertex given up on may have become manifold since (later insertions nearby); one that is
  // still singular makes the result "not manifold", never "done".
  if (status_ == MeshStatus::Done)
    for (Index v : given_up_)
      if (dt_.is_vertex(v) && !rc_.vertex_is_manifold(v) && !rc_.vertex_on_junction(v)) {
        status_ = MeshStatus::NotManifold;
        break;
      }
  res.status = status_;
  res.seconds_refine = seconds_since(t0_);
  if (res.seconds_surface == 0) res.seconds_surface = res.seconds_refine;

  extract_result(mc_, opt_, res);
  res.surface_vertices_inserted = surface_inserted_;
  res.volume_vertices_inserted = volume_inserted_;
  res.far_vertices = far_count_;
  res.encroachments = encroachments_;
  res.manifold_steps = manifold_steps_;
  res.sliver_steps = sliver_steps_;
  res.sliver_budget_reached = sliver_off_;
  res.missed_crossings = rc_.missed_crossings();
  res.duplicate_points = duplicates_;
  res.seconds_total = seconds_since(t0_);
  return res;
}

}  // namespace

MeshResult mesh_domain(const oracles::Oracle& oracle, const MeshOptions& options) {
  MeshComplex mc(oracle);
  return mesh_domain(mc, options);
}

// The octahedron scaled by 2^k meshed identically for |k| <= 125; at 2^135 and 2^-130 the meshes
// differed silently (other vertex counts, minimum dihedral 90 or 0 degrees), 2^-180 failed an
// assertion, and 2^260 gave a "done" mesh of 4 cells without a surface.
void check_scale(const std::string& what, double size, double reach) {
  if (size >= kMinDomainScale && reach <= kMaxDomainScale) return;
  std::ostringstream os;
  os << what << " is outside the supported scale: size >= 2^-100 (7.9e-31) and coordinates within 2^100 "
     << "(1.3e30); rescale the input";
  throw InvalidInput(os.str());
}

void check_domain_scale(const oracles::Oracle& oracle) {
  const oracles::Sphere3 bs = oracle.bounding_sphere();
  const double reach = std::max({std::fabs(bs.center.x), std::fabs(bs.center.y), std::fabs(bs.center.z)}) + bs.radius;
  std::ostringstream os;
  os << "mesh_domain: the domain's bounding sphere (radius " << bs.radius << ", centre (" << bs.center.x << ", "
     << bs.center.y << ", " << bs.center.z << "))";
  check_scale(os.str(), bs.radius, reach);
}

MeshResult mesh_domain(MeshComplex& complex, const MeshOptions& options) {
  check_domain_scale(complex.oracle());
  validate(options.facet);
  if (!options.surface_only) validate(options.cell);
  validate(options.budget);
  // The refiner reads only changes(): no operation history while it runs (restored after, for
  // the optimizers that may follow on the same complex).
  struct HistoryOff {
    MeshComplex& mc;
    bool was;
    explicit HistoryOff(MeshComplex& m) : mc(m), was(m.records_history()) { mc.record_history(false); }
    ~HistoryOff() { mc.record_history(was); }
  } history_off(complex);
  Refiner r(complex, options);
  MeshResult res = r.run();
  // Never hand back an empty mesh as a success: it means the oracle labelled every cell outside
  // (or found no surface), which a user must hear about.
  const bool empty = options.surface_only ? res.surface.triangles.empty() : res.volume.tets.empty();
  if (empty && res.status == MeshStatus::Done)
    throw InvalidInput(std::string("mesh_domain: the refinement ended with an empty mesh (no ") +
                       (options.surface_only ? "restricted facet" : "cell inside the domain") +
                       "): check that the domain is closed and inside its bounding sphere");
  return res;
}

void extract_result(const MeshComplex& mc, const MeshOptions& opt, MeshResult& res) {
  using Clock = std::chrono::steady_clock;
  const auto t1 = Clock::now();
  const delaunay::Triangulation3& dt = mc.triangulation();
  const RestrictedComplex& rc = mc.complex();
  res.surface_balls.clear();
  res.surface = detail::extract_surface(dt, rc, &res.surface_balls);
  if (opt.measure) {
    res.surface_stats = surface_topology(res.surface);
    res.surface_stats.max_center_distance = detail::max_center_distance(dt, rc);
    res.surface_stats.max_surface_distance = detail::max_surface_distance(res.surface, mc.oracle());
  }
  res.volume = TetMesh{};
  res.volume_measure = 0;
  if (!opt.surface_only) res.volume = detail::extract_volume(dt, rc, res.volume_measure);
  res.triangulation_valid = res.complex_valid = true;
  res.validation_message.clear();
  if (opt.validate) {
    delaunay::Triangulation3Report report;
    res.triangulation_valid = dt.validate(&report);
    res.validation_message = report.message;
    if (res.triangulation_valid) res.complex_valid = rc.validate(res.validation_message);
  }
  res.missed_crossings = rc.missed_crossings();
  res.seconds_extract = std::chrono::duration<double>(Clock::now() - t1).count();
}

}  // namespace tessera::refine
