// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Per-predicate statistics: calls, filter failures, exact evaluations, perturbation decisions
/// (design guide, "Predicates": "counters ... are cheap and always there").
///
/// Cost model: every thread owns a block of counters reached through one `thread_local` pointer
/// (initial-exec TLS model: one %fs-relative load; inline orient3d reads it before its filter
/// and counts the call only once the filter has decided, see count_call_returning(), its cold
/// path counting its own calls; the other inline predicates count on entry). A counter is bumped
/// with a relaxed atomic
/// load and a relaxed atomic store (plain `mov`/`add`/`mov`, no lock prefix): only the owning
/// thread writes its block, readers from other threads see a possibly slightly stale but
/// untorn value. Blocks are registered under a mutex on a thread's first predicate call and are
/// never freed while the process runs (a block of an exited thread is recycled by the next new
/// thread, keeping its counts), so predicate_stats() sums live and exited threads alike.

#include <atomic>
#include <cstdint>

namespace tessera::kernel {

/// Identifies one predicate family. `_perturbed` variants count under their base family.
enum class PredicateId : std::uint8_t {
  orient3d,
  insphere,
  power_test3,
  orient4d,
  insphere4,
  power_test4,
  coplanar_orient,
  coplanar_circle,
  coplanar_power,
  compare_distance,   ///< compare_squared_distance and compare_power_distance
  diametric_sphere,
  cohyperplanar_orient,
  cohyperplanar_sphere,
  cohyperplanar_power,
  count
};

/// Counters of one predicate family.
struct PredicateCounters {
  std::uint64_t calls = 0;            ///< public calls
  std::uint64_t filter_failures = 0;  ///< calls the floating-point filter could not decide
  std::uint64_t exact = 0;            ///< exact (GMP) evaluations
  std::uint64_t perturbed = 0;        ///< answers decided by symbolic perturbation
};

/// Stable lower-case name ("orient3d", "insphere", ...), used as JSON key by the tools.
const char* predicate_name(PredicateId id);

/// Counters of `id` summed over all threads, live and exited.
PredicateCounters predicate_stats(PredicateId id);

/// Sets every counter of every thread to zero. Counts made concurrently by other threads while
/// this runs may survive the reset.
void reset_predicate_stats();

namespace detail {

/// Which counter of a family.
enum class CounterKind : std::uint8_t { calls, filter_failures, exact, perturbed };

/// One thread's counters, cache-line aligned so that threads never share a line.
struct alignas(64) ThreadPredicateCounters {
  std::atomic<std::uint64_t> v[std::size_t(PredicateId::count)][4];
};

// The initial-exec TLS model turns the access into one %fs-relative load even in the -fPIC code
// of the static library (valid: tessera_kernel is never dlopen'ed). It is left to the compiler
// under AddressSanitizer: with -fsanitize=undefined GCC 12 tests the flags of the `add %fs:0`
// of an initial-exec access, which the linker's TLS relaxation rewrites into a flag-less `lea`,
// giving a spurious "load of null pointer" report. Define TESSERA_NO_TLS_IE to opt out elsewhere.
#if defined(__SANITIZE_ADDRESS__) || defined(TESSERA_NO_TLS_IE)
#define TESSERA_TLS_MODEL
#else
#define TESSERA_TLS_MODEL [[gnu::tls_model("initial-exec")]]
#endif

/// This thread's block, nullptr before its first predicate call.
/// `constinit`: the variable is known to be statically initialized, so an access from another
/// translation unit needs no TLS wrapper call / init-function test (GCC emits one per access for
/// a plain `extern thread_local`).
TESSERA_TLS_MODEL extern thread_local constinit ThreadPredicateCounters* tl_predicate_counters;

/// Allocates (or recycles) and registers this thread's block; called once per thread.
[[gnu::cold, gnu::noinline]] ThreadPredicateCounters* register_predicate_thread();

/// Adds n to counter `k` of `id` in block b (the calling thread's; no lock-prefixed instruction).
[[gnu::always_inline]] inline void bump(ThreadPredicateCounters* b, PredicateId id, CounterKind k,
                                        std::uint64_t n = 1) {
  std::atomic<std::uint64_t>& c = b->v[std::size_t(id)][std::size_t(k)];
  c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

/// Adds n to counter `k` of `id` for the calling thread.
[[gnu::always_inline]] inline void count(PredicateId id, CounterKind k, std::uint64_t n = 1) {
  ThreadPredicateCounters* b = tl_predicate_counters;
  if (b == nullptr) [[unlikely]] b = register_predicate_thread();
  bump(b, id, k, n);
}

/// count(id, calls) for a thread that has no block yet (registers it), returning `answer`.
[[gnu::cold, gnu::noinline]] int count_first_call(PredicateId id, int answer);

/// Counts a call of `id` in b = tl_predicate_counters as read by the caller (nullptr: this
/// thread's first call) and returns `answer`. For the inline predicates' fast paths: the
/// caller reads b before its filter, so the TLS access is not in the branch (its offset stays
/// hoisted out of the caller's loops), and only the answer is live across the cold
/// registration call (it is passed through), not the caller's operands.
[[gnu::always_inline]] inline int count_call_returning(ThreadPredicateCounters* b, PredicateId id,
                                                       int answer) {
  if (b == nullptr) [[unlikely]] return count_first_call(id, answer);
  bump(b, id, CounterKind::calls);
  return answer;
}

}  // namespace detail
}  // namespace tessera::kernel
