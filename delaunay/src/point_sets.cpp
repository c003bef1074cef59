// SPDX-License-Identifier: MIT
#include "tessera/delaunay/point_sets.h"

#include <cmath>
#include <random>

#include "tessera/common/error.h"

namespace tessera::delaunay {
namespace {

/// Uniform double in [0, 1) from the top 53 bits (portable, unlike uniform_real_distribution).
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

/// Standard normal by Box-Muller (portable).
double normal(std::mt19937_64& rng) {
  double u1;
  do u1 = unit(rng); while (u1 <= 0);
  const double u2 = unit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

template <int D>
std::vector<std::array<double, D>> generate(std::size_t n, Distribution dist, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::array<double, D>> out(n);
  switch (dist) {
    case Distribution::uniform:
      for (auto& p : out)
        for (int k = 0; k < D; ++k) p[k] = unit(rng);
      break;
    case Distribution::gaussian: {
      constexpr int kClusters = 16;
      std::array<double, D> centre[kClusters];
      for (auto& c : centre)
        for (int k = 0; k < D; ++k) c[k] = unit(rng);
      for (auto& p : out) {
        const auto& c = centre[rng() % kClusters];
        for (int k = 0; k < D; ++k) p[k] = c[k] + 0.02 * normal(rng);
      }
      break;
    }
    case Distribution::sphere:
      for (auto& p : out) {
        double r2;
        do {
          r2 = 0;
          for (int k = 0; k < D; ++k) {
            p[k] = normal(rng);
            r2 += p[k] * p[k];
          }
        } while (r2 == 0);
        const double r = std::sqrt(r2);
        for (int k = 0; k < D; ++k) p[k] /= r;
      }
      break;
    case Distribution::grid: {
      std::size_t m = 1;
      while (std::pow(double(m), D) < double(n)) ++m;
      for (std::size_t i = 0; i < n; ++i) {
        std::size_t r = i;
        for (int k = 0; k < D; ++k) {
          out[i][k] = double(r % m);
          r /= m;
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace

Distribution parse_distribution(const std::string& name) {
  if (name == "uniform") return Distribution::uniform;
  if (name == "gaussian") return Distribution::gaussian;
  if (name == "sphere") return Distribution::sphere;
  if (name == "grid") return Distribution::grid;
  throw InvalidInput("--distribution " + name + ": unknown (expected uniform, gaussian, sphere or grid)");
}

std::vector<Point3> random_points3(std::size_t n, Distribution dist, std::uint64_t seed) {
  const auto raw = generate<3>(n, dist, seed);
  std::vector<Point3> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {raw[i][0], raw[i][1], raw[i][2]};
  return out;
}

std::vector<Point4> random_points4(std::size_t n, Distribution dist, std::uint64_t seed) {
  const auto raw = generate<4>(n, dist, seed);
  std::vector<Point4> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = Point4{raw[i]};
  return out;
}

std::vector<double> random_weights(std::size_t n, double max_weight, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<double> w(n);
  for (auto& x : w) x = max_weight * unit(rng);
  return w;
}

}  // namespace tessera::delaunay
