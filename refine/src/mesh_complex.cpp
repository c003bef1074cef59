// SPDX-License-Identifier: MIT
#include "tessera/refine/mesh_complex.h"

#include <algorithm>

#include "tessera/common/error.h"

namespace tessera::refine {

// Follows one operation, which the triangulation may report as several destroyed/created pairs
// (a move by removal and insertion): the complex is updated after each pair (the triangulation
// is valid then), the released facets are read before each pair overwrites its cells, and cells
// created and destroyed again within the operation are left out of the destroyed list, so that
// destroyed_* describe the cells the operation started from.
struct MeshComplex::Collector : public delaunay::Triangulation3Observer {
  explicit Collector(MeshComplex& mc) : mc(mc) {}
  MeshComplex& mc;
  std::vector<Index> destroyed, created, pending, ids, fresh;
  bool history = true;  // record destroyed / created cells and facet keys (record_history)
  std::vector<int> destroyed_labels;
  std::vector<std::array<Index, 4>> destroyed_vertices;
  std::vector<FacetKey> released, created_keys;
  std::vector<std::uint32_t> created_in;  // per cell id: the operation that created it
  std::uint32_t op = 0;
  ComplexChanges sub;
  void begin() {
    ++op;
    pairs = 0;
    destroyed.clear();
    created.clear();
    pending.clear();
    destroyed_labels.clear();
    destroyed_vertices.clear();
    released.clear();
    created_keys.clear();
    mc.changes_.clear();
  }
  bool made_here(Index c) const { return c < created_in.size() && created_in[c] == op; }
  void cells_destroyed(std::span<const Index> cells) override {
    const RestrictedComplex& rc = mc.rc_;
    pending.assign(cells.begin(), cells.end());
    if (!history) return;
    // A facet between two destroyed cells is one release: collect record ids once each.
    ids.clear();
    for (Index c : cells)
      if (c < rc.cell_capacity())
        for (int k = 0; k < 4; ++k) {
          const Index id = rc.facet_of(c, k);
          if (id != NONE) ids.push_back(id);
        }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (Index id : ids) released.push_back(mc.key(id));
    for (Index c : cells) {
      if (made_here(c)) continue;
      destroyed.push_back(c);
      const Index* cv = mc.dt_.cell_vertices(c);
      destroyed_vertices.push_back({cv[0], cv[1], cv[2], cv[3]});
      destroyed_labels.push_back(c < rc.cell_capacity() ? rc.label(c) : 0);
    }
  }
  void cells_created(std::span<const Index> cells) override {
    if (history) {
      for (Index c : cells) {
        if (c >= created_in.size()) created_in.resize(std::max<std::size_t>(c + 1, 2 * created_in.size()), 0);
        created_in[c] = op;
      }
      created.insert(created.end(), cells.begin(), cells.end());
    }
    ++pairs;
    fresh.assign(cells.begin(), cells.end());
    apply(pending, fresh);
    pending.clear();
  }
  void apply(const std::vector<Index>& d, const std::vector<Index>& c) {
    mc.rc_.update(d, c, sub);
    ComplexChanges& all = mc.changes_;
    all.new_facets.insert(all.new_facets.end(), sub.new_facets.begin(), sub.new_facets.end());
    if (history)
      for (Index id : sub.new_facets) created_keys.push_back(mc.key(id));
    all.new_cells.insert(all.new_cells.end(), sub.new_cells.begin(), sub.new_cells.end());
    all.touched_vertices.insert(all.touched_vertices.end(), sub.touched_vertices.begin(),
                                sub.touched_vertices.end());
  }
  // After the operation: the created cells that still exist, once each; the facet and cell
  // lists of the changes restricted to what still exists.
  void finish() {
    const auto& dt = mc.dt_;
    if (history) {
      std::sort(created.begin(), created.end());
      created.erase(std::unique(created.begin(), created.end()), created.end());
      std::erase_if(created, [&](Index c) { return !dt.is_cell_alive(c) || !made_here(c); });
      std::sort(released.begin(), released.end());
      std::sort(created_keys.begin(), created_keys.end());
    }
    ComplexChanges& all = mc.changes_;
    if (pairs > 1) {  // one pair: changes_ is exactly that update's
      std::erase_if(all.new_facets, [&](Index id) { return !mc.rc_.facet(id).alive; });
      std::sort(all.new_facets.begin(), all.new_facets.end());
      all.new_facets.erase(std::unique(all.new_facets.begin(), all.new_facets.end()), all.new_facets.end());
      std::erase_if(all.new_cells, [&](Index c) { return !dt.is_cell_alive(c) || mc.rc_.label(c) == 0; });
      std::sort(all.new_cells.begin(), all.new_cells.end());
      all.new_cells.erase(std::unique(all.new_cells.begin(), all.new_cells.end()), all.new_cells.end());
    }
  }
  int pairs = 0;  // destroyed/created pairs of the current operation
};

MeshComplex::MeshComplex(const oracles::Oracle& oracle, delaunay::Triangulation3::Kind kind)
    : oracle_(oracle), dt_(kind), rc_(dt_, oracle), collector_(std::make_unique<Collector>(*this)) {}

MeshComplex::~MeshComplex() { dt_.set_observer(nullptr); }

void MeshComplex::record_history(bool on) {
  collector_->history = on;
  collector_->begin();  // no stale history from before the switch
}

bool MeshComplex::records_history() const { return collector_->history; }

FacetKey MeshComplex::key(Index id) const {
  const SurfaceFacet& f = rc_.facet(id);
  FacetKey k;
  k.v = f.v;
  std::sort(k.v.begin(), k.v.end());
  const int a = rc_.label(f.cell[0]), b = rc_.label(f.cell[1]);
  k.label_lo = std::min(a, b);
  k.label_hi = std::max(a, b);
  return k;
}

void MeshComplex::insert_far_points() {
  if (dt_.number_of_vertices() != 0) throw InternalError("MeshComplex: far points must come first");
  const oracles::Sphere3 bs = oracle_.bounding_sphere();
  const double R = std::max(bs.radius, 1e-300);
  // The corners of a cube of half-side 4R around the centre: more than 3R away from the domain
  // (see restricted_complex.h).
  std::vector<Point3> far;
  for (int i = 0; i < 8; ++i)
    far.push_back(bs.center + Point3{(i & 1) ? 4 * R : -4 * R, (i & 2) ? 4 * R : -4 * R,
                                     (i & 4) ? 4 * R : -4 * R});
  const std::vector<Index> ids = dt_.insert(std::span<const Point3>(far));
  for (Index v : ids) rc_.set_vertex_kind(v, VertexKind::Far);
  far_count_ = dt_.number_of_vertices();
  dt_.set_observer(collector_.get());
  collector_->begin();
  std::vector<Index> all;
  for (std::size_t c = 0; c < dt_.cell_capacity(); ++c)
    if (dt_.is_cell_alive(Index(c))) all.push_back(Index(c));
  collector_->cells_created(all);
  collector_->finish();
}

Index MeshComplex::insert(const Point3& p, Index hint, VertexKind kind,
                          delaunay::InsertOutcome* outcome) {
  return insert_with(p, hint, kind, nullptr, outcome);
}

Index MeshComplex::insert_unless(const Point3& p, Index hint, VertexKind kind,
                                 const delaunay::ConflictVeto& veto, delaunay::InsertOutcome* outcome) {
  return insert_with(p, hint, kind, &veto, outcome);
}

Index MeshComplex::insert_with(const Point3& p, Index hint, VertexKind kind,
                               const delaunay::ConflictVeto* veto, delaunay::InsertOutcome* outcome) {
  // The kind must be known before the complex evaluates the new cells, i.e. inside the
  // insertion: give it to the vertex slot the insertion will use.
  collector_->begin();
  rc_.set_vertex_kind(dt_.vertex_capacity(), kind);
  delaunay::InsertOutcome out = delaunay::InsertOutcome::inserted;
  const Index v = veto ? dt_.insert_unless(p, hint, *veto, &out) : dt_.insert(p, hint, &out);
  if (outcome) *outcome = out;
  collector_->finish();
  if (out != delaunay::InsertOutcome::inserted) return NONE;
  TESSERA_ASSERT_MSG(rc_.vertex_kind(v) == kind, "MeshComplex: vertex slot not the expected one");
  return v;
}

Index MeshComplex::move(Index v, const Point3& p) {
  // v keeps its slot, and with it its kind (the complex reads kinds by slot).
  collector_->begin();
  const Index w = dt_.move(v, p);
  collector_->finish();
  return w;
}

void MeshComplex::set_weight(Index v, double w) {
  if (!dt_.is_regular()) throw InvalidInput("MeshComplex::set_weight: the triangulation is not regular");
  collector_->begin();
  dt_.set_weight(v, w);
  collector_->finish();
}

const std::vector<Index>& MeshComplex::destroyed_cells() const { return collector_->destroyed; }
const std::vector<Index>& MeshComplex::created_cells() const { return collector_->created; }
const std::vector<int>& MeshComplex::destroyed_labels() const { return collector_->destroyed_labels; }
const std::vector<FacetKey>& MeshComplex::released_facets() const { return collector_->released; }
const std::vector<std::array<Index, 4>>& MeshComplex::destroyed_vertices() const {
  return collector_->destroyed_vertices;
}

const std::vector<FacetKey>& MeshComplex::created_facets() const {
  return collector_->created_keys;
}

}  // namespace tessera::refine
