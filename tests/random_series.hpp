// Random Poisson series on the attitude model's symbol set, for property tests.
// Deterministic: each generator is seeded explicitly.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <ostream>

#include "deprit/io/text.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/kernel/series.hpp"
#include "deprit/model/attitude.hpp"

namespace deprit {
// Readable GoogleTest failure messages.
inline void PrintTo(const Rational& q, std::ostream* os) { *os << q.to_string(); }
inline void PrintTo(const Series& f, std::ostream* os) { *os << to_text(f); }
}  // namespace deprit

namespace deprit::testing {

struct RandomSeriesOptions {
  int terms = 8;
  int max_exponent = 3;        // |exponent| of ordinary symbols (momenta, parameters)
  int max_circle_power = 3;    // powers of cI, sI, cJ, sJ (sI, sJ may be negative)
  bool negative_sines = true;  // allow sI^-k, sJ^-k
  int max_multiplier = 3;
  int max_coef = 9;
  bool negative_exponents = true;  // allow negative exponents of ordinary symbols
};

// Small series with small exponents: for iterated brackets, whose size grows fast.
inline RandomSeriesOptions tiny_series() {
  RandomSeriesOptions o;
  o.terms = 2;
  o.max_multiplier = 1;
  o.max_exponent = 1;
  o.max_circle_power = 1;
  return o;
}

class RandomSeries {
 public:
  explicit RandomSeries(unsigned seed, SymbolSetPtr symbols = attitude::symbol_set())
      : rng_(seed), symbols_(std::move(symbols)) {}

  const SymbolSetPtr& symbols() const { return symbols_; }

  Series operator()(const RandomSeriesOptions& o = {}) {
    std::vector<TermSpec> terms;
    const auto& syms = *symbols_;
    for (int i = 0; i < o.terms; ++i) {
      TermSpec t;
      t.coef = Rational(uniform(-o.max_coef, o.max_coef), uniform(1, o.max_coef));
      t.exponents.assign(syms.symbol_count(), 0);
      for (std::size_t s = 0; s < syms.symbol_count(); ++s) {
        auto circle = syms.circle_of(s);
        if (!circle) {
          // N and L are eliminated in the attitude model (they stay at exponent 0).
          if (syms.symbols()[s] == "N" || syms.symbols()[s] == "L") continue;
          t.exponents[s] = uniform(o.negative_exponents ? -o.max_exponent : 0, o.max_exponent);
        } else if (circle->cos_index == s) {
          t.exponents[s] = uniform(0, o.max_circle_power);
        } else {
          t.exponents[s] = uniform(o.negative_sines ? -o.max_circle_power : 0, o.max_circle_power);
        }
      }
      t.is_sin = uniform(0, 1) == 1;
      t.multipliers.assign(syms.angle_count(), 0);
      for (auto& m : t.multipliers) m = uniform(-o.max_multiplier, o.max_multiplier);
      terms.push_back(std::move(t));
    }
    return Series(symbols_, terms);
  }

  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform_real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

 private:
  std::mt19937 rng_;
  SymbolSetPtr symbols_;
};

// ---------------------------------------------------------------------------------------
// Checking helpers. They re-derive the documented invariants from the unpacked terms and do
// not use the kernel's own canonical-form machinery.

// "" when f is canonical, else a description of the first violation: strictly increasing
// terms in the documented order (trigonometric argument, i.e. multipliers compared
// lexicographically, then cos before sin, then the exponents lexicographically), non-zero
// coefficients, first non-zero multiplier positive, no sine of the zero argument, and for
// every circle pair (c, s) with exponents (a, k): a >= 0 and (k in {0, 1} or (k < 0 and a <= 1)).
inline std::string normal_form_violation(const Series& f) {
  const auto& syms = *f.symbols();
  std::vector<int> prev;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const TermSpec t = f.unpack(f.terms()[i]);
    const std::string where = "term " + std::to_string(i) + ": ";
    if (t.coef.is_zero()) return where + "zero coefficient";
    int first = 0;
    for (int m : t.multipliers)
      if (m != 0) {
        first = m;
        break;
      }
    if (first < 0) return where + "first non-zero multiplier is negative";
    if (first == 0 && t.is_sin) return where + "sine of the zero argument";
    for (const auto& p : syms.circle_pairs()) {
      const int a = t.exponents[p.cos_index], k = t.exponents[p.sin_index];
      const bool ok = a >= 0 && ((k == 0 || k == 1) || (k < 0 && a <= 1));
      if (!ok)
        return where + "circle monomial " + syms.symbols()[p.cos_index] + "^" + std::to_string(a) + "*" +
               syms.symbols()[p.sin_index] + "^" + std::to_string(k) + " is not in the basis";
    }
    std::vector<int> order(t.multipliers);
    order.push_back(t.is_sin ? 1 : 0);
    order.insert(order.end(), t.exponents.begin(), t.exponents.end());
    if (i > 0 && !(prev < order)) return where + "not strictly after the previous term";
    prev = std::move(order);
  }
  return "";
}

// Hand-built terms: term(syms, Rational(1, 2), {{"M", 2}, {"a1", 1}}, {2, -1, 0}, false).
inline TermSpec term(const SymbolSetPtr& syms, const Rational& coef, const std::vector<std::pair<std::string, int>>& powers = {},
                     std::vector<int> multipliers = {}, bool is_sin = false) {
  TermSpec t;
  t.coef = coef;
  t.exponents.assign(syms->symbol_count(), 0);
  for (const auto& [name, e] : powers) t.exponents[syms->symbol_index(name)] += e;
  t.is_sin = is_sin;
  t.multipliers = std::move(multipliers);
  return t;
}
inline Series series_of(const SymbolSetPtr& syms, const std::vector<TermSpec>& terms) { return Series(syms, terms); }

// A numerical point: symbol values and angle values (radians). Circle pairs are (cos φ,
// sin φ) of some φ; in the attitude model N = M cJ and L = M cI.
struct Point {
  std::vector<double> symbols, angles;
};

inline Point random_point(RandomSeries& g, double min_circle_angle = 0.35, double max_circle_angle = 2.8) {
  const auto& syms = *g.symbols();
  Point p;
  p.symbols.assign(syms.symbol_count(), 0.0);
  for (std::size_t i = 0; i < syms.symbol_count(); ++i) p.symbols[i] = g.uniform_real(0.6, 1.8);
  for (const auto& c : syms.circle_pairs()) {
    const double phi = g.uniform_real(min_circle_angle, max_circle_angle);
    p.symbols[c.cos_index] = std::cos(phi);
    p.symbols[c.sin_index] = std::sin(phi);
  }
  auto M = syms.find_symbol("M"), N = syms.find_symbol("N"), L = syms.find_symbol("L");
  auto cJ = syms.find_symbol("cJ"), cI = syms.find_symbol("cI");
  if (M && N && cJ) p.symbols[*N] = p.symbols[*M] * p.symbols[*cJ];
  if (M && L && cI) p.symbols[*L] = p.symbols[*M] * p.symbols[*cI];
  p.angles.assign(syms.angle_count(), 0.0);
  for (auto& a : p.angles) a = g.uniform_real(-3.14159, 3.14159);
  return p;
}

// Σ |coefficient × monomial| at p: the scale against which rounding errors are measured.
inline double magnitude(const Series& f, const Point& p) {
  double total = 0;
  for (const auto& term : f.terms()) {
    const TermSpec t = f.unpack(term);
    double v = std::abs(t.coef.to_double());
    for (std::size_t i = 0; i < t.exponents.size(); ++i) v *= std::pow(std::abs(p.symbols[i]), t.exponents[i]);
    total += v;
  }
  return total;
}

// An exact point: rational symbol values (non-zero; circle pairs and angles are Pythagorean
// pairs such as (3/5, 4/5), with random signs and order), with its floating-point twin.
struct ExactPoint {
  std::vector<Rational> symbols;
  std::vector<RationalAngle> angles;
  Point as_double() const {
    Point p;
    for (const auto& x : symbols) p.symbols.push_back(x.to_double());
    for (const auto& a : angles) p.angles.push_back(std::atan2(a.sin.to_double(), a.cos.to_double()));
    return p;
  }
};

inline RationalAngle random_pythagorean(RandomSeries& g) {
  static const int triples[][3] = {{3, 4, 5}, {5, 12, 13}, {8, 15, 17}, {7, 24, 25}, {20, 21, 29}};
  const auto& t = triples[g.uniform(0, 4)];
  Rational c(t[0], t[2]), s(t[1], t[2]);
  if (g.uniform(0, 1)) std::swap(c, s);
  if (g.uniform(0, 1)) c = -c;
  if (g.uniform(0, 1)) s = -s;
  return {c, s};
}

inline ExactPoint random_exact_point(RandomSeries& g) {
  const auto& syms = *g.symbols();
  ExactPoint p;
  for (std::size_t i = 0; i < syms.symbol_count(); ++i)
    p.symbols.push_back(Rational(g.uniform(1, 9) * (g.uniform(0, 1) ? 1 : -1), g.uniform(1, 5)));
  for (const auto& c : syms.circle_pairs()) {
    const RationalAngle a = random_pythagorean(g);
    p.symbols[c.cos_index] = a.cos;
    p.symbols[c.sin_index] = a.sin;
  }
  auto M = syms.find_symbol("M"), N = syms.find_symbol("N"), L = syms.find_symbol("L");
  auto cJ = syms.find_symbol("cJ"), cI = syms.find_symbol("cI");
  if (M && N && cJ) p.symbols[*N] = p.symbols[*M] * p.symbols[*cJ];
  if (M && L && cI) p.symbols[*L] = p.symbols[*M] * p.symbols[*cI];
  for (std::size_t j = 0; j < syms.angle_count(); ++j) p.angles.push_back(random_pythagorean(g));
  return p;
}

inline Rational evaluate_exact_at(const Series& f, const ExactPoint& p) {
  return evaluate_exact(f, std::span<const Rational>(p.symbols), std::span<const RationalAngle>(p.angles));
}
inline double evaluate_at(const Series& f, const Point& p) { return evaluate<double>(f, p.symbols, p.angles); }

// How many times longer the randomized tests run: DEPRIT_TEST_MULTIPLIER (a positive
// integer; 1 when unset), as FLINT's test multiplier, for long runs of the same tests on new
// random inputs (`DEPRIT_TEST_MULTIPLIER=50 ctest -R test_product`).
inline int test_multiplier() {
  const char* v = std::getenv("DEPRIT_TEST_MULTIPLIER");
  if (v == nullptr || *v == '\0') return 1;
  char* end = nullptr;
  const long m = std::strtol(v, &end, 10);
  if (*end != '\0' || m < 1 || m > 1000000) {
    std::fprintf(stderr, "DEPRIT_TEST_MULTIPLIER=%s is not an integer from 1 to 10^6; using 1\n", v);
    return 1;
  }
  return static_cast<int>(m);
}

}  // namespace deprit::testing
