// SPDX-License-Identifier: MIT
#pragma once
// The voxel cell of a point and its trilinear label (LabelInterpolation::Trilinear), shared by
// the label function and crossing search (label_image_trilinear.cpp) and the sampled walk
// (label_image_sampled_walk.cpp): inline, since they run once per sample of every walk.
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tessera/oracles/label_image_oracle.h"

namespace tessera::oracles {

namespace detail {
/// The trilinear label at fractions f of a cell with corner labels l (corner c = bit 0 x, bit 1
/// y, bit 2 z) that are not all one: the label of largest total weight, ties to the smaller.
int weighted_label(const int l[8], const double f[3]);
/// weighted_label() of the corner labels packed one byte each in x (corner c in byte c).
int weighted_label_bytes(std::uint64_t x, const double f[3]);
}  // namespace detail

[[gnu::always_inline]] inline bool LabelImageOracle::cell_of(const Point3& p, long i0[3],
                                                             double f[3]) const {
  // Voxel centres at integers: u = (p - origin) / spacing as a product by the reciprocal, and a
  // floor by truncation (libm's floor, no SSE4.1 in the baseline ISA, and the division were the
  // critical path). x and y in one SSE2 register: the same correctly rounded operations as the
  // scalar z, lane by lane (u in (-1, kMaxVoxelsPerAxis], so truncation to 32 bits is exact).
#if defined(__SSE2__)
  static_assert(kMaxVoxelsPerAxis < (std::size_t(1) << 31));
  const __m128d uxy = _mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(&p.x), _mm_loadu_pd(image_.origin.data())),
                                 _mm_loadu_pd(inv_spacing_));
  const double uz = (p.z - image_.origin[2]) * inv_spacing_[2];
  const __m128d in = _mm_and_pd(_mm_cmpgt_pd(uxy, _mm_set1_pd(-1.0)),
                                _mm_cmplt_pd(uxy, _mm_loadu_pd(dims_d_)));
  if (_mm_movemask_pd(in) != 3 || !(uz > -1.0 && uz < dims_d_[2])) return false;  // and NaN
  const __m128d txy = _mm_cvtepi32_pd(_mm_cvttpd_epi32(uxy));
  const __m128d ixy = _mm_sub_pd(txy, _mm_and_pd(_mm_cmpgt_pd(txy, uxy), _mm_set1_pd(1.0)));
  _mm_storeu_pd(f, _mm_sub_pd(uxy, ixy));
  const __m128i ij = _mm_cvttpd_epi32(ixy);
  i0[0] = _mm_cvtsi128_si32(ij);
  i0[1] = _mm_cvtsi128_si32(_mm_shuffle_epi32(ij, 1));
  const long tz = long(uz);
  i0[2] = tz - long(double(tz) > uz);
  f[2] = uz - double(i0[2]);
#else
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = (p[i] - image_.origin[i]) * inv_spacing_[i];
    if (!(u > -1.0 && u < dims_d_[i])) return false;  // also rejects NaN
    const long t = long(u);
    i0[i] = t - long(double(t) > u);
    f[i] = u - double(i0[i]);
  }
#endif
  return true;
}

template <class T>
[[gnu::always_inline]] inline int LabelImageOracle::interior_label(const T* v,
                                                                  const double f[3]) const {
  const std::size_t sy = image_.dims[0], sz = image_.dims[0] * image_.dims[1];
  if constexpr (sizeof(T) == 1) {
    // The eight bytes in one word (corner c in byte c): the uniform test is one comparison, and
    // no array is stored and reloaded on the way.
    std::uint16_t r[4];
    std::memcpy(&r[0], v, 2);
    std::memcpy(&r[1], v + sy, 2);
    std::memcpy(&r[2], v + sz, 2);
    std::memcpy(&r[3], v + sz + sy, 2);
    const std::uint64_t x = std::uint64_t(r[0]) | std::uint64_t(r[1]) << 16 |
                            std::uint64_t(r[2]) << 32 | std::uint64_t(r[3]) << 48;
    const std::uint64_t l0 = x & 0xff;
    if (x == l0 * 0x0101010101010101ULL) return int(l0);  // one label, no weights
    return detail::weighted_label_bytes(x, f);
  } else {
    const int l[8] = {v[0], v[1], v[sy], v[sy + 1], v[sz], v[sz + 1], v[sz + sy], v[sz + sy + 1]};
    if (l[0] == l[1] && l[0] == l[2] && l[0] == l[3] && l[0] == l[4] && l[0] == l[5] &&
        l[0] == l[6] && l[0] == l[7])
      return l[0];
    return detail::weighted_label(l, f);
  }
}

template <class T>
[[gnu::always_inline]] inline int LabelImageOracle::cell_label(const T* lab, const long i0[3],
                                                              const double f[3]) const {
  // Interior cells (the common case) inline; a mixed or border cell's weights out of line.
  if (!interior_cell(i0)) return border_cell_label(i0, f);
  return interior_label(
      lab + image_.index(std::size_t(i0[0]), std::size_t(i0[1]), std::size_t(i0[2])), f);
}

template <class T>
[[gnu::always_inline]] inline int LabelImageOracle::trilinear_label_in(const T* lab,
                                                                      const Point3& p) const {
  long i0[3];
  double f[3];
  return cell_of(p, i0, f) ? cell_label(lab, i0, f) : 0;
}

}  // namespace tessera::oracles
