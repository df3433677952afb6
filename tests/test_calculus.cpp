// Calculus: partial derivatives (with the chain rule through state functions), the Poisson
// bracket, averages and antiderivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/attitude.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;
using namespace deprit::testing;

class CalculusTest : public ::testing::Test {
 protected:
  SymbolSetPtr S = attitude::symbol_set();
  PhaseSpace P = attitude::phase_space(S);
  Series one = Series::constant(S, Rational(1));
  std::size_t ell = S->angle_index("ell"), mu = S->angle_index("mu"), nu = S->angle_index("nu");
  std::size_t iM = S->symbol_index("M"), iN = S->symbol_index("N"), iL = S->symbol_index("L");
  std::size_t icI = S->symbol_index("cI"), isI = S->symbol_index("sI"), icJ = S->symbol_index("cJ"),
              isJ = S->symbol_index("sJ");

  Series sym(const char* name, int e = 1) const { return Series::symbol(S, name, e); }
  Series num(std::int64_t p, std::int64_t q = 1) const { return Series::constant(S, Rational(p, q)); }
  Series cosine(int a, int b, int c) const {
    const int m[] = {a, b, c};
    return Series::cosine(S, m);
  }
  Series sine(int a, int b, int c) const {
    const int m[] = {a, b, c};
    return Series::sine(S, m);
  }

  // f as a function of the momenta (M, N, L) through the definitions cos J = N/M,
  // cos I = L/M, sin = sqrt(1 - cos^2) (inclinations in (0, π)); other values from `base`.
  double eval_mnl(const Series& f, const Point& base, double M, double N, double L) const {
    Point p = base;
    p.symbols[iM] = M;
    p.symbols[iN] = N;
    p.symbols[iL] = L;
    p.symbols[icJ] = N / M;
    p.symbols[isJ] = std::sqrt(1 - (N / M) * (N / M));
    p.symbols[icI] = L / M;
    p.symbols[isI] = std::sqrt(1 - (L / M) * (L / M));
    return evaluate_at(f, p);
  }
};

RandomSeriesOptions small_options(int terms) {
  RandomSeriesOptions o;
  o.terms = terms;
  o.max_exponent = 2;
  o.max_circle_power = 2;
  o.max_multiplier = 2;
  return o;
}

// ---- Partial derivatives ---------------------------------------------------------------

TEST_F(CalculusTest, PartialAngleByHand) {
  // d/dmu [3 M cos(2 ell - mu)] = 3 M sin(2 ell - mu)
  EXPECT_EQ(partial_angle(num(3) * sym("M") * cosine(2, -1, 0), mu), num(3) * sym("M") * sine(2, -1, 0));
  // d/dell [3 M cos(2 ell - mu)] = -6 M sin(2 ell - mu)
  EXPECT_EQ(partial_angle(num(3) * sym("M") * cosine(2, -1, 0), ell), num(-6) * sym("M") * sine(2, -1, 0));
  // d/dnu sin(ell - 3 nu) = -3 cos(ell - 3 nu)
  EXPECT_EQ(partial_angle(sine(1, 0, -3), nu), num(-3) * cosine(1, 0, -3));
  EXPECT_TRUE(partial_angle(sym("M") + cosine(0, 1, 0), ell).is_zero());
  EXPECT_THROW(partial_angle(one, 3), std::invalid_argument);
}

TEST_F(CalculusTest, PartialAngleAgainstFiniteDifferences) {
  const double h = 1e-5;
  for (unsigned seed = 0; seed < 60; ++seed) {
    RandomSeries gen(10 + seed);
    const Series f = gen();
    const Point p = random_point(gen);
    for (std::size_t a = 0; a < 3; ++a) {
      Point plus = p, minus = p;
      plus.angles[a] += h;
      minus.angles[a] -= h;
      const double fd = (evaluate_at(f, plus) - evaluate_at(f, minus)) / (2 * h);
      const Series df = partial_angle(f, a);
      ASSERT_EQ(normal_form_violation(df), "");
      ASSERT_NEAR(evaluate_at(df, p), fd, 1e-7 * magnitude(f, p)) << "seed " << seed << " angle " << a;
    }
  }
}

TEST_F(CalculusTest, PartialSymbolByHand) {
  const std::size_t n = S->symbol_index("n");
  EXPECT_EQ(partial_symbol(sym("M", 3) * sym("n"), iM), num(3) * sym("M", 2) * sym("n"));
  EXPECT_EQ(partial_symbol(sym("M", 3) * sym("n"), n), sym("M", 3));
  EXPECT_EQ(partial_symbol(sym("M", -2), iM), num(-2) * sym("M", -3));
  EXPECT_EQ(partial_symbol(sym("sJ", -1), isJ), -sym("sJ", -2));
  EXPECT_EQ(partial_symbol(sym("cJ") * sym("sJ"), isJ), sym("cJ"));
  EXPECT_EQ(partial_symbol(sym("cJ", 3) * cosine(0, 1, 0), icJ), num(3) * sym("cJ", 2) * cosine(0, 1, 0));
  EXPECT_TRUE(partial_symbol(cosine(1, 1, 0), iM).is_zero());
  EXPECT_THROW(partial_symbol(one, S->symbol_count()), std::invalid_argument);
}

TEST_F(CalculusTest, StateFunctionDerivativesByHand) {
  // (3.3) for Q = J (with N) and Q = I (with L).
  EXPECT_EQ(partial_momentum(sym("cJ"), iM, P), -(sym("cJ") * sym("M", -1)));
  EXPECT_EQ(partial_momentum(sym("sJ"), iM, P), sym("cJ", 2) * sym("M", -1) * sym("sJ", -1));
  EXPECT_EQ(partial_momentum(sym("cJ"), iN, P), sym("M", -1));
  EXPECT_EQ(partial_momentum(sym("sJ"), iN, P), -(sym("cJ") * sym("M", -1) * sym("sJ", -1)));
  EXPECT_TRUE(partial_momentum(sym("cJ"), iL, P).is_zero());
  EXPECT_TRUE(partial_momentum(sym("sJ"), iL, P).is_zero());
  EXPECT_EQ(partial_momentum(sym("cI"), iL, P), sym("M", -1));
  EXPECT_EQ(partial_momentum(sym("sI"), iL, P), -(sym("cI") * sym("M", -1) * sym("sI", -1)));
  EXPECT_TRUE(partial_momentum(sym("cI"), iN, P).is_zero());
  // N = M cJ, so ∂(M cJ)/∂M = cJ - cJ = 0 and ∂(M cJ)/∂N = 1.
  EXPECT_TRUE(partial_momentum(sym("M") * sym("cJ"), iM, P).is_zero());
  EXPECT_EQ(partial_momentum(sym("M") * sym("cJ"), iN, P), one);
  // M sJ = sqrt(M^2 - N^2): ∂/∂M = M / sqrt(M^2 - N^2) = sJ^-1.
  EXPECT_EQ(partial_momentum(sym("M") * sym("sJ"), iM, P), sym("sJ", -1));
  // Parameters are constants.
  EXPECT_EQ(partial_momentum(sym("kappa") * sym("M", 2), iM, P), num(2) * sym("kappa") * sym("M"));
}

TEST_F(CalculusTest, StateFunctionDerivativesAgainstFiniteDifferencesOfDefinitions) {
  for (unsigned seed = 0; seed < 80; ++seed) {
    RandomSeries gen(100 + seed);
    const Series f = gen();
    const Point p = random_point(gen, 0.5, 2.6);
    const double M = p.symbols[iM], N = p.symbols[iN], L = p.symbols[iL];
    const double h = 1e-5 * M;
    const double fdM = (eval_mnl(f, p, M + h, N, L) - eval_mnl(f, p, M - h, N, L)) / (2 * h);
    const double fdN = (eval_mnl(f, p, M, N + h, L) - eval_mnl(f, p, M, N - h, L)) / (2 * h);
    const double fdL = (eval_mnl(f, p, M, N, L + h) - eval_mnl(f, p, M, N, L - h)) / (2 * h);
    const double at = eval_mnl(f, p, M, N, L);
    ASSERT_NEAR(at, evaluate_at(f, p), 1e-12 * magnitude(f, p));  // the point is consistent
    const Series dM = partial_momentum(f, iM, P), dN = partial_momentum(f, iN, P), dL = partial_momentum(f, iL, P);
    for (const Series* d : {&dM, &dN, &dL}) ASSERT_EQ(normal_form_violation(*d), "");
    const double scale = magnitude(f, p) / M;
    ASSERT_NEAR(evaluate_at(dM, p), fdM, 1e-6 * (scale + magnitude(dM, p))) << "seed " << seed;
    ASSERT_NEAR(evaluate_at(dN, p), fdN, 1e-6 * (scale + magnitude(dN, p))) << "seed " << seed;
    ASSERT_NEAR(evaluate_at(dL, p), fdL, 1e-6 * (scale + magnitude(dL, p))) << "seed " << seed;
  }
}

TEST_F(CalculusTest, LeibnizRuleForMomenta) {
  for (unsigned seed = 0; seed < 40; ++seed) {
    RandomSeries gen(200 + seed);
    const Series f = gen(small_options(6)), g = gen(small_options(6));
    for (std::size_t p : {iM, iN, iL})
      ASSERT_EQ(partial_momentum(f * g, p, P), f * partial_momentum(g, p, P) + partial_momentum(f, p, P) * g)
          << "seed " << seed << " momentum " << p;
    ASSERT_EQ(partial_momentum(f + g, iM, P), partial_momentum(f, iM, P) + partial_momentum(g, iM, P));
  }
}

TEST_F(CalculusTest, MomentumDerivativesAreLinearInEveryCoefficientRange) {
  // The chain rule runs in integers over f's common denominator while the numerators, the
  // multiples and the circle-reduction factors fit — 64-bit numerators, else 128-bit ones
  // (c80: numerators of 80 bits and more, held by GMP) — and in rationals otherwise (numerators
  // beyond 126 bits, or 128-bit-overflowing products: numerators near 2^62 times the
  // binomials of high sine powers). ∂(c f)/∂p = c ∂f/∂p across the ranges; the rational
  // path is the reference.
  const Rational c62((std::int64_t(1) << 62) - 1, 3), c40(std::int64_t(1) << 40, 7);
  const Rational c80(mpq_class((mpz_class(1) << 80) + 3, mpz_class(11)));
  const Rational big(mpq_class((mpz_class(1) << 130) + 3, mpz_class(11)));
  for (unsigned seed = 0; seed < 25; ++seed) {
    RandomSeries gen(260 + seed);
    Series f = gen(small_options(8));
    f += Rational(gen.uniform(1, 9), gen.uniform(1, 9)) * sym("sI", 60 + gen.uniform(0, 3)) * sym("M", 2) * cosine(0, 1, 0);
    for (std::size_t p : {iM, iN, iL}) {
      const Series reference = partial_momentum(big * f, p, P) / big;  // rational path
      ASSERT_EQ(partial_momentum(f, p, P), reference) << "seed " << seed << " momentum " << p;
      ASSERT_EQ(partial_momentum(c40 * f, p, P), c40 * reference) << "seed " << seed;
      ASSERT_EQ(partial_momentum(c62 * f, p, P), c62 * reference) << "seed " << seed;
      ASSERT_EQ(partial_momentum(c80 * f, p, P), c80 * reference) << "seed " << seed;
    }
  }
  // A state function e with ∂e/∂p = (2^62 − 1) p: the integer chain rule of
  // (2^62 − 1) e^100 overflows 128 bits, (2^62 − 1)² · 100 > 2^127, and falls back.
  const auto T = SymbolSet::make({"p", "e"}, {"q"});
  PhaseSpace space(T, {{"q", "p"}});
  const Rational c(std::numeric_limits<std::int64_t>::max() / 2);
  space.declare_state_function("e", {{"p", Series::constant(T, c) * Series::symbol(T, "p")}});
  const Series h = Series::constant(T, c) * Series::symbol(T, "e", 100);
  EXPECT_EQ(partial_momentum(h, 0, space),
            Series::constant(T, c * c * Rational(100)) * Series::symbol(T, "e", 99) * Series::symbol(T, "p"));
}

// ---- Poisson bracket -------------------------------------------------------------------

TEST_F(CalculusTest, BracketsOfCanonicalCoordinatesByHand) {
  const auto T = SymbolSet::make({"p", "P", "x"}, {"q", "Q"});
  const PhaseSpace space(T, {{"q", "p"}, {"Q", "P"}});
  auto s = [&](const char* n, int e = 1) { return Series::symbol(T, n, e); };
  auto c = [&](int a, int b) {
    const int m[] = {a, b};
    return Series::cosine(T, m);
  };
  auto sn = [&](int a, int b) {
    const int m[] = {a, b};
    return Series::sine(T, m);
  };
  // {f, g} = f_q g_p - f_p g_q
  EXPECT_EQ(poisson_bracket(c(1, 0), s("p"), space), -sn(1, 0));
  EXPECT_EQ(poisson_bracket(s("p"), c(1, 0), space), sn(1, 0));
  EXPECT_EQ(poisson_bracket(sn(1, 0), s("p"), space), c(1, 0));
  EXPECT_EQ(poisson_bracket(sn(0, 2), s("P"), space), Series::constant(T, Rational(2)) * c(0, 2));
  EXPECT_TRUE(poisson_bracket(c(1, 0), s("P"), space).is_zero());
  EXPECT_TRUE(poisson_bracket(s("x") * c(1, 1), s("x"), space).is_zero());
  EXPECT_TRUE(poisson_bracket(s("p"), s("P"), space).is_zero());
  // {p^2, sin q} = -2 p cos q
  EXPECT_EQ(poisson_bracket(s("p", 2), sn(1, 0), space), Series::constant(T, Rational(-2)) * s("p") * c(1, 0));
  // {p cos Q, P sin q} = -P cos q cos Q - p sin q sin Q
  //                    = -(P + p)/2 cos(q - Q) - (P - p)/2 cos(q + Q)
  const Rational h(1, 2);
  const Series expected(T, std::vector<TermSpec>{{-h, {0, 1}, false, {1, -1}}, {-h, {1}, false, {1, -1}},
                                                 {-h, {0, 1}, false, {1, 1}}, {h, {1}, false, {1, 1}}});
  EXPECT_EQ(poisson_bracket(s("p") * c(0, 1), s("P") * sn(1, 0), space), expected);
}

TEST_F(CalculusTest, BracketsWithStateFunctionsByHand) {
  // {cos mu, M} = -sin mu and the reverse.
  EXPECT_EQ(poisson_bracket(cosine(0, 1, 0), sym("M"), P), -sine(0, 1, 0));
  EXPECT_EQ(poisson_bracket(sym("M"), cosine(0, 1, 0), P), sine(0, 1, 0));
  EXPECT_EQ(poisson_bracket(cosine(1, 0, 0), sym("L"), P), -sine(1, 0, 0));
  EXPECT_EQ(poisson_bracket(sine(0, 0, 1), sym("N"), P), cosine(0, 0, 1));
  EXPECT_TRUE(poisson_bracket(cosine(0, 1, 0), sym("N"), P).is_zero());
  // {cos mu, cJ} = -sin mu ∂cJ/∂M = cJ M^-1 sin mu
  EXPECT_EQ(poisson_bracket(cosine(0, 1, 0), sym("cJ"), P), sym("cJ") * sym("M", -1) * sine(0, 1, 0));
  // {sin nu, cJ} = cos nu ∂cJ/∂N = M^-1 cos nu
  EXPECT_EQ(poisson_bracket(sine(0, 0, 1), sym("cJ"), P), sym("M", -1) * cosine(0, 0, 1));
  // {cos 2ell, sI} = -2 sin 2ell ∂sI/∂L = 2 cI M^-1 sI^-1 sin 2ell
  EXPECT_EQ(poisson_bracket(cosine(2, 0, 0), sym("sI"), P),
            num(2) * sym("cI") * sym("M", -1) * sym("sI", -1) * sine(2, 0, 0));
  // {M^2/2, cos mu} = M sin mu (the free rotation about the angular momentum).
  EXPECT_EQ(poisson_bracket(num(1, 2) * sym("M", 2), cosine(0, 1, 0), P), sym("M") * sine(0, 1, 0));
}

TEST_F(CalculusTest, BracketAntisymmetryAndBilinearity) {
  for (unsigned seed = 0; seed < 40; ++seed) {
    RandomSeries gen(300 + seed);
    const Series f = gen(small_options(5)), g = gen(small_options(5)), h = gen(small_options(5));
    const Series fg = poisson_bracket(f, g, P);
    ASSERT_EQ(normal_form_violation(fg), "");
    ASSERT_EQ(fg, -poisson_bracket(g, f, P)) << "seed " << seed;
    ASSERT_TRUE(poisson_bracket(f, f, P).is_zero()) << "seed " << seed;
    ASSERT_EQ(poisson_bracket(f + h, g, P), fg + poisson_bracket(h, g, P)) << "seed " << seed;
    ASSERT_EQ(poisson_bracket(Rational(3, 7) * f, g, P), Rational(3, 7) * fg);
    // Constants are central.
    ASSERT_TRUE(poisson_bracket(f, num(5, 2), P).is_zero());
  }
}

TEST_F(CalculusTest, BracketLeibnizRule) {
  for (unsigned seed = 0; seed < 30; ++seed) {
    RandomSeries gen(400 + seed);
    const Series f = gen(small_options(4)), g = gen(small_options(4)), h = gen(small_options(4));
    // {fg, h} = f {g, h} + {f, h} g
    ASSERT_EQ(poisson_bracket(f * g, h, P), f * poisson_bracket(g, h, P) + poisson_bracket(f, h, P) * g)
        << "seed " << seed;
  }
}

TEST_F(CalculusTest, JacobiIdentity) {
  for (unsigned seed = 0; seed < 25; ++seed) {
    RandomSeries gen(500 + seed);
    const Series f = gen(small_options(4)), g = gen(small_options(4)), h = gen(small_options(4));
    const Series j = poisson_bracket(f, poisson_bracket(g, h, P), P) + poisson_bracket(g, poisson_bracket(h, f, P), P) +
                     poisson_bracket(h, poisson_bracket(f, g, P), P);
    ASSERT_TRUE(j.is_zero()) << "seed " << seed << ": " << j.size() << " terms";
  }
}

TEST_F(CalculusTest, BracketSumEqualsSumOfScaledBrackets) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    RandomSeries gen(650 + seed);
    std::vector<Series> f, g;
    const int n = gen.uniform(1, 5);
    for (int k = 0; k < n; ++k) {
      f.push_back(gen(small_options(4)));
      g.push_back(gen(small_options(4)));
    }
    std::vector<BracketTerm> terms;
    Series expected(S);
    for (int k = 0; k < n; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      const Rational factor(gen.uniform(-6, 6), gen.uniform(1, 5));
      terms.push_back({&f[i], &g[i], factor});
      expected += factor * poisson_bracket(f[i], g[i], P);
    }
    // The same series may appear in several brackets, and with a zero factor.
    terms.push_back({&f[0], &f[0], Rational(3)});
    terms.push_back({&f[0], &g[0], Rational(0)});
    terms.push_back({&g[0], &f[0], Rational(mpq_class(mpz_class(1) << 80, mpz_class(3)))});
    expected += Rational(mpq_class(mpz_class(1) << 80, mpz_class(3))) * poisson_bracket(g[0], f[0], P);
    ASSERT_EQ(bracket_sum(terms, P), expected) << "seed " << seed;
  }
  EXPECT_TRUE(bracket_sum(std::span<const BracketTerm>{}, P).is_zero());
}

TEST_F(CalculusTest, BracketAgainstFiniteDifferencesInCanonicalVariables) {
  // {f, g} = Σ f_q g_p - f_p g_q with all derivatives by central differences in
  // (ell, mu, nu, L, M, N), the state functions following from their definitions.
  const double h = 1e-5;
  for (unsigned seed = 0; seed < 30; ++seed) {
    RandomSeries gen(600 + seed);
    const Series f = gen(small_options(5)), g = gen(small_options(5));
    const Point p = random_point(gen, 0.5, 2.6);
    const double M = p.symbols[iM], N = p.symbols[iN], L = p.symbols[iL];
    auto at = [&](const Series& s, std::size_t angle, double dq, double dM, double dN, double dL) {
      Point q = p;
      if (dq != 0) q.angles[angle] += dq;
      return eval_mnl(s, q, M + dM, N + dN, L + dL);
    };
    auto dq = [&](const Series& s, std::size_t a) { return (at(s, a, h, 0, 0, 0) - at(s, a, -h, 0, 0, 0)) / (2 * h); };
    auto dp = [&](const Series& s, std::size_t a) {
      const double hp = h * M;
      if (a == ell) return (at(s, 0, 0, 0, 0, hp) - at(s, 0, 0, 0, 0, -hp)) / (2 * hp);
      if (a == mu) return (at(s, 0, 0, hp, 0, 0) - at(s, 0, 0, -hp, 0, 0)) / (2 * hp);
      return (at(s, 0, 0, 0, hp, 0) - at(s, 0, 0, 0, -hp, 0)) / (2 * hp);
    };
    double expected = 0;
    for (std::size_t a : {ell, mu, nu}) expected += dq(f, a) * dp(g, a) - dp(f, a) * dq(g, a);
    const Series b = poisson_bracket(f, g, P);
    const double scale = magnitude(f, p) * magnitude(g, p) / M;
    ASSERT_NEAR(evaluate_at(b, p), expected, 1e-6 * (scale + magnitude(b, p))) << "seed " << seed;
  }
}

// ---- Averages and antiderivatives --------------------------------------------------------

TEST_F(CalculusTest, AverageAndPeriodicPartSplitTheSeries) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    RandomSeries gen(700 + seed);
    const Series f = gen();
    for (std::size_t a = 0; a < 3; ++a) {
      const Series avg = average_over(f, a), per = periodic_part(f, a);
      ASSERT_EQ(avg + per, f);
      for (const auto& t : avg.terms()) ASSERT_EQ(avg.unpack(t).multipliers[a], 0);
      for (const auto& t : per.terms()) ASSERT_NE(per.unpack(t).multipliers[a], 0);
      ASSERT_TRUE(average_over(per, a).is_zero());
      ASSERT_EQ(average_over(avg, a), avg);
    }
  }
  EXPECT_THROW(average_over(one, 3), std::invalid_argument);
  EXPECT_THROW(periodic_part(one, 3), std::invalid_argument);
}

TEST_F(CalculusTest, AverageAgainstNumericalQuadrature) {
  // The mean over K equally spaced points is exact for trigonometric polynomials of degree < K.
  const int K = 32;
  for (unsigned seed = 0; seed < 40; ++seed) {
    RandomSeries gen(800 + seed);
    const Series f = gen();
    const Point p = random_point(gen);
    for (std::size_t a = 0; a < 3; ++a) {
      double mean = 0;
      for (int k = 0; k < K; ++k) {
        Point q = p;
        q.angles[a] = 2 * std::numbers::pi * k / K;
        mean += evaluate_at(f, q) / K;
      }
      ASSERT_NEAR(evaluate_at(average_over(f, a), p), mean, 1e-12 * magnitude(f, p)) << "seed " << seed;
    }
  }
}

TEST_F(CalculusTest, AntiderivativeByHand) {
  // ∫ cos(2 ell - mu) dmu = -sin(2 ell - mu)
  EXPECT_EQ(antiderivative(cosine(2, -1, 0), mu), -sine(2, -1, 0));
  // ∫ sin mu dmu = -cos mu
  EXPECT_EQ(antiderivative(sine(0, 1, 0), mu), -cosine(0, 1, 0));
  // ∫ 3 M cos(2 mu) dmu = 3/2 M sin(2 mu)
  EXPECT_EQ(antiderivative(num(3) * sym("M") * cosine(0, 2, 0), mu), num(3, 2) * sym("M") * sine(0, 2, 0));
  // ∫ sin(ell - 2 nu) dnu = cos(ell - 2 nu) / 2   (d/dnu cos(ell - 2 nu) = 2 sin(ell - 2 nu))
  EXPECT_EQ(antiderivative(sine(1, 0, -2), nu), num(1, 2) * cosine(1, 0, -2));
  EXPECT_TRUE(antiderivative(Series(S), mu).is_zero());
}

TEST_F(CalculusTest, AntiderivativeDifferentiatesBackToThePeriodicPart) {
  for (unsigned seed = 0; seed < 60; ++seed) {
    RandomSeries gen(900 + seed);
    const Series f = gen();
    for (std::size_t a = 0; a < 3; ++a) {
      const Series per = periodic_part(f, a);
      const Series w = antiderivative(per, a);
      ASSERT_EQ(normal_form_violation(w), "");
      ASSERT_EQ(partial_angle(w, a), per) << "seed " << seed;
      ASSERT_TRUE(average_over(w, a).is_zero());
    }
  }
}

TEST_F(CalculusTest, AntiderivativeOfNonZeroAverageThrows) {
  EXPECT_THROW(antiderivative(one, mu), std::domain_error);
  EXPECT_THROW(antiderivative(cosine(0, 1, 0) + sym("M"), mu), std::domain_error);
  EXPECT_THROW(antiderivative(cosine(1, 0, 0), mu), std::domain_error);  // free of mu
  try {
    (void)antiderivative(cosine(1, 0, 0) + cosine(0, 0, 1), nu);
    ADD_FAILURE() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("nu"), std::string::npos) << e.what();
  }
  EXPECT_THROW(antiderivative(cosine(0, 1, 0), 3), std::invalid_argument);
}

// ---- Phase-space validation --------------------------------------------------------------

TEST_F(CalculusTest, PhaseSpaceRejectsInconsistentCircleStateFunctions) {
  const Series iM1 = sym("M", -1), cJ = sym("cJ"), isJ = sym("sJ", -1);
  {
    PhaseSpace space(S, {{"ell", "L"}, {"mu", "M"}, {"nu", "N"}});
    space.declare_state_function("cJ", {{"M", -(cJ * iM1)}, {"N", iM1}});
    // Wrong sign of ∂sJ/∂M.
    EXPECT_THROW(space.declare_state_function("sJ", {{"M", -(cJ * cJ * iM1 * isJ)}, {"N", -(cJ * iM1 * isJ)}}),
                 std::invalid_argument);
  }
  {
    PhaseSpace space(S, {{"ell", "L"}, {"mu", "M"}, {"nu", "N"}});
    space.declare_state_function("cJ", {{"M", -(cJ * iM1)}, {"N", iM1}});
    // ∂sJ/∂N missing (zero) while ∂cJ/∂N is not.
    EXPECT_THROW(space.declare_state_function("sJ", {{"M", cJ * cJ * iM1 * isJ}}), std::invalid_argument);
  }
  {
    PhaseSpace space(S, {{"ell", "L"}, {"mu", "M"}, {"nu", "N"}});
    // Declared in the other order: the check happens at the second declaration.
    space.declare_state_function("sJ", {{"M", cJ * cJ * iM1 * isJ}, {"N", -(cJ * iM1 * isJ)}});
    EXPECT_THROW(space.declare_state_function("cJ", {{"M", cJ * iM1}, {"N", iM1}}), std::invalid_argument);
  }
  {
    PhaseSpace space(S, {{"ell", "L"}, {"mu", "M"}, {"nu", "N"}});
    space.declare_state_function("sJ", {{"M", cJ * cJ * iM1 * isJ}, {"N", -(cJ * iM1 * isJ)}});
    EXPECT_NO_THROW(space.declare_state_function("cJ", {{"M", -(cJ * iM1)}, {"N", iM1}}));
    EXPECT_THROW(space.declare_state_function("cJ", {{"M", -(cJ * iM1)}}), std::invalid_argument);  // twice
    EXPECT_THROW(space.declare_state_function("cI", {{"n", iM1}}), std::invalid_argument);          // not a momentum
    EXPECT_THROW(space.declare_state_function("zz", {}), std::invalid_argument);
    // A state function is a function of the momenta: a derivative along an angle is refused.
    const int m[] = {1, 0, 0};
    try {
      space.declare_state_function("cI", {{"L", iM1 * Series::cosine(S, m)}});
      ADD_FAILURE() << "a derivative with cos(ell) was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("depends on the angles"), std::string::npos) << e.what();
    }
    const auto other = SymbolSet::make({"x"}, {"t"});
    EXPECT_THROW(space.declare_state_function("cI", {{"L", Series::symbol(other, "x")}}), std::invalid_argument);
  }
  EXPECT_THROW(PhaseSpace(S, {{"ell", "L"}, {"ell", "M"}}), std::invalid_argument);
  EXPECT_THROW(PhaseSpace(S, {{"ell", "L"}, {"mu", "L"}}), std::invalid_argument);
  EXPECT_THROW(PhaseSpace(S, {{"xx", "L"}}), std::invalid_argument);
  EXPECT_THROW(PhaseSpace(S, {{"ell", "xx"}}), std::invalid_argument);
}

TEST_F(CalculusTest, NonCircleStateFunction) {
  // e stands for p^2: ∂(e^2)/∂p = 2 e · 2 p.
  const auto T = SymbolSet::make({"p", "e"}, {"q"});
  PhaseSpace space(T, {{"q", "p"}});
  space.declare_state_function("e", {{"p", Series::constant(T, Rational(2)) * Series::symbol(T, "p")}});
  const Series e = Series::symbol(T, "e"), p = Series::symbol(T, "p");
  EXPECT_EQ(partial_momentum(e * e, 0, space), Series::constant(T, Rational(4)) * e * p);
  EXPECT_EQ(partial_momentum(e * p, 0, space), e + Series::constant(T, Rational(2)) * p * p);
  const int m[] = {1};
  // {cos q, e} = -sin q · 2p
  EXPECT_EQ(poisson_bracket(Series::cosine(T, m), e, space), Series::constant(T, Rational(-2)) * p * Series::sine(T, m));
}

}  // namespace
