// Evaluation of Poisson series: numerically in any floating type (double, long double,
// Boost.Multiprecision floats), and exactly at rational points, where each angle and
// each circle pair is given by a Pythagorean pair (cos, sin) such as (3/5, 4/5).
#pragma once

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "deprit/kernel/series.hpp"

namespace deprit {

namespace detail {
template <class T>
T from_rational(const Rational& q) {
  if (q.is_small()) return T(static_cast<long long>(q.small_num())) / T(static_cast<long long>(q.small_den()));
  if constexpr (std::is_same_v<T, double>) {
    return q.to_double();  // mpq_get_d: the quotient itself, however large its parts
  } else if constexpr (std::is_floating_point_v<T>) {
    // Through a wide-exponent binary float, so that huge numerators and denominators do
    // not overflow before the division.
    using wide = boost::multiprecision::cpp_bin_float_50;
    return static_cast<T>(wide(q.numerator().get_str()) / wide(q.denominator().get_str()));
  } else {
    return T(q.numerator().get_str()) / T(q.denominator().get_str());
  }
}

template <class T>
T integer_power(T x, int e) {
  if (e < 0) return T(1) / integer_power(x, -e);
  T r(1);
  while (e != 0) {
    if (e & 1) r *= x;
    e >>= 1;
    if (e != 0) x *= x;
  }
  return r;
}

template <class T>
bool is_finite_value(const T& x) {
  using std::isfinite;
  return static_cast<bool>(isfinite(x));
}
}  // namespace detail

// f at the given symbol values and angle values (radians). Throws std::domain_error for
// a non-finite input or a zero symbol raised to a negative power.
template <class T>
T evaluate(const Series& f, std::span<const T> symbol_values, std::span<const T> angle_values) {
  using std::cos;
  using std::sin;
  const auto& syms = *f.symbols();
  if (symbol_values.size() != syms.symbol_count() || angle_values.size() != syms.angle_count())
    throw std::invalid_argument("evaluate: expected " + std::to_string(syms.symbol_count()) + " symbol and " +
                                std::to_string(syms.angle_count()) + " angle values");
  for (std::size_t i = 0; i < symbol_values.size(); ++i)
    if (!detail::is_finite_value(symbol_values[i]))
      throw std::domain_error("evaluate: value of '" + syms.symbols()[i] + "' is not finite");
  for (std::size_t j = 0; j < angle_values.size(); ++j)
    if (!detail::is_finite_value(angle_values[j]))
      throw std::domain_error("evaluate: value of '" + syms.angles()[j] + "' is not finite");
  T total(0);
  for (const auto& term : f.terms()) {
    TermSpec t = f.unpack(term);
    T v = detail::from_rational<T>(t.coef);
    for (std::size_t i = 0; i < t.exponents.size(); ++i) {
      if (t.exponents[i] == 0) continue;
      if (t.exponents[i] < 0 && symbol_values[i] == T(0))
        throw std::domain_error("evaluate: '" + syms.symbols()[i] + "' is zero but appears with a negative power");
      v *= detail::integer_power(symbol_values[i], t.exponents[i]);
    }
    T arg(0);
    bool any = false;
    for (std::size_t j = 0; j < t.multipliers.size(); ++j)
      if (t.multipliers[j] != 0) {
        arg += T(t.multipliers[j]) * angle_values[j];
        any = true;
      }
    if (t.is_sin)
      v *= sin(arg);
    else if (any)
      v *= cos(arg);
    total += v;
  }
  return total;
}

template <class T>
T evaluate(const Series& f, const std::vector<T>& symbol_values, const std::vector<T>& angle_values) {
  return evaluate<T>(f, std::span<const T>(symbol_values), std::span<const T>(angle_values));
}

// Evaluates one set of series at many points: the terms are unpacked and their
// coefficients converted to T once, and at each point the powers of the symbols and the
// multiples of the angles (Chebyshev recurrence) are computed once for all the series.
template <class T>
class SeriesEvaluator {
 public:
  explicit SeriesEvaluator(const std::vector<const Series*>& series) {
    if (series.empty()) throw std::invalid_argument("SeriesEvaluator needs at least one series");
    symbols_ = series[0]->symbols();
    const std::size_t ns = symbols_->symbol_count(), na = symbols_->angle_count();
    lo_.assign(ns, 0);
    hi_.assign(ns, 0);
    kmax_.assign(na, 1);
    for (const Series* f : series) {
      require_same_symbols(*series[0], *f);
      std::vector<Term_> terms;
      for (const auto& term : f->terms()) {
        TermSpec t = f->unpack(term);
        Term_ u{detail::from_rational<T>(t.coef), {}, {}, t.is_sin};
        for (std::size_t i = 0; i < ns; ++i)
          if (t.exponents[i] != 0) {
            u.powers.emplace_back(i, t.exponents[i]);
            lo_[i] = std::min(lo_[i], t.exponents[i]);
            hi_[i] = std::max(hi_[i], t.exponents[i]);
          }
        for (std::size_t j = 0; j < na; ++j)
          if (t.multipliers[j] != 0) {
            u.multiples.emplace_back(j, t.multipliers[j]);
            kmax_[j] = std::max(kmax_[j], std::abs(t.multipliers[j]));
          }
        terms.push_back(std::move(u));
      }
      series_.push_back(std::move(terms));
    }
  }

  // The values of all the series at one point; std::domain_error as evaluate().
  std::vector<T> operator()(std::span<const T> symbol_values, std::span<const T> angle_values) const {
    using std::cos;
    using std::sin;
    const auto& syms = *symbols_;
    const std::size_t ns = syms.symbol_count(), na = syms.angle_count();
    if (symbol_values.size() != ns || angle_values.size() != na)
      throw std::invalid_argument("SeriesEvaluator: wrong number of symbol or angle values");
    std::vector<std::vector<T>> pw(ns);
    for (std::size_t i = 0; i < ns; ++i) {
      const T& x = symbol_values[i];
      if (!detail::is_finite_value(x)) throw std::domain_error("evaluate: value of '" + syms.symbols()[i] + "' is not finite");
      if (lo_[i] < 0 && x == T(0))
        throw std::domain_error("evaluate: '" + syms.symbols()[i] + "' is zero but appears with a negative power");
      auto& p = pw[i];
      p.assign(static_cast<std::size_t>(hi_[i] - lo_[i] + 1), T(1));
      const std::size_t zero = static_cast<std::size_t>(-lo_[i]);
      for (std::size_t e = zero + 1; e < p.size(); ++e) p[e] = p[e - 1] * x;
      if (zero > 0) {
        const T inverse = T(1) / x;
        for (std::size_t e = zero; e-- > 0;) p[e] = p[e + 1] * inverse;
      }
    }
    std::vector<std::vector<T>> c(na), s(na);
    for (std::size_t j = 0; j < na; ++j) {
      if (!detail::is_finite_value(angle_values[j]))
        throw std::domain_error("evaluate: value of '" + syms.angles()[j] + "' is not finite");
      const std::size_t k = static_cast<std::size_t>(kmax_[j]);
      c[j].assign(k + 1, T(1));
      s[j].assign(k + 1, T(0));
      c[j][1] = cos(angle_values[j]);
      s[j][1] = sin(angle_values[j]);
      for (std::size_t m = 1; m < k; ++m) {
        c[j][m + 1] = 2 * c[j][1] * c[j][m] - c[j][m - 1];
        s[j][m + 1] = 2 * c[j][1] * s[j][m] - s[j][m - 1];
      }
    }
    std::vector<T> out;
    out.reserve(series_.size());
    for (const auto& terms : series_) {
      T total(0);
      for (const auto& t : terms) {
        T v = t.coef;
        for (const auto& [i, e] : t.powers) v *= pw[i][static_cast<std::size_t>(e - lo_[i])];
        if (!t.multiples.empty()) {
          T cr(1), sr(0);
          for (const auto& [j, m] : t.multiples) {
            const std::size_t a = static_cast<std::size_t>(m < 0 ? -m : m);
            const T cj = c[j][a], sj = m < 0 ? T(-s[j][a]) : s[j][a];
            const T cn = cr * cj - sr * sj;
            sr = sr * cj + cr * sj;
            cr = cn;
          }
          v *= t.is_sin ? sr : cr;
        }
        total += v;
      }
      out.push_back(total);
    }
    return out;
  }

 private:
  struct Term_ {
    T coef;
    std::vector<std::pair<std::size_t, int>> powers;     // (symbol, exponent), non-zero
    std::vector<std::pair<std::size_t, int>> multiples;  // (angle, multiplier), non-zero
    bool is_sin;
  };
  SymbolSetPtr symbols_;
  std::vector<int> lo_, hi_, kmax_;
  std::vector<std::vector<Term_>> series_;
};

struct RationalAngle {
  Rational cos, sin;  // must satisfy cos^2 + sin^2 = 1
};

// f exactly, with symbol values (circle pairs must satisfy c^2 + s^2 = 1) and each angle
// given by its rational cosine and sine. Throws std::domain_error if a pair is not on the
// unit circle or a zero symbol has a negative power.
Rational evaluate_exact(const Series& f, std::span<const Rational> symbol_values,
                        std::span<const RationalAngle> angle_values);

// f at `count` points given column by column: columns[i][k] is the k-th value of symbol i,
// then of angle i − symbol_count; result[k] receives f there (the array evaluation of the
// Python Series.__call__, and its benchmark). std::invalid_argument for another number of
// columns.
void evaluate_columns(const Series& f, std::span<const double* const> columns, std::size_t count, double* result);

}  // namespace deprit
