// SPDX-License-Identifier: MIT
// Volumes of meshed implicit solids (torus, tangle cube, genus 2) against an independent
// quadrature of the indicator f < 0 (issue #7: "torus, tangle cube and genus-2 volumes against
// numerically integrated values").
//
// Reference: for each column (x, y) of an M x M midpoint grid over the bounding box, the length
// of {z : f(x, y, z) < 0} is found by sampling z at K points and bisecting every sign change to
// double precision; the column lengths are summed with the midpoint rule. Its error comes from
// the silhouettes (where the column length has a square-root profile, O(h^1.5)); it is checked
// on the torus, whose volume 2 pi^2 R r^2 is exact.
//
// Tolerance of the mesh volume: the mesh is bounded by the restricted Delaunay surface, whose
// vertices lie on the surface; each facet deviates from the surface by a bump whose height is
// bounded through the facet-distance criterion (|circumcenter - c_f| <= d) and whose mean over
// the facet is about half its height (a paraboloid cap over the circumdisk has mean r^2/2 for a
// maximum r^2). So |V_mesh - V| <~ area * d / 2, with no cancellation assumed between convex and
// saddle parts; the test asserts that (plus the quadrature's error), and, at cell size 0.05, a
// relative error <= 1% for the torus and the tangle cube (measured: 0.6%, 0.9%; the mesh is
// always a little smaller) and <= 5% for genus 2, a thin solid (volume / area ~ 0.04, measured
// 3.2%). TESSERA_TEST_SCALE < 1 (sanitizer builds) coarsens the mesh and the quadrature.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tessera/kernel/predicates.h"
#include "tessera/oracles/implicit_catalog.h"
#include "tessera/oracles/implicit_oracle.h"
#include "tessera/refine/mesher.h"

using namespace tessera;

namespace {
double scale() {
  const char* s = std::getenv("TESSERA_TEST_SCALE");
  const double v = s ? std::atof(s) : 1.0;
  return v > 0 ? v : 1.0;
}

// Volume of {f < 0} inside [-R, R]^3 by column quadrature (see the file comment).
double column_quadrature(const oracles::ScalarFunction& f, double R, int M, int K) {
  const double h = 2 * R / M, dz = 2 * R / K;
  double sum = 0;
  for (int i = 0; i < M; ++i) {
    const double x = -R + (i + 0.5) * h;
    for (int j = 0; j < M; ++j) {
      const double y = -R + (j + 0.5) * h;
      double z0 = -R, f0 = f({x, y, z0});
      double len = 0, enter = f0 < 0 ? z0 : NAN;
      for (int k = 1; k <= K; ++k) {
        const double z1 = -R + k * dz, f1 = f({x, y, z1});
        if ((f0 < 0) != (f1 < 0)) {
          double lo = z0, hi = z1;  // f(lo) has the sign of f0
          for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
            const double mid = 0.5 * (lo + hi);
            if ((f({x, y, mid}) < 0) == (f0 < 0)) lo = mid; else hi = mid;
          }
          const double zc = 0.5 * (lo + hi);
          if (f0 < 0) len += zc - enter; else enter = zc;
        }
        z0 = z1;
        f0 = f1;
      }
      if (f0 < 0) len += R - enter;
      sum += len;
    }
  }
  return sum * h * h;
}

double surface_area(const TriangleSurface& s) {
  double a = 0;
  for (const auto& t : s.triangles)
    a += 0.5 * norm(cross(s.vertices[t[1]] - s.vertices[t[0]], s.vertices[t[2]] - s.vertices[t[0]]));
  return a;
}

int grid() { return std::max(60, int(std::lround(320 * std::cbrt(std::min(scale(), 4.0))))); }
}  // namespace

TEST_CASE("volume_integrals: the column quadrature reproduces the torus volume") {
  const auto& cs = oracles::find_implicit("torus");
  const double exact = 2 * M_PI * M_PI * 0.7 * 0.09;
  const double q = column_quadrature(cs.f, cs.bounding_radius, grid(), grid());
  CAPTURE(q);
  CAPTURE(exact);
  // Silhouette error O(h^1.5): about 1e-4 relative at M = 320.
  CHECK(std::abs(q - exact) <= (grid() >= 320 ? 5e-4 : 5e-3) * exact);
}

TEST_CASE("volume_integrals: torus, tangle cube and genus 2 meshes match the quadrature") {
  // Cell size 0.05 at scale 1 (Release), coarser under sanitizers (scale 0.1: 0.108), finer
  // above (scale 8: 0.025).
  const double size = 0.05 / std::cbrt(scale());
  for (const std::string name : {"torus", "tangle", "genus2"}) {
    CAPTURE(name);
    const auto& cs = oracles::find_implicit(name);
    const double ref = name == "torus" ? 2 * M_PI * M_PI * 0.7 * 0.09
                                       : column_quadrature(cs.f, cs.bounding_radius, grid(), grid());
    const auto oracle = oracles::ImplicitOracle::from_catalog(name);
    refine::MeshOptions o;
    o.facet.angle_deg = 30;
    o.facet.size = size;
    o.facet.distance = size / 10;
    o.cell.radius_edge_ratio = 2;
    o.cell.size = size;
    o.budget.max_seconds = 120;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = refine::mesh_domain(oracle, o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    REQUIRE(r.status == refine::MeshStatus::Done);
    CHECK(r.surface_stats.manifold);
    CHECK(r.surface_stats.euler_characteristic == 2 - 2 * cs.genus);
    int negative = 0;
    for (const auto& t : r.volume.tets)
      if (kernel::orient3d(r.volume.vertices[t[0]], r.volume.vertices[t[1]], r.volume.vertices[t[2]],
                           r.volume.vertices[t[3]]) != Sign::POSITIVE)
        ++negative;
    CHECK(negative == 0);
    const double area = surface_area(r.surface);
    const double err = std::abs(r.volume_measure - ref);
    CHECK(r.volume_measure < ref);  // inscribed facets: the mesh is a little smaller
    const double bound = 0.5 * area * o.facet.distance;
    MESSAGE(name << ": size " << size << ", " << r.volume.tets.size() << " cells, " << secs
                 << " s; volume " << r.volume_measure << " vs reference " << ref << " (rel. error "
                 << err / ref << "); area " << area << ", area x facet distance / 2 = " << bound
                 << ", max surface distance " << r.surface_stats.max_surface_distance);
    CHECK(err <= bound + 1e-3 * ref);
    if (size <= 0.05) CHECK(err <= (name == "genus2" ? 0.05 : 0.01) * ref);
  }
}
