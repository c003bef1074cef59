// SPDX-License-Identifier: MIT
#pragma once
// Synthetic labeled images shared by the tests of several layers.
#include <cstddef>

#include "tessera/common/mesh_data.h"
#include "tessera/kernel/point.h"

namespace test_images {

/// Voxels of size h over [-1, 1]^3 (centres at -1 + i h): label 2 inside radius r_in, label 1
/// up to radius r_out, 0 outside. Nested, so no curve where three labels meet.
inline tessera::LabelImage nested_balls(double h, double r_in, double r_out) {
  using tessera::Point3;
  tessera::LabelImage im;
  const int n = int(2.0 / h) + 1;
  im.dims = {std::size_t(n), std::size_t(n), std::size_t(n)};
  im.spacing = {h, h, h};
  im.origin = {-1, -1, -1};
  im.labels.resize(std::size_t(n) * std::size_t(n) * std::size_t(n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = norm(Point3{-1 + i * h, -1 + j * h, -1 + k * h});
        im.labels[im.index(std::size_t(i), std::size_t(j), std::size_t(k))] =
            r < r_in ? 2 : (r < r_out ? 1 : 0);
      }
  return im;
}

}  // namespace test_images
