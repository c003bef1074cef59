// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Built-in implicit surfaces f(x, y, z) = 0, f < 0 inside (`tessera-mesh --implicit NAME`,
/// `--list-implicit`). Every entry fits in the origin-centred ball of radius 1.6 (checked by
/// tests/oracles/test_implicit_oracle.cpp: f > 0 on a dense sample of that sphere and the
/// extent computed by hand in the entry's description).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::oracles {

/// A scalar field R^3 -> R (negative inside the domain).
using ScalarFunction = std::function<double(const Point3&)>;
/// Its gradient.
using GradientFunction = std::function<Point3(const Point3&)>;

/// One catalog surface.
struct CatalogSurface {
  std::string name;           ///< e.g. "torus"
  std::string formula;        ///< the definition, as text (valid muparser syntax)
  std::string description;    ///< one line: what it is and its extent
  double bounding_radius;     ///< origin-centred ball enclosing the surface (1.6 for all)
  double reach;               ///< a lower bound of the local feature size, 0 when unknown
  int components;             ///< number of connected components of the surface
  int genus;                  ///< genus of each component
  ScalarFunction f;           ///< f(p)
  GradientFunction gradient;  ///< analytic gradient of f
};

/// All built-in surfaces, in a fixed order: sphere, ellipsoid, torus, tangle, genus2,
/// two-spheres.
const std::vector<CatalogSurface>& implicit_catalog();

/// The catalog entry called `name`. Throws InvalidInput naming the unknown name and listing the
/// known ones.
const CatalogSurface& find_implicit(std::string_view name);

}  // namespace tessera::oracles
