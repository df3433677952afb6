// Poisson series: finite sums of  rational * Laurent monomial * cos|sin(integer
// combination of angles), kept canonical.
//
// Canonical form (proof in docs/kernel.md):
//  * terms sorted by Key, keys unique, no zero coefficient;
//  * trigonometric part: first non-zero multiplier positive, no sin of the zero argument;
//  * for each circle pair (c, s), with c^2 + s^2 = 1, the monomial c^a s^k is in the basis
//        { c^a, c^a s : a >= 0 }  ∪  { s^k, c s^k : k < 0 }
//    of Q[c, s, 1/s]/(c^2 + s^2 - 1), which keeps polynomials in c^2 = cos^2 as they are.
// So a series that is mathematically zero is the empty series.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "deprit/kernel/key.hpp"
#include "deprit/kernel/rational.hpp"
#include "deprit/kernel/symbols.hpp"

namespace deprit {

struct Term {
  Key key;
  Rational coef;
  friend bool operator==(const Term&, const Term&) = default;
};

// The unpacked form of a term, for building series and reading them back.
struct TermSpec {
  Rational coef;
  std::vector<int> exponents;    // one per symbol (missing trailing entries are 0)
  bool is_sin = false;
  std::vector<int> multipliers;  // one per angle (missing trailing entries are 0)
};

class Series {
 public:
  explicit Series(SymbolSetPtr symbols);
  // Builds the canonical form of an arbitrary sum of terms (any trig sign, unreduced
  // circle monomials, repeated keys).
  Series(SymbolSetPtr symbols, std::span<const TermSpec> terms);

  static Series constant(SymbolSetPtr symbols, const Rational& value);
  static Series symbol(SymbolSetPtr symbols, std::string_view name, int exponent = 1);
  // cos(m . θ) or sin(m . θ) with coefficient 1.
  static Series cosine(SymbolSetPtr symbols, std::span<const int> multipliers);
  static Series sine(SymbolSetPtr symbols, std::span<const int> multipliers);

  const SymbolSetPtr& symbols() const noexcept { return symbols_; }
  const std::vector<Term>& terms() const noexcept { return terms_; }
  std::size_t size() const noexcept { return terms_.size(); }
  bool is_zero() const noexcept { return terms_.empty(); }
  // The coefficient of a canonical key (zero when absent).
  Rational coefficient(const Key& key) const;
  TermSpec unpack(const Term& term) const;

  Series operator-() const;
  Series& operator+=(const Series& other);
  Series& operator-=(const Series& other);
  Series& operator*=(const Series& other);
  Series& operator*=(const Rational& factor);
  friend Series operator+(Series a, const Series& b) { return a += b; }
  friend Series operator-(Series a, const Series& b) { return a -= b; }
  friend Series operator*(const Series& a, const Series& b);
  friend Series operator*(Series a, const Rational& k) { return a *= k; }
  friend Series operator*(const Rational& k, Series a) { return a *= k; }
  friend Series operator/(Series a, const Rational& k);

  // Equal symbol sets and equal canonical term lists: mathematical equality.
  friend bool operator==(const Series& a, const Series& b);

  // Internal: adopts terms that are already canonical and sorted (used by the kernel's
  // own operations; checked in debug builds).
  static Series from_canonical(SymbolSetPtr symbols, std::vector<Term> terms);
  // Internal: gives up the terms, for the kernel's operations in place (a series passed
  // by value is transformed without copying its coefficients).
  std::vector<Term> release() && noexcept { return std::move(terms_); }

 private:
  SymbolSetPtr symbols_;
  std::vector<Term> terms_;
};

// Σ factor_k · a_k · b_k, computed in one pass (one accumulation and one circle reduction
// for all the products): the shape of Poisson brackets and of Deprit's recursion.
struct ProductTerm {
  const Series* a;
  const Series* b;
  Rational factor;
};
Series sum_of_products(std::span<const ProductTerm> terms);

// Throws std::invalid_argument when two series do not share one symbol set.
void require_same_symbols(const Series& a, const Series& b);

// Multiplication and division by a monomial  prod x_i^e_i  (exponents per symbol); f is
// transformed in place when passed as a temporary.
Series multiply_by_monomial(Series f, std::span<const int> exponents);
Series divide_by_monomial(Series f, std::span<const int> exponents);
Series pow(const Series& f, int exponent);  // negative exponents only for a single monomial
// Keeps only the terms whose exponent of `symbol` is at most `max_exponent`.
Series truncate(const Series& f, std::size_t symbol, int max_exponent);

}  // namespace deprit
