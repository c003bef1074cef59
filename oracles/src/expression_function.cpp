// SPDX-License-Identifier: MIT
#include "tessera/oracles/expression_function.h"

#include <cmath>
#include <mutex>
#include <vector>

#include <muParser.h>

namespace tessera::oracles {

namespace {

double natural_log(double v) { return std::log(v); }

/// One parser with its own variable storage (muparser binds variables by address).
struct Slot {
  mu::Parser parser;
  double x = 0, y = 0, z = 0;

  explicit Slot(const std::string& expression) {
    parser.DefineVar("x", &x);
    parser.DefineVar("y", &y);
    parser.DefineVar("z", &z);
    // muparser's meaning of "log" changed across versions; pin it to the natural logarithm.
    parser.DefineFun("log", natural_log);
    parser.SetExpr(expression);
  }
};

[[noreturn]] void throw_parse_error(const std::string& expression,
                                    const mu::Parser::exception_type& e) {
  int pos = e.GetPos();
  if (pos < 0) pos = 0;
  if (pos > int(expression.size())) pos = int(expression.size());
  std::string msg = "implicit expression: " + e.GetMsg();
  // muparser's message usually already says "at position N"; add it when it does not.
  if (msg.find("position") == std::string::npos) msg += " at position " + std::to_string(pos);
  msg += "\n  " + expression + "\n  " + std::string(std::size_t(pos), ' ') + "^";
  throw ExpressionError(msg, pos);
}

}  // namespace

struct ExpressionFunction::Impl {
  std::string expression;
  std::mutex mutex;
  std::vector<std::unique_ptr<Slot>> all;  // owns every parser
  std::vector<Slot*> free;                 // parsers not in use (capacity == all.size())

  Slot* acquire() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!free.empty()) {
        Slot* s = free.back();
        free.pop_back();
        return s;
      }
    }
    auto slot =
        std::make_unique<Slot>(expression);  // already validated: cannot throw a parse error
    std::lock_guard<std::mutex> lock(mutex);
    all.push_back(std::move(slot));
    free.reserve(all.size());
    return all.back().get();
  }
  void release(Slot* s) {
    std::lock_guard<std::mutex> lock(mutex);
    free.push_back(s);
  }
};

ExpressionFunction::ExpressionFunction(std::string expression) : impl_(std::make_unique<Impl>()) {
  impl_->expression = std::move(expression);
  const std::string& text = impl_->expression;
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ExpressionError("implicit expression: empty expression at position 0\n  \n  ^", 0);
  try {
    auto slot = std::make_unique<Slot>(text);
    slot->parser.Eval();  // forces the parse (muparser parses lazily)
    int n = 0;
    slot->parser.Eval(n);
    if (n != 1) {
      const std::size_t comma = text.find(',');
      const int pos = comma == std::string::npos ? 0 : int(comma);
      throw ExpressionError("implicit expression: expected one value, got " + std::to_string(n) +
                                " (top-level comma) at position " + std::to_string(pos) + "\n  " +
                                text + "\n  " + std::string(std::size_t(pos), ' ') + "^",
                            pos);
    }
    impl_->all.push_back(std::move(slot));
    impl_->free.reserve(1);
    impl_->free.push_back(impl_->all.back().get());
  } catch (const mu::Parser::exception_type& e) {
    throw_parse_error(text, e);
  }
}

ExpressionFunction::~ExpressionFunction() = default;

double ExpressionFunction::operator()(const Point3& p) const {
  Slot* s = impl_->acquire();
  s->x = p.x;
  s->y = p.y;
  s->z = p.z;
  double v;
  try {
    v = s->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    impl_->release(s);
    throw InvalidInput("implicit expression: evaluation failed: " + e.GetMsg());
  }
  impl_->release(s);
  return v;
}

const std::string& ExpressionFunction::expression() const { return impl_->expression; }

}  // namespace tessera::oracles
