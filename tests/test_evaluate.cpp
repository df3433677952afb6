// Evaluation: numerically in several floating types and exactly at Pythagorean points.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/attitude.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;
using namespace deprit::testing;
using Big = boost::multiprecision::cpp_bin_float_50;

class EvaluateTest : public ::testing::Test {
 protected:
  SymbolSetPtr S = attitude::symbol_set();
  std::size_t iM = S->symbol_index("M"), ikappa = S->symbol_index("kappa"), isJ = S->symbol_index("sJ"),
              icJ = S->symbol_index("cJ"), icI = S->symbol_index("cI"), isI = S->symbol_index("sI");
  std::vector<double> unit_symbols() const {
    std::vector<double> v(S->symbol_count(), 1.0);
    v[isI] = 0.0;  // (cI, sI) = (1, 0), (cJ, sJ) = (1, 0): on the circle
    v[isJ] = 0.0;
    return v;
  }
  ExactPoint exact_point() const {
    ExactPoint p;
    p.symbols.assign(S->symbol_count(), Rational(1));
    p.symbols[iM] = Rational(3, 2);
    p.symbols[icI] = Rational(3, 5);
    p.symbols[isI] = Rational(4, 5);
    p.symbols[icJ] = Rational(5, 13);
    p.symbols[isJ] = Rational(12, 13);
    p.angles = {{Rational(3, 5), Rational(4, 5)}, {Rational(5, 13), Rational(12, 13)}, {Rational(8, 17), Rational(15, 17)}};
    return p;
  }
};

TEST_F(EvaluateTest, HandValues) {
  // 3/2 M^2 cos(ell - 2 mu) - 1/3 kappa sin(2 nu) + 5 at M = 2, kappa = -3
  const Series f = series_of(S, {term(S, Rational(3, 2), {{"M", 2}}, {1, -2, 0}),
                                 term(S, Rational(-1, 3), {{"kappa", 1}}, {0, 0, 2}, true), term(S, Rational(5))});
  std::vector<double> x = unit_symbols();
  x[iM] = 2.0;
  x[ikappa] = -3.0;
  const std::vector<double> th = {0.3, 0.1, -0.7};
  EXPECT_NEAR(evaluate<double>(f, x, th), 6 * std::cos(0.3 - 0.2) + std::sin(-1.4) + 5, 1e-14);
  // M^-3 sJ^-1 at M = 2, sJ = 0.5.
  std::vector<double> y = unit_symbols();
  y[iM] = 2.0;
  y[icJ] = std::sqrt(0.75);
  y[isJ] = 0.5;
  EXPECT_NEAR(evaluate<double>(series_of(S, {term(S, Rational(1), {{"M", -3}, {"sJ", -1}})}), y, th), 0.25, 1e-15);
  EXPECT_EQ(evaluate<double>(Series(S), x, th), 0.0);
}

TEST_F(EvaluateTest, NonFiniteInputThrows) {
  const Series f = Series::symbol(S, "M") + Series::constant(S, Rational(1));
  const std::vector<double> th = {0.1, 0.2, 0.3};
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    std::vector<double> x = unit_symbols();
    x[iM] = bad;
    EXPECT_THROW(evaluate<double>(f, x, th), std::domain_error);
    // Even when the symbol does not appear in the series.
    x = unit_symbols();
    x[ikappa] = bad;
    EXPECT_THROW(evaluate<double>(f, x, th), std::domain_error);
    std::vector<double> bad_angles = th;
    bad_angles[2] = bad;
    EXPECT_THROW(evaluate<double>(f, unit_symbols(), bad_angles), std::domain_error);
    std::vector<long double> xl(S->symbol_count(), 1.0L), tl = {0.1L, static_cast<long double>(bad), 0.3L};
    EXPECT_THROW(evaluate<long double>(f, xl, tl), std::domain_error);
  }
  std::vector<Big> xb(S->symbol_count(), Big(1)), tb = {Big(0), Big(0), Big(0)};
  xb[0] = std::numeric_limits<Big>::quiet_NaN();
  EXPECT_THROW(evaluate<Big>(f, xb, tb), std::domain_error);
}

TEST_F(EvaluateTest, ZeroToANegativePowerThrows) {
  const std::vector<double> th = {0.1, 0.2, 0.3};
  std::vector<double> x = unit_symbols();
  x[iM] = 0.0;
  EXPECT_THROW(evaluate<double>(Series::symbol(S, "M", -1), x, th), std::domain_error);
  EXPECT_EQ(evaluate<double>(Series::symbol(S, "M", 2), x, th), 0.0);
  // sJ = 0 with sJ^-1.
  EXPECT_THROW(evaluate<double>(Series::symbol(S, "sJ", -1), unit_symbols(), th), std::domain_error);
  ExactPoint p = exact_point();
  p.symbols[iM] = Rational(0);
  EXPECT_THROW(evaluate_exact_at(Series::symbol(S, "M", -2), p), std::domain_error);
  EXPECT_TRUE(evaluate_exact_at(Series::symbol(S, "M", 2), p).is_zero());
}

TEST_F(EvaluateTest, WrongNumberOfValuesThrows) {
  const Series f = Series::symbol(S, "M");
  EXPECT_THROW(evaluate<double>(f, std::vector<double>(3, 1.0), std::vector<double>(3, 0.0)), std::invalid_argument);
  EXPECT_THROW(evaluate<double>(f, unit_symbols(), std::vector<double>(2, 0.0)), std::invalid_argument);
  ExactPoint p = exact_point();
  p.angles.pop_back();
  EXPECT_THROW(evaluate_exact_at(f, p), std::invalid_argument);
}

TEST_F(EvaluateTest, FloatingTypesAgree) {
  for (unsigned seed = 0; seed < 100; ++seed) {
    RandomSeries gen(10 + seed);
    const Series f = gen();
    const Point p = random_point(gen);
    const std::vector<long double> xl(p.symbols.begin(), p.symbols.end()), tl(p.angles.begin(), p.angles.end());
    const std::vector<Big> xb(p.symbols.begin(), p.symbols.end()), tb(p.angles.begin(), p.angles.end());
    const double d = evaluate_at(f, p);
    const long double l = evaluate<long double>(f, xl, tl);
    const Big b = evaluate<Big>(f, xb, tb);
    const double scale = magnitude(f, p);
    ASSERT_NEAR(d, static_cast<double>(b), 1e-13 * scale) << "seed " << seed;
    ASSERT_LE(std::abs(static_cast<double>(static_cast<Big>(l) - b)), 1e-16 * scale) << "seed " << seed;
  }
}

TEST_F(EvaluateTest, ColumnsGiveTheValuesPointByPoint) {
  RandomSeries gen(77);
  const Series f = gen();
  std::vector<Point> points;
  for (int k = 0; k < 20; ++k) points.push_back(random_point(gen));
  const std::size_t ns = S->symbol_count(), na = S->angle_count();
  std::vector<std::vector<double>> columns(ns + na);
  for (const Point& p : points) {
    for (std::size_t i = 0; i < ns; ++i) columns[i].push_back(p.symbols[i]);
    for (std::size_t j = 0; j < na; ++j) columns[ns + j].push_back(p.angles[j]);
  }
  std::vector<const double*> inputs;
  for (const auto& c : columns) inputs.push_back(c.data());
  std::vector<double> result(points.size());
  evaluate_columns(f, inputs, points.size(), result.data());
  for (std::size_t k = 0; k < points.size(); ++k)
    EXPECT_NEAR(result[k], evaluate_at(f, points[k]), 1e-13 * magnitude(f, points[k])) << k;
  inputs.pop_back();
  EXPECT_THROW(evaluate_columns(f, inputs, points.size(), result.data()), std::invalid_argument);
}

TEST_F(EvaluateTest, BigCoefficientsWithinDoubleRange) {
  const Rational q(mpq_class((mpz_class(1) << 100) + 1, mpz_class(3)));
  const std::vector<double> th = {0, 0, 0};
  EXPECT_NEAR(evaluate<double>(Series::constant(S, q), unit_symbols(), th), q.to_double(), 1e-15 * q.to_double());
  const Rational tiny(mpq_class(mpz_class(1), (mpz_class(1) << 200) + 1));
  EXPECT_NEAR(evaluate<double>(Series::constant(S, tiny), unit_symbols(), th), std::ldexp(1.0, -200), 1e-15 * std::ldexp(1.0, -200));
  const std::vector<Big> xb(S->symbol_count(), Big(1)), tb(3, Big(0));
  std::vector<Big> xbc = xb;
  xbc[isI] = 0;
  xbc[isJ] = 0;
  const Big value = evaluate<Big>(Series::constant(S, q), xbc, tb);
  EXPECT_EQ(value, (Big(1) * pow(Big(2), 100) + 1) / 3);
}

TEST_F(EvaluateTest, BigNumeratorAndDenominatorBeyondDoubleRange) {
  mpz_class p400, p5000;
  mpz_ui_pow_ui(p400.get_mpz_t(), 10, 400);
  mpz_ui_pow_ui(p5000.get_mpz_t(), 10, 5000);
  const std::vector<double> th = {0, 0, 0};
  const Series a = Series::constant(S, Rational(mpq_class(p400 + 1, p400)));
  EXPECT_NEAR(evaluate<double>(a, unit_symbols(), th), 1.0, 1e-15);
  const Series b = Series::constant(S, Rational(mpq_class(p5000 + 1, p5000)));
  const std::vector<long double> xl(S->symbol_count(), 1.0L), tl(3, 0.0L);
  EXPECT_NEAR(static_cast<double>(evaluate<long double>(b, xl, tl)), 1.0, 1e-15);
}

TEST_F(EvaluateTest, ExactHandValues) {
  const ExactPoint p = exact_point();  // ell = (3/5, 4/5), mu = (5/13, 12/13), nu = (8/17, 15/17)
  auto value = [&](const std::vector<TermSpec>& t) { return evaluate_exact_at(series_of(S, t), p); };
  EXPECT_EQ(value({term(S, Rational(1), {}, {2})}), Rational(-7, 25));               // cos 2ell = c^2 - s^2
  EXPECT_EQ(value({term(S, Rational(1), {}, {1, 1}, true)}), Rational(56, 65));     // sin(ell + mu)
  EXPECT_EQ(value({term(S, Rational(1), {}, {1, -1})}), Rational(63, 65));          // cos(ell - mu)
  EXPECT_EQ(value({term(S, Rational(1), {}, {3}, true)}), Rational(44, 125));       // 3s - 4s^3
  EXPECT_EQ(value({term(S, Rational(1), {}, {3})}), Rational(-117, 125));           // 4c^3 - 3c
  EXPECT_EQ(value({term(S, Rational(1), {}, {-1, 2}, true)}), Rational(836, 845));  // sin(2mu - ell)
  EXPECT_EQ(value({term(S, Rational(1), {}, {0, 0, -1}, true)}), Rational(-15, 17));  // sin(-nu)
  EXPECT_EQ(value({term(S, Rational(2), {{"M", -2}, {"sJ", -1}})}), Rational(2 * 4 * 13, 9 * 12));
  EXPECT_EQ(value({term(S, Rational(1), {{"cI", 1}, {"sI", 1}}, {0, 1})}), Rational(3 * 4 * 5, 5 * 5 * 13));
}

TEST_F(EvaluateTest, ExactRejectsPointsOffTheCircle) {
  const Series f = Series::symbol(S, "M");
  ExactPoint p = exact_point();
  p.angles[1] = {Rational(1, 2), Rational(1, 2)};
  EXPECT_THROW(evaluate_exact_at(f, p), std::domain_error);
  p = exact_point();
  p.angles[0] = {Rational(3, 5), Rational(-3, 5)};
  EXPECT_THROW(evaluate_exact_at(f, p), std::domain_error);
  p = exact_point();
  p.symbols[icJ] = Rational(1, 2);  // (1/2, 12/13)
  EXPECT_THROW(evaluate_exact_at(f, p), std::domain_error);
  p = exact_point();
  p.symbols[isI] = Rational(-4, 5);  // (3/5, -4/5) is on the circle
  EXPECT_NO_THROW(evaluate_exact_at(f, p));
}

TEST_F(EvaluateTest, ExactAgreesWithFloatingPoint) {
  for (unsigned seed = 0; seed < 100; ++seed) {
    RandomSeries gen(200 + seed);
    const Series f = gen();
    const ExactPoint p = random_exact_point(gen);
    const Point q = p.as_double();
    ASSERT_NEAR(evaluate_exact_at(f, p).to_double(), evaluate_at(f, q), 1e-12 * magnitude(f, q)) << "seed " << seed;
  }
}

}  // namespace

namespace {
using namespace deprit;

TEST(SeriesEvaluator, AgreesWithExactEvaluationAtPythagoreanPoints) {
  // The batch evaluator (power tables, Chebyshev multiples) against evaluate_exact, where
  // the angles are given by exact cosines and sines: cos θ = 3/5 is θ = acos(3/5).
  const SymbolSetPtr S = attitude::symbol_set();
  deprit::testing::RandomSeries random(77, S);
  std::vector<Series> series;
  for (int i = 0; i < 6; ++i) series.push_back(random());
  std::vector<const Series*> pointers;
  for (const auto& s : series) pointers.push_back(&s);
  const SeriesEvaluator<long double> batch(pointers);
  std::vector<Rational> xq(S->symbol_count(), Rational(2, 3));
  xq[S->symbol_index("cI")] = Rational(3, 5);
  xq[S->symbol_index("sI")] = Rational(4, 5);
  xq[S->symbol_index("cJ")] = Rational(-5, 13);
  xq[S->symbol_index("sJ")] = Rational(12, 13);
  const std::vector<RationalAngle> aq = {{Rational(3, 5), Rational(4, 5)}, {Rational(8, 17), Rational(-15, 17)},
                                         {Rational(-7, 25), Rational(24, 25)}};
  std::vector<long double> x, a;
  for (const auto& q : xq) x.push_back(static_cast<long double>(q.to_double()));
  for (const auto& q : aq) a.push_back(std::atan2(static_cast<long double>(q.sin.to_double()), static_cast<long double>(q.cos.to_double())));
  const auto values = batch(x, a);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const double exact = evaluate_exact(series[i], xq, aq).to_double();
    EXPECT_NEAR(static_cast<double>(values[i]), exact, 1e-12 * (1 + std::fabs(exact))) << i;
  }
  EXPECT_THROW(batch(std::vector<long double>(S->symbol_count(), NAN), a), std::domain_error);
}

}  // namespace
