// Series: canonical construction, ring axioms, powers, monomial operations, truncation.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "deprit/kernel/series.hpp"
#include "deprit/model/attitude.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;
using deprit::testing::normal_form_violation;
using deprit::testing::RandomSeries;
using deprit::testing::RandomSeriesOptions;
using deprit::testing::series_of;
using deprit::testing::term;

class SeriesTest : public ::testing::Test {
 protected:
  SymbolSetPtr S = attitude::symbol_set();
  Series one = Series::constant(S, Rational(1));
  Series zero = Series(S);
  Series sym(const char* name, int e = 1) const { return Series::symbol(S, name, e); }
  Series num(std::int64_t p, std::int64_t q = 1) const { return Series::constant(S, Rational(p, q)); }
};

TEST_F(SeriesTest, ZeroCoefficientsAndSineOfZeroAreDropped) {
  EXPECT_TRUE(series_of(S, {term(S, Rational(0), {{"M", 1}})}).is_zero());
  EXPECT_TRUE(series_of(S, {term(S, Rational(5), {{"M", 1}}, {0, 0, 0}, true)}).is_zero());
  EXPECT_TRUE(series_of(S, {term(S, Rational(5), {}, {}, true)}).is_zero());
  EXPECT_TRUE(Series::constant(S, Rational(0)).is_zero());
  const int zero_mult[] = {0, 0, 0};
  EXPECT_TRUE(Series::sine(S, zero_mult).is_zero());
  EXPECT_EQ(Series::cosine(S, zero_mult), one);  // cos 0 = 1
  EXPECT_TRUE(zero.is_zero());
  EXPECT_EQ(zero.size(), 0u);
}

TEST_F(SeriesTest, TrigonometricSignsAreCanonicalised) {
  // sin(-x) = -sin x
  const Series a = series_of(S, {term(S, Rational(3), {{"M", 1}}, {-2, 1, 0}, true)});
  const Series b = series_of(S, {term(S, Rational(-3), {{"M", 1}}, {2, -1, 0}, true)});
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 1u);
  const TermSpec t = a.unpack(a.terms()[0]);
  EXPECT_EQ(t.multipliers, (std::vector<int>{2, -1, 0}));
  EXPECT_TRUE(t.is_sin);
  EXPECT_EQ(t.coef, Rational(-3));
  // cos(-x) = cos x
  const Series c = series_of(S, {term(S, Rational(5, 7), {}, {0, -1, 2})});
  const Series d = series_of(S, {term(S, Rational(5, 7), {}, {0, 1, -2})});
  EXPECT_EQ(c, d);
  const TermSpec u = c.unpack(c.terms()[0]);
  EXPECT_EQ(u.multipliers, (std::vector<int>{0, 1, -2}));
  EXPECT_EQ(u.coef, Rational(5, 7));
  // Trailing multipliers may be omitted.
  EXPECT_EQ(series_of(S, {term(S, Rational(1), {}, {0, 1})}), series_of(S, {term(S, Rational(1), {}, {0, 1, 0})}));
}

TEST_F(SeriesTest, RepeatedKeysMerge) {
  const Series f = series_of(S, {term(S, Rational(2), {{"M", 1}}, {0, 1}), term(S, Rational(3), {{"M", 1}}, {0, 1}),
                                 term(S, Rational(1, 2), {{"M", 1}}, {0, -1})});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f.terms()[0].coef, Rational(11, 2));
  // sin(mu) + sin(-mu) = 0 and M - M = 0.
  EXPECT_TRUE(series_of(S, {term(S, Rational(1), {}, {0, 1}, true), term(S, Rational(1), {}, {0, -1}, true)}).is_zero());
  EXPECT_TRUE(series_of(S, {term(S, Rational(1), {{"M", 1}}), term(S, Rational(-1), {{"M", 1}})}).is_zero());
  // cos(ell - mu) + cos(mu - ell) = 2 cos(ell - mu).
  const Series g =
      series_of(S, {term(S, Rational(1), {}, {1, -1}), term(S, Rational(1), {}, {-1, 1})});
  EXPECT_EQ(g, series_of(S, {term(S, Rational(2), {}, {1, -1})}));
}

TEST_F(SeriesTest, CircleMonomialsAreReducedAtConstruction) {
  // sJ^2 = 1 - cJ^2
  EXPECT_EQ(series_of(S, {term(S, Rational(1), {{"sJ", 2}})}),
            series_of(S, {term(S, Rational(1)), term(S, Rational(-1), {{"cJ", 2}})}));
  // cJ^3 sJ^-1 = cJ sJ^-1 - cJ sJ
  EXPECT_EQ(series_of(S, {term(S, Rational(1), {{"cJ", 3}, {"sJ", -1}})}),
            series_of(S, {term(S, Rational(1), {{"cJ", 1}, {"sJ", -1}}), term(S, Rational(-1), {{"cJ", 1}, {"sJ", 1}})}));
  // cI^2 sI^-2 = sI^-2 - 1
  EXPECT_EQ(series_of(S, {term(S, Rational(1), {{"cI", 2}, {"sI", -2}})}),
            series_of(S, {term(S, Rational(1), {{"sI", -2}}), term(S, Rational(-1))}));
  // sI^4 = 1 - 2 cI^2 + cI^4, times other factors and a trig part.
  EXPECT_EQ(series_of(S, {term(S, Rational(3), {{"M", 2}, {"sI", 4}}, {1, 0, 1}, true)}),
            series_of(S, {term(S, Rational(3), {{"M", 2}}, {1, 0, 1}, true),
                          term(S, Rational(-6), {{"M", 2}, {"cI", 2}}, {1, 0, 1}, true),
                          term(S, Rational(3), {{"M", 2}, {"cI", 4}}, {1, 0, 1}, true)}));
  // Everything mathematically zero through c^2 + s^2 = 1 is empty.
  EXPECT_TRUE(series_of(S, {term(S, Rational(1), {{"cJ", 2}, {"sJ", -1}}), term(S, Rational(1), {{"sJ", 1}}),
                            term(S, Rational(-1), {{"sJ", -1}})})
                  .is_zero());
  EXPECT_TRUE(series_of(S, {term(S, Rational(1), {{"cI", 2}}), term(S, Rational(1), {{"sI", 2}}), term(S, Rational(-1))})
                  .is_zero());
  EXPECT_TRUE(series_of(S, {term(S, Rational(1), {{"cJ", 4}, {"sJ", -3}}), term(S, Rational(2), {{"cJ", 2}, {"sJ", -1}}),
                            term(S, Rational(1), {{"sJ", 1}}), term(S, Rational(-1), {{"sJ", -3}})})
                  .is_zero());  // sJ^-3 (cJ^2 + sJ^2)^2 - sJ^-3
}

TEST_F(SeriesTest, InvalidTermsThrow) {
  EXPECT_THROW(series_of(S, {term(S, Rational(1), {{"cJ", -1}})}), std::domain_error);
  TermSpec too_long{Rational(1), std::vector<int>(S->symbol_count() + 1, 0), false, {}};
  EXPECT_THROW(series_of(S, {too_long}), std::invalid_argument);
  TermSpec too_many_angles{Rational(1), {}, false, std::vector<int>(S->angle_count() + 1, 0)};
  EXPECT_THROW(series_of(S, {too_many_angles}), std::invalid_argument);
  EXPECT_THROW(Series::symbol(S, "nope"), std::invalid_argument);
  EXPECT_THROW(Series(SymbolSetPtr{}), std::invalid_argument);
}

TEST_F(SeriesTest, RandomSeriesAreCanonical) {
  for (unsigned seed = 0; seed < 200; ++seed) {
    RandomSeries gen(seed);
    RandomSeriesOptions o;
    o.terms = 12;
    o.max_circle_power = 5;
    const Series f = gen(o);
    ASSERT_EQ(normal_form_violation(f), "") << "seed " << seed;
    // Unpacking and rebuilding reproduces the series.
    std::vector<TermSpec> specs;
    for (const auto& t : f.terms()) specs.push_back(f.unpack(t));
    ASSERT_EQ(Series(S, specs), f);
    for (const auto& t : f.terms()) ASSERT_EQ(f.coefficient(t.key), t.coef);
  }
}

TEST_F(SeriesTest, CoefficientLookup) {
  const Series f = series_of(S, {term(S, Rational(2, 3), {{"M", 1}}, {0, 1}), term(S, Rational(-5), {}, {1})});
  ASSERT_EQ(f.size(), 2u);
  Key absent = f.terms()[0].key;
  absent.trig ^= 1;  // the sine of the same argument is not a term
  EXPECT_TRUE(f.coefficient(absent).is_zero());
  EXPECT_EQ(f.coefficient(f.terms()[1].key), f.terms()[1].coef);
}

TEST_F(SeriesTest, AdditiveGroupLaws) {
  for (unsigned seed = 0; seed < 100; ++seed) {
    RandomSeries gen(1000 + seed);
    const Series a = gen(), b = gen(), c = gen();
    ASSERT_EQ(a + b, b + a);
    ASSERT_EQ((a + b) + c, a + (b + c));
    ASSERT_TRUE((a + (-a)).is_zero());
    ASSERT_TRUE((a - a).is_zero());
    ASSERT_EQ(a - b, a + (-b));
    ASSERT_EQ(a + zero, a);
    ASSERT_EQ(-(-a), a);
    ASSERT_EQ(a * Rational(2), a + a);
    ASSERT_EQ(a / Rational(2) + a / Rational(2), a);
    ASSERT_TRUE((a * Rational(0)).is_zero());
    ASSERT_EQ(normal_form_violation(a + b), "");
    ASSERT_EQ(normal_form_violation(a - b), "");
    Series acc = a;
    acc += b;
    acc -= c;
    ASSERT_EQ(acc, a + b - c);
    // In place with itself (the sum takes its left operand's terms), with GMP-held
    // coefficients too.
    const Rational big(mpq_class((mpz_class(1) << 90) + 1, 7));
    for (const Series& x : {a, a * big}) {
      Series twice = x;
      twice += twice;
      ASSERT_EQ(twice, x * Rational(2));
      twice -= twice;
      ASSERT_TRUE(twice.is_zero());
    }
  }
  EXPECT_THROW(one / Rational(0), std::domain_error);
}

TEST_F(SeriesTest, RingAxioms) {
  RandomSeriesOptions o;
  o.terms = 6;
  for (unsigned seed = 0; seed < 40; ++seed) {
    RandomSeries gen(2000 + seed);
    const Series a = gen(o), b = gen(o), c = gen(o);
    const Series ab = a * b;
    ASSERT_EQ(normal_form_violation(ab), "") << "seed " << seed;
    ASSERT_EQ(ab, b * a) << "seed " << seed;
    ASSERT_EQ(ab * c, a * (b * c)) << "seed " << seed;
    ASSERT_EQ(a * (b + c), ab + a * c) << "seed " << seed;
    ASSERT_EQ((a - b) * c, a * c - b * c) << "seed " << seed;
    ASSERT_EQ(one * a, a);
    ASSERT_EQ(a * one, a);
    ASSERT_TRUE((a * zero).is_zero());
    ASSERT_TRUE((zero * a).is_zero());
    ASSERT_EQ(a * (-b), -ab);
    ASSERT_EQ((Rational(3, 4) * a) * b, Rational(3, 4) * ab);
    Series d = a;
    d *= b;
    ASSERT_EQ(d, ab);
  }
}

TEST_F(SeriesTest, PowerAgreesWithRepeatedMultiplication) {
  RandomSeriesOptions o;
  o.terms = 4;
  o.max_exponent = 2;
  o.max_circle_power = 2;
  for (unsigned seed = 0; seed < 20; ++seed) {
    RandomSeries gen(3000 + seed);
    const Series f = gen(o);
    Series expected = one;
    for (int k = 0; k <= 5; ++k) {
      ASSERT_EQ(pow(f, k), expected) << "seed " << seed << " k " << k;
      expected = expected * f;
    }
  }
  EXPECT_EQ(pow(zero, 0), one);
  EXPECT_TRUE(pow(zero, 3).is_zero());
}

TEST_F(SeriesTest, NegativePowersOfMonomials) {
  // (3/2 M^2 n sJ^-1)^-2 = 4/9 M^-4 n^-2 sJ^2 = 4/9 M^-4 n^-2 (1 - cJ^2)
  const Series f = series_of(S, {term(S, Rational(3, 2), {{"M", 2}, {"n", 1}, {"sJ", -1}})});
  const Series expected = series_of(S, {term(S, Rational(4, 9), {{"M", -4}, {"n", -2}}),
                                        term(S, Rational(-4, 9), {{"M", -4}, {"n", -2}, {"cJ", 2}})});
  EXPECT_EQ(pow(f, -2), expected);
  EXPECT_EQ(pow(f, -2) * pow(f, 2), one);
  EXPECT_EQ(pow(f, -1) * f, one);
  EXPECT_EQ(pow(num(-2, 3), -3), num(-27, 8));
  // Not a monomial, a trigonometric factor, or a negative power of a circle cosine.
  EXPECT_THROW(pow(sym("M") + one, -1), std::domain_error);
  const int m[] = {0, 1, 0};
  EXPECT_THROW(pow(Series::cosine(S, m), -1), std::domain_error);
  EXPECT_THROW(pow(sym("cJ"), -1), std::domain_error);
  EXPECT_THROW(pow(zero, -1), std::domain_error);
}

TEST_F(SeriesTest, MultiplyAndDivideByMonomialAreInverse) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> e(-3, 3);
  for (unsigned seed = 0; seed < 100; ++seed) {
    RandomSeries gen(4000 + seed);
    const Series f = gen();
    std::vector<int> m(S->symbol_count(), 0);
    for (const char* name : {"M", "n", "kappa", "a1", "a3", "sI", "sJ"}) m[S->symbol_index(name)] = e(rng);
    const Series g = multiply_by_monomial(f, m);
    ASSERT_EQ(normal_form_violation(g), "");
    ASSERT_EQ(divide_by_monomial(g, m), f) << "seed " << seed;
    ASSERT_EQ(multiply_by_monomial(divide_by_monomial(f, m), m), f) << "seed " << seed;
    // Multiplying by the monomial as a series gives the same.
    ASSERT_EQ(g, f * Series(S, std::vector<TermSpec>{TermSpec{Rational(1), m, false, {}}})) << "seed " << seed;
    // A monomial free of the circle pairs (the frequency of a homological equation) shifts
    // the keys in place; with them the terms are reduced again.
    std::vector<int> plain = m;
    plain[S->symbol_index("sI")] = plain[S->symbol_index("sJ")] = 0;
    const Series h = multiply_by_monomial(f, plain);
    ASSERT_EQ(normal_form_violation(h), "");
    ASSERT_EQ(h, f * Series(S, std::vector<TermSpec>{TermSpec{Rational(1), plain, false, {}}})) << "seed " << seed;
    ASSERT_EQ(divide_by_monomial(h, plain), f) << "seed " << seed;
    // Non-negative cosine powers can be multiplied in as well.
    std::vector<int> mc = m;
    mc[S->symbol_index("cJ")] = 2;
    ASSERT_EQ(multiply_by_monomial(f, mc), f * Series(S, std::vector<TermSpec>{TermSpec{Rational(1), mc, false, {}}}));
  }
  // Shorter exponent lists are padded; too long ones are rejected.
  const int just_m[] = {2};
  EXPECT_EQ(multiply_by_monomial(sym("n"), just_m), sym("M", 2) * sym("n"));
  std::vector<int> too_long(S->symbol_count() + 1, 0);
  EXPECT_THROW(multiply_by_monomial(one, too_long), std::invalid_argument);
}

TEST_F(SeriesTest, Truncate) {
  const std::size_t M = S->symbol_index("M");
  const Series f = num(1) + sym("M") + num(1, 2) * sym("M", 2) + sym("M", -1) * sym("kappa") + sym("M", 3) * sym("n");
  EXPECT_EQ(truncate(f, M, 1), num(1) + sym("M") + sym("M", -1) * sym("kappa"));
  EXPECT_EQ(truncate(f, M, -1), sym("M", -1) * sym("kappa"));
  EXPECT_EQ(truncate(f, M, 3), f);
  EXPECT_TRUE(truncate(f, M, -2).is_zero());
  EXPECT_THROW(truncate(f, S->symbol_count(), 0), std::invalid_argument);
  for (unsigned seed = 0; seed < 50; ++seed) {
    RandomSeries gen(5000 + seed);
    const Series g = gen();
    for (int k = -3; k <= 3; ++k) {
      const Series low = truncate(g, M, k), high = g - low;
      ASSERT_EQ(normal_form_violation(low), "");
      for (const auto& t : low.terms()) ASSERT_LE(low.unpack(t).exponents[M], k);
      for (const auto& t : high.terms()) ASSERT_GT(high.unpack(t).exponents[M], k);
    }
  }
}

TEST_F(SeriesTest, SymbolSetsMustAgree) {
  const auto other = SymbolSet::make({"x"}, {"t"});
  const Series x = Series::symbol(other, "x");
  EXPECT_THROW(sym("M") + x, std::invalid_argument);
  EXPECT_THROW(sym("M") - x, std::invalid_argument);
  EXPECT_THROW(sym("M") * x, std::invalid_argument);
  EXPECT_THROW(require_same_symbols(sym("M"), x), std::invalid_argument);
  EXPECT_FALSE(Series::constant(other, Rational(1)) == one);
  // A separately built but equal symbol set is compatible.
  const auto same = attitude::symbol_set();
  const Series m2 = Series::symbol(same, "M");
  EXPECT_EQ(m2 + sym("M"), sym("M") * Rational(2));
  EXPECT_EQ(m2, sym("M"));
}

TEST_F(SeriesTest, SymbolSetValidation) {
  EXPECT_THROW(SymbolSet({"x", "x"}, {}), std::invalid_argument);
  EXPECT_THROW(SymbolSet({"x"}, {"x"}), std::invalid_argument);
  EXPECT_THROW(SymbolSet({""}, {}), std::invalid_argument);
  EXPECT_THROW(SymbolSet({"c", "s"}, {}, {{"c", "t"}}), std::invalid_argument);
  EXPECT_THROW(SymbolSet({"c", "s"}, {}, {{"c", "c"}}), std::invalid_argument);
  EXPECT_THROW(SymbolSet({"c", "s", "d"}, {}, {{"c", "s"}, {"d", "s"}}), std::invalid_argument);
  std::vector<std::string> many_symbols, many_angles;
  for (std::size_t i = 0; i <= kMaxSymbols; ++i) many_symbols.emplace_back(1, static_cast<char>('a' + i));
  for (std::size_t i = 0; i <= kMaxAngles; ++i) many_angles.emplace_back(1, static_cast<char>('A' + i));
  EXPECT_THROW(SymbolSet(many_symbols, {}), std::invalid_argument);
  EXPECT_THROW(SymbolSet({}, many_angles), std::invalid_argument);
  many_symbols.pop_back();
  many_angles.pop_back();
  EXPECT_NO_THROW(SymbolSet(many_symbols, many_angles));
  const SymbolSet ok({"c", "s", "x"}, {"t"}, {{"c", "s"}});
  EXPECT_EQ(ok.circle_of(1)->cos_index, 0u);
  EXPECT_FALSE(ok.circle_of(2).has_value());
  EXPECT_EQ(ok.symbol_index("x"), 2u);
  EXPECT_THROW(ok.angle_index("x"), std::invalid_argument);
}

}  // namespace
