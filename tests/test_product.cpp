// The product of series: the trigonometric product formulas, the canonical zero through
// c^2 + s^2 = 1, numerical and exact evaluation of products, and the exact fallback paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <gmpxx.h>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "deprit/kernel/evaluate.hpp"
#include "deprit/kernel/series.hpp"
#include "deprit/model/attitude.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;
using namespace deprit::testing;

// f g as Σ f_i g over `parts` pieces f_i of f, each product below `max_pairs` pairs (so done
// by another path of the kernel: unthreaded, or flat); checks that the pieces add up to f.
Series split_product(const Series& f, const Series& g, std::size_t parts, std::size_t max_pairs) {
  std::vector<std::vector<TermSpec>> chunks(parts);
  for (std::size_t i = 0; i < f.size(); ++i) chunks[i % parts].push_back(f.unpack(f.terms()[i]));
  Series sum(f.symbols()), split(f.symbols());
  for (const auto& c : chunks) {
    const Series fi(f.symbols(), c);
    EXPECT_LT(fi.size() * g.size(), max_pairs);
    sum += fi;
    split += fi * g;
  }
  EXPECT_EQ(sum, f);
  return split;
}

class ProductTest : public ::testing::Test {
 protected:
  SymbolSetPtr S = attitude::symbol_set();
  Series one = Series::constant(S, Rational(1));
  Series sym(const char* name, int e = 1) const { return Series::symbol(S, name, e); }
  Series num(std::int64_t p, std::int64_t q = 1) const { return Series::constant(S, Rational(p, q)); }
};

// ---- Canonical zero ---------------------------------------------------------------------

TEST_F(ProductTest, CanonicalZeroThroughTheCircleRelation) {
  const Series cJ = sym("cJ"), sJ = sym("sJ"), cI = sym("cI"), sI = sym("sI");
  const Series isJ = sym("sJ", -1);
  // cJ^2 sJ^-1 + sJ - sJ^-1 = (cJ^2 + sJ^2 - 1) / sJ
  const Series a = cJ * cJ * isJ + sJ - isJ;
  EXPECT_TRUE(a.is_zero()) << a.size() << " terms left";
  // (cI^2 + sI^2)^5 - 1
  EXPECT_TRUE((pow(cI * cI + sI * sI, 5) - one).is_zero());
  // sJ^-3 (cJ^2 + sJ^2)^2 - sJ^-3
  const Series isJ3 = sym("sJ", -3);
  EXPECT_TRUE((isJ3 * pow(cJ * cJ + sJ * sJ, 2) - isJ3).is_zero());
  // 1 + cot^2 J - 1/sin^2 J
  EXPECT_TRUE((one + cJ * cJ * sym("sJ", -2) - sym("sJ", -2)).is_zero());
  // cos^2 2J + sin^2 2J - 1 with cos 2J = c^2 - s^2, sin 2J = 2 c s
  const Series c2 = cJ * cJ - sJ * sJ, s2 = num(2) * cJ * sJ;
  EXPECT_TRUE((c2 * c2 + s2 * s2 - one).is_zero());
  // (cJ / sJ)^2 sJ^2 - cJ^2
  EXPECT_TRUE((pow(cJ * isJ, 2) * sJ * sJ - cJ * cJ).is_zero());
  // Mixed pairs: (cI sJ - sI cJ)^2 + (cI cJ + sI sJ)^2 - 1  (sin^2 + cos^2 of I - J)
  const Series sd = cI * sJ - sI * cJ, cd = cI * cJ + sI * sJ;
  EXPECT_TRUE((sd * sd + cd * cd - one).is_zero());
  // cos^3 J = cos J (1 - sin^2 J) written two ways, with negative sine powers around.
  EXPECT_EQ(cJ * cJ * cJ * isJ3, cJ * isJ3 - cJ * isJ);
}

TEST_F(ProductTest, RandomSeriesTimesCircleRelationIsZero) {
  // The relation itself reduces to the empty series ...
  EXPECT_TRUE((sym("cJ") * sym("cJ") + sym("sJ") * sym("sJ") - one).is_zero());
  // ... and so does f (cJ^2 + sJ^2 - 1) expanded before any reduction can see the relation.
  for (unsigned seed = 0; seed < 60; ++seed) {
    RandomSeries gen(100 + seed);
    const Series f = gen();
    const Series z = f * sym("cJ", 2) + f * sym("sJ", 2) - f;
    ASSERT_TRUE(z.is_zero()) << "seed " << seed << ": " << z.size() << " terms";
    const Series w = (f * sym("cI")) * sym("cI") + (f * sym("sI")) * sym("sI") - f;
    ASSERT_TRUE(w.is_zero()) << "seed " << seed;
    // With extra negative sine powers: g (cJ^2 + sJ^2) - g for g = f sJ^-2.
    const Series g = f * sym("sJ", -2);
    ASSERT_TRUE((g * sym("cJ", 2) + g * sym("sJ", 2) - g).is_zero()) << "seed " << seed;
    // Both relations at once, through a product of the two expansions.
    const Series h = f * sym("sI", -1);
    const Series both = (h * sym("cI", 2) + h * sym("sI", 2)) * (sym("cJ", 2) + sym("sJ", 2)) - h;
    ASSERT_TRUE(both.is_zero()) << "seed " << seed;
  }
}

TEST_F(ProductTest, OrderOfOperationsDoesNotChangeTheTermList) {
  RandomSeriesOptions o;
  o.terms = 3;
  o.max_circle_power = 2;
  for (unsigned seed = 0; seed < 4; ++seed) {
    RandomSeries gen(200 + seed);
    std::vector<Series> v = {gen(o), gen(o), gen(o), gen(o)};
    std::vector<int> idx = {0, 1, 2, 3};
    const Series reference = ((v[0] * v[1]) * v[2]) * v[3];
    ASSERT_EQ(normal_form_violation(reference), "");
    do {
      const Series left = ((v[idx[0]] * v[idx[1]]) * v[idx[2]]) * v[idx[3]];
      const Series balanced = (v[idx[0]] * v[idx[1]]) * (v[idx[2]] * v[idx[3]]);
      ASSERT_EQ(left.terms(), reference.terms()) << "seed " << seed;
      ASSERT_EQ(balanced.terms(), reference.terms()) << "seed " << seed;
    } while (std::next_permutation(idx.begin(), idx.end()));
    // Expanded products summed in different orders.
    const Series expanded1 = v[0] * v[2] + v[0] * v[3] + v[1] * v[2] + v[1] * v[3];
    const Series expanded2 = v[3] * v[1] + (v[2] * v[1] + (v[3] * v[0] + v[2] * v[0]));
    ASSERT_EQ(((v[0] + v[1]) * (v[2] + v[3])).terms(), expanded1.terms());
    ASSERT_EQ(expanded2.terms(), expanded1.terms());
  }
}

TEST_F(ProductTest, EveryResultIsInNormalForm) {
  RandomSeriesOptions o;
  o.terms = 5;
  o.max_circle_power = 4;
  for (unsigned seed = 0; seed < 25; ++seed) {
    RandomSeries gen(300 + seed);
    const Series a = gen(o), b = gen(o);
    for (const Series& r : {a * b, a * a, a * b * b, pow(a, 3), a * b - b * a + a})
      ASSERT_EQ(normal_form_violation(r), "") << "seed " << seed;
  }
}

// ---- Trigonometric product formulas ------------------------------------------------------

TEST_F(ProductTest, TrigonometricProductFormulasSymbolically) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> m(-4, 4);
  for (int iter = 0; iter < 300; ++iter) {
    const std::vector<int> a = {m(rng), m(rng), m(rng)}, b = {m(rng), m(rng), m(rng)};
    std::vector<int> sum(3), diff(3);
    for (int j = 0; j < 3; ++j) {
      sum[static_cast<std::size_t>(j)] = a[static_cast<std::size_t>(j)] + b[static_cast<std::size_t>(j)];
      diff[static_cast<std::size_t>(j)] = a[static_cast<std::size_t>(j)] - b[static_cast<std::size_t>(j)];
    }
    const Series ca = Series::cosine(S, a), sa = Series::sine(S, a), cb = Series::cosine(S, b), sb = Series::sine(S, b);
    const Rational h(1, 2);
    // Right-hand sides built by construction only (no product involved).
    EXPECT_EQ(ca * cb, series_of(S, {term(S, h, {}, diff), term(S, h, {}, sum)}));
    EXPECT_EQ(sa * sb, series_of(S, {term(S, h, {}, diff), term(S, -h, {}, sum)}));
    EXPECT_EQ(sa * cb, series_of(S, {term(S, h, {}, sum, true), term(S, h, {}, diff, true)}));
    EXPECT_EQ(ca * sb, series_of(S, {term(S, h, {}, sum, true), term(S, -h, {}, diff, true)}));
  }
}

TEST_F(ProductTest, TrigonometricProductFormulasNumerically) {
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> m(-5, 5);
  std::uniform_real_distribution<double> angle(-3.2, 3.2);
  const std::vector<double> syms(S->symbol_count(), 1.0);
  for (int iter = 0; iter < 300; ++iter) {
    const std::vector<int> a = {m(rng), m(rng), m(rng)}, b = {m(rng), m(rng), m(rng)};
    const std::vector<double> th = {angle(rng), angle(rng), angle(rng)};
    const double A = a[0] * th[0] + a[1] * th[1] + a[2] * th[2];
    const double B = b[0] * th[0] + b[1] * th[1] + b[2] * th[2];
    const Series ca = Series::cosine(S, a), sa = Series::sine(S, a), cb = Series::cosine(S, b), sb = Series::sine(S, b);
    EXPECT_NEAR(evaluate<double>(ca * cb, syms, th), std::cos(A) * std::cos(B), 1e-12);
    EXPECT_NEAR(evaluate<double>(sa * sb, syms, th), std::sin(A) * std::sin(B), 1e-12);
    EXPECT_NEAR(evaluate<double>(sa * cb, syms, th), std::sin(A) * std::cos(B), 1e-12);
    EXPECT_NEAR(evaluate<double>(ca * sb, syms, th), std::cos(A) * std::sin(B), 1e-12);
    EXPECT_NEAR(evaluate<double>(sa * sa + ca * ca, syms, th), 1.0, 1e-12);
  }
}

// ---- Products evaluated -----------------------------------------------------------------

TEST_F(ProductTest, ProductEvaluatesToProductOfValues) {
  for (unsigned seed = 0; seed < 80; ++seed) {
    RandomSeries gen(400 + seed);
    const Series f = gen(), g = gen();
    const Series fg = f * g;
    for (int k = 0; k < 3; ++k) {
      const Point p = random_point(gen);
      const double expected = evaluate_at(f, p) * evaluate_at(g, p);
      const double scale = std::max(magnitude(f, p) * magnitude(g, p), magnitude(fg, p));
      ASSERT_NEAR(evaluate_at(fg, p), expected, 1e-12 * scale) << "seed " << seed;
    }
  }
}

TEST_F(ProductTest, ProductEvaluatesExactlyAtPythagoreanPoints) {
  // The fixed points of the brief first, then random ones.
  ExactPoint fixed;
  fixed.symbols = {Rational(3, 2), Rational(0), Rational(0), Rational(2, 7), Rational(-5, 3), Rational(7, 4),
                   Rational(1, 9), Rational(3, 5), Rational(4, 5), Rational(5, 13), Rational(12, 13)};
  fixed.symbols[1] = fixed.symbols[0] * fixed.symbols[9];
  fixed.symbols[2] = fixed.symbols[0] * fixed.symbols[7];
  fixed.angles = {{Rational(8, 17), Rational(15, 17)}, {Rational(3, 5), Rational(4, 5)}, {Rational(5, 13), Rational(12, 13)}};
  for (unsigned seed = 0; seed < 50; ++seed) {
    RandomSeries gen(500 + seed);
    const Series f = gen(), g = gen();
    const Series fg = f * g;
    ASSERT_EQ(evaluate_exact_at(fg, fixed), evaluate_exact_at(f, fixed) * evaluate_exact_at(g, fixed)) << seed;
    const ExactPoint p = random_exact_point(gen);
    ASSERT_EQ(evaluate_exact_at(fg, p), evaluate_exact_at(f, p) * evaluate_exact_at(g, p)) << seed;
  }
}

TEST_F(ProductTest, ProductsWithoutCirclePairs) {
  const auto T = SymbolSet::make({"x", "y", "z"}, {"t", "u"});
  for (unsigned seed = 0; seed < 40; ++seed) {
    RandomSeries gen(600 + seed, T);
    const Series f = gen(), g = gen(), h = gen();
    ASSERT_EQ(f * g, g * f);
    ASSERT_EQ((f * g) * h, f * (g * h));
    ASSERT_EQ(normal_form_violation(f * g), "");
    const ExactPoint p = random_exact_point(gen);
    ASSERT_EQ(evaluate_exact_at(f * g, p), evaluate_exact_at(f, p) * evaluate_exact_at(g, p));
  }
}

// ---- Large coefficients: the exact fallbacks must agree with the small-value path --------

TEST_F(ProductTest, HugeCoefficientsAgreeWithSmallValuePath) {
  const Rational K(mpq_class((mpz_class(1) << 80) + 1, mpz_class("12157665459056928801", 10)));  // (2^80+1)/3^40
  for (unsigned seed = 0; seed < 20; ++seed) {
    RandomSeries gen(700 + seed);
    const Series f = gen(), g = gen();
    const Series small = f * g;
    ASSERT_EQ((K * f) * g, K * small) << "seed " << seed;
    ASSERT_EQ(f * (K * g), K * small) << "seed " << seed;
    ASSERT_EQ((K * f) * (K * g), (K * K) * small) << "seed " << seed;
  }
}

TEST_F(ProductTest, LargeDenominatorsAgreeWithTermwiseProducts) {
  // Distinct primes near 2^31: the common denominator of a series overflows 64 bits.
  const std::int64_t primes[] = {2147483647, 2147483629, 2147483587, 2147483579, 2147483563,
                                 2147483549, 2147483543, 2147483497, 2147483489, 2147483477};
  for (unsigned seed = 0; seed < 15; ++seed) {
    RandomSeries gen(800 + seed);
    const Series f0 = gen(), g = gen();
    std::vector<TermSpec> specs;
    for (std::size_t i = 0; i < f0.size(); ++i) {
      TermSpec t = f0.unpack(f0.terms()[i]);
      t.coef /= Rational(primes[i % 10]);
      specs.push_back(t);
    }
    const Series f(S, specs);
    Series termwise(S);  // each single-term product has a small common denominator
    for (const auto& t : specs) termwise += Series(S, std::vector<TermSpec>{t}) * g;
    ASSERT_EQ(f * g, termwise) << "seed " << seed;
    ASSERT_EQ(g * f, termwise) << "seed " << seed;
    const ExactPoint p = random_exact_point(gen);
    ASSERT_EQ(evaluate_exact_at(f * g, p), evaluate_exact_at(f, p) * evaluate_exact_at(g, p));
  }
}

TEST_F(ProductTest, AccumulatorOverflowFallsBackToExactArithmetic) {
  // f = c Σ_k sJ^e_k cos(k mu) with c = 2^63 - 3: the constant term of f^2 accumulates
  // six products of size ~2^126 and overflows 128 bits.
  const Rational c(std::numeric_limits<std::int64_t>::max() - 2);
  Series g(S);
  for (int k = 1; k <= 8; ++k) {
    const int m[] = {0, k, 0};
    g += Series::cosine(S, m) * sym("sJ", k % 3 == 0 ? 0 : 1);
  }
  const Series f = c * g;
  const Series expected = (c * c) * (g * g);
  EXPECT_EQ(f * f, expected);
  // Hand check of the constant term of g^2 restricted to the cos(k mu) parts with the same
  // sine power: (1/2) Σ_k s^(2 e_k) -> 1/2 (2 + 6 sJ^2) = 1 + 3 (1 - cJ^2) = 4 - 3 cJ^2.
  Key constant_key{};
  EXPECT_EQ((g * g).coefficient(constant_key), Rational(4));
  EXPECT_EQ((f * f).coefficient(constant_key), Rational(4) * c * c);
}

TEST_F(ProductTest, WideAccumulatorOverflowFallsBackToGmp) {
  // Numerators of 126 bits fit the 256-bit tier, but the constant term of
  // (c Σ_{k=1..16} cos kμ)² sums sixteen products of about 2^252 (doubled, for the ½ of
  // cos² = ½(1 + cos 2x)) and overflows it; the GMP tier must then give exactly 8c².
  const mpz_class c = (mpz_class(1) << 126) - 5;
  Series f(S);
  for (int k = 1; k <= 16; ++k) {
    const int m[] = {0, k, 0};
    f += Series::cosine(S, m);
  }
  f *= Rational(c);
  const Series square = f * f;
  EXPECT_EQ(square.coefficient(Key{}), Rational(mpz_class(8 * c * c)));
  Series termwise(S);
  for (const auto& t : f.terms()) termwise += Series(S, std::vector<TermSpec>{f.unpack(t)}) * f;
  EXPECT_EQ(square, termwise);
}

TEST_F(ProductTest, MediumCoefficientsAgreeWithScaledProducts) {
  // Numerators of ~2^40 (pair products ~2^80: beyond 64 bits, well within 128 bits) and
  // ~2^62 with distinct small denominators.
  const Rational k40(std::int64_t(1) << 40), k62((std::int64_t(1) << 62) - 1, 3);
  for (unsigned seed = 0; seed < 20; ++seed) {
    RandomSeries gen(900 + seed);
    const Series f = gen(), g = gen();
    const Series fg = f * g;
    ASSERT_EQ((k40 * f) * (k40 * g), (k40 * k40) * fg) << "seed " << seed;
    ASSERT_EQ((k62 * f) * g, k62 * fg) << "seed " << seed;
    ASSERT_EQ((k62 * f) * (k40 * g), (k62 * k40) * fg) << "seed " << seed;
    // Numerators beyond 64 bits (2^80/3 and 2^100/7 over small denominators) whose pair
    // products still fit in 126 bits: accumulated in 128 bits.
    const Rational k80(mpq_class((mpz_class(1) << 80) + 1, 3)), k100(mpq_class((mpz_class(1) << 100) - 1, 7));
    ASSERT_EQ((k80 * f) * g, k80 * fg) << "seed " << seed;
    ASSERT_EQ((k80 * f) * (k40 * g), (k80 * k40) * fg) << "seed " << seed;
    ASSERT_EQ(f * (k100 * g), k100 * fg) << "seed " << seed;
  }
}

TEST_F(ProductTest, PairProductEqualToInt64Min) {
  // Regression: the int64 tier used to negate the pair product (`sign > 0 ? p : -p`), which
  // overflows for p == INT64_MIN and gave -2^62 - 2^62 cos(2 mu) here.
  const int m[] = {0, 1, 0};
  const Series a = Series::sine(S, m) * Rational(-(std::int64_t(1) << 32));
  const Series b = Series::sine(S, m) * Rational(std::int64_t(1) << 31);
  const Rational h(std::int64_t(1) << 62);
  const int m2[] = {0, 2, 0};
  EXPECT_EQ(a * b, Series::constant(S, -h) + Series::cosine(S, m2) * h);
}

TEST_F(ProductTest, SumOfProductsEqualsSumOfScaledProducts) {
  RandomSeriesOptions o;
  o.terms = 5;
  for (unsigned seed = 0; seed < 30; ++seed) {
    RandomSeries gen(1000 + seed);
    std::vector<Series> a, b;
    std::vector<ProductTerm> terms;
    const int n = gen.uniform(1, 4);
    for (int k = 0; k < n; ++k) {
      a.push_back(gen(o));
      b.push_back(gen(o));
    }
    Series expected(S);
    for (int k = 0; k < n; ++k) {
      const Rational factor(gen.uniform(-7, 7), gen.uniform(1, 6));
      terms.push_back({&a[static_cast<std::size_t>(k)], &b[static_cast<std::size_t>(k)], factor});
      expected += factor * (a[static_cast<std::size_t>(k)] * b[static_cast<std::size_t>(k)]);
    }
    const Series got = sum_of_products(terms);
    ASSERT_EQ(got, expected) << "seed " << seed;
    ASSERT_EQ(normal_form_violation(got), "");
    const ExactPoint p = random_exact_point(gen);
    Rational value(0);
    for (const auto& t : terms) value += t.factor * evaluate_exact_at(*t.a, p) * evaluate_exact_at(*t.b, p);
    ASSERT_EQ(evaluate_exact_at(got, p), value) << "seed " << seed;
  }
  // A sum that cancels exactly, a huge factor, and the errors.
  RandomSeries gen(1100);
  const Series f = gen(), g = gen();
  const std::vector<ProductTerm> cancel = {{&f, &g, Rational(2, 3)}, {&g, &f, Rational(-2, 3)}};
  EXPECT_TRUE(sum_of_products(cancel).is_zero());
  const Rational huge(mpq_class(mpz_class(1) << 90, mpz_class(7)));
  const std::vector<ProductTerm> big = {{&f, &g, huge}, {&f, &f, Rational(1, 5)}};
  EXPECT_EQ(sum_of_products(big), huge * (f * g) + Rational(1, 5) * (f * f));
  EXPECT_THROW(sum_of_products(std::span<const ProductTerm>{}), std::invalid_argument);
  const auto other = SymbolSet::make({"x"}, {"t"});
  const Series x = Series::symbol(other, "x");
  const std::vector<ProductTerm> mixed = {{&f, &g, Rational(1)}, {&x, &x, Rational(1)}};
  EXPECT_THROW(sum_of_products(mixed), std::invalid_argument);
}

TEST_F(ProductTest, SumOfProductsWithLargeFactorDenominator) {
  // Regression: `2 * factor.small_den()` used to overflow for denominators above 2^62
  // (this returned -M^2).
  const Series M = sym("M");
  const Rational factor(1, std::numeric_limits<std::int64_t>::max());
  const std::vector<ProductTerm> t = {{&M, &M, factor}};
  EXPECT_EQ(sum_of_products(t), factor * (M * M));
}

TEST_F(ProductTest, LargeProductsEqualSumsOfSmallerProducts) {
  // Products with more than 2^18 pairs may be split across threads; the halves below that
  // size are not. f g = f1 g + f2 g for f = f1 + f2, in every accumulator tier.
  // Dense in a small key space (all arguments a ell + b mu with |a|, |b| <= 7, four
  // monomials), so that the many pairs collide onto few result terms.
  RandomSeries gen(1200);
  auto dense = [&] {
    std::vector<TermSpec> terms;
    const std::vector<std::vector<std::pair<std::string, int>>> monomials = {
        {}, {{"M", 1}}, {{"sJ", 1}}, {{"cJ", 1}, {"sJ", -1}}};
    for (int a = -7; a <= 7; ++a)
      for (int b = -7; b <= 7; ++b)
        for (const auto& mono : monomials)
          for (bool is_sin : {false, true})
            terms.push_back(term(S, Rational(gen.uniform(1, 9), gen.uniform(1, 9)), mono, {a, b, 0}, is_sin));
    return Series(S, terms);
  };
  const Series f = dense(), g = dense();
  ASSERT_GT(f.size() * g.size(), std::size_t(1) << 18);
  const Series split = split_product(f, g, 4, std::size_t(1) << 18);
  EXPECT_EQ(f * g, split);
  EXPECT_EQ(g * f, split);
  const ExactPoint p = random_exact_point(gen);
  EXPECT_EQ(evaluate_exact_at(f * g, p), evaluate_exact_at(f, p) * evaluate_exact_at(g, p));
  // 128-bit and GMP accumulators.
  const Rational k40(std::int64_t(1) << 40);
  EXPECT_EQ((k40 * f) * (k40 * g), (k40 * k40) * split);
  const Rational K(mpq_class((mpz_class(1) << 90) + 1, mpz_class(7)));
  EXPECT_EQ((K * f) * g, K * split);
}

TEST_F(ProductTest, GroupedProductsEqualFlatProducts) {
  // Series dense in the exponent of one symbol (cI from 0 to 6, sJ from −3 to 3, or M, a3,
  // kappa — first, last and middle digits of their packed word — over negative and positive
  // exponents: the inner symbol of the grouped product, chosen by the kernel from the
  // operands; the circle reduction of a row differs for a cosine, a sine and neither) are
  // multiplied group by group once a product has more than 2^12 pairs. Splitting f into
  // pieces of fewer pairs gives the flat product of each piece: f g = Σ f_i g, in every
  // accumulator tier, on one thread and on two (above 2^18 pairs).
  RandomSeries gen(1300);
  auto dense = [&](const std::string& inner, int lo, int hi, int harmonics) {
    std::vector<TermSpec> terms;
    const std::vector<std::vector<std::pair<std::string, int>>> outer = {
        {}, {{"sI", 1}}, {{"sI", -1}, {"n", 1}}, {{"cJ", 1}, {"kappa", 1}}, {{"a1", -2}, {"M", -1}}};
    for (int a = -harmonics; a <= harmonics; ++a)
      for (int b = 0; b <= 2; ++b)
        for (const auto& mono : outer)
          for (int e = lo; e <= hi; ++e) {
            if (gen.uniform(0, 5) == 0) continue;  // holes in the dense rows
            auto powers = mono;
            powers.push_back({inner, e});
            terms.push_back(term(S, Rational(gen.uniform(-9, 9), gen.uniform(1, 9)), powers, {a, b, 0}, gen.uniform(0, 1) == 1));
          }
    return Series(S, terms);
  };
  for (const auto& [inner, lo, hi, harmonics] :
       {std::tuple<std::string, int, int, int>{"cI", 0, 6, 1}, {"cI", 0, 6, 3}, {"M", -4, 4, 2}, {"a3", -5, 3, 1},
        {"kappa", -3, 5, 1}, {"sJ", -3, 3, 1}}) {
    const Series f = dense(inner, lo, hi, harmonics), g = dense(inner, lo, hi, 1);
    ASSERT_GT(f.size() * g.size(), std::size_t(1) << 14);
    const Series split = split_product(f, g, (f.size() * g.size() >> 11) + 1, std::size_t(1) << 12);
    EXPECT_EQ(f * g, split) << inner << " " << harmonics;
    EXPECT_EQ(g * f, split) << inner << " " << harmonics;
    EXPECT_EQ(normal_form_violation(f * g), "");
    const ExactPoint p = random_exact_point(gen);
    EXPECT_EQ(evaluate_exact_at(f * g, p), evaluate_exact_at(f, p) * evaluate_exact_at(g, p));
    const Rational k40(std::int64_t(1) << 40), k62((std::int64_t(1) << 62) - 1, 3);
    EXPECT_EQ((k40 * f) * (k40 * g), (k40 * k40) * split);
    EXPECT_EQ((k62 * f) * (k62 * g), (k62 * k62) * split);
    const Rational K(mpq_class((mpz_class(1) << 90) + 1, mpz_class(7)));
    EXPECT_EQ((K * f) * (K * g), (K * K) * split);
    const std::vector<ProductTerm> fused = {{&f, &g, Rational(3, 2)}, {&g, &f, Rational(-1, 5)}, {&f, &f, K}};
    EXPECT_EQ(sum_of_products(fused), Rational(13, 10) * split + K * (f * f));
    // 128-bit accumulation of numerators beyond 64 bits (a about 2^80 or 2^96, b small or
    // 2^20): unchecked where the bound allows, the sums alone checked where every product
    // fits in 127 bits but the count of pairs does not bound the sums (a 2^100, b 2^20 or
    // 2^24), checked where it does not (and then, if a sum overflows, on to 256 bits). 256-bit products of 2 to 4 limbs by 1 or 2 (numerators of
    // a about 2^100, times the factor's 1 to 2^100; of b 1 to 2^60), and one whose bound
    // exceeds 2^255 (checked accumulation, overflowing to 512 bits). Beyond 126-bit numerators
    // (130–250 bits): 384-bit accumulators (bounds of about 290 bits) and 512-bit ones (about
    // 450 bits), unchecked where the bound allows (grouped), checked otherwise (a numerator
    // times the factor past 256 bits; the flat pieces); a bound past 2^511 (checked,
    // overflowing to GMP); numerators past 256 bits (GMP).
    auto big = [](int bits, int offset, int den) { return Rational(mpq_class((mpz_class(1) << bits) + offset, den)); };
    for (const auto& [sa, sb, factor] : {std::tuple{big(80, 3, 5), Rational(1), Rational(1)},
                                         std::tuple{big(80, 3, 5), big(20, 1, 1), Rational(-7, 3)},
                                         std::tuple{big(96, 3, 5), Rational(1), Rational(1)},
                                         std::tuple{big(100, 3, 5), big(20, 1, 1), Rational(1)},
                                         std::tuple{big(100, 3, 5), big(24, -1, 1), Rational(-1, 3)},
                                         std::tuple{big(100, 3, 5), big(30, 1, 1), Rational(1)},
                                         std::tuple{big(100, 3, 5), big(30, 1, 1), big(40, 7, 3)},
                                         std::tuple{big(100, 3, 5), big(60, -1, 1), big(40, 7, 3)},
                                         std::tuple{big(100, 3, 5), Rational(1), big(100, 1, 1)},
                                         std::tuple{big(100, 3, 5), big(60, -1, 1), big(80, 1, 1)},
                                         std::tuple{big(140, 3, 5), big(130, -1, 1), Rational(1)},
                                         std::tuple{big(200, 3, 5), big(150, 1, 1), big(100, 7, 3)},
                                         std::tuple{big(230, 3, 5), big(200, 1, 1), Rational(1)},
                                         std::tuple{big(250, 3, 5), big(250, -1, 1), Rational(1)},
                                         std::tuple{big(300, 3, 5), big(20, 1, 1), Rational(1)}}) {
      const Series fa = sa * f, gb = sb * g;
      const std::vector<ProductTerm> scaled = {{&fa, &gb, factor}};
      EXPECT_EQ(sum_of_products(scaled), (sa * sb * factor) * split) << inner << " " << harmonics;
      if (sa.numerator() > mpz_class(1) << 126 && inner == "cI" && harmonics == 1) {  // the flat form, in pieces
        EXPECT_EQ(split_product(fa, gb, (fa.size() * gb.size() >> 11) + 1, std::size_t(1) << 12) * factor,
                  (sa * sb * factor) * split);
      }
    }
  }
}

// Every accumulator tier of the product kernel (64-bit, 128-bit unchecked, sums-checked
// and checked, 256-bit, 384- and 512-bit, GMP; flat and grouped) against GMP, as FLINT tests
// its fast paths: coefficients of random sizes (numerators of 1 to 8, 40, 64, 100, 126, 200
// or 300 bits, varying within a series, so the limb kernels' dispatch by significant limbs varies along a group; common
// denominators of 0 to 80 bits; factors of 0 to 120 bits; random signs), checked by exact
// evaluation in GMP rationals (a ring homomorphism: value(f·g) = value(f)·value(g)) and
// against the same sum split into flat pieces. DEPRIT_TEST_MULTIPLIER runs it longer.
TEST_F(ProductTest, EveryTierAgainstGmpOnRandomSizes) {
  const int rounds = 10 * test_multiplier();
  for (int round = 0; round < rounds; ++round) {
    RandomSeries gen(7100 + static_cast<unsigned>(round));
    gmp_randclass random_bits(gmp_randinit_default);
    random_bits.seed(static_cast<unsigned long>(7100 + round));
    const std::vector<std::string> inner = {"cI", "sJ", "M", "a3", "kappa"};
    const std::string x = inner[static_cast<std::size_t>(gen.uniform(0, 4))];
    const int lo = x == "cI" ? 0 : gen.uniform(-4, 0), hi = lo + gen.uniform(3, 7);
    auto coefficient = [&](int bits, const mpz_class& den) {
      const int b = gen.uniform(1, bits);
      mpz_class n = random_bits.get_z_bits(static_cast<unsigned long>(b));
      if (n == 0) n = 1;
      if (gen.uniform(0, 1)) n = -n;
      mpq_class q(n, gen.uniform(0, 2) == 0 ? mpz_class(1) : den);
      q.canonicalize();
      return Rational(q);
    };
    auto dense = [&](int harmonics) {
      const int bits = std::vector<int>{8, 40, 64, 100, 126, 200, 300}[static_cast<std::size_t>(gen.uniform(0, 6))];
      const int den_bits = gen.uniform(0, 1) ? 0 : gen.uniform(1, 80);
      const mpz_class den = random_bits.get_z_bits(static_cast<unsigned long>(den_bits)) + 1;
      std::vector<TermSpec> terms;
      const std::vector<std::vector<std::pair<std::string, int>>> outer = {
          {}, {{"sI", 1}}, {{"n", 1}, {"cJ", 1}}, {{"a1", -2}, {"M", -1}}};
      for (int a = -harmonics; a <= harmonics; ++a)
        for (int b = 0; b <= 2; ++b)
          for (const auto& mono : outer)
            for (int e = lo; e <= hi; ++e) {
              if (gen.uniform(0, 4) == 0) continue;
              auto powers = mono;
              powers.push_back({x, e});
              terms.push_back(term(S, coefficient(bits, den), powers, {a, b, 0}, gen.uniform(0, 1) == 1));
            }
      return Series(S, terms);
    };
    const Series f = dense(gen.uniform(1, 2)), g = dense(1);
    const mpz_class fden = random_bits.get_z_bits(static_cast<unsigned long>(gen.uniform(0, 40))) + 1;
    const Rational factor = coefficient(gen.uniform(0, 1) ? 4 : gen.uniform(1, 120), fden);
    const std::string at = "round " + std::to_string(round) + ", inner " + x + ", " + std::to_string(f.size()) + "×" +
                           std::to_string(g.size()) + " terms";
    const std::vector<ProductTerm> one = {{&f, &g, factor}};
    const Series fg = sum_of_products(one);
    EXPECT_EQ(normal_form_violation(fg), "") << at;
    for (int k = 0; k < 2; ++k) {
      const ExactPoint p = random_exact_point(gen);
      EXPECT_EQ(evaluate_exact_at(fg, p), factor * evaluate_exact_at(f, p) * evaluate_exact_at(g, p)) << at;
    }
    EXPECT_EQ(fg, factor * split_product(f, g, (f.size() * g.size() >> 11) + 1, std::size_t(1) << 12)) << at;
    // A fused sum whose products differ in size and sign: one bound, one common denominator.
    const Series h = dense(1);
    const std::vector<ProductTerm> fused = {{&f, &g, factor}, {&g, &h, -factor}, {&h, &f, Rational(1, 3)}};
    const Series sum = sum_of_products(fused);
    const ExactPoint p = random_exact_point(gen);
    const Rational vf = evaluate_exact_at(f, p), vg = evaluate_exact_at(g, p), vh = evaluate_exact_at(h, p);
    EXPECT_EQ(evaluate_exact_at(sum, p), factor * vf * vg - factor * vg * vh + Rational(1, 3) * vh * vf) << at;
  }
}

TEST_F(ProductTest, HighSinePowersReduceWithLargeBinomials) {
  // sJ^127 = sJ (1 - cJ^2)^63 involves binomial(63, 31) ~ 9.2e17.
  const Series direct = sym("sJ", 127);
  const Series product = sym("sJ", 64) * sym("sJ", 63);
  EXPECT_EQ(product, direct);
  EXPECT_EQ(direct.size(), 64u);
  EXPECT_EQ(normal_form_violation(direct), "");
  ExactPoint p;
  p.symbols.assign(S->symbol_count(), Rational(1));
  p.symbols[S->symbol_index("cJ")] = Rational(3, 5);
  p.symbols[S->symbol_index("sJ")] = Rational(4, 5);
  p.symbols[S->symbol_index("cI")] = Rational(1);
  p.symbols[S->symbol_index("sI")] = Rational(0);
  p.angles.assign(S->angle_count(), RationalAngle{Rational(1), Rational(0)});
  mpq_class expected(1);
  for (int i = 0; i < 127; ++i) expected *= mpq_class(4, 5);
  EXPECT_EQ(evaluate_exact_at(direct, p).to_mpq(), expected);
  // The exponent of the cosine cannot leave the packed range silently.
  EXPECT_THROW(sym("cJ", 127) * sym("sJ") * sym("sJ"), std::overflow_error);
}

TEST_F(ProductTest, RangeOfLargeOperandsIsCheckedOnEveryTerm) {
  // One term of extreme exponent or multiplier among a hundred ordinary ones (the
  // extremes of large operands are found from their distinct packed words, in key order):
  // its square leaves the packed range, and just inside it the product is computed.
  deprit::testing::RandomSeries random(31);
  RandomSeriesOptions o;
  o.terms = 120;
  const Series base = random(o);
  ASSERT_GT(base.size(), 64u);  // the sorted path of extremes_of
  const int ell_mu[] = {1, 1, 0};
  const std::vector<std::pair<const char*, int>> extremes = {{"kappa", 1}, {"M", -1}, {"a3", 1}, {"cJ", 1}, {"cI", 1}};
  for (const auto& [name, sign] : extremes) {
    SCOPED_TRACE(name);
    const Series out = base + sym(name, sign * 64) * Series::cosine(S, ell_mu);
    EXPECT_THROW(out * out, std::overflow_error);
    const Series in = base + sym(name, sign * 60) * Series::cosine(S, ell_mu);
    EXPECT_NO_THROW(in * in);
  }
  const int fast[] = {0, 64, 1}, inside[] = {0, 60, 1};
  const Series out = base + sym("n") * Series::sine(S, fast), in = base + sym("n") * Series::sine(S, inside);
  EXPECT_THROW(out * out, std::overflow_error);
  EXPECT_NO_THROW(in * in);
}

}  // namespace
