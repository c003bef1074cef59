// SPDX-License-Identifier: MIT
#include "tessera/oracles/implicit_catalog.h"

#include <cmath>

#include "tessera/common/error.h"

namespace tessera::oracles {

namespace {

std::vector<CatalogSurface> make_catalog() {
  std::vector<CatalogSurface> c;
  c.push_back({"sphere", "x^2+y^2+z^2-1", "unit sphere (extent 1)", 1.6, 1.0, 1, 0,
               [](const Point3& p) { return p.x * p.x + p.y * p.y + p.z * p.z - 1.0; },
               [](const Point3& p) {
                 return Point3{2 * p.x, 2 * p.y, 2 * p.z};
               }});
  c.push_back({"ellipsoid", "x^2+(y/0.6)^2+(z/0.4)^2-1",
               "ellipsoid with semi-axes 1, 0.6, 0.4 (extent 1; reach = min curvature radius "
               "0.4^2/1 = 0.16)",
               1.6, 0.16, 1, 0,
               [](const Point3& p) {
                 const double y = p.y / 0.6, z = p.z / 0.4;
                 return p.x * p.x + y * y + z * z - 1.0;
               },
               [](const Point3& p) {
                 return Point3{2 * p.x, 2 * p.y / 0.36, 2 * p.z / 0.16};
               }});
  c.push_back({"torus", "(sqrt(x^2+y^2)-0.7)^2+z^2-0.09",
               "torus, radii 0.7 and 0.3 around the z axis (extent 1, reach 0.3)", 1.6, 0.3, 1, 1,
               [](const Point3& p) {
                 const double q = std::sqrt(p.x * p.x + p.y * p.y) - 0.7;
                 return q * q + p.z * p.z - 0.09;
               },
               [](const Point3& p) {
                 const double r = std::sqrt(p.x * p.x + p.y * p.y);
                 const double s = r > 0 ? 2 * (r - 0.7) / r : 0.0;
                 return Point3{s * p.x, s * p.y, 2 * p.z};
               }});
  c.push_back({"tangle", "(2.5*x)^4-5*(2.5*x)^2+(2.5*y)^4-5*(2.5*y)^2+(2.5*z)^4-5*(2.5*z)^2+11.8",
               "tangle cube X^4-5X^2+Y^4-5Y^2+Z^4-5Z^2+11.8, X=2.5x.. (genus 5; farthest points "
               "on the diagonals at |p| = 1.389)",
               1.6, 0.0, 1, 5,
               [](const Point3& p) {
                 const double X = 2.5 * p.x, Y = 2.5 * p.y, Z = 2.5 * p.z;
                 const double X2 = X * X, Y2 = Y * Y, Z2 = Z * Z;
                 return X2 * X2 - 5 * X2 + Y2 * Y2 - 5 * Y2 + Z2 * Z2 - 5 * Z2 + 11.8;
               },
               [](const Point3& p) {
                 const double X = 2.5 * p.x, Y = 2.5 * p.y, Z = 2.5 * p.z;
                 return Point3{2.5 * (4 * X * X * X - 10 * X), 2.5 * (4 * Y * Y * Y - 10 * Y),
                               2.5 * (4 * Z * Z * Z - 10 * Z)};
               }});
  c.push_back(
      {"genus2", "((1.2*x+1)*(1.2*x)^2*(1.2*x-1)+(1.2*y)^2)^2+(1.2*z)^2-0.01",
       "genus-2 surface ((X+1)X^2(X-1)+Y^2)^2+Z^2-0.01, X=1.2x.. (extent sqrt(1.1)/1.2 = 0.874)",
       1.6, 0.0, 1, 2,
       [](const Point3& p) {
         const double X = 1.2 * p.x, Y = 1.2 * p.y, Z = 1.2 * p.z;
         const double q = (X + 1) * X * X * (X - 1) + Y * Y;
         return q * q + Z * Z - 0.01;
       },
       [](const Point3& p) {
         const double X = 1.2 * p.x, Y = 1.2 * p.y, Z = 1.2 * p.z;
         const double q = (X + 1) * X * X * (X - 1) + Y * Y;
         return Point3{1.2 * 2 * q * (4 * X * X * X - 2 * X), 1.2 * 2 * q * 2 * Y, 1.2 * 2 * Z};
       }});
  c.push_back({"two-spheres", "min((x-0.5)^2+y^2+z^2-0.16,(x+0.5)^2+y^2+z^2-0.16)",
               "two disjoint spheres of radius 0.4 centred at (+-0.5, 0, 0) (extent 0.9; gap "
               "0.2, reach 0.1)",
               1.6, 0.1, 2, 0,
               [](const Point3& p) {
                 const double r = p.y * p.y + p.z * p.z;
                 const double a = (p.x - 0.5) * (p.x - 0.5) + r - 0.16;
                 const double b = (p.x + 0.5) * (p.x + 0.5) + r - 0.16;
                 return std::min(a, b);
               },
               [](const Point3& p) {
                 const double cx = p.x >= 0 ? 0.5 : -0.5;  // the nearer centre is the active term
                 return Point3{2 * (p.x - cx), 2 * p.y, 2 * p.z};
               }});
  return c;
}

}  // namespace

const std::vector<CatalogSurface>& implicit_catalog() {
  static const std::vector<CatalogSurface> catalog = make_catalog();
  return catalog;
}

const CatalogSurface& find_implicit(std::string_view name) {
  std::string known;
  for (const CatalogSurface& s : implicit_catalog()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InvalidInput("unknown implicit surface '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace tessera::oracles
