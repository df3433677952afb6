#include "deprit/kernel/series.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdlib>
#include <stdexcept>

#include "canonical.hpp"

namespace deprit {

namespace detail {

namespace {
// Pascal's triangle to row 63, the largest the circle reduction needs (q <= 127 / 2); its
// entries reach C(63, 31) < 2^60. Immutable, built at compile time.
constexpr int kPascalRows = 64;
constexpr auto kPascal = [] {
  std::array<std::array<std::int64_t, kPascalRows>, kPascalRows> c{};
  for (int n = 0; n < kPascalRows; ++n) {
    c[n][0] = 1;
    for (int k = 1; k <= n; ++k) c[n][k] = c[n - 1][k - 1] + (k < n ? c[n - 1][k] : 0);
  }
  return c;
}();
}  // namespace

std::int64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  if (n < kPascalRows) return kPascal[static_cast<std::size_t>(n)][static_cast<std::size_t>(k)];
  k = std::min(k, n - k);
  std::int64_t r = 1;
  for (int i = 1; i <= k; ++i) {
    // r * (n - k + i) / i is exact at every step; n <= 254 keeps it in range up to the
    // overflow check below.
    int128 t = static_cast<int128>(r) * (n - k + i) / i;
    if (t > INT64_MAX) throw std::overflow_error("binomial coefficient overflow");
    r = static_cast<std::int64_t>(t);
  }
  return r;
}

void SeriesBuilder::add(const Digits& exponents, std::int64_t argument, bool is_sin, const Rational& coef) {
  std::int64_t trig;
  bool negate;
  if (coef.is_zero() || !canonical_trig(argument, is_sin, trig, negate)) return;
  const Rational c = negate ? -coef : coef;
  const auto& circles = symbols_->circle_pairs();
  if (is_reduced(exponents, circles)) {
    map_[Key{pack_monomial(exponents), trig}] += c;
    return;
  }
  reduce_circles(exponents, circles, 0, 1, [&](const Digits& d, std::int64_t f) {
    map_[Key{pack_monomial(d), trig}] += c * Rational(f);
  });
}

void SeriesBuilder::add_unreduced(const Key& key, const Digits& d, const Rational& coef) {
  if (coef.is_zero()) return;
  const auto& circles = symbols_->circle_pairs();
  if (is_reduced(d, circles)) {
    map_[key] += coef;
    return;
  }
  reduce_circles(key, d, circles, 0, 1, [&](const Key& k, std::int64_t f) { map_[k] += coef * Rational(f); });
}

Series SeriesBuilder::finish() {
  std::vector<Term> terms;
  terms.reserve(map_.size());
  map_.for_each([&](const Key& k, Rational& v) {
    if (!v.is_zero()) terms.push_back({k, std::move(v)});
  });
  std::sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) { return a.key < b.key; });
  return Series::from_canonical(symbols_, std::move(terms));
}

}  // namespace detail

using detail::Digits;

void require_same_symbols(const Series& a, const Series& b) {
  if (a.symbols() == b.symbols()) return;
  if (!a.symbols() || !b.symbols() || !(*a.symbols() == *b.symbols()))
    throw std::invalid_argument("series built on different symbol sets cannot be combined");
}

Series::Series(SymbolSetPtr symbols) : symbols_(std::move(symbols)) {
  if (!symbols_) throw std::invalid_argument("a series needs a symbol set");
}

Series::Series(SymbolSetPtr symbols, std::span<const TermSpec> terms) : Series(std::move(symbols)) {
  detail::SeriesBuilder b(symbols_, terms.size());
  for (const auto& t : terms) {
    if (t.exponents.size() > symbols_->symbol_count())
      throw std::invalid_argument("term has more exponents than there are symbols");
    if (t.multipliers.size() > symbols_->angle_count())
      throw std::invalid_argument("term has more multipliers than there are angles");
    Digits d{};
    std::copy(t.exponents.begin(), t.exponents.end(), d.begin());
    b.add(d, pack_word(t.multipliers), t.is_sin, t.coef);
  }
  *this = b.finish();
}

Series Series::from_canonical(SymbolSetPtr symbols, std::vector<Term> terms) {
  Series s(std::move(symbols));
#ifndef NDEBUG
  for (std::size_t i = 0; i < terms.size(); ++i) {
    assert(!terms[i].coef.is_zero());
    assert(terms[i].key.argument() >= 0 && !(terms[i].key.argument() == 0 && terms[i].key.is_sin()));
    assert(i == 0 || terms[i - 1].key < terms[i].key);
  }
#endif
  s.terms_ = std::move(terms);
  return s;
}

Series Series::constant(SymbolSetPtr symbols, const Rational& value) {
  Series s(std::move(symbols));
  if (!value.is_zero()) s.terms_.push_back({Key{}, value});
  return s;
}

Series Series::symbol(SymbolSetPtr symbols, std::string_view name, int exponent) {
  TermSpec t{Rational(1), std::vector<int>(symbols->symbol_count(), 0), false, {}};
  t.exponents[symbols->symbol_index(name)] = exponent;
  return Series(std::move(symbols), std::span<const TermSpec>(&t, 1));
}

Series Series::cosine(SymbolSetPtr symbols, std::span<const int> multipliers) {
  TermSpec t{Rational(1), {}, false, {multipliers.begin(), multipliers.end()}};
  return Series(std::move(symbols), std::span<const TermSpec>(&t, 1));
}

Series Series::sine(SymbolSetPtr symbols, std::span<const int> multipliers) {
  TermSpec t{Rational(1), {}, true, {multipliers.begin(), multipliers.end()}};
  return Series(std::move(symbols), std::span<const TermSpec>(&t, 1));
}

Rational Series::coefficient(const Key& key) const {
  auto it = std::lower_bound(terms_.begin(), terms_.end(), key,
                             [](const Term& t, const Key& k) { return t.key < k; });
  if (it != terms_.end() && it->key == key) return it->coef;
  return Rational(0);
}

TermSpec Series::unpack(const Term& term) const {
  TermSpec t;
  t.coef = term.coef;
  Digits d = detail::unpack_monomial(term.key);
  t.exponents.assign(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(symbols_->symbol_count()));
  t.is_sin = term.key.is_sin();
  auto m = unpack_word(term.key.argument());
  t.multipliers.assign(m.begin(), m.begin() + static_cast<std::ptrdiff_t>(symbols_->angle_count()));
  return t;
}

Series Series::operator-() const {
  Series r(*this);
  for (auto& t : r.terms_) t.coef = -t.coef;
  return r;
}

namespace {
// Merge of two sorted canonical term lists; sign = +1 or -1 for the second.
// a ± b, taking a's terms: most coefficients are copied from one side only, and a copy of a
// GMP-held one is an allocation.
std::vector<Term> merge(std::vector<Term>&& a, const std::vector<Term>& b, int sign) {
  std::vector<Term> out;
  out.reserve(a.size() + b.size());
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].key < b[j].key)) {
      out.push_back(std::move(a[i++]));
    } else if (i == a.size() || b[j].key < a[i].key) {
      out.push_back(b[j]);
      if (sign < 0) out.back().coef.negate();
      ++j;
    } else {
      Rational& c = a[i].coef;
      if (sign > 0)
        c += b[j].coef;
      else
        c -= b[j].coef;
      if (!c.is_zero()) out.push_back(std::move(a[i]));
      ++i;
      ++j;
    }
  }
  return out;
}
}  // namespace

Series& Series::operator+=(const Series& other) {
  require_same_symbols(*this, other);
  terms_ = merge(std::move(terms_), other.terms_, +1);
  return *this;
}

Series& Series::operator-=(const Series& other) {
  require_same_symbols(*this, other);
  terms_ = merge(std::move(terms_), other.terms_, -1);
  return *this;
}

Series& Series::operator*=(const Series& other) { return *this = *this * other; }

Series& Series::operator*=(const Rational& factor) {
  if (factor.is_zero()) {
    terms_.clear();
    return *this;
  }
  if (factor.is_one()) return *this;
  if (factor == Rational(-1)) {
    for (auto& t : terms_) t.coef.negate();
    return *this;
  }
  for (auto& t : terms_) t.coef *= factor;
  return *this;
}

Series operator/(Series a, const Rational& k) {
  if (k.is_zero()) throw std::domain_error("division of a series by zero");
  return a *= Rational(1) / k;
}

bool operator==(const Series& a, const Series& b) {
  if (!(a.symbols_ == b.symbols_ || *a.symbols_ == *b.symbols_)) return false;
  return a.terms_ == b.terms_;
}

Series multiply_by_monomial(Series f, std::span<const int> exponents) {
  const auto& syms = *f.symbols();
  if (exponents.size() > syms.symbol_count()) throw std::invalid_argument("monomial has more exponents than symbols");
  auto exponent = [&](std::size_t i) { return i < exponents.size() ? exponents[i] : 0; };
  const bool circle_free = std::all_of(syms.circle_pairs().begin(), syms.circle_pairs().end(), [&](const CirclePair& p) {
    return exponent(p.cos_index) == 0 && exponent(p.sin_index) == 0;
  });
  if (circle_free) {
    // Nothing to reduce: the packed words add, and adding one constant to every key keeps
    // their order (the frequency of a homological equation times ∂W/∂θ).
    Digits e{};
    for (std::size_t i = 0; i < exponents.size(); ++i) e[i] = exponents[i];
    const auto shift = detail::pack_monomial(e);
    const SymbolSetPtr symbols = f.symbols();
    std::vector<Term> terms = std::move(f).release();
    for (auto& t : terms) {
      for (std::size_t i = 0; i < exponents.size(); ++i)
        if (e[i] != 0 && std::abs(t.key.exponent(i) + e[i]) > kDigitMax)
          throw std::overflow_error("exponent of '" + syms.symbols()[i] + "' outside [-127, 127]");
      for (std::size_t w = 0; w < kMonomialWords; ++w) t.key.mono[w] += shift[w];
    }
    return Series::from_canonical(symbols, std::move(terms));
  }
  detail::SeriesBuilder b(f.symbols(), f.size());
  for (const auto& t : f.terms()) {
    Digits d = detail::unpack_monomial(t.key);
    for (std::size_t i = 0; i < exponents.size(); ++i) {
      d[i] += exponents[i];
      if (d[i] > kDigitMax || d[i] < -kDigitMax)
        throw std::overflow_error("exponent of '" + syms.symbols()[i] + "' outside [-127, 127]");
    }
    b.add(d, t.key.argument(), t.key.is_sin(), t.coef);
  }
  return b.finish();
}

Series divide_by_monomial(Series f, std::span<const int> exponents) {
  std::vector<int> neg(exponents.begin(), exponents.end());
  for (auto& e : neg) e = -e;
  return multiply_by_monomial(std::move(f), neg);
}

Series pow(const Series& f, int exponent) {
  if (exponent < 0) {
    if (f.size() != 1 || f.terms()[0].key.trig != 0)
      throw std::domain_error("negative power of a series that is not a single monomial");
    TermSpec t = f.unpack(f.terms()[0]);
    std::vector<int> e = t.exponents;
    for (auto& x : e) x *= exponent;
    Series unit = Series::constant(f.symbols(), pow(t.coef, exponent));
    return multiply_by_monomial(unit, e);
  }
  Series result = Series::constant(f.symbols(), Rational(1)), base = f;
  for (unsigned e = static_cast<unsigned>(exponent); e != 0; e >>= 1) {
    if (e & 1u) result = result * base;
    if (e > 1) base = base * base;
  }
  return result;
}

Series truncate(const Series& f, std::size_t symbol, int max_exponent) {
  if (symbol >= f.symbols()->symbol_count()) throw std::invalid_argument("truncate: symbol index out of range");
  std::vector<Term> kept;
  for (const auto& t : f.terms())
    if (t.key.exponent(symbol) <= max_exponent) kept.push_back(t);
  return Series::from_canonical(f.symbols(), std::move(kept));
}

}  // namespace deprit
