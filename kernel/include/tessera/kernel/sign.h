// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The result type of every predicate.

#include <cstdint>

namespace tessera {

/// Sign of a predicate's determinant. Predicates never return a raw double.
enum class Sign : std::int8_t { NEGATIVE = -1, ZERO = 0, POSITIVE = 1 };

/// -s.
constexpr Sign operator-(Sign s) { return Sign(-std::int8_t(s)); }
/// Product of signs.
constexpr Sign operator*(Sign a, Sign b) { return Sign(std::int8_t(a) * std::int8_t(b)); }
/// Sign of a number (NaN gives ZERO; predicates reject NaN before this is reached).
template <class T>
constexpr Sign sign_of(T v) {
  return v > 0 ? Sign::POSITIVE : (v < 0 ? Sign::NEGATIVE : Sign::ZERO);
}
/// Integer value -1, 0, 1.
constexpr int to_int(Sign s) { return int(s); }

}  // namespace tessera
