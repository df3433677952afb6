// Hamilton's equations — the engine's rate_<coordinate> — evaluated in a floating type T for
// an integrator's inner loop: a reference integration of the paper's attitude problem over
// 30 periods evaluates them 5 million times. The terms are grouped by trigonometric argument
// (k₁q₁ + … + k_A q_A, cos or sin), so that each group's polynomial in the symbols is summed
// first and its cosine or sine, built from the multiples of the angles by the Chebyshev
// recurrence, is formed once; symbols fixed for the whole integration (the physical
// parameters) are multiplied into the coefficients at construction, which merges the
// monomials that differ only in them; nothing is allocated per call. The values are those of
// SeriesEvaluator up to the rounding of the folded coefficients and the order of the
// additions. Symbols, Angles and Count (the number of series) are the problem's.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdlib>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "deprit/kernel/evaluate.hpp"
#include "deprit/kernel/series.hpp"

namespace deprit {

template <class T, std::size_t Symbols, std::size_t Angles, std::size_t Count = 2 * Angles>
class RateEvaluator {
 public:
  static constexpr std::size_t kSymbols = Symbols, kAngles = Angles, kSeries = Count;
  // The series share one symbol set of kSymbols symbols and kAngles angles; fixed holds
  // (symbol index, value) pairs, whose values operator() then ignores.
  explicit RateEvaluator(const std::array<const Series*, kSeries>& series,
                         const std::vector<std::pair<std::size_t, T>>& fixed = {}) {
    const auto& syms = *series[0]->symbols();
    if (syms.symbol_count() != kSymbols || syms.angle_count() != kAngles)
      throw std::invalid_argument("RateEvaluator: expected " + std::to_string(kSymbols) + " symbols and " +
                                  std::to_string(kAngles) + " angles");
    lo_.fill(0);
    hi_.fill(0);
    kmax_.fill(1);
    for (std::size_t v = 0; v < kSeries; ++v) {
      require_same_symbols(*series[0], *series[v]);
      using Argument = std::tuple<std::array<int, kAngles>, bool>;
      std::map<Argument, std::map<std::array<int, kSymbols>, T>> groups;
      for (const auto& term : series[v]->terms()) {
        const TermSpec t = series[v]->unpack(term);
        T coef = detail::from_rational<T>(t.coef);
        std::array<int, kSymbols> exponents{};
        for (std::size_t i = 0; i < kSymbols && i < t.exponents.size(); ++i) exponents[i] = t.exponents[i];
        for (const auto& [i, value] : fixed) {
          if (i >= kSymbols) throw std::invalid_argument("RateEvaluator: no symbol " + std::to_string(i));
          coef *= detail::integer_power(value, exponents[i]);
          exponents[i] = 0;
        }
        std::array<int, kAngles> k{};
        for (std::size_t j = 0; j < kAngles && j < t.multipliers.size(); ++j) {
          k[j] = t.multipliers[j];
          kmax_[j] = std::max(kmax_[j], std::abs(k[j]));
        }
        const bool constant = k == std::array<int, kAngles>{};
        groups[{k, t.is_sin && !constant}][exponents] += coef;
      }
      for (const auto& [argument, polynomial] : groups) {
        Group g{v, std::get<0>(argument), std::get<1>(argument), {}};
        for (const auto& [exponents, coef] : polynomial) {
          Monomial m{coef, {}, 0};
          for (std::size_t i = 0; i < kSymbols; ++i)
            if (exponents[i] != 0) {
              lo_[i] = std::min(lo_[i], exponents[i]);
              hi_[i] = std::max(hi_[i], exponents[i]);
              m.factors[m.count++] = {i, exponents[i]};
            }
          g.monomials.push_back(m);
        }
        groups_.push_back(std::move(g));
      }
    }
    for (Group& g : groups_)
      for (Monomial& m : g.monomials)
        for (std::size_t f = 0; f < m.count; ++f)
          m.factors[f].second -= lo_[m.factors[f].first];  // an index into the symbol's table of powers
    for (std::size_t i = 0; i < kSymbols; ++i)
      if (hi_[i] - lo_[i] + 1 > static_cast<int>(kMaxPowers))
        throw std::invalid_argument("RateEvaluator: exponents span more than " + std::to_string(kMaxPowers));
    for (std::size_t j = 0; j < kAngles; ++j)
      if (kmax_[j] >= static_cast<int>(kMaxMultiple))
        throw std::invalid_argument("RateEvaluator: a multiplier reaches " + std::to_string(kMaxMultiple));
  }

  // The rates at the symbols and angles, each in the order of the series' symbol set.
  std::array<T, kSeries> operator()(const std::array<T, kSymbols>& symbols, const std::array<T, kAngles>& angles) const {
    using std::cos;
    using std::sin;
    std::array<std::array<T, kMaxPowers>, kSymbols> pw;
    for (std::size_t i = 0; i < kSymbols; ++i) {
      const std::size_t zero = static_cast<std::size_t>(-lo_[i]), top = static_cast<std::size_t>(hi_[i] - lo_[i]);
      pw[i][zero] = T(1);
      for (std::size_t e = zero + 1; e <= top; ++e) pw[i][e] = pw[i][e - 1] * symbols[i];
      if (zero > 0) {
        const T inverse = T(1) / symbols[i];
        for (std::size_t e = zero; e-- > 0;) pw[i][e] = pw[i][e + 1] * inverse;
      }
    }
    std::array<std::array<T, kMaxMultiple>, kAngles> c, s;
    for (std::size_t j = 0; j < kAngles; ++j) {
      c[j][0] = T(1);
      s[j][0] = T(0);
      c[j][1] = cos(angles[j]);
      s[j][1] = sin(angles[j]);
      for (std::size_t m = 1; m < static_cast<std::size_t>(kmax_[j]); ++m) {
        c[j][m + 1] = 2 * c[j][1] * c[j][m] - c[j][m - 1];
        s[j][m + 1] = 2 * c[j][1] * s[j][m] - s[j][m - 1];
      }
    }
    std::array<T, kSeries> out;
    out.fill(T(0));
    for (const Group& g : groups_) {
      T poly(0);
      for (const Monomial& m : g.monomials) {
        T v = m.coef;
        for (std::size_t f = 0; f < m.count; ++f) v *= pw[m.factors[f].first][static_cast<std::size_t>(m.factors[f].second)];
        poly += v;
      }
      T cr(1), sr(0);  // cos and sin of k·q
      for (std::size_t j = 0; j < kAngles; ++j) {
        if (g.k[j] == 0) continue;
        const std::size_t a = static_cast<std::size_t>(std::abs(g.k[j]));
        const T cj = c[j][a], sj = g.k[j] < 0 ? T(-s[j][a]) : s[j][a];
        const T cn = cr * cj - sr * sj;
        sr = sr * cj + cr * sj;
        cr = cn;
      }
      out[g.series] += poly * (g.is_sin ? sr : cr);
    }
    return out;
  }

 private:
  static constexpr std::size_t kMaxPowers = 16, kMaxMultiple = 16;
  struct Monomial {
    T coef;
    std::array<std::pair<std::size_t, int>, kSymbols> factors;  // (symbol, power's index), non-zero exponents
    std::size_t count;
  };
  struct Group {
    std::size_t series;
    std::array<int, kAngles> k;
    bool is_sin;
    std::vector<Monomial> monomials;
  };
  std::array<int, kSymbols> lo_, hi_;
  std::array<int, kAngles> kmax_;
  std::vector<Group> groups_;
};

}  // namespace deprit
