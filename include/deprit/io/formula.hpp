// Numeric formulas: the value of a state function at a state, as a model file writes it,
// e.g. "G/H" or "sqrt(1 - c^2)". A Poisson series cannot hold a square root, and the
// state functions of a model are given to the engine by their derivatives only (rule (3.3)
// of the paper); propagation also needs their values, which these formulas give.
//
// Grammar (whitespace free between tokens):
//   formula  := sign? term (('+' | '-') term)*
//   term     := factor (('*' | '/') factor)*
//   factor   := ('+' | '-') factor | power
//   power    := primary ('^' exponent)?
//   exponent := sign? INTEGER | '(' sign? INTEGER ')'
//   primary  := NUMBER | NAME | '(' formula ')' | FUNCTION '(' formula ')'
//   FUNCTION := 'sqrt' | 'cos' | 'sin' | 'acos' | 'asin' | 'atan' | 'exp' | 'log'
// with NUMBER and NAME as in io/expression.hpp. The numbers are exact rationals, converted
// once per floating type; the value is computed in that type. The functions are there for
// values and for Newton's charts (io/model_file.hpp: [values], [chart]), e.g. J = acos(N/M).
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "deprit/io/expression.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/kernel/rational.hpp"

namespace deprit {

class Formula {
 public:
  enum class Op : unsigned char {
    number, name, add, subtract, multiply, divide, negate, power,
    sqrt, cos, sin, acos, asin, atan, exp, log,  // the functions: one argument each
  };
  struct Step {
    Op op;
    std::size_t index = 0;  // name: into the values; number: into the constants
    int exponent = 0;       // power
  };

  Formula() = default;
  // Throws ParseError at the offending token. `names` are the names the formula may use, in
  // the order of the values it is evaluated on.
  Formula(std::string_view text, const std::vector<std::string>& names, const TextOrigin& origin = {});

  const std::string& text() const { return text_; }
  // The names it uses, as indices into `names`, each once, in increasing order.
  const std::vector<std::size_t>& uses() const { return uses_; }

  // The value at `values` (indexed as `names`): NaN outside a function's real domain (the
  // square root or the logarithm of a negative number, acos or asin beyond ±1), ±inf or NaN
  // for a division by zero — the caller says which state was bad.
  template <class T>
  T operator()(std::span<const T> values) const {
    using std::abs, std::acos, std::asin, std::atan, std::cos, std::exp, std::log, std::sin, std::sqrt;
    const T nan(std::nan(""));
    std::vector<T> stack;
    stack.reserve(depth_);
    for (const Step& s : program_) {
      switch (s.op) {
        case Op::number:
          stack.push_back(detail::from_rational<T>(constants_[s.index]));
          break;
        case Op::name:
          stack.push_back(values[s.index]);
          break;
        case Op::negate:
          stack.back() = -stack.back();
          break;
        case Op::sqrt:
          stack.back() = stack.back() < T(0) ? nan : T(sqrt(stack.back()));
          break;
        case Op::cos:
          stack.back() = cos(stack.back());
          break;
        case Op::sin:
          stack.back() = sin(stack.back());
          break;
        case Op::acos:
          stack.back() = abs(stack.back()) > T(1) ? nan : T(acos(stack.back()));
          break;
        case Op::asin:
          stack.back() = abs(stack.back()) > T(1) ? nan : T(asin(stack.back()));
          break;
        case Op::atan:
          stack.back() = atan(stack.back());
          break;
        case Op::exp:
          stack.back() = exp(stack.back());
          break;
        case Op::log:
          stack.back() = stack.back() < T(0) ? nan : T(log(stack.back()));
          break;
        case Op::power:
          stack.back() = detail::integer_power(stack.back(), s.exponent);
          break;
        default: {
          const T b = stack.back();
          stack.pop_back();
          T& a = stack.back();
          if (s.op == Op::add) a = a + b;
          else if (s.op == Op::subtract) a = a - b;
          else if (s.op == Op::multiply) a = a * b;
          else a = a / b;
        }
      }
    }
    return stack.back();
  }

 private:
  friend class FormulaParser;
  std::string text_;
  std::vector<Step> program_;  // postfix
  std::vector<Rational> constants_;
  std::vector<std::size_t> uses_;
  std::size_t depth_ = 0;  // the largest stack the program needs
};

}  // namespace deprit
