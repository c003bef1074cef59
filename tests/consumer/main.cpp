// SPDX-License-Identifier: MIT
// An outside program linking the installed tessera::tessera: exact predicates, a Delaunay
// triangulation, and a quality measure.
#include <cstdio>

#include "tessera/delaunay/point_sets.h"
#include "tessera/delaunay/triangulation3.h"
#include "tessera/kernel/predicates.h"
#include "tessera/optimize/quality.h"

int main() {
  using namespace tessera;
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  const Sign s = kernel::orient3d(a, b, c, d);
  const double v = optimize::tet_quality(a, b, c, d).volume;
  const auto pts = delaunay::random_points3(2000, delaunay::Distribution::uniform, 42);
  delaunay::Triangulation3 t;
  t.insert(std::span<const Point3>(pts));
  const bool valid = t.validate();
  std::printf("consumer: orient3d = %d, volume = %g, %zu vertices, %zu finite cells, valid = %d\n",
              to_int(s), v, t.number_of_vertices(), t.number_of_finite_cells(), int(valid));
  return (s == Sign::POSITIVE && v > 0 && valid && t.number_of_vertices() == 2000) ? 0 : 1;
}
