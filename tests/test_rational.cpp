// Rational: normalisation, the small/big representation boundary, arithmetic against GMP's
// mpq_class as an oracle, parsing and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "deprit/kernel/rational.hpp"

namespace deprit {
inline void PrintTo(const Rational& q, std::ostream* os) { *os << q.to_string(); }
}  // namespace deprit

namespace {
using deprit::int128;
using deprit::Rational;

constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();

mpz_class z(const char* decimal) { return mpz_class(decimal, 10); }

// The documented representation: lowest terms, positive denominator, inline ("small")
// exactly when numerator and denominator lie in [-(2^63 - 1), 2^63 - 1].
::testing::AssertionResult Matches(const Rational& r, mpq_class q) {
  q.canonicalize();
  const mpz_class lim(z("9223372036854775807"));
  const bool should_be_small = abs(q.get_num()) <= lim && q.get_den() <= lim;
  if (r.to_mpq() != q) return ::testing::AssertionFailure() << r.to_string() << " != " << q.get_str();
  if (r.numerator() != q.get_num() || r.denominator() != q.get_den())
    return ::testing::AssertionFailure() << "numerator/denominator of " << q.get_str();
  if (r.is_small() != should_be_small)
    return ::testing::AssertionFailure() << q.get_str() << ": is_small() = " << r.is_small();
  if (r.is_small() && (mpz_class(static_cast<long>(r.small_num())) != q.get_num() ||
                       mpz_class(static_cast<long>(r.small_den())) != q.get_den()))
    return ::testing::AssertionFailure() << q.get_str() << ": small_num/small_den";
  if (r.sign() != sgn(q)) return ::testing::AssertionFailure() << q.get_str() << ": sign";
  if (r.is_zero() != (q == 0) || r.is_one() != (q == 1) || r.is_integer() != (q.get_den() == 1))
    return ::testing::AssertionFailure() << q.get_str() << ": is_zero/is_one/is_integer";
  if (r.to_string() != q.get_str()) return ::testing::AssertionFailure() << r.to_string() << " vs " << q.get_str();
  const double d = q.get_d();
  const bool moderate = mpz_sizeinbase(q.get_num().get_mpz_t(), 2) < 1000 && mpz_sizeinbase(q.get_den().get_mpz_t(), 2) < 1000;
  if (moderate && std::abs(r.to_double() - d) > 1e-15 * std::abs(d))
    return ::testing::AssertionFailure() << q.get_str() << ": to_double " << r.to_double() << " vs " << d;
  return ::testing::AssertionSuccess();
}

// Random integers of very different sizes, including the ones next to the int64 limits.
class IntegerSource {
 public:
  explicit IntegerSource(unsigned seed) : rng_(seed), gmp_(gmp_randinit_default) { gmp_.seed(seed); }
  mpz_class operator()() {
    mpz_class v;
    switch (pick(0, 5)) {
      case 0: v = pick(0, 12); break;
      case 1: v = z("9223372036854775807") - pick(0, 3); break;  // at the small limit
      case 2: v = gmp_.get_z_bits(pick(1, 62)); break;
      case 3: v = gmp_.get_z_bits(pick(63, 66)); break;         // just beyond int64
      case 4: v = gmp_.get_z_bits(pick(67, 130)); break;
      default: v = gmp_.get_z_bits(pick(131, 400)); break;       // huge
    }
    return pick(0, 1) ? mpz_class(-v) : v;
  }
  mpz_class nonzero() {
    mpz_class v;
    do v = (*this)();
    while (v == 0);
    return v;
  }
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

 private:
  std::mt19937 rng_;
  gmp_randclass gmp_;
};

TEST(Rational, NormalisesSignAndLowestTerms) {
  const Rational a(6, -4);
  EXPECT_TRUE(a.is_small());
  EXPECT_EQ(a.small_num(), -3);
  EXPECT_EQ(a.small_den(), 2);
  EXPECT_EQ(a.to_string(), "-3/2");

  const Rational b(-10, -15);
  EXPECT_EQ(b.small_num(), 2);
  EXPECT_EQ(b.small_den(), 3);

  const Rational zero(0, -7);
  EXPECT_TRUE(zero.is_zero());
  EXPECT_EQ(zero.small_num(), 0);
  EXPECT_EQ(zero.small_den(), 1);
  EXPECT_EQ(zero, Rational(0));
  EXPECT_EQ(zero.to_string(), "0");

  EXPECT_TRUE(Rational(kMax, kMax).is_one());
  EXPECT_EQ(Rational(12, 4).to_string(), "3");
  EXPECT_TRUE(Rational(12, 4).is_integer());
  EXPECT_FALSE(Rational(12, 8).is_integer());
  EXPECT_EQ(Rational(-1, 3).sign(), -1);
  EXPECT_EQ(Rational(0).sign(), 0);
  EXPECT_EQ(Rational(1, 3).sign(), 1);
  EXPECT_EQ(Rational(2, 6), Rational(-1, -3));
}

TEST(Rational, BoundaryOfTheSmallRange) {
  EXPECT_TRUE(Matches(Rational(kMax), mpq_class(z("9223372036854775807"))));
  EXPECT_TRUE(Matches(Rational(-kMax), mpq_class(z("-9223372036854775807"))));
  // INT64_MIN as a numerator is outside the small range; halved it is inside.
  EXPECT_TRUE(Matches(Rational(kMin, 1), mpq_class(z("-9223372036854775808"))));
  EXPECT_TRUE(Matches(Rational(kMin, 2), mpq_class(z("-4611686018427387904"))));
  EXPECT_TRUE(Matches(Rational(kMin, -1), mpq_class(z("9223372036854775808"))));
  EXPECT_TRUE(Matches(Rational(1, kMin), mpq_class(z("-1"), z("9223372036854775808"))));
  EXPECT_TRUE(Matches(Rational(kMin, kMin), mpq_class(1)));
  // From 128-bit fractions.
  const int128 two100 = static_cast<int128>(1) << 100, two98 = static_cast<int128>(1) << 98;
  EXPECT_TRUE(Matches(Rational::fraction(two100, two98), mpq_class(4)));
  EXPECT_TRUE(Matches(Rational::fraction(-two100, 3), mpq_class(mpz_class(-1) << 100, mpz_class(3))));
  EXPECT_TRUE(Matches(Rational::fraction(3, -two100), mpq_class(mpz_class(-3), mpz_class(1) << 100)));
  EXPECT_TRUE(Matches(Rational::fraction(0, -two100), mpq_class(0)));
  // From mpq_class: a non-canonical input is canonicalised, fitting values become small.
  EXPECT_TRUE(Matches(Rational(mpq_class(z("-20"), z("-8"))), mpq_class(5, 2)));
  EXPECT_TRUE(Matches(Rational(mpq_class(mpz_class(1) << 200, mpz_class(1) << 199)), mpq_class(2)));
  EXPECT_TRUE(Matches(Rational(mpz_class(mpz_class(1) << 70)), mpq_class(mpz_class(1) << 70)));
}

TEST(Rational, SmallToBigAndBack) {
  const Rational m(kMax);
  Rational sq = m * m;
  EXPECT_FALSE(sq.is_small());
  EXPECT_TRUE(Matches(sq, mpq_class(z("85070591730234615847396907784232501249"))));
  Rational back = sq / m;
  EXPECT_TRUE(back.is_small());
  EXPECT_EQ(back, m);

  // Sums crossing the limit: 2^63 is big, 2^63 - 1 small again.
  Rational s = m + Rational(1);
  EXPECT_TRUE(Matches(s, mpq_class(z("9223372036854775808"))));
  s -= Rational(1);
  EXPECT_TRUE(s.is_small());
  EXPECT_EQ(s, m);
  // -(2^63 - 1) - 1 = INT64_MIN is big (outside the symmetric small range); +1 is small.
  Rational t = Rational(-kMax) - Rational(1);
  EXPECT_TRUE(Matches(t, mpq_class(z("-9223372036854775808"))));
  EXPECT_TRUE(Matches(-t, mpq_class(z("9223372036854775808"))));
  t += Rational(1);
  EXPECT_TRUE(t.is_small());
  EXPECT_EQ(t, Rational(-kMax));

  // Denominators: 1/(2^63-1) * 1/(2^63-2) is big; times (2^63-1) it is small again.
  Rational d = Rational(1, kMax) * Rational(1, kMax - 1);
  EXPECT_FALSE(d.is_small());
  d *= Rational(kMax);
  EXPECT_TRUE(Matches(d, mpq_class(mpz_class(1), z("9223372036854775806"))));

  // A big value minus itself is the small zero; a big value times zero too.
  Rational big = Rational(mpq_class(mpz_class(3) << 300, mpz_class(7)));
  Rational copy = big;
  EXPECT_TRUE((big - copy).is_zero());
  EXPECT_TRUE((big * Rational(0)).is_zero());
  EXPECT_TRUE((big / big).is_one());
  // Canonical representation means equality can compare representations.
  EXPECT_EQ(Rational(mpq_class(mpz_class(1) << 64, mpz_class(1) << 63)), Rational(2));
}

TEST(Rational, ArithmeticAgainstMpqOracle) {
  IntegerSource src(20240601);
  for (int iter = 0; iter < 1500; ++iter) {
    const mpq_class qa(src(), src.nonzero()), qb(src(), src.nonzero());
    mpq_class ca = qa, cb = qb;
    ca.canonicalize();
    cb.canonicalize();
    const Rational a(qa), b(qb);
    ASSERT_TRUE(Matches(a, ca));
    ASSERT_TRUE(Matches(b, cb));
    ASSERT_TRUE(Matches(a + b, ca + cb)) << ca.get_str() << " + " << cb.get_str();
    ASSERT_TRUE(Matches(a - b, ca - cb)) << ca.get_str() << " - " << cb.get_str();
    ASSERT_TRUE(Matches(a * b, ca * cb)) << ca.get_str() << " * " << cb.get_str();
    ASSERT_TRUE(Matches(-a, mpq_class(-ca)));
    if (cb != 0) {
      ASSERT_TRUE(Matches(a / b, ca / cb)) << ca.get_str() << " / " << cb.get_str();
    }
    Rational acc = a;
    acc += b;
    acc *= b;
    acc -= a;
    ASSERT_TRUE(Matches(acc, (ca + cb) * cb - ca));
    ASSERT_EQ(a == b, ca == cb);
    ASSERT_EQ(a < b, ca < cb) << ca.get_str() << " < " << cb.get_str();
    ASSERT_EQ(b < a, cb < ca);
    ASSERT_EQ(a, Rational(ca));  // equal values, equal representations
  }
}

TEST(Rational, FractionsOfWideIntegersAgainstMpq) {
  // Rational::fraction(n, d) reduces by gcd(n, d): for a denominator below 2^63 (the common
  // denominator of a product) by one 128-bit remainder and a binary gcd, otherwise by
  // Euclid's 128-bit algorithm. Numerators of up to 126 bits, denominators with shared
  // powers of 2, 3, 5, 7 and of either size.
  std::mt19937_64 rng(2026121501);
  auto to_mpz = [](int128 v) {
    const bool negative = v < 0;
    const deprit::uint128 m = negative ? deprit::uint128(0) - static_cast<deprit::uint128>(v) : static_cast<deprit::uint128>(v);
    mpz_class z = mpz_class(static_cast<unsigned long>(m >> 64));
    z <<= 64;
    z += static_cast<unsigned long>(static_cast<std::uint64_t>(m));
    return negative ? mpz_class(-z) : z;
  };
  for (int iter = 0; iter < 3000; ++iter) {
    // common <= 2^3 3^3 5^3 7^3 < 2^24; n < 2^64 · 2^38 · 2^24 and d likewise, below 2^126.
    int128 common = 1;
    for (int p : {2, 3, 5, 7})
      for (int k = static_cast<int>(rng() % 4); k > 0; --k) common *= p;
    const int shift_n = static_cast<int>(rng() % 39), shift_d = static_cast<int>(rng() % (iter % 2 ? 10 : 39));
    int128 n = static_cast<int128>(rng() >> (rng() % 60)) << shift_n;
    n = n * common;
    if (rng() % 2) n = -n;
    int128 d = static_cast<int128>((rng() >> (rng() % 63)) | 1) << shift_d;
    d = d * common;
    if (rng() % 7 == 0) d = -d;
    if (rng() % 11 == 0) n = 0;
    mpq_class expected(to_mpz(n), to_mpz(d));
    expected.canonicalize();
    ASSERT_TRUE(Matches(Rational::fraction(n, d), expected)) << expected.get_str();
  }
}

TEST(Rational, BigTimesSmallAgainstMpq) {
  // A GMP-held value times a small one is cancelled in place: against mpq, with results
  // that stay big, that come back to the small range, of either sign, and zero.
  const mpz_class two64 = mpz_class(1) << 64;
  const std::vector<mpq_class> bigs = {mpq_class(two64 + 1, 3), mpq_class(-(two64 * 3), 7), mpq_class(7, two64 - 1),
                                       mpq_class(two64 * 9, 5 * 7 * 11)};
  const std::vector<std::pair<std::int64_t, std::int64_t>> smalls = {
      {1, 1}, {-1, 1}, {0, 1}, {3, 1}, {7, 3}, {-35, 4}, {11, std::int64_t(1) << 62}, {INT64_MAX, 9}, {1, 3}};
  for (const auto& qb : bigs)
    for (const auto& [n, d] : smalls) {
      mpq_class q(qb);
      q.canonicalize();
      Rational a(q);
      ASSERT_FALSE(a.is_small());
      a *= Rational(n, d);
      mpq_class expected = q * mpq_class(mpz_class(std::to_string(n)), mpz_class(std::to_string(d)));
      expected.canonicalize();
      ASSERT_TRUE(Matches(a, expected)) << q.get_str() << " * " << n << "/" << d;
      ASSERT_EQ(a, Rational(expected));
    }
  // (2^64 + 1)/3 · 3/(2^64 + 1) would need a big factor; (3·2^62)/5 · 5/2^61 = 6 comes back.
  Rational r(mpq_class(mpz_class(3) * (mpz_class(1) << 62), 5));
  r *= Rational(5, std::int64_t(1) << 61);
  EXPECT_TRUE(r.is_small());
  EXPECT_EQ(r, Rational(6));
}

TEST(Rational, ToWideReadsValuesOfUpTo126Bits) {
  // Small values, GMP-held ones of up to 126 bits (either sign, numerator or denominator
  // the wide one), and none beyond.
  int128 n = 0, d = 0;
  ASSERT_TRUE(Rational(-7, 3).to_wide(n, d));
  EXPECT_TRUE(n == -7 && d == 3);
  for (int bits : {64, 65, 100, 126}) {
    const mpz_class big = (mpz_class(1) << (bits - 1)) + 12345;  // exactly `bits` bits, odd
    for (const mpq_class& q : {mpq_class(big, 3), mpq_class(-big, 7), mpq_class(5, big)}) {
      const Rational r(q);
      ASSERT_TRUE(r.to_wide(n, d)) << bits;
      EXPECT_TRUE(Rational::fraction(n, d) == r) << bits;
      EXPECT_TRUE(d > 0) << bits;
    }
  }
  const mpz_class too_big = (mpz_class(1) << 126) + 1;  // 127 bits
  EXPECT_FALSE(Rational(mpq_class(too_big, 3)).to_wide(n, d));
  EXPECT_FALSE(Rational(mpq_class(3, too_big)).to_wide(n, d));
}

TEST(Rational, SameDenominatorAndCancellingSums) {
  // Values with equal denominators and sums that cancel exactly (fast paths).
  IntegerSource src(77);
  for (int iter = 0; iter < 500; ++iter) {
    const mpz_class d = abs(src.nonzero());
    const mpq_class qa(src(), d), qb(src(), d);
    mpq_class ca = qa, cb = qb;
    ca.canonicalize();
    cb.canonicalize();
    const Rational a(ca), b(cb);
    ASSERT_TRUE(Matches(a + b, ca + cb));
    ASSERT_TRUE(Matches(a + (-a), mpq_class(0)));
    ASSERT_TRUE(Matches((a + b) - b, ca));
  }
}

TEST(Rational, PowerAgainstRepeatedMultiplication) {
  IntegerSource src(5);
  for (int iter = 0; iter < 200; ++iter) {
    mpz_class n = src(), d = src.nonzero();
    // Keep the bases moderate so that the powers stay reasonably sized.
    if (abs(n) > mpz_class(1) << 100) n >>= 200;
    if (abs(d) > mpz_class(1) << 100) d >>= 200;
    if (d == 0) d = 3;
    mpq_class q(n, d);
    q.canonicalize();
    const Rational r(q);
    const int e = src.pick(0, 9);
    mpq_class expected = 1;
    for (int i = 0; i < e; ++i) expected *= q;
    ASSERT_TRUE(Matches(pow(r, e), expected)) << q.get_str() << "^" << e;
    if (q != 0) {
      ASSERT_TRUE(Matches(pow(r, -e), mpq_class(1 / expected))) << q.get_str() << "^-" << e;
    }
  }
  EXPECT_EQ(pow(Rational(2, 3), -3), Rational(27, 8));
  EXPECT_EQ(pow(Rational(-2), 63), Rational(mpq_class(z("-9223372036854775808"))));
  EXPECT_TRUE(pow(Rational(0), 0).is_one());
  EXPECT_TRUE(pow(Rational(0), 3).is_zero());
}

TEST(Rational, ParseAcceptsIntegersAndFractions) {
  EXPECT_EQ(Rational::parse("7"), Rational(7));
  EXPECT_EQ(Rational::parse("-7"), Rational(-7));
  EXPECT_EQ(Rational::parse("0"), Rational(0));
  EXPECT_EQ(Rational::parse("-0"), Rational(0));
  EXPECT_EQ(Rational::parse("3/4"), Rational(3, 4));
  EXPECT_EQ(Rational::parse("-14/21"), Rational(-2, 3));
  EXPECT_EQ(Rational::parse("0/5"), Rational(0));
  EXPECT_EQ(Rational::parse("9223372036854775807"), Rational(kMax));
  EXPECT_TRUE(Matches(Rational::parse("-123456789012345678901234567890/4"),
                      mpq_class(z("-61728394506172839450617283945"), z("2"))));
  EXPECT_TRUE(Matches(Rational::parse("18446744073709551616/18446744073709551614"),
                      mpq_class(z("9223372036854775808"), z("9223372036854775807"))));
}

TEST(Rational, ParseReadsDecimalDigitsWithLeadingZeros) {
  EXPECT_EQ(Rational::parse("010"), Rational(10));
  EXPECT_EQ(Rational::parse("-007/010"), Rational(-7, 10));
  EXPECT_EQ(Rational::parse("09"), Rational(9));
}

TEST(Rational, ParseRejectsGarbage) {
  for (const char* bad : {"", "-", "/", "1/", "/2", "a", "1a", "1.5", " 1", "1 ", "+1", "1/-2", "--1", "1/2/3",
                          "1//2", "0x10", "1e5", "-/3", "½"})
    EXPECT_THROW(Rational::parse(bad), std::invalid_argument) << '"' << bad << '"';
  EXPECT_THROW(Rational::parse("1/0"), std::invalid_argument);
  EXPECT_THROW(Rational::parse("-5/0"), std::invalid_argument);
  EXPECT_THROW(Rational::parse("0/0"), std::invalid_argument);
}

TEST(Rational, DivisionByZeroThrows) {
  EXPECT_THROW(Rational(1, 0), std::domain_error);
  EXPECT_THROW(Rational::fraction(5, 0), std::domain_error);
  EXPECT_THROW(Rational(3) / Rational(0), std::domain_error);
  Rational big(mpq_class(mpz_class(1) << 100, mpz_class(3)));
  EXPECT_THROW(big / Rational(0), std::domain_error);
  Rational x(2, 5);
  EXPECT_THROW(x /= Rational(0), std::domain_error);
  EXPECT_THROW(pow(Rational(0), -1), std::domain_error);
  // Division by negative values keeps the denominator positive.
  EXPECT_TRUE(Matches(Rational(3, 7) / Rational(-9, 2), mpq_class(-2, 21)));
  EXPECT_TRUE(Matches(Rational(3, 7) / Rational(-kMax), mpq_class(mpz_class(-3), z("64563604257983430649"))));
}

TEST(Rational, CopyMoveAndSelfAssignmentKeepValues) {
  Rational big(mpq_class(mpz_class(5) << 200, mpz_class(11)));
  const Rational original = big;
  Rational copy;
  copy = big;
  EXPECT_EQ(copy, original);
  Rational& alias = copy;
  copy = alias;  // self-assignment
  EXPECT_EQ(copy, original);
  Rational moved = std::move(copy);
  EXPECT_EQ(moved, original);
  Rational small(3, 4);
  small = moved;
  EXPECT_EQ(small, original);
  moved = Rational(1, 2);
  EXPECT_EQ(moved, Rational(1, 2));
  EXPECT_EQ(big, original);
}

TEST(Rational, Int64MinFromTheIntegerConstructorIsCanonical) {
  // Regression: the implicit constructor used to store INT64_MIN inline (non-canonical:
  // unequal to Rational(INT64_MIN, 1), and negation overflowed).
  const Rational a(kMin);
  const Rational b(kMin, 1);
  EXPECT_FALSE(a.is_small());
  EXPECT_EQ(a, b);
  EXPECT_TRUE(Matches(-a, mpq_class(z("9223372036854775808"))));
}

}  // namespace
