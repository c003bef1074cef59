// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Reproducible point sets for tests, benchmarks and `tessera-delaunay --random`: uniform in the
/// unit cube, Gaussian clusters, on the unit sphere, and integer grids, in 3D and 4D. The same
/// (distribution, n, seed) gives the same doubles on every platform (std::mt19937_64 and our own
/// transforms, not std::*_distribution, whose output is implementation-defined).

#include <cstdint>
#include <string>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::delaunay {

/// The distributions of `tessera-delaunay --distribution`.
enum class Distribution {
  uniform,   ///< uniform in [0, 1]^d
  gaussian,  ///< 16 Gaussian clusters (sigma 0.02) with uniform random centres in [0, 1]^d
  sphere,    ///< uniform on the unit sphere S^(d-1) centred at the origin (cospherical points)
  grid,      ///< integer grid points 0..m-1 on each axis, the first n of ceil(n^(1/d))^d in order
};

/// Parses "uniform", "gaussian", "sphere" or "grid"; throws InvalidInput naming the value.
Distribution parse_distribution(const std::string& name);

/// `n` random points in 3D drawn from `dist` with `seed`.
std::vector<Point3> random_points3(std::size_t n, Distribution dist, std::uint64_t seed);

/// `n` random points in 4D drawn from `dist` with `seed`.
std::vector<Point4> random_points4(std::size_t n, Distribution dist, std::uint64_t seed);

/// `n` weights uniform in [0, max_weight) with `seed` (for regular triangulations).
std::vector<double> random_weights(std::size_t n, double max_weight, std::uint64_t seed);

}  // namespace tessera::delaunay
