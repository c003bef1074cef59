// SPDX-License-Identifier: MIT
#include "tessera/optimize/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "tessera/refine/mesher.h"

namespace tessera::optimize {
namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

double angle_between(const Point3& u, const Point3& v) {
  // atan2 of |u x v| and u.v is accurate near 0 and 180 degrees, unlike acos.
  return std::atan2(norm(cross(u, v)), dot(u, v));
}
}  // namespace

std::array<double, 6> dihedral_angles_deg(const Point3& a, const Point3& b, const Point3& c,
                                          const Point3& d) {
  const Point3 p[4] = {a, b, c, d};
  // Normal of the face opposite vertex k, pointing away from vertex k (outward for a positive
  // tetrahedron, inward for a negative one: angles are the same either way).
  Point3 n[4];
  for (int k = 0; k < 4; ++k) {
    const Point3& u = p[(k + 1) % 4];
    const Point3& v = p[(k + 2) % 4];
    const Point3& w = p[(k + 3) % 4];
    Point3 nk = cross(v - u, w - u);
    if (dot(nk, p[k] - u) > 0) nk = -1.0 * nk;
    n[k] = nk;
  }
  // The dihedral angle at edge (i, j) is pi minus the angle between the outward normals of the
  // two faces containing the edge, i.e. the faces opposite the other two vertices k and l.
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::array<double, 6> out{};
  for (int e = 0; e < 6; ++e) {
    int others[2], m = 0;
    for (int v = 0; v < 4; ++v)
      if (v != kEdges[e][0] && v != kEdges[e][1]) others[m++] = v;
    const Point3& nk = n[others[0]];
    const Point3& nl = n[others[1]];
    if (squared_norm(nk) == 0 || squared_norm(nl) == 0) {
      out[e] = 0;
      continue;
    }
    out[e] = (std::numbers::pi - angle_between(nk, nl)) * kDeg;
  }
  return out;
}

TetQuality tet_quality(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  TetQuality q;
  const Point3 u = b - a, v = c - a, w = d - a;
  const double det = dot(u, cross(v, w));
  q.volume = det / 6.0;
  const auto angles = dihedral_angles_deg(a, b, c, d);
  q.min_dihedral_deg = *std::min_element(angles.begin(), angles.end());
  q.max_dihedral_deg = *std::max_element(angles.begin(), angles.end());
  const double e2[6] = {squared_norm(u), squared_norm(v), squared_norm(w),
                        squared_distance(b, c), squared_distance(b, d), squared_distance(c, d)};
  const double min_edge = std::sqrt(*std::min_element(e2, e2 + 6));
  if (det == 0) {
    q.radius_ratio = 0;
    q.radius_edge_ratio = std::numeric_limits<double>::infinity();
    return q;
  }
  // Circumcenter offset from a: (|u|^2 (v x w) + |v|^2 (w x u) + |w|^2 (u x v)) / (2 det).
  const Point3 off = (e2[0] * cross(v, w) + e2[1] * cross(w, u) + e2[2] * cross(u, v)) * (0.5 / det);
  const double R = norm(off);
  const double area_sum = 0.5 * (norm(cross(v - u, w - u)) + norm(cross(v, w)) + norm(cross(w, u)) +
                                 norm(cross(u, v)));
  const double r_in = 3.0 * std::abs(q.volume) / area_sum;
  q.radius_ratio = 3.0 * r_in / R;
  q.radius_edge_ratio = min_edge > 0 ? R / min_edge : std::numeric_limits<double>::infinity();
  return q;
}

double min_triangle_angle_deg(const Point3& a, const Point3& b, const Point3& c) {
  const Point3 ab = b - a, ac = c - a, bc = c - b;
  if (squared_norm(cross(ab, ac)) == 0) return 0;
  const double A = angle_between(ab, ac);
  const double B = angle_between(-1.0 * ab, bc);
  const double C = std::numbers::pi - A - B;
  return std::min({A, B, C}) * kDeg;
}

namespace {
// The measures square and cube lengths in double: the mesher's range (refine/mesher.h). A
// tetrahedron at 1e308 had volume inf and a minimum dihedral of 180 above a maximum of 0; one at
// 1e-320 was "inverted" (volume 0).
void check_mesh_scale(const TetMesh& mesh) {
  constexpr double kMax = refine::kMaxDomainScale;
  Point3 lo{kMax, kMax, kMax}, hi{-kMax, -kMax, -kMax};
  auto add = [&](Index v) {
    for (std::size_t i = 0; i < 3; ++i) lo[i] = std::min(lo[i], mesh.vertices[v][i]), hi[i] = std::max(hi[i], mesh.vertices[v][i]);
  };
  for (const auto& t : mesh.tets) std::for_each(t.begin(), t.end(), add);
  for (const auto& t : mesh.triangles) std::for_each(t.begin(), t.end(), add);
  if (mesh.tets.empty() && mesh.triangles.empty()) return;
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double reach = std::max({-lo.x, -lo.y, -lo.z, hi.x, hi.y, hi.z});
  std::ostringstream os;
  os << "mesh_quality: the mesh's bounding box (extent " << extent << ", coordinates up to " << reach << ")";
  refine::check_scale(os.str(), extent, reach);
}
}  // namespace

QualityReport mesh_quality(const TetMesh& mesh) {
  check_mesh_scale(mesh);
  QualityReport r;
  r.cells = mesh.tets.size();
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& tet = mesh.tets[t];
    const Point3& a = mesh.vertices[tet[0]];
    const Point3& b = mesh.vertices[tet[1]];
    const Point3& c = mesh.vertices[tet[2]];
    const Point3& d = mesh.vertices[tet[3]];
    const TetQuality q = tet_quality(a, b, c, d);
    if (q.volume <= 0) ++r.inverted_cells;
    r.volume += q.volume;
    r.min_dihedral_deg = std::min(r.min_dihedral_deg, q.min_dihedral_deg);
    r.max_dihedral_deg = std::max(r.max_dihedral_deg, q.max_dihedral_deg);
    r.min_radius_ratio = std::min(r.min_radius_ratio, q.radius_ratio);
    r.max_radius_edge_ratio = std::max(r.max_radius_edge_ratio, q.radius_edge_ratio);
    if (q.min_dihedral_deg < 5) ++r.cells_below_5deg;
    if (q.min_dihedral_deg < 10) ++r.cells_below_10deg;
    if (q.min_dihedral_deg < 15) ++r.cells_below_15deg;
    for (double ang : dihedral_angles_deg(a, b, c, d))
      ++r.dihedral_histogram[std::min<std::size_t>(179, std::size_t(std::max(0.0, ang)))];
    const int label = t < mesh.tet_labels.size() ? mesh.tet_labels[t] : 1;
    auto& lq = r.labels[label];
    ++lq.cells;
    lq.volume += q.volume;
  }
  if (r.cells == 0) r.min_dihedral_deg = 0;
  for (const auto& tri : mesh.triangles)
    r.min_facet_angle_deg = std::min(
        r.min_facet_angle_deg,
        min_triangle_angle_deg(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]));
  return r;
}

double min_facet_angle_deg(const TriangleSurface& s) {
  double m = 180;
  for (const auto& t : s.triangles)
    m = std::min(m, min_triangle_angle_deg(s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]));
  return m;
}

}  // namespace tessera::optimize
