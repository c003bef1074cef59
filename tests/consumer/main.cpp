// SPDX-License-Identifier: MIT
// An outside program linking the installed tessera::tessera.
#include <cstdio>

#include "tessera/kernel/predicates.h"
#include "tessera/optimize/quality.h"

int main() {
  using namespace tessera;
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  const Sign s = kernel::orient3d(a, b, c, d);
  const double v = optimize::tet_quality(a, b, c, d).volume;
  std::printf("consumer: orient3d = %d, volume = %g\n", to_int(s), v);
  return (s == Sign::POSITIVE && v > 0) ? 0 : 1;
}
