// SPDX-License-Identifier: MIT
/// \file
/// Triangulation4's batched conflict determinants: the baseline (SSE2, the kernel's own
/// insphere4_value / power_test4_value, one cell at a time) and the run-time choice among the
/// evaluators of triangulation4_lanes.h.

#include <cstdlib>

#include "tessera/kernel/predicates_filter.h"
#include "triangulation4_glue_lanes.h"
#include "triangulation4_lanes.h"

namespace tessera::delaunay::detail {

void sphere4_dets_sse2(const Index* cells, const double* pts, const Index* ns, std::size_t k,
                       const double* q, double* det) {
  const Point4* const p = reinterpret_cast<const Point4*>(pts);
  const Point4& qp = *reinterpret_cast<const Point4*>(q);
  for (std::size_t j = 0; j < k; ++j) {
    std::ptrdiff_t id[5];
    lanes::cell_ids(cells, ns[j], id);
    det[j] = kernel::filter::insphere4_value(p[id[0]], p[id[1]], p[id[2]], p[id[3]], p[id[4]], qp)
                 .det;
  }
}

void power4_dets_sse2(const Index* cells, const double* pts, const double* wts, const Index* ns,
                      std::size_t k, const double* q, double wq, double* det) {
  const Point4* const p = reinterpret_cast<const Point4*>(pts);
  const WeightedPoint4 qw{*reinterpret_cast<const Point4*>(q), wq};
  for (std::size_t j = 0; j < k; ++j) {
    std::ptrdiff_t id[5];
    lanes::cell_ids(cells, ns[j], id);
    auto w = [&](std::ptrdiff_t u) { return WeightedPoint4{p[u], wts[u]}; };
    det[j] = kernel::filter::power_test4_value(w(id[0]), w(id[1]), w(id[2]), w(id[3]), w(id[4]), qw)
                 .det;
  }
}

namespace {
using U4 = Index __attribute__((vector_size(16)));  // 4 lanes: SSE2
}  // namespace

void glue_ridges4_sse2(const Index* lid, const Index* facets, const Index* ids, std::size_t n,
                       std::size_t stride, Index* entry, Index* ref, Index* slot) {
  lanes::glue_ridges<U4>(lid, facets, ids, n, stride, entry, ref, slot);
}

namespace {

/// 0 sse2, 1 avx2, 2 avx-512 (F + DQ): the widest this build and CPU have, at most 1 when
/// TESSERA_DISABLE_AVX512 is set, 0 when TESSERA_DISABLE_AVX2 is.
int simd_level() {
  int level = 0;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
#if defined(TESSERA_T4_AVX2)
  if (__builtin_cpu_supports("avx2")) level = 1;
#endif
#if defined(TESSERA_T4_AVX512)
  if (level == 1 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"))
    level = 2;
#endif
#endif
  if (level > 1 && std::getenv("TESSERA_DISABLE_AVX512") != nullptr) level = 1;
  if (std::getenv("TESSERA_DISABLE_AVX2") != nullptr) level = 0;  // as Triangulation3's search
  return level;
}

}  // namespace

SphereDets4 pick_sphere_dets4() {
  switch (simd_level()) {
#if defined(TESSERA_T4_AVX2)
    case 1: return sphere4_dets_avx2;
#endif
#if defined(TESSERA_T4_AVX512)
    case 2: return sphere4_dets_avx512;
#endif
    default: return sphere4_dets_sse2;
  }
}

PowerDets4 pick_power_dets4() {
  switch (simd_level()) {
#if defined(TESSERA_T4_AVX2)
    case 1: return power4_dets_avx2;
#endif
#if defined(TESSERA_T4_AVX512)
    case 2: return power4_dets_avx512;
#endif
    default: return power4_dets_sse2;
  }
}

WalkOrients4 pick_walk_orients4() {
#if defined(TESSERA_T4_AVX512)
  if (simd_level() == 2) return walk_orients4_avx512;
#endif
  return nullptr;
}

SplitBatch4 pick_split_batch4() {
#if defined(TESSERA_T4_AVX512)
  if (simd_level() == 2) return split_batch4_avx512;
#endif
  return nullptr;
}

GlueRidges4 pick_glue_ridges4() {
  switch (simd_level()) {
#if defined(TESSERA_T4_AVX2)
    case 1: return glue_ridges4_avx2;
#endif
#if defined(TESSERA_T4_AVX512)
    case 2: return glue_ridges4_avx512;
#endif
    default: return glue_ridges4_sse2;
  }
}

}  // namespace tessera::delaunay::detail
