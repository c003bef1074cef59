// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Error conventions shared by every layer (design guide, "Errors, logging, progress").
///
/// - Bad user data (files, flags, point sets, domains) -> throw tessera::InvalidInput whose
///   message says what is wrong and where ("points.xyz:12: NaN coordinate").
/// - A broken invariant of our own code -> TESSERA_ASSERT (always on) or TESSERA_DEBUG_ASSERT
///   (debug builds only), which throw tessera::InternalError. The library never calls exit() or
///   abort() on user data.

#include <stdexcept>
#include <string>

namespace tessera {

/// Thrown for bad input: the message names what is wrong and where (file, line, flag, value).
class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(const std::string& what) : std::runtime_error(what) {}
};

/// Thrown when an internal invariant fails (a bug in tessera, not in the input).
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

namespace detail {
/// Builds the message and throws InternalError; out of line to keep asserts cheap at call sites.
[[noreturn]] void assertion_failed(const char* expr, const char* file, int line, const char* msg);
}  // namespace detail

}  // namespace tessera

/// Always-on invariant check; throws tessera::InternalError with file and line.
#define TESSERA_ASSERT(expr)                                                           \
  do {                                                                                 \
    if (!(expr)) [[unlikely]]                                                          \
      ::tessera::detail::assertion_failed(#expr, __FILE__, __LINE__, nullptr);         \
  } while (0)

/// Always-on invariant check with an explanatory message.
#define TESSERA_ASSERT_MSG(expr, msg)                                                  \
  do {                                                                                 \
    if (!(expr)) [[unlikely]]                                                          \
      ::tessera::detail::assertion_failed(#expr, __FILE__, __LINE__, (msg));           \
  } while (0)

/// Debug-only invariant check (compiled out when NDEBUG is defined).
#ifdef NDEBUG
#define TESSERA_DEBUG_ASSERT(expr) ((void)0)
#else
#define TESSERA_DEBUG_ASSERT(expr) TESSERA_ASSERT(expr)
#endif
