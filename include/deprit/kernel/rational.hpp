// Exact rational coefficients of Poisson series.
//
// A Rational is always in lowest terms with a positive denominator. Values whose
// numerator and denominator fit in 64 bits are held inline (the common case in
// perturbation theories, whose denominators are products of small primes); larger ones
// live in a GMP mpq_class. The representation is canonical: a value is small exactly
// when it fits, so equality can compare representations.
#pragma once

#include <cstdint>
#include <gmpxx.h>
#include <memory>
#include <string>
#include <string_view>

#include "deprit/kernel/int128.hpp"

namespace deprit {

class Rational {
 public:
  Rational() noexcept = default;
  // Implicit from integers is natural. INT64_MIN is outside the small range (see below).
  Rational(std::int64_t n) : num_(n) {  // NOLINT
    if (n == INT64_MIN) *this = Rational(mpq_class(mpz_class(std::to_string(n))));
  }
  Rational(std::int64_t n, std::int64_t d);       // throws std::domain_error if d == 0
  explicit Rational(const mpq_class& q);
  explicit Rational(const mpz_class& z) : Rational(mpq_class(z)) {}

  Rational(const Rational& o) : num_(o.num_), den_(o.den_), big_(o.big_ ? new mpq_class(*o.big_) : nullptr) {}
  Rational(Rational&& o) noexcept : num_(o.num_), den_(o.den_), big_(o.big_) { o.big_ = nullptr; }
  Rational& operator=(const Rational& o) {
    if (this != &o) *this = Rational(o);
    return *this;
  }
  Rational& operator=(Rational&& o) noexcept {
    std::swap(num_, o.num_);
    std::swap(den_, o.den_);
    std::swap(big_, o.big_);
    return *this;
  }
  ~Rational() { delete big_; }

  // n/d in lowest terms from 128-bit integers; throws std::domain_error if d == 0.
  static Rational fraction(int128 n, int128 d);

  // Parses "p" or "p/q" (optional leading '-'); throws std::invalid_argument otherwise.
  static Rational parse(std::string_view text);

  bool is_small() const noexcept { return big_ == nullptr; }
  bool is_zero() const noexcept { return big_ == nullptr && num_ == 0; }
  bool is_one() const noexcept { return big_ == nullptr && num_ == 1 && den_ == 1; }
  bool is_integer() const noexcept { return big_ ? big_->get_den() == 1 : den_ == 1; }
  int sign() const noexcept;
  // Valid only when is_small().
  std::int64_t small_num() const noexcept { return num_; }
  std::int64_t small_den() const noexcept { return den_; }

  // The value as n/d in lowest terms when both fit in 126 bits; false otherwise. No
  // allocation: the kernel's integer paths read even GMP-held values this way.
  bool to_wide(int128& n, int128& d) const noexcept;

  mpq_class to_mpq() const;
  mpz_class numerator() const;
  mpz_class denominator() const;
  double to_double() const;
  std::string to_string() const;  // "p" or "p/q", lowest terms

  Rational operator-() const;
  void negate() noexcept;  // in place: no allocation
  Rational& operator+=(const Rational& o);
  Rational& operator-=(const Rational& o);
  Rational& operator*=(const Rational& o);
  Rational& operator/=(const Rational& o);  // throws std::domain_error on division by zero
  friend Rational operator+(Rational a, const Rational& b) { return a += b; }
  friend Rational operator-(Rational a, const Rational& b) { return a -= b; }
  friend Rational operator*(Rational a, const Rational& b) { return a *= b; }
  friend Rational operator/(Rational a, const Rational& b) { return a /= b; }

  friend bool operator==(const Rational& a, const Rational& b) noexcept;
  friend bool operator<(const Rational& a, const Rational& b);

 private:
  // Builds from a (possibly unnormalised) 128-bit fraction, d != 0.
  static Rational from_wide(int128 n, int128 d);
  void set_from_mpq(mpq_class q);
  void add_big(const Rational& o, int sign);
  void shrink() noexcept;

  std::int64_t num_ = 0;
  std::int64_t den_ = 1;
  mpq_class* big_ = nullptr;  // owned; non-null iff the value does not fit in 64 bits
};

Rational pow(const Rational& base, int exponent);  // throws std::domain_error for 0^negative

}  // namespace deprit
