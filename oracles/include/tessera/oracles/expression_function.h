// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// f(x, y, z) given as a text expression, parsed once and evaluated by muparser (bytecode).
///
/// Grammar: muparser's (https://beltoforion.de/en/muparser/): numbers, variables x, y, z,
/// + - * / and ^ (power), parentheses, sqrt, exp, log (natural logarithm), sin, cos, tan, abs,
/// min, max (any number of arguments) and the other muparser built-ins, constants _pi and _e.
///
/// Thread safety: a muparser instance keeps its variables and its evaluation stack inside itself,
/// so one instance cannot be evaluated by two threads at once. ExpressionFunction keeps a small
/// pool of parsers: a call takes a free parser under a mutex (creating a new one only when all are
/// busy, so the pool grows to the number of threads that evaluate concurrently), evaluates
/// without holding the lock, and gives the parser back. Concurrent calls are therefore safe and
/// run in parallel; a single-threaded caller always reuses the same parser (no allocation).

#include <memory>
#include <string>

#include "tessera/common/error.h"
#include "tessera/kernel/point.h"

namespace tessera::oracles {

/// A parse error in an expression: what() reads
/// `implicit expression: <reason> at position <p>` followed by the expression and a caret line
/// under the offending character; position() is that 0-based character index.
class ExpressionError : public InvalidInput {
 public:
  ExpressionError(const std::string& what, int position)
      : InvalidInput(what), position_(position) {}
  /// 0-based index of the offending character in the expression.
  int position() const { return position_; }

 private:
  int position_;
};

/// A scalar function of (x, y, z) parsed from text.
class ExpressionFunction {
 public:
  /// Parses `expression` (variables x, y, z). Throws ExpressionError on a syntax error, an
  /// unknown name, or when the expression does not evaluate to a single value.
  explicit ExpressionFunction(std::string expression);
  ~ExpressionFunction();
  ExpressionFunction(const ExpressionFunction&) = delete;
  ExpressionFunction& operator=(const ExpressionFunction&) = delete;

  /// f(p). Thread-safe (see the file comment). NaN where the expression is undefined.
  double operator()(const Point3& p) const;

  /// The text given to the constructor.
  const std::string& expression() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera::oracles
