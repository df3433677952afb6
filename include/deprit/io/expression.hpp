// Expressions in ordinary infix notation, read into exact canonical Poisson series, e.g.
//   -omega*J      3/4*beta*(1 - 3*cE^2)*sE^2*cos(2*theta - 2*phi)      J + beta*J^2*sin(theta)^4
//
// Grammar (whitespace, tabs and newlines are free between tokens):
//   expression := sign? term (('+' | '-') term)*
//   term       := factor (('*' | '/') factor)*
//   factor     := ('+' | '-') factor | power
//   power      := primary ('^' exponent)?
//   exponent   := sign? INTEGER | '(' sign? INTEGER ')'
//   primary    := NUMBER | NAME | '(' expression ')' | ('cos' | 'sin') '(' expression ')'
//   NUMBER     := digits ('.' digits)? ([eE] sign? digits)?     (also '.5'): read exactly
//   NAME       := [A-Za-z][A-Za-z0-9_]*, a symbol or an angle of the symbol set
// so -x^2 is -(x^2), and a^b^c is refused (the exponent is an integer literal).
//
// Everything is expanded when read: products and integer powers of sums, and powers of
// cos and sin (product-to-sum), into the kernel's canonical form (docs/kernel.md), so two
// expressions of the same function give the same series. Decimals are exact rationals
// (0.1 is 1/10). What is not a finite Poisson series over the symbol set is refused at its
// position: an angle outside cos/sin, cos or sin of anything but an integer combination of
// angles (a symbol, a non-integer multiple, a constant phase), division by a sum or by a
// trigonometric term, a negative power of anything but a monomial, a non-integer
// exponent, and whatever the kernel refuses (a negative power of a circle cosine, exponents
// or multipliers outside [-127, 127]).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "deprit/io/json.hpp"
#include "deprit/kernel/rational.hpp"
#include "deprit/kernel/series.hpp"

namespace deprit {

// Where the expression's first character is, for the positions of errors: in a model file,
// the first character inside the quotes of its string.
struct TextOrigin {
  std::string source = "<expression>";
  std::size_t line = 1;
  std::size_t column = 1;
};

// Throws ParseError (source:line:column: message; columns count Unicode code points).
Series parse_expression(std::string_view text, const SymbolSetPtr& symbols, const TextOrigin& origin = {});

// The number digits ('.' digits)? ([eE] sign? digits)? at text[pos], exactly (0.1 is 1/10),
// for expressions and formulas (io/formula.hpp); pos moves past it. A malformed number
// gives no value, with where and why.
struct DecimalScan {
  std::optional<Rational> value;
  std::size_t error_at = 0;
  const char* error = "";
};
DecimalScan scan_decimal(std::string_view text, std::size_t& pos);

// The words the grammar reserves: cos, sin. No symbol or angle may be named so.
bool is_reserved_word(std::string_view name);

}  // namespace deprit
