// Deprit's triangle as printed (Deprit 1969), every entry computed with plain Poisson
// brackets: the independent check of the engine's triangle, which computes its upper
// diagonals only in the linear combinations the later diagonals need.
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "deprit/kernel/calculus.hpp"

namespace deprit::testing {

// The outputs T[n][0], n = 0 … N, of the triangle for f = Σ εᵐ/m! f_m and W = Σ εᵐ/m! W_{m+1}.
// With `first_bracket` the input f_0 is a coordinate ξ, given only by {ξ, W_m}.
inline std::vector<Series> textbook_triangle(const std::vector<Series>& f, const std::vector<Series>& W,
                                             const PhaseSpace& space, int N,
                                             const std::function<Series(const Series&)>& first_bracket = {}) {
  const auto at = [&](const std::vector<Series>& v, int m) {
    return m < static_cast<int>(v.size()) ? v[static_cast<std::size_t>(m)] : Series(space.symbols());
  };
  std::vector<std::vector<Series>> T(static_cast<std::size_t>(N + 1));
  for (int j = 0; j <= N; ++j) T[0].push_back(at(f, j));
  for (int i = 1; i <= N; ++i)
    for (int j = 0; i + j <= N; ++j) {
      Series e = T[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(j + 1)];
      std::int64_t binomial = 1;  // C(j, k)
      for (int k = 0; k <= j; binomial = binomial * (j - k) / (k + 1), ++k) {
        const Series& low = T[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(j - k)];
        const Series w = at(W, k);
        const Series b = (i == 1 && j == k && first_bracket) ? first_bracket(w) : poisson_bracket(low, w, space);
        e += b * Rational(binomial);
      }
      T[static_cast<std::size_t>(i)].push_back(std::move(e));
    }
  std::vector<Series> out;
  for (int n = 0; n <= N; ++n) out.push_back(T[static_cast<std::size_t>(n)][0]);
  return out;
}

// One canonical pair per angle, (q, p) and (Q, P), a parameter c, no state functions:
// brackets that stay small through many iterations.
struct SmallPhaseSpace {
  SymbolSetPtr s = SymbolSet::make({"p", "P", "c"}, {"q", "Q"});
  PhaseSpace space{s, {{"q", "p"}, {"Q", "P"}}};

  // `terms` random terms r p^a P^b c^e trig(k q + l Q), small exponents and multipliers.
  Series random(std::mt19937& rng, int terms) const {
    std::uniform_int_distribution<int> exponent(0, 2), multiplier(-2, 2), coefficient(-5, 5), trig(0, 1);
    Series f(s);
    for (int t = 0; t < terms; ++t) {
      const int m[] = {multiplier(rng), multiplier(rng)};
      const Series angle = trig(rng) ? Series::sine(s, m) : Series::cosine(s, m);
      int r = coefficient(rng);
      if (r == 0) r = 1;
      f += Series::symbol(s, "p", exponent(rng)) * Series::symbol(s, "P", exponent(rng)) *
           Series::symbol(s, "c", exponent(rng)) * angle * Rational(r);
    }
    return f;
  }
};

}  // namespace deprit::testing
