// SPDX-License-Identifier: MIT
#include "tessera/kernel/predicate_stats.h"

#include <memory>
#include <mutex>
#include <vector>

namespace tessera::kernel {
namespace detail {

constinit thread_local ThreadPredicateCounters* tl_predicate_counters = nullptr;

namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::unique_ptr<ThreadPredicateCounters>> blocks;  // all blocks ever made
  std::vector<ThreadPredicateCounters*> free_blocks;             // blocks of exited threads
};

// Intentionally leaked: threads may exit (and release their block) during static destruction.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

// Returns the block to the free list when its thread exits; the counts stay in the block.
struct ThreadReleaser {
  ThreadPredicateCounters* block = nullptr;
  ~ThreadReleaser() {
    if (block == nullptr) return;
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.free_blocks.push_back(block);
    tl_predicate_counters = nullptr;
  }
};

}  // namespace

ThreadPredicateCounters* register_predicate_thread() {
  thread_local ThreadReleaser releaser;
  Registry& r = registry();
  ThreadPredicateCounters* b = nullptr;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    if (!r.free_blocks.empty()) {
      b = r.free_blocks.back();
      r.free_blocks.pop_back();
    } else {
      r.blocks.push_back(std::make_unique<ThreadPredicateCounters>());
      b = r.blocks.back().get();
      for (auto& row : b->v)
        for (auto& c : row) c.store(0, std::memory_order_relaxed);
    }
  }
  releaser.block = b;
  tl_predicate_counters = b;
  return b;
}

int count_first_call(PredicateId id, int answer) {
  count(id, CounterKind::calls);
  return answer;
}

}  // namespace detail

const char* predicate_name(PredicateId id) {
  switch (id) {
    case PredicateId::orient3d: return "orient3d";
    case PredicateId::insphere: return "insphere";
    case PredicateId::power_test3: return "power_test3";
    case PredicateId::orient4d: return "orient4d";
    case PredicateId::insphere4: return "insphere4";
    case PredicateId::power_test4: return "power_test4";
    case PredicateId::coplanar_orient: return "coplanar_orient";
    case PredicateId::coplanar_circle: return "coplanar_circle";
    case PredicateId::coplanar_power: return "coplanar_power";
    case PredicateId::compare_distance: return "compare_distance";
    case PredicateId::diametric_sphere: return "diametric_sphere";
    case PredicateId::cohyperplanar_orient: return "cohyperplanar_orient";
    case PredicateId::cohyperplanar_sphere: return "cohyperplanar_sphere";
    case PredicateId::cohyperplanar_power: return "cohyperplanar_power";
    case PredicateId::count: break;
  }
  return "unknown";
}

PredicateCounters predicate_stats(PredicateId id) {
  PredicateCounters s;
  if (std::size_t(id) >= std::size_t(PredicateId::count)) return s;
  detail::Registry& r = detail::registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& b : r.blocks) {
    const auto& row = b->v[std::size_t(id)];
    s.calls += row[0].load(std::memory_order_relaxed);
    s.filter_failures += row[1].load(std::memory_order_relaxed);
    s.exact += row[2].load(std::memory_order_relaxed);
    s.perturbed += row[3].load(std::memory_order_relaxed);
  }
  return s;
}

void reset_predicate_stats() {
  detail::Registry& r = detail::registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& b : r.blocks)
    for (auto& row : b->v)
      for (auto& c : row) c.store(0, std::memory_order_relaxed);
}

}  // namespace tessera::kernel
