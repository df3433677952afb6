#include "deprit/kernel/rational.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace deprit {

namespace {
using i128 = int128;
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();

// INT64_MIN is excluded from the small range so that negation never overflows.
bool fits(i128 v) { return v >= -static_cast<i128>(kMax) && v <= static_cast<i128>(kMax); }

// Binary gcd (Stein): shifts and subtractions instead of the divisions of Euclid's, which
// dominate the normalisation of the products' coefficients.
std::uint64_t binary_gcd(std::uint64_t a, std::uint64_t b) {
  if (a == 0) return b;
  if (b == 0) return a;
  const int shift = __builtin_ctzll(a | b);
  a >>= __builtin_ctzll(a);
  do {
    b >>= __builtin_ctzll(b);
    if (a > b) std::swap(a, b);
    b -= a;
  } while (b != 0);
  return a << shift;
}

i128 gcd128(i128 a, i128 b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  // One 128-bit remainder brings a 64-bit denominator (the common case) to a 64-bit gcd.
  if (b != 0 && (b >> 63) == 0) {
    if ((a >> 63) != 0) a %= b;
    return static_cast<i128>(binary_gcd(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b)));
  }
  while (b != 0) {
    i128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}

mpq_class small_mpq(std::int64_t n, std::int64_t d) {  // already in lowest terms, d > 0
  mpq_class q;
  mpq_set_si(q.get_mpq_t(), n, static_cast<unsigned long>(d));
  return q;
}

mpz_class to_mpz(i128 v) {
  bool neg = v < 0;
  uint128 u = neg ? static_cast<uint128>(-(v + 1)) + 1u
                                          : static_cast<uint128>(v);
  mpz_class hi(static_cast<unsigned long>(static_cast<std::uint64_t>(u >> 64)));
  mpz_class lo(static_cast<unsigned long>(static_cast<std::uint64_t>(u)));
  mpz_class r = (hi << 64) + lo;
  return neg ? mpz_class(-r) : r;
}
}  // namespace

Rational::Rational(std::int64_t n, std::int64_t d) {
  if (d == 0) throw std::domain_error("rational with zero denominator");
  *this = from_wide(n, d);
}

Rational::Rational(const mpq_class& q) {
  mpq_class c = q;
  c.canonicalize();
  set_from_mpq(std::move(c));
}

void Rational::set_from_mpq(mpq_class q) {
  delete big_;
  big_ = nullptr;
  const mpz_class& n = q.get_num();
  const mpz_class& d = q.get_den();
  if (n.fits_slong_p() && d.fits_slong_p() && n.get_si() != std::numeric_limits<long>::min()) {
    num_ = n.get_si();
    den_ = d.get_si();
  } else {
    num_ = 0;
    den_ = 1;
    big_ = new mpq_class(std::move(q));
  }
}

Rational Rational::from_wide(i128 n, i128 d) {
  if (fits(n) && fits(d) && d > 0) {
    // 64-bit gcd: several times cheaper than the 128-bit one.
    std::int64_t a = static_cast<std::int64_t>(n), b = static_cast<std::int64_t>(d);
    const auto g = static_cast<std::int64_t>(binary_gcd(static_cast<std::uint64_t>(a < 0 ? -a : a), static_cast<std::uint64_t>(b)));
    Rational r;
    r.num_ = a / g;
    r.den_ = a == 0 ? 1 : b / g;
    return r;
  }
  if (d < 0) {
    n = -n;
    d = -d;
  }
  i128 g = gcd128(n, d);
  if (g > 1) {
    n /= g;
    d /= g;
  }
  if (n == 0) d = 1;
  Rational r;
  if (fits(n) && fits(d)) {
    r.num_ = static_cast<std::int64_t>(n);
    r.den_ = static_cast<std::int64_t>(d);
  } else {
    r.big_ = new mpq_class(to_mpz(n), to_mpz(d));  // already coprime
  }
  return r;
}

Rational Rational::fraction(i128 n, i128 d) {
  if (d == 0) throw std::domain_error("rational with zero denominator");
  return from_wide(n, d);
}

Rational Rational::parse(std::string_view text) {
  auto fail = [&] { throw std::invalid_argument("expected a rational \"p\" or \"p/q\", got \"" + std::string(text) + "\""); };
  if (text.empty()) fail();
  auto valid_int = [](std::string_view s) {
    std::size_t i = (!s.empty() && s[0] == '-') ? 1 : 0;
    if (i == s.size()) return false;
    for (; i < s.size(); ++i)
      if (s[i] < '0' || s[i] > '9') return false;
    return true;
  };
  auto slash = text.find('/');
  std::string_view ns = text.substr(0, slash);
  std::string_view ds = slash == std::string_view::npos ? std::string_view("1") : text.substr(slash + 1);
  if (!valid_int(ns) || !valid_int(ds) || ds[0] == '-') fail();
  mpz_class n(std::string(ns), 10), d(std::string(ds), 10);  // base 10: GMP's default 0 reads "010" as octal
  if (d == 0) throw std::invalid_argument("rational \"" + std::string(text) + "\" has a zero denominator");
  mpq_class q(n, d);
  q.canonicalize();
  return Rational(q);
}

bool Rational::to_wide(i128& n, i128& d) const noexcept {
  if (!big_) {
    n = num_;
    d = den_;
    return true;
  }
  auto narrow = [](mpz_srcptr z, i128& v) {
    if (mpz_sizeinbase(z, 2) > 126) return false;
    const std::size_t limbs = mpz_size(z);  // GMP limbs are 64 bits on this platform
    static_assert(sizeof(mp_limb_t) == sizeof(std::uint64_t));
    uint128 m = limbs > 0 ? mpz_getlimbn(z, 0) : 0;
    if (limbs > 1) m |= static_cast<uint128>(mpz_getlimbn(z, 1)) << 64;
    v = mpz_sgn(z) < 0 ? -static_cast<i128>(m) : static_cast<i128>(m);
    return true;
  };
  return narrow(mpq_numref(big_->get_mpq_t()), n) && narrow(mpq_denref(big_->get_mpq_t()), d);
}

int Rational::sign() const noexcept {
  if (big_) return sgn(*big_);
  return (num_ > 0) - (num_ < 0);
}

mpq_class Rational::to_mpq() const {
  if (big_) return *big_;
  return mpq_class(mpz_class(static_cast<long>(num_)), mpz_class(static_cast<long>(den_)));
}
mpz_class Rational::numerator() const { return big_ ? big_->get_num() : mpz_class(static_cast<long>(num_)); }
mpz_class Rational::denominator() const { return big_ ? big_->get_den() : mpz_class(static_cast<long>(den_)); }

double Rational::to_double() const {
  if (big_) return big_->get_d();
  return static_cast<double>(num_) / static_cast<double>(den_);
}

std::string Rational::to_string() const {
  if (big_) return big_->get_str();
  return den_ == 1 ? std::to_string(num_) : std::to_string(num_) + "/" + std::to_string(den_);
}

Rational Rational::operator-() const {
  Rational r(*this);
  r.negate();
  return r;
}

void Rational::negate() noexcept {
  if (big_)
    mpq_neg(big_->get_mpq_t(), big_->get_mpq_t());
  else
    num_ = -num_;  // never INT64_MIN: small values exclude it
}

Rational& Rational::operator+=(const Rational& o) {
  if (!big_ && !o.big_) {
    if (den_ == o.den_) {
      *this = from_wide(static_cast<i128>(num_) + o.num_, den_);
    } else {
      *this = from_wide(static_cast<i128>(num_) * o.den_ + static_cast<i128>(o.num_) * den_,
                        static_cast<i128>(den_) * o.den_);
    }
    return *this;
  }
  add_big(o, +1);
  return *this;
}

Rational& Rational::operator-=(const Rational& o) {
  if (!big_ && !o.big_) return *this += -o;
  add_big(o, -1);
  return *this;
}

// this ± o with a GMP-held operand, in place in this one's mpq when it has one.
void Rational::add_big(const Rational& o, int sign) {
  if (!big_) {
    Rational sum = o;
    if (sign < 0) sum.negate();
    mpq_add(sum.big_->get_mpq_t(), sum.big_->get_mpq_t(), small_mpq(num_, den_).get_mpq_t());
    *this = std::move(sum);
  } else if (o.big_) {
    (sign > 0 ? mpq_add : mpq_sub)(big_->get_mpq_t(), big_->get_mpq_t(), o.big_->get_mpq_t());
  } else {
    (sign > 0 ? mpq_add : mpq_sub)(big_->get_mpq_t(), big_->get_mpq_t(), small_mpq(o.num_, o.den_).get_mpq_t());
  }
  shrink();
}

// Back to the machine words when the GMP-held value fits them.
void Rational::shrink() noexcept {
  mpz_srcptr n = mpq_numref(big_->get_mpq_t()), d = mpq_denref(big_->get_mpq_t());
  if (mpz_fits_slong_p(n) && mpz_fits_slong_p(d) && mpz_get_si(n) != std::numeric_limits<long>::min()) {
    num_ = mpz_get_si(n);
    den_ = mpz_get_si(d);
    delete big_;
    big_ = nullptr;
  }
}

Rational& Rational::operator*=(const Rational& o) {
  if (!big_ && !o.big_) {
    // Cross-cancel first so that the 128-bit products stay small.
    std::int64_t g1 = std::gcd(num_, o.den_), g2 = std::gcd(o.num_, den_);
    if (g1 == 0) g1 = 1;
    if (g2 == 0) g2 = 1;
    // Cross-cancelled factors of coprime pairs: the product is in lowest terms already.
    const i128 n = static_cast<i128>(num_ / g1) * (o.num_ / g2);
    const i128 d = static_cast<i128>(den_ / g2) * (o.den_ / g1);
    if (fits(n) && fits(d)) {
      num_ = static_cast<std::int64_t>(n);
      den_ = n == 0 ? 1 : static_cast<std::int64_t>(d);
    } else {
      *this = from_wide(n, d);
    }
    return *this;
  }
  if (big_ && !o.big_) {
    // In place, cross-cancelled by the small factor (a series scaled by a binomial, a
    // derivative's multiplier): no temporaries.
    if (o.num_ == 0) return *this = Rational();
    mpz_ptr n = mpq_numref(big_->get_mpq_t()), d = mpq_denref(big_->get_mpq_t());
    const auto on = static_cast<unsigned long>(o.num_ < 0 ? -o.num_ : o.num_);  // |INT64_MIN| is never small
    const auto od = static_cast<unsigned long>(o.den_);
    const unsigned long g1 = mpz_gcd_ui(nullptr, d, on), g2 = mpz_gcd_ui(nullptr, n, od);
    if (g2 > 1) mpz_divexact_ui(n, n, g2);
    mpz_mul_ui(n, n, on / g1);
    if (o.num_ < 0) mpz_neg(n, n);
    if (g1 > 1) mpz_divexact_ui(d, d, g1);
    mpz_mul_ui(d, d, od / g2);
    shrink();
    return *this;
  }
  set_from_mpq(to_mpq() * o.to_mpq());
  return *this;
}

Rational& Rational::operator/=(const Rational& o) {
  if (o.is_zero()) throw std::domain_error("division of a rational by zero");
  if (!o.big_) return *this *= Rational(o.den_ * (o.num_ < 0 ? -1 : 1), o.num_ < 0 ? -o.num_ : o.num_);
  set_from_mpq(to_mpq() / o.to_mpq());
  return *this;
}

bool operator==(const Rational& a, const Rational& b) noexcept {
  if (!a.big_ && !b.big_) return a.num_ == b.num_ && a.den_ == b.den_;
  if (a.big_ && b.big_) return *a.big_ == *b.big_;
  return false;  // canonical: a small and a big value are never equal
}

bool operator<(const Rational& a, const Rational& b) {
  if (!a.big_ && !b.big_)
    return static_cast<i128>(a.num_) * b.den_ < static_cast<i128>(b.num_) * a.den_;
  return a.to_mpq() < b.to_mpq();
}

Rational pow(const Rational& base, int exponent) {
  if (exponent < 0) {
    if (base.is_zero()) throw std::domain_error("zero raised to a negative power");
    return pow(Rational(1) / base, -exponent);
  }
  Rational result(1), b(base);
  for (unsigned e = static_cast<unsigned>(exponent); e != 0; e >>= 1) {
    if (e & 1u) result *= b;
    if (e > 1) b *= b;
  }
  return result;
}

}  // namespace deprit
