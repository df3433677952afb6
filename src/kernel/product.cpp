// The product of Poisson series, the kernel's hot spot.
//
// Each pair of terms gives two terms by the product formulas
//   cos a cos b = ½[cos(a−b) + cos(a+b)],   sin a sin b = ½[cos(a−b) − cos(a+b)],
//   sin a cos b = ½[sin(a+b) + sin(a−b)],   cos a sin b = ½[sin(a+b) − sin(a−b)],
// with monomials multiplied by adding packed words. The circle reduction is lazy: the
// products are accumulated with unreduced monomials and each distinct one is reduced
// once at the end (row by row in the grouped form), which is far cheaper than reducing
// each of the n·m pair products.
//
// Integer accumulation (after FLINT's small-value idea, and its fmpq_poly's common
// denominator): the operands are scaled to integer numerators over one common
// denominator, so the n·m inner loop is an integer multiply-accumulate — in 64-bit
// integers, redone in 128-bit, then 256-bit, then 384- or 512-bit integers when an
// overflow check fires or the numerators are too wide, and in GMP integers (mpz_addmul)
// beyond.
#include <algorithm>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif
#include <array>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "canonical.hpp"
#include "deprit/kernel/parallel.hpp"

namespace deprit {

namespace {
using i128 = int128;
using detail::Digits;
using detail::integer_numerators;
using detail::KeyMap;

struct Overflow {};

// The extreme exponents and multipliers of a series' terms.
struct Extremes {
  Digits lo{}, hi{};
  std::array<int, kMaxAngles> multiplier{};
};

// Each distinct packed word is unpacked once: a series has far fewer distinct words in
// each position (monomials in a few symbols, a few arguments) than terms. The terms are
// in key order — argument, then the monomial words — so repeats are mostly consecutive
// and are dropped as they come; the arguments come out distinct and need no sort.
Extremes extremes_of(const Series& s) {
  const auto& syms = *s.symbols();
  const std::size_t ns = syms.symbol_count(), na = syms.angle_count();
  Extremes x;
  std::array<std::vector<std::int64_t>, kMonomialWords + 1> words;
  auto push = [](std::vector<std::int64_t>& w, std::int64_t v) {
    if (w.empty() || w.back() != v) w.push_back(v);
  };
  for (const auto& t : s.terms()) {
    for (std::size_t w = 0; w < kMonomialWords; ++w) push(words[w], t.key.mono[w]);
    push(words[kMonomialWords], t.key.argument());
  }
  for (std::size_t w = 0; w < kMonomialWords; ++w)
    if (words[w].size() > 64) {  // below, sorting costs more than it saves
      std::sort(words[w].begin(), words[w].end());
      words[w].erase(std::unique(words[w].begin(), words[w].end()), words[w].end());
    }
  for (std::size_t w = 0; w < kMonomialWords; ++w)
    for (std::int64_t v : words[w]) {
      const auto d = unpack_word(v);
      for (std::size_t i = 0; i < kDigitsPerWord && w * kDigitsPerWord + i < ns; ++i) {
        x.lo[w * kDigitsPerWord + i] = std::min(x.lo[w * kDigitsPerWord + i], d[i]);
        x.hi[w * kDigitsPerWord + i] = std::max(x.hi[w * kDigitsPerWord + i], d[i]);
      }
    }
  for (std::int64_t v : words[kMonomialWords]) {
    const auto m = unpack_word(v);
    for (std::size_t j = 0; j < na; ++j) x.multiplier[j] = std::max(x.multiplier[j], std::abs(m[j]));
  }
  return x;
}

// Throws std::overflow_error when some exponent or multiplier of the product could
// leave the packed digit range.
void check_product_range(const SymbolSet& syms, const Extremes& a, const Extremes& b) {
  for (std::size_t i = 0; i < syms.symbol_count(); ++i)
    if (a.lo[i] + b.lo[i] < -kDigitMax || a.hi[i] + b.hi[i] > kDigitMax)
      throw std::overflow_error("product: exponent of '" + syms.symbols()[i] + "' would leave [-127, 127]");
  for (std::size_t j = 0; j < syms.angle_count(); ++j)
    if (a.multiplier[j] + b.multiplier[j] > kDigitMax)
      throw std::overflow_error("product: multiplier of '" + syms.angles()[j] + "' would leave [-127, 127]");
}

// The distinct operands of a sum, in the order they first appear.
std::vector<const Series*> distinct_operands(std::span<const ProductTerm> terms) {
  std::vector<const Series*> operands;
  for (const auto& t : terms)
    for (const Series* s : {t.a, t.b})
      if (std::find(operands.begin(), operands.end(), s) == operands.end()) operands.push_back(s);
  return operands;
}
std::size_t operand_index(const std::vector<const Series*>& operands, const Series* s) {
  return static_cast<std::size_t>(std::find(operands.begin(), operands.end(), s) - operands.begin());
}

// Below this many operand terms a second thread costs more than the work per operand (its
// extremes, its integer numerators) that it would share: about 30 ns a term on the reference
// host (docs/performance.md), against the region cost measured by the pool.
constexpr double kOperandTermNs = 30;
std::size_t parallel_operand_terms() {
  static const std::size_t n = parallel_min_units(kOperandTermNs);
  return n;
}
bool many_operand_terms(std::size_t terms) { return parallel_worth(terms, kOperandTermNs, parallel_operand_terms); }

// f(operand) for each operand, on all cores when they have many terms.
template <class R, class F>
std::vector<R> per_operand(const std::vector<const Series*>& operands, F&& f) {
  std::size_t terms = 0;
  for (const Series* s : operands) terms += s->size();
  std::vector<R> out(operands.size());
  parallel_for(operands.size(), !many_operand_terms(terms) ? 1 : hardware_threads(),
               [&](std::size_t i) { out[i] = f(*operands[i]); });
  return out;
}

// Calls add(key, sign) for the (up to) two terms of the product of keys a and b, with
// the unreduced monomial a.mono + b.mono.
template <class Add>
inline void pair_product(const Key& a, const Key& b, Add&& add) {
  Key k;
  k.mono[0] = a.mono[0] + b.mono[0];
  k.mono[1] = a.mono[1] + b.mono[1];
  const std::int64_t ta = a.argument(), tb = b.argument();
  const std::int64_t sum = ta + tb;
  std::int64_t diff = ta - tb;
  const bool flip = diff < 0;
  if (flip) diff = -diff;
  switch ((a.is_sin() ? 2 : 0) | (b.is_sin() ? 1 : 0)) {
    case 0:  // cos cos
      k.trig = Key::make_trig(sum, false);
      add(k, +1);
      k.trig = Key::make_trig(diff, false);
      add(k, +1);
      break;
    case 3:  // sin sin
      k.trig = Key::make_trig(diff, false);
      add(k, +1);
      k.trig = Key::make_trig(sum, false);
      add(k, -1);
      break;
    case 2:  // sin a cos b
      k.trig = Key::make_trig(sum, true);
      add(k, +1);
      if (diff != 0) {
        k.trig = Key::make_trig(diff, true);
        add(k, flip ? -1 : +1);
      }
      break;
    case 1:  // cos a sin b
      k.trig = Key::make_trig(sum, true);
      add(k, +1);
      if (diff != 0) {
        k.trig = Key::make_trig(diff, true);
        add(k, flip ? +1 : -1);
      }
      break;
  }
}

template <class V>
std::vector<Term> collect(KeyMap<V>& map, auto&& to_rational) {
  std::vector<Term> terms;
  terms.reserve(map.size());
  map.for_each([&](const Key& k, V& v) {
    if (v != 0) terms.push_back({k, to_rational(v)});
  });
  std::sort(terms.begin(), terms.end(), [](const Term& x, const Term& y) { return x.key < y.key; });
  return terms;
}

// Accumulator tiers. Each computes acc ± x·y; the machine-integer tiers throw Overflow
// so that the caller can move to the next tier.
template <class NumT, class AccT>
struct CheckedIntegerTier {
  using Num = NumT;
  using Acc = AccT;
  static Acc mul(Num x, Num y) {
    Acc r;
    if (__builtin_mul_overflow(static_cast<Acc>(x), static_cast<Acc>(y), &r)) throw Overflow{};
    return r;
  }
  static void addmul(Acc& acc, const Acc& x, Num y, int sign) {
    // Subtract rather than negate: −p overflows for p = INT64_MIN.
    Acc p;
    if (__builtin_mul_overflow(x, static_cast<Acc>(y), &p) ||
        (sign > 0 ? __builtin_add_overflow(acc, p, &acc) : __builtin_sub_overflow(acc, p, &acc)))
      throw Overflow{};
  }
  static void add(Acc& acc, const Acc& x, int sign) {
    if (sign > 0 ? __builtin_add_overflow(acc, x, &acc) : __builtin_sub_overflow(acc, x, &acc)) throw Overflow{};
  }
  static Rational ratio(const Acc& v, const Acc& d) { return Rational::fraction(v, d); }
};
using Int64Tier = CheckedIntegerTier<std::int64_t, std::int64_t>;
using Int128Tier = CheckedIntegerTier<std::int64_t, i128>;
// 128-bit accumulation of numerators wider than 64 bits, for sums whose every pair product
// fits in 126 bits: the numerators of the order-10 to 14 series are 65–100 bits, their products
// with the small coefficients of the other operand 80–95 bits, which 256-bit limbs would
// carry at twice the cost.
using Int128WideTier = CheckedIntegerTier<i128, i128>;

struct BigTier {
  using Num = mpz_class;
  using Acc = mpz_class;
  static Acc mul(const Num& x, const Num& y) { return x * y; }
  static void addmul(Acc& acc, const Acc& x, const Num& y, int sign) {
    if (sign > 0)
      mpz_addmul(acc.get_mpz_t(), x.get_mpz_t(), y.get_mpz_t());
    else
      mpz_submul(acc.get_mpz_t(), x.get_mpz_t(), y.get_mpz_t());
  }
  static void add(Acc& acc, const Acc& x, int sign) {
    if (sign > 0)
      acc += x;
    else
      acc -= x;
  }
  static Rational ratio(const Acc& v, const Acc& d) { return Rational(mpq_class(v, d)); }
};

// Two's-complement integers of N limbs, the accumulators between 128-bit integers and GMP:
// 256 bits (Wide) at orders 10–14, where the numerators of the series are 70–126 bits and
// their products too big for 128 bits; 384 and 512 bits beyond (LimbTier). mpz slots
// (pointers to heap limbs) are several times slower.
template <std::size_t N>
struct Limbs {
  std::array<std::uint64_t, N> w{};  // little-endian
  bool negative() const { return (w[N - 1] >> 63) != 0; }
  friend bool operator==(const Limbs& a, int zero) {
    std::uint64_t any = 0;
    for (std::uint64_t x : a.w) any |= x;
    return zero == 0 && any == 0;
  }
};
using Wide = Limbs<4>;

// x + y + carry, the carry out in `carry`: the add-with-carry instruction where there is
// one (GCC 12 compiles the 128-bit form of a carry chain to spills and a loop).
[[gnu::always_inline]] inline std::uint64_t add_with_carry(std::uint64_t x, std::uint64_t y, unsigned char& carry) {
#if defined(__x86_64__)
  unsigned long long r;
  carry = _addcarry_u64(carry, x, y, &r);
  return r;
#else
  const uint128 t = static_cast<uint128>(x) + y + carry;
  carry = static_cast<unsigned char>(t >> 64);
  return static_cast<std::uint64_t>(t);
#endif
}
// acc + p or acc − p, for p a magnitude of n limbs that fits or (n = N) a two's-complement
// value, without a branch on the sign (as unpredictable as the terms' signs) or on how far a
// carry goes: −p is ~p + 1, its limbs past n all ones, so both are one carry chain over the
// accumulator's limbs. (Overflow past 2^(64N) is not checked: for sums under a bound.)
template <std::size_t N, std::size_t n>
[[gnu::always_inline]] inline void add_or_subtract(Limbs<N>& acc, const std::uint64_t* p, bool subtract) {
  const std::uint64_t flip = std::uint64_t{0} - static_cast<std::uint64_t>(subtract);
  unsigned char c = static_cast<unsigned char>(subtract);
#pragma GCC unroll 8
  for (std::size_t i = 0; i < N; ++i) acc.w[i] = add_with_carry(acc.w[i], (i < n ? p[i] : 0) ^ flip, c);
}

template <std::size_t N>
Limbs<N> negate(const Limbs<N>& a) {
  Limbs<N> r;
  unsigned carry = 1;
  for (std::size_t i = 0; i < N; ++i) {
    const std::uint64_t v = ~a.w[i] + carry;
    carry = carry && v == 0;
    r.w[i] = v;
  }
  return r;
}

uint128 magnitude(int128 x) { return x < 0 ? uint128(0) - static_cast<uint128>(x) : static_cast<uint128>(x); }

// |x|·|y| into 6 limbs.
std::array<std::uint64_t, 6> multiply(const std::array<std::uint64_t, 4>& x, uint128 y) {
  std::array<std::uint64_t, 6> r{};
  const std::uint64_t ys[2] = {static_cast<std::uint64_t>(y), static_cast<std::uint64_t>(y >> 64)};
  for (std::size_t j = 0; j < 2; ++j) {
    uint128 carry = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const uint128 t = static_cast<uint128>(x[i]) * ys[j] + r[i + j] + carry;
      r[i + j] = static_cast<std::uint64_t>(t);
      carry = t >> 64;
    }
    r[4 + j] += static_cast<std::uint64_t>(carry);
  }
  return r;
}

// acc + p (or − p); Overflow if the signed result does not fit in 256 bits.
void add_to(Wide& acc, const Wide& p) {
  const bool a = acc.negative(), b = p.negative();
  unsigned carry = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const uint128 t = static_cast<uint128>(acc.w[i]) + p.w[i] + carry;
    acc.w[i] = static_cast<std::uint64_t>(t);
    carry = static_cast<unsigned>(t >> 64);
  }
  if (a == b && acc.negative() != a) throw Overflow{};
}

template <std::size_t N>
mpz_class to_mpz(const Limbs<N>& v) {
  const Limbs<N> m = v.negative() ? negate(v) : v;
  mpz_class r;
  mpz_import(r.get_mpz_t(), N, -1, sizeof(std::uint64_t), 0, 0, m.w.data());
  return v.negative() ? mpz_class(-r) : r;
}

struct Int256Tier {
  using Num = int128;
  using Acc = Wide;
  static Acc mul(Num x, Num y) {
    const auto r = multiply({static_cast<std::uint64_t>(magnitude(x)), static_cast<std::uint64_t>(magnitude(x) >> 64), 0, 0},
                            magnitude(y));
    Wide p;
    std::copy(r.begin(), r.begin() + 4, p.w.begin());  // < 2^254: fits
    return (x < 0) != (y < 0) ? negate(p) : p;
  }
  static void addmul(Acc& acc, const Acc& x, Num y, int sign) {
    const Wide mx = x.negative() ? negate(x) : x;
    const auto r = multiply(mx.w, magnitude(y));
    if (r[4] != 0 || r[5] != 0 || (r[3] >> 63) != 0) throw Overflow{};
    Wide p;
    std::copy(r.begin(), r.begin() + 4, p.w.begin());
    const bool negative_product = (x.negative() != (y < 0)) != (sign < 0);
    add_to(acc, negative_product ? negate(p) : p);
  }
  static void add(Acc& acc, const Acc& x, int sign) { add_to(acc, sign > 0 ? x : negate(x)); }
  static Rational ratio(const Acc& v, const Acc& d) { return Rational(mpq_class(to_mpz(v), to_mpz(d))); }
};

// Zero, keeping the storage: an mpz keeps its limbs (assigning a fresh value would free them
// and the next multiply-add allocate them again).
template <class Acc>
void clear(Acc& x) {
  x = Acc{};
}
void clear(mpz_class& x) { mpz_set_ui(x.get_mpz_t(), 0); }

// acc += f·x for an integer factor of the circle reduction (mostly ±1): no GMP temporary.
template <class Tier>
void add_multiple(typename Tier::Acc& acc, const typename Tier::Acc& x, std::int64_t f) {
  if (f == 1 || f == -1) {
    Tier::add(acc, x, static_cast<int>(f));
  } else if constexpr (std::is_same_v<Tier, BigTier>) {
    const auto m = static_cast<unsigned long>(f < 0 ? -f : f);  // |f| < 2^63: a binomial coefficient
    (f > 0 ? mpz_addmul_ui : mpz_submul_ui)(acc.get_mpz_t(), x.get_mpz_t(), m);
  } else {
    Tier::addmul(acc, x, typename Tier::Num(f), +1);
  }
}

// Multiply-accumulate policies of the grouped product: operands prepared once per row or
// column, then acc += a·b per pair (into the product of two groups; its sign is applied when
// it is added to a row, by add(acc, x, ±1)).
template <class Tier>
struct CheckedMac {
  using A = typename Tier::Acc;
  using B = typename Tier::Num;
  static const A& prepare_a(const A& a) { return a; }
  static const B& prepare_b(const B& b) { return b; }
  static void mac(A& acc, const A& a, const B& b) { Tier::addmul(acc, a, b, +1); }
  static void add(A& acc, const A& x, int sign) { Tier::add(acc, x, sign); }
};

int bit_length(uint128 x) {
  const auto hi = static_cast<std::uint64_t>(x >> 64), lo = static_cast<std::uint64_t>(x);
  if (hi != 0) return 128 - __builtin_clzll(hi);
  return lo != 0 ? 64 - __builtin_clzll(lo) : 0;
}
int bits_of(int128 x) { return bit_length(magnitude(x)); }
int bits_of(const mpz_class& x) { return sgn(x) == 0 ? 0 : static_cast<int>(mpz_sizeinbase(x.get_mpz_t(), 2)); }
template <class V>
int max_bits(const std::vector<V>& v) {
  int m = 0;
  for (const auto& x : v) m = std::max(m, bits_of(x));
  return m;
}

// 256-bit accumulation of |a|·|b| (a of XL limbs, b of YL) with the sign applied by adding
// or subtracting, for sums known not to overflow (see accumulate_grouped).
template <std::size_t XL, std::size_t YL>
struct UncheckedWideMac {
  struct A {
    std::array<std::uint64_t, XL> w;
    bool negative;
  };
  struct B {
    std::array<std::uint64_t, YL> w;
    bool negative;
  };
  static A prepare_a(const Wide& x) {
    const Wide m = x.negative() ? negate(x) : x;
    A a{{}, x.negative()};
    std::copy(m.w.begin(), m.w.begin() + XL, a.w.begin());
    return a;
  }
  static B prepare_b(int128 y) {
    const uint128 m = magnitude(y);
    B b{{}, y < 0};
    b.w[0] = static_cast<std::uint64_t>(m);
    if constexpr (YL > 1) b.w[1] = static_cast<std::uint64_t>(m >> 64);
    return b;
  }
  static void mac(Wide& acc, const A& a, const B& b) {
    std::uint64_t p[4] = {0, 0, 0, 0};
    for (std::size_t j = 0; j < YL; ++j) {
      std::uint64_t carry = 0;
      for (std::size_t i = 0; i < XL && i + j < 4; ++i) {
        const uint128 t = static_cast<uint128>(a.w[i]) * b.w[j] + p[i + j] + carry;
        p[i + j] = static_cast<std::uint64_t>(t);
        carry = static_cast<std::uint64_t>(t >> 64);
      }
      if (XL + j < 4) p[XL + j] = carry;
    }
    add_or_subtract<4, 4>(acc, p, a.negative != b.negative);
  }
  static void add(Wide& acc, const Wide& x, int sign) { add_or_subtract<4, 4>(acc, x.w.data(), sign < 0); }
};

// 128-bit accumulation for sums known not to overflow (see accumulate_grouped).
template <class Num>
struct UncheckedInt128Mac {
  using A = int128;
  using B = Num;
  static const A& prepare_a(const A& a) { return a; }
  static const B& prepare_b(const B& b) { return b; }
  static void mac(int128& acc, const A& a, const B& b) { acc += a * b; }
  static void add(int128& acc, const int128& x, int sign) { acc = sign > 0 ? acc + x : acc - x; }
};

// 128-bit products that fit (every |a|·|b| below 2^127) into sums that might not: where
// the count of pairs leaves the bound above 127 bits only the additions are checked, an add
// with carry and an overflow flag, instead of a checked 128-bit product (the library call
// __muloti4) per pair.
template <class Num>
struct SumCheckedInt128Mac {
  using A = int128;
  using B = Num;
  static const A& prepare_a(const A& a) { return a; }
  static const B& prepare_b(const B& b) { return b; }
  static void mac(int128& acc, const A& a, const B& b) {
    if (__builtin_add_overflow(acc, a * static_cast<int128>(b), &acc)) throw Overflow{};
  }
  static void add(int128& acc, const int128& x, int sign) { CheckedIntegerTier<Num, int128>::add(acc, x, sign); }
};

// Beyond 256 bits (orders 15–20: numerators of 130–250 bits over the common denominator,
// pair products of 260–500 bits), 384- or 512-bit two's-complement accumulators (as wide as
// the sum's bound needs: fewer limbs to add and to move) and numerators of up to 4 limbs held
// as magnitude and sign. GMP costs a call and a size dispatch per operation on these
// 2–4-limb numbers; fixed limbs do not. The operations are checked, as in the 256-bit tier,
// except the grouped multiply–accumulate under its bound (UncheckedLimbMac).
struct Big4 {
  std::array<std::uint64_t, 4> m{};  // |v|, little-endian
  bool negative = false;
  Big4() = default;
  explicit Big4(std::int64_t v)
      : m{v < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v), 0, 0, 0}, negative(v < 0) {}
};
int bits_of(const Big4& v) {
  for (std::size_t i = 4; i-- > 0;)
    if (v.m[i] != 0) return static_cast<int>(64 * i) + 64 - __builtin_clzll(v.m[i]);
  return 0;
}
// acc ± p (p: N limbs, two's complement or a magnitude to subtract), without a check.
template <std::size_t N>
void add_limbs(Limbs<N>& acc, const std::uint64_t* p, bool subtract) {
  unsigned char c = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const uint128 t = subtract ? static_cast<uint128>(acc.w[i]) - p[i] - c : static_cast<uint128>(acc.w[i]) + p[i] + c;
    acc.w[i] = static_cast<std::uint64_t>(t);
    c = static_cast<unsigned char>((t >> 64) != 0);
  }
}
// |x| (nx limbs) times |y| (ny limbs) into r, zeroed, of nx + ny limbs. Inlined, so that
// constant counts unroll it (UncheckedLimbMac's kernels).
[[gnu::always_inline]] inline void multiply_limbs(const std::uint64_t* x, std::size_t nx, const std::uint64_t* y,
                                                  std::size_t ny, std::uint64_t* r) {
  for (std::size_t j = 0; j < ny; ++j) {
    std::uint64_t carry = 0;
    for (std::size_t i = 0; i < nx; ++i) {
      const uint128 t = static_cast<uint128>(x[i]) * y[j] + r[i + j] + carry;
      r[i + j] = static_cast<std::uint64_t>(t);
      carry = static_cast<std::uint64_t>(t >> 64);
    }
    r[nx + j] = carry;
  }
}
// The low N limbs of an M-limb magnitude, if it fits in N limbs as a positive
// two's-complement value.
template <std::size_t N, std::size_t M>
bool narrow_limbs(const std::array<std::uint64_t, M>& r, Limbs<N>& p) {
  if (std::any_of(r.begin() + N, r.end(), [](std::uint64_t v) { return v != 0; }) || (r[N - 1] >> 63) != 0)
    return false;
  std::copy(r.begin(), r.begin() + N, p.w.begin());
  return true;
}

// N = 6 (384 bits) where the sum's bound allows, else 8 (512 bits).
template <std::size_t N>
struct LimbTier {
  using Num = Big4;
  using Acc = Limbs<N>;
  static Acc mul(const Num& x, const Num& y) {
    std::array<std::uint64_t, 8> r{};
    multiply_limbs(x.m.data(), 4, y.m.data(), 4, r.data());
    Acc p;
    if (!narrow_limbs(r, p)) throw Overflow{};
    return x.negative != y.negative ? negate(p) : p;
  }
  static void addmul(Acc& acc, const Acc& x, const Num& y, int sign) {
    const Acc mx = x.negative() ? negate(x) : x;
    std::array<std::uint64_t, N + 4> r{};
    multiply_limbs(mx.w.data(), N, y.m.data(), 4, r.data());
    Acc p;
    if (!narrow_limbs(r, p)) throw Overflow{};
    add(acc, p, (x.negative() != y.negative) != (sign < 0) ? -1 : +1);
  }
  static void add(Acc& acc, const Acc& x, int sign) {
    const Acc p = sign > 0 ? x : negate(x);
    const bool a = acc.negative(), b = p.negative();
    add_limbs(acc, p.w.data(), false);
    if (a == b && acc.negative() != a) throw Overflow{};
  }
  static Rational ratio(const Acc& v, const Acc& d) { return Rational(mpq_class(to_mpz(v), to_mpz(d))); }
};
using Int384Tier = LimbTier<6>;
using Int512Tier = LimbTier<8>;
template <class Tier>
constexpr bool is_limb_tier = std::is_same_v<Tier, Int384Tier> || std::is_same_v<Tier, Int512Tier>;

// The 384- and 512-bit multiply–accumulate for sums known not to overflow (see
// accumulate_grouped): each operand multiplied by its significant limbs only.
template <std::size_t N>
struct UncheckedLimbMac {
  struct Operand {
    std::array<std::uint64_t, 4> m;
    std::size_t limbs;
    bool negative;
  };
  using A = Operand;
  using B = Operand;
  static std::size_t significant(const std::array<std::uint64_t, 4>& m) {
    std::size_t n = 4;
    while (n > 0 && m[n - 1] == 0) --n;
    return n;
  }
  static A prepare_a(const Limbs<N>& x) {  // |x| < 2^256 by the bound
    const Limbs<N> m = x.negative() ? negate(x) : x;
    A a{{m.w[0], m.w[1], m.w[2], m.w[3]}, 0, x.negative()};
    a.limbs = significant(a.m);
    return a;
  }
  static B prepare_b(const Big4& y) { return {y.m, significant(y.m), y.negative}; }
  // acc[exponent[j] − lo] += a·b[j] along one entry of a's group against b's group, by
  // unrolled kernels for the operands' significant limbs (loops over run-time counts cost
  // their branches on every pair; orders 16–20 spend half their time here): a's chosen once
  // for the run, b's per pair among four.
  static void mac_run(Limbs<N>* acc, const A& a, const B* b, const int* exponent, std::size_t begin, std::size_t end,
                      int lo) {
    switch (a.limbs) {
      case 1: return mac_run_fixed<1>(acc, a, b, exponent, begin, end, lo);
      case 2: return mac_run_fixed<2>(acc, a, b, exponent, begin, end, lo);
      case 3: return mac_run_fixed<3>(acc, a, b, exponent, begin, end, lo);
      case 4: return mac_run_fixed<4>(acc, a, b, exponent, begin, end, lo);
      default: return;  // a zero operand
    }
  }
  template <std::size_t XL>
  static void mac_run_fixed(Limbs<N>* acc, const A& a, const B* b, const int* exponent, std::size_t begin,
                            std::size_t end, int lo) {
    const std::uint64_t* x = a.m.data();
    for (std::size_t j = begin; j < end; ++j) {
      Limbs<N>& cell = acc[exponent[j] - lo];
      const bool subtract = a.negative != b[j].negative;
      const std::uint64_t* y = b[j].m.data();
      switch (b[j].limbs) {
        case 1: mac_fixed<XL, 1>(cell, x, y, subtract); break;
        case 2: mac_fixed<XL, 2>(cell, x, y, subtract); break;
        case 3: mac_fixed<XL, 3>(cell, x, y, subtract); break;
        case 4: mac_fixed<XL, 4>(cell, x, y, subtract); break;
        default: break;
      }
    }
  }
  template <std::size_t XL, std::size_t YL>
  static void mac_fixed(Limbs<N>& acc, const std::uint64_t* x, const std::uint64_t* y, bool subtract) {
    std::uint64_t p[XL + YL] = {};
    multiply_limbs(x, XL, y, YL, p);
    add_or_subtract<N, XL + YL>(acc, p, subtract);
  }
  static void add(Limbs<N>& acc, const Limbs<N>& x, int sign) { add_or_subtract<N, N>(acc, x.w.data(), sign < 0); }
};

// The integer numerators of one operand's terms, shared by the products it enters (the
// derivatives of one entry of the triangle enter several).
template <class Num>
using Numerators = std::shared_ptr<const std::vector<Num>>;

// One product factor·a·b of a fused sum with integer numerators over a common
// denominator D of the whole sum: factor·a_i·b_j = scale·na_i·nb_j / D (the ½ of the
// product-to-sum formulas included).
template <class Tier>
struct IntegerProduct {
  const Series* a;
  const Series* b;
  Numerators<typename Tier::Num> na, nb;
  typename Tier::Num scale;
};

// One operand's numerators over its own common denominator D (none when they do not fit).
template <class Num>
struct OperandNumerators {
  Numerators<Num> n;
  Num D = 1;
};

// The products in another tier whose numerators are of the same type: they share them.
template <class To, class From>
std::vector<IntegerProduct<To>> same_numerators(const std::vector<IntegerProduct<From>>& in) {
  static_assert(std::is_same_v<typename To::Num, typename From::Num>);
  std::vector<IntegerProduct<To>> out;
  for (const auto& p : in) out.push_back({p.a, p.b, p.na, p.nb, p.scale});
  return out;
}

// The products in another tier, each distinct operand's numerators converted once by
// narrow(from, to), which is false when a value does not fit (on all cores when they are
// many); nothing if one does not.
template <class To, class From, class Narrow>
std::optional<std::vector<IntegerProduct<To>>> narrowed(const std::vector<IntegerProduct<From>>& in, Narrow&& narrow) {
  using FromNum = typename From::Num;
  using ToNum = typename To::Num;
  std::vector<const std::vector<FromNum>*> from;  // distinct, in the order they first appear
  for (const auto& p : in)
    for (const auto* n : {p.na.get(), p.nb.get()})
      if (std::find(from.begin(), from.end(), n) == from.end()) from.push_back(n);
  std::size_t values = 0;
  for (const auto* n : from) values += n->size();
  std::vector<Numerators<ToNum>> to(from.size());
  parallel_for(from.size(), !many_operand_terms(values) ? 1 : hardware_threads(), [&](std::size_t k) {
    auto v = std::make_shared<std::vector<ToNum>>(from[k]->size());
    for (std::size_t i = 0; i < v->size(); ++i)
      if (!narrow((*from[k])[i], (*v)[i])) return;
    to[k] = std::move(v);
  });
  auto converted = [&](const Numerators<FromNum>& n) {
    return to[static_cast<std::size_t>(std::find(from.begin(), from.end(), n.get()) - from.begin())];
  };
  std::vector<IntegerProduct<To>> out;
  for (const auto& p : in) {
    IntegerProduct<To> q{p.a, p.b, converted(p.na), converted(p.nb), {}};
    if (!q.na || !q.nb || !narrow(p.scale, q.scale)) return std::nullopt;
    out.push_back(std::move(q));
  }
  return out;
}

// Accumulates the pair products of rows [first, last) — a row is one term of some a_k —
// into `map`.
template <class Tier>
void accumulate_rows(const std::vector<IntegerProduct<Tier>>& products, std::size_t first, std::size_t last,
                     KeyMap<typename Tier::Acc>& map) {
  using Acc = typename Tier::Acc;
  std::size_t row = 0;
  for (const auto& prod : products) {
    const auto& ta = prod.a->terms();
    const auto& tb = prod.b->terms();
    if (row + ta.size() <= first) {
      row += ta.size();
      continue;
    }
    for (std::size_t i = 0; i < ta.size(); ++i, ++row) {
      if (row < first) continue;
      if (row >= last) return;
      const Key& ka = ta[i].key;
      const Acc ca = Tier::mul((*prod.na)[i], prod.scale);
      for (std::size_t j = 0; j < tb.size(); ++j) {
        const auto& cb = (*prod.nb)[j];
        pair_product(ka, tb[j].key, [&](const Key& k, int sign) { Tier::addmul(map[k], ca, cb, sign); });
      }
    }
  }
}

// Below this many pair products a second thread costs more than it saves: a pair costs about
// 4 ns on the reference host (the 64- and 128-bit grouped tiers; the wider ones more).
constexpr double kPairNs = 3.8;
std::size_t parallel_pairs() {
  static const std::size_t n = parallel_min_units(kPairNs);
  return n;
}
bool many_pairs(std::size_t pairs) { return parallel_worth(pairs, kPairNs, parallel_pairs); }

// Runs work(t, first, last) for t = 0, 1, ... over `threads` chunks of [0, units) of about
// equal weight (weight(u): the pair products of unit u), chunk 0 on the calling thread.
template <class Weight, class Work>
void split_work(std::size_t units, std::size_t threads, Weight&& weight, Work&& work) {
  std::size_t total = 0;
  for (std::size_t u = 0; u < units; ++u) total += weight(u);
  std::vector<std::size_t> bounds{0};
  std::size_t done = 0;
  for (std::size_t u = 0; u < units; ++u) {
    done += weight(u);
    if (done * threads >= total * bounds.size() && bounds.size() < threads) bounds.push_back(u + 1);
  }
  bounds.push_back(units);
  // Chunk t's work goes to its own accumulators whatever thread runs it: on the pool, the
  // chunks of a nested region may all run on the caller.
  parallel_for(bounds.size() - 1, threads, [&](std::size_t t) { work(t, bounds[t], bounds[t + 1]); });
}

// The flat form: every pair of terms is one or two hash-map insertions. Rows (terms of
// some a_k) split across the threads, one map each, merged in a fixed order; integer sums
// are exact, so the result does not depend on the split.
template <class Tier>
void accumulate_flat(const std::vector<IntegerProduct<Tier>>& products, std::size_t pairs, std::size_t sizes,
                     KeyMap<typename Tier::Acc>& raw) {
  using Acc = typename Tier::Acc;
  std::vector<std::size_t> row_width;
  for (const auto& p : products)
    for (std::size_t i = 0; i < p.a->size(); ++i) row_width.push_back(p.b->size());
  const std::size_t threads = !many_pairs(pairs) ? 1 : detail::available_threads();
  std::vector<KeyMap<Acc>> maps;
  for (std::size_t t = 1; t < threads; ++t) maps.emplace_back(std::min(2 * pairs / threads, 4 * sizes + 64));
  split_work(
      row_width.size(), threads, [&](std::size_t r) { return row_width[r]; },
      [&](std::size_t t, std::size_t first, std::size_t last) {
        accumulate_rows(products, first, last, t == 0 ? raw : maps[t - 1]);
      });
  for (auto& m : maps) m.for_each([&](const Key& k, Acc& v) { Tier::add(raw[k], v, +1); });
}

// The grouped form (after the recursive sparse-dense representation of TRIP): the terms of
// each operand are grouped by everything but the exponent of one symbol, the inner symbol.
// A pair of groups costs one hash-map look-up per argument (sum and difference), for the
// row of the product's outer key; its pairs of terms accumulate into that dense row,
// indexed by the sum of their inner exponents. The Poisson series of a perturbation theory
// are dense polynomials in a few symbols (here the cosines of the inclinations), so this
// replaces most insertions by contiguous multiply-adds.
struct InnerSymbol {
  std::size_t symbol = 0, word = 0, digit = 0;
  std::int64_t weight = 0;
  explicit InnerSymbol(std::size_t s)
      : symbol(s), word(s / kDigitsPerWord), digit(s % kDigitsPerWord), weight(digit_weight(digit)) {}
  // One digit of the balanced radix: the lower digits sum to L with |L| <= (weight − 1)/2,
  // so floor((w + (weight − 1)/2) / weight) is the word above them, whose last digit this is.
  int exponent(const Key& k) const {
    const std::int64_t v = k.mono[word] + (weight - 1) / 2;
    const std::int64_t above = v >= 0 ? v / weight : -((-v + weight - 1) / weight);
    std::int64_t r = above % kRadix;
    if (r > kDigitMax) r -= kRadix;
    if (r < -kDigitMax) r += kRadix;
    return static_cast<int>(r);
  }
  Key outer(const Key& k, int e) const {
    Key o = k;
    o.mono[word] -= e * weight;
    return o;
  }
};

struct Groups {
  std::vector<Key> outer;           // per group
  std::vector<std::uint32_t> begin;  // group g is entries [begin[g], begin[g + 1])
  std::vector<std::uint32_t> term;   // per entry: the term's index in the series
  std::vector<int> exponent;         // per entry: inner exponent − min_exponent
  std::vector<int> lo, hi;           // per group: the extremes of its entries' `exponent`
  int min_exponent = 0, max_exponent = 0;
  std::size_t groups() const { return outer.size(); }
  std::size_t size(std::size_t g) const { return begin[g + 1] - begin[g]; }
};

// Groups in the order of their first terms, terms in their order (both canonical, hence
// deterministic), found by hashing the outer keys rather than sorting.
Groups group_terms(const Series& s, const InnerSymbol& x) {
  const auto& terms = s.terms();
  Groups g;
  std::vector<std::uint32_t> group_of(terms.size());
  std::vector<int> exponent(terms.size());
  std::vector<std::uint32_t> count;
  KeyMap<std::uint32_t> index(terms.size());
  g.min_exponent = INT32_MAX;
  g.max_exponent = INT32_MIN;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const int e = x.exponent(terms[i].key);
    exponent[i] = e;
    g.min_exponent = std::min(g.min_exponent, e);
    g.max_exponent = std::max(g.max_exponent, e);
    const Key outer = x.outer(terms[i].key, e);
    std::uint32_t& id = index[outer];
    if (id == 0) {
      g.outer.push_back(outer);
      count.push_back(0);
      id = static_cast<std::uint32_t>(g.outer.size());
    }
    group_of[i] = id - 1;
    ++count[id - 1];
  }
  if (terms.empty()) g.min_exponent = g.max_exponent = 0;
  g.begin.assign(g.outer.size() + 1, 0);
  for (std::size_t k = 0; k < count.size(); ++k) g.begin[k + 1] = g.begin[k] + count[k];
  std::vector<std::uint32_t> next(g.begin.begin(), g.begin.end() - 1);
  g.term.resize(terms.size());
  g.exponent.resize(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::uint32_t slot = next[group_of[i]]++;
    g.term[slot] = static_cast<std::uint32_t>(i);
    g.exponent[slot] = exponent[i] - g.min_exponent;
  }
  g.lo.assign(g.outer.size(), INT32_MAX);
  g.hi.assign(g.outer.size(), INT32_MIN);
  for (std::size_t k = 0; k < g.outer.size(); ++k)
    for (std::uint32_t e = g.begin[k]; e < g.begin[k + 1]; ++e) {
      g.lo[k] = std::min(g.lo[k], g.exponent[e]);
      g.hi[k] = std::max(g.hi[k], g.exponent[e]);
    }
  return g;
}

// The average group size of s when grouped by each symbol (1 for a symbol whose exponent
// does not vary), estimated from the coincidences among a fixed pseudo-random sample of k
// terms: with groups of size g among n terms, a pair of sampled terms falls in one group
// with probability (g − 1)/(n − 1). (A sample evenly spaced in the sorted order would miss
// the members of a group, which lie far apart there.)
std::vector<double> group_sizes(const Series& s, std::size_t symbol_count) {
  const auto& terms = s.terms();
  constexpr std::size_t kSample = 256;
  std::vector<std::size_t> picks;
  if (terms.size() <= kSample) {
    for (std::size_t i = 0; i < terms.size(); ++i) picks.push_back(i);
  } else {
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (std::size_t j = 0; j < kSample; ++j) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      picks.push_back(static_cast<std::size_t>((state >> 33) % terms.size()));
    }
    std::sort(picks.begin(), picks.end());
    picks.erase(std::unique(picks.begin(), picks.end()), picks.end());
  }
  const double n = static_cast<double>(terms.size()), k = static_cast<double>(picks.size());
  std::vector<Digits> digits;
  for (std::size_t i : picks) digits.push_back(detail::unpack_monomial(terms[i].key));
  std::vector<double> sizes(symbol_count, 1.0);
  if (picks.size() < 2) return sizes;
  for (std::size_t x = 0; x < symbol_count; ++x) {
    if (std::all_of(digits.begin(), digits.end(), [&](const Digits& d) { return d[x] == digits[0][x]; })) continue;
    const InnerSymbol inner(x);
    KeyMap<char> seen(picks.size());
    for (std::size_t i = 0; i < picks.size(); ++i) seen[inner.outer(terms[picks[i]].key, digits[i][x])] = 1;
    const double coincidences = k - static_cast<double>(seen.size());
    sizes[x] = picks.size() == terms.size() ? n / static_cast<double>(seen.size())
                                            : 1.0 + coincidences * (n - 1.0) / (k * (k - 1.0) / 2.0);
  }
  return sizes;
}

// Below this many pair products grouping the operands costs more than it saves; and a
// symbol is worth grouping by only if it makes pairs of groups of at least this many pairs.
constexpr std::size_t kGroupedPairs = 1u << 12;
constexpr double kMinPairsPerGroupPair = 3.0;

// The inner symbol for a fused sum, chosen on its largest operands; none if no symbol
// gives large enough groups.
std::optional<InnerSymbol> choose_inner_symbol(std::span<const ProductTerm> terms, std::size_t symbol_count) {
  const Series* a = terms[0].a;
  const Series* b = terms[0].b;
  for (const auto& t : terms) {
    if (t.a->size() > a->size()) a = t.a;
    if (t.b->size() > b->size()) b = t.b;
  }
  const auto ga = group_sizes(*a, symbol_count), gb = group_sizes(*b, symbol_count);
  std::size_t best = 0;
  for (std::size_t x = 1; x < symbol_count; ++x)
    if (ga[x] * gb[x] > ga[best] * gb[best]) best = x;
  if (symbol_count == 0 || ga[best] * gb[best] < kMinPairsPerGroupPair) return std::nullopt;
  return InnerSymbol(best);
}

// Dense rows of accumulators, one per outer key, `width` inner exponents each, numbered in
// the order they were first asked for (the numbers stay valid as rows are added; the
// pointers do not).
template <class Acc>
class Rows {
 public:
  // Room is reserved for twice the expected rows' cells: reserved memory is not touched
  // until used, while growing the cells by copies would write (and fault in) about twice
  // their pages.
  Rows(std::size_t width, std::size_t expected) : width_(width), index_(expected) {
    keys_.reserve(expected);
    cells_.reserve(2 * expected * width);
  }
  std::size_t width() const { return width_; }
  std::size_t size() const { return keys_.size(); }
  std::size_t bytes() const { return cells_.size() * sizeof(Acc); }
  std::uint32_t index(const Key& outer) { return index(outer, KeyHash{}(outer)); }
  std::uint32_t index(const Key& outer, std::size_t hash) {
    std::uint32_t& r = index_.find_or_insert(outer, hash);
    if (r == 0) {
      cells_.resize(cells_.size() + width_);
      keys_.push_back(outer);
      r = static_cast<std::uint32_t>(keys_.size());
    }
    return r - 1;
  }
  Acc* row(const Key& outer) { return at(index(outer)); }
  void prefetch(std::size_t hash) const { index_.prefetch(hash); }
  Acc* at(std::size_t r) { return cells_.data() + r * width_; }
  const Key& key(std::size_t r) const { return keys_[r]; }
  template <class F>
  void for_each(F&& f) {
    for (std::size_t r = 0; r < keys_.size(); ++r) f(keys_[r], at(r));
  }

 private:
  std::size_t width_;
  KeyMap<std::uint32_t> index_;  // outer key → 1 + its row
  std::vector<Key> keys_;
  std::vector<Acc> cells_;
};

// The bits of the largest |a_i·scale|, |b_j| and single pair product |a_i·scale·b_j| over
// the products of a sum: no partial sum of its n pairs exceeds 2^(pair + bits(n)).
struct OperandBits {
  int a = 0, b = 0, pair = 0;
};
template <class Tier>
OperandBits operand_bits(const std::vector<IntegerProduct<Tier>>& products) {
  OperandBits bits;
  for (const auto& p : products) {
    const int a = max_bits(*p.na) + bits_of(p.scale), b = max_bits(*p.nb);
    bits.a = std::max(bits.a, a);
    bits.b = std::max(bits.b, b);
    bits.pair = std::max(bits.pair, a + b);
  }
  return bits;
}

// The accumulated rows (unreduced monomials), over the inner exponents lo, lo + 1, ….
template <class Tier>
Rows<typename Tier::Acc> accumulate_grouped(const std::vector<IntegerProduct<Tier>>& products,
                                            const InnerSymbol& inner, std::size_t sizes, int& lo) {
  using Acc = typename Tier::Acc;
  using Num = typename Tier::Num;
  // One grouping per distinct operand (the derivatives of one entry enter several products).
  std::vector<const Series*> operands;
  for (const auto& p : products) {
    operands.push_back(p.a);
    operands.push_back(p.b);
  }
  std::sort(operands.begin(), operands.end());
  operands.erase(std::unique(operands.begin(), operands.end()), operands.end());
  std::size_t pairs = 0;
  for (const auto& p : products) pairs += p.a->size() * p.b->size();
  const std::size_t threads = !many_pairs(pairs) ? 1 : detail::available_threads();
  std::vector<Groups> grouped(operands.size());
  parallel_for(operands.size(), threads, [&](std::size_t i) { grouped[i] = group_terms(*operands[i], inner); });
  auto groups_of = [&](const Series* s) -> const Groups& {
    return grouped[static_cast<std::size_t>(std::lower_bound(operands.begin(), operands.end(), s) - operands.begin())];
  };
  lo = INT32_MAX;
  int hi = INT32_MIN;
  struct Unit {
    std::size_t product, group, pairs;
  };
  std::vector<Unit> units;
  for (std::size_t p = 0; p < products.size(); ++p) {
    const Groups& A = groups_of(products[p].a);
    const Groups& B = groups_of(products[p].b);
    lo = std::min(lo, A.min_exponent + B.min_exponent);
    hi = std::max(hi, A.max_exponent + B.max_exponent);
    for (std::size_t g = 0; g < A.groups(); ++g) units.push_back({p, g, A.size(g) * B.term.size()});
  }
  const std::size_t width = static_cast<std::size_t>(hi - lo) + 1;
  const std::size_t expected = sizes / (width * threads) + 16;
  std::vector<Rows<Acc>> rows;
  for (std::size_t t = 0; t < threads; ++t) rows.emplace_back(width, expected);

  auto run = [&](auto mac) {
    using Mac = decltype(mac);
    split_work(
        units.size(), threads, [&](std::size_t u) { return units[u].pairs; },
        [&](std::size_t t, std::size_t first, std::size_t last) {
          Rows<Acc>& out = rows[t];
          std::vector<typename Mac::B> nb;
          std::vector<typename Mac::A> ca;
          std::vector<Acc> product;  // of one pair of groups, before it goes to its two rows
          // The rows of a group of a against every group of b, looked up before the products:
          // the look-ups are then independent of each other and their cache misses overlap.
          struct Target {
            Key key;
            std::size_t hash;
            int sign;
            std::uint32_t row;
          };
          std::vector<Target> targets;
          std::vector<std::uint32_t> of_group;  // of_group[h]: b's group h's first target
          std::size_t current = SIZE_MAX;
          for (std::size_t u = first; u < last; ++u) {
            const auto& prod = products[units[u].product];
            const Groups& A = groups_of(prod.a);
            const Groups& B = groups_of(prod.b);
            if (units[u].product != current) {  // b's numerators in group order
              current = units[u].product;
              nb.resize(B.term.size());
              for (std::size_t k = 0; k < B.term.size(); ++k) nb[k] = Mac::prepare_b((*prod.nb)[B.term[k]]);
            }
            const std::size_t g = units[u].group;
            const std::size_t base = static_cast<std::size_t>(A.min_exponent + B.min_exponent - lo);
            ca.clear();
            for (std::size_t i = A.begin[g]; i < A.begin[g + 1]; ++i)
              ca.push_back(Mac::prepare_a(Tier::mul((*prod.na)[A.term[i]], prod.scale)));
            targets.clear();
            of_group.resize(B.groups() + 1);
            for (std::size_t h = 0; h < B.groups(); ++h) {
              of_group[h] = static_cast<std::uint32_t>(targets.size());
              pair_product(A.outer[g], B.outer[h], [&](const Key& k, int sign) {
                const std::size_t hash = KeyHash{}(k);
                out.prefetch(hash);
                targets.push_back({k, hash, sign, 0});
              });
            }
            of_group[B.groups()] = static_cast<std::uint32_t>(targets.size());
            for (auto& t : targets) t.row = out.index(t.key, t.hash);
            // The rows a group product is added to are scattered over a table of up to
            // hundreds of MB (orders 16–20), and their loads were the largest stall there:
            // each target's cells are fetched two targets ahead, once the table is larger
            // than a core's L2 (below, the prefetches cost more than they save).
            std::size_t ahead = 0, ahead_group = 0;
            const bool far = out.bytes() > (std::size_t(1) << 20);
            auto fetch_ahead = [&](std::size_t until) {
              if (!far) return;
              for (; ahead < std::min(until, targets.size()); ++ahead) {
                while (of_group[ahead_group + 1] <= ahead) ++ahead_group;
                const std::size_t cells = static_cast<std::size_t>(A.hi[g] - A.lo[g] + B.hi[ahead_group] -
                                                                   B.lo[ahead_group]) + 1;
                const char* first = reinterpret_cast<const char*>(out.at(targets[ahead].row) + base +
                                                                  static_cast<std::size_t>(A.lo[g] + B.lo[ahead_group]));
                for (std::size_t byte = 0; byte < cells * sizeof(Acc); byte += 64) __builtin_prefetch(first + byte, 1);
              }
            };
            fetch_ahead(2);
            // The product of two groups is a polynomial in the inner symbol that goes, with a
            // sign, to the rows of both arguments of the product formulas (sum and
            // difference): it is multiplied once and added twice.
            for (std::size_t h = 0; h < B.groups(); ++h) {
              const int a_lo = A.lo[g], b_lo = B.lo[h];
              const std::size_t w = static_cast<std::size_t>(A.hi[g] - a_lo + B.hi[h] - b_lo) + 1;
              if (product.size() < w) product.resize(w);
              for (std::size_t e = 0; e < w; ++e) clear(product[e]);
              for (std::size_t i = A.begin[g]; i < A.begin[g + 1]; ++i) {
                Acc* r = product.data() + (A.exponent[i] - a_lo);
                const auto& x = ca[i - A.begin[g]];
                if constexpr (requires { Mac::mac_run(r, x, nb.data(), B.exponent.data(), 0, 0, 0); })
                  Mac::mac_run(r, x, nb.data(), B.exponent.data(), B.begin[h], B.begin[h + 1], b_lo);
                else
                  for (std::size_t j = B.begin[h]; j < B.begin[h + 1]; ++j) Mac::mac(r[B.exponent[j] - b_lo], x, nb[j]);
              }
              for (std::size_t t = of_group[h]; t < of_group[h + 1]; ++t) {
                fetch_ahead(t + 3);
                Acc* row = out.at(targets[t].row) + base + static_cast<std::size_t>(a_lo + b_lo);
                for (std::size_t e = 0; e < w; ++e) mac.add(row[e], product[e], targets[t].sign);
              }
            }
          }
        });
  };
  if constexpr (std::is_same_v<Tier, Int256Tier>) {
    // The 256-bit accumulations cannot overflow when every |a_i·scale|·|b_j|, times the
    // number of pairs, is below 2^255: then the limbs are multiplied without any check.
    // (In 64 bits the checked operations cost no more, measured.)
    const auto [bits_a, bits_b, bits_pair] = operand_bits(products);
    if (bits_pair + bit_length(static_cast<uint128>(pairs)) + 1 <= 255 && bits_b <= 128) {
      const bool narrow_b = bits_b <= 64;
      if (bits_a <= 128)
        narrow_b ? run(UncheckedWideMac<2, 1>{}) : run(UncheckedWideMac<2, 2>{});
      else if (bits_a <= 192)
        narrow_b ? run(UncheckedWideMac<3, 1>{}) : run(UncheckedWideMac<3, 2>{});
      else
        narrow_b ? run(UncheckedWideMac<4, 1>{}) : run(UncheckedWideMac<4, 2>{});
    } else {
      run(CheckedMac<Tier>{});
    }
  } else if constexpr (is_limb_tier<Tier>) {
    constexpr std::size_t N = std::tuple_size_v<decltype(Acc{}.w)>;
    const auto bits = operand_bits(products);
    const int bound = bits.pair + bit_length(static_cast<uint128>(pairs)) + 1;
    if (bits.a <= 256 && bits.b <= 256 && bound <= static_cast<int>(64 * N) - 1)
      run(UncheckedLimbMac<N>{});
    else
      run(CheckedMac<Tier>{});
  } else if constexpr (std::is_same_v<Tier, Int128Tier> || std::is_same_v<Tier, Int128WideTier>) {
    // A checked 128-bit product is a library call (__muloti4): by the same bound it is not
    // needed, and where only the sums might overflow, only they are checked.
    const int pair_bits = operand_bits(products).pair;
    if (pair_bits + bit_length(static_cast<uint128>(pairs)) + 1 <= 127)
      run(UncheckedInt128Mac<Num>{});
    else if (pair_bits <= 127)
      run(SumCheckedInt128Mac<Num>{});
    else
      run(CheckedMac<Tier>{});
  } else {
    run(CheckedMac<Tier>{});
  }
  for (std::size_t t = 1; t < threads; ++t)
    rows[t].for_each([&](const Key& k, Acc* src) {
      Acc* dst = rows[0].row(k);
      for (std::size_t e = 0; e < width; ++e)
        if (src[e] != 0) Tier::add(dst[e], src[e], +1);
    });
  return std::move(rows[0]);
}

// The circle reduction of accumulated rows, row by row. Along a row only the inner exponent
// varies, so the circle pairs without the inner symbol are reduced once per row, and the
// inner symbol's pair once per cell into rows looked up once per row; each basis monomial
// then costs one multiply-add instead of a reduction of its digits and a hash look-up.
// Rows are split among `threads`; `lo` becomes the first inner exponent of the result.
template <class Tier>
Rows<typename Tier::Acc> reduce_circle_rows(Rows<typename Tier::Acc>& in, int& lo, const InnerSymbol& x,
                                            const std::vector<CirclePair>& circles, std::size_t threads) {
  using Acc = typename Tier::Acc;
  std::optional<CirclePair> own;  // the inner symbol's pair
  std::vector<CirclePair> others;
  for (const auto& p : circles)
    if (p.cos_index == x.symbol || p.sin_index == x.symbol)
      own = p;
    else
      others.push_back(p);
  const bool inner_is_cos = own && own->cos_index == x.symbol;
  const std::size_t fixed_symbol = !own ? x.symbol : inner_is_cos ? own->sin_index : own->cos_index;
  const InnerSymbol fixed_digit(fixed_symbol);  // the other symbol of the pair, fixed along a row
  // The inner exponents of the basis: c^a s^k (k >= 0) gives c^(a + 2j), j <= k/2, and
  // c^a s^k (k < 0) at most c^a; s^k gives s^k (k < 0) or s^0, s^1.
  const int hi = lo + static_cast<int>(in.width()) - 1;
  int out_lo = lo, out_hi = hi;
  if (inner_is_cos) {
    int k_max = 0;
    for (std::size_t r = 0; r < in.size(); ++r) k_max = std::max(k_max, in.key(r).exponent(fixed_symbol));
    out_lo = 0;
    out_hi = std::max(hi + k_max, 1);
  } else if (own) {
    out_lo = std::min(lo, 0);
    out_hi = std::max(hi, 1);
  }
  out_lo = std::max(out_lo, -kDigitMax);
  out_hi = std::min(out_hi, kDigitMax);
  const std::size_t out_width = static_cast<std::size_t>(out_hi - out_lo) + 1;
  auto out_of_range = [] { return std::overflow_error("exponent of a circle function would leave [-127, 127]"); };

  const auto other_words = detail::circle_words(others);
  std::vector<Rows<Acc>> outs;
  for (std::size_t t = 0; t < threads; ++t) outs.emplace_back(out_width, in.size() / threads + 16);
  split_work(
      in.size(), threads, [](std::size_t) { return std::size_t{1}; },
      [&](std::size_t t, std::size_t first, std::size_t last) {
        Rows<Acc>& out = outs[t];
        struct Target {
          Key base;  // the row's key with the other pairs reduced
          std::int64_t factor;
          std::vector<std::pair<int, std::uint32_t>> rows;  // (exponent of fixed_symbol, row in out)
        };
        std::vector<Target> targets;
        for (std::size_t r = first; r < last; ++r) {
          const Key& key = in.key(r);
          const Acc* cells = in.at(r);
          targets.clear();
          detail::reduce_circles(key, detail::unpack_circle_digits(key, other_words), others, 0, 1,
                                 [&](const Key& base, std::int64_t f) { targets.push_back({base, f, {}}); });
          if (!own) {
            for (const auto& target : targets) {
              Acc* dst = out.row(target.base);
              for (std::size_t e = 0; e < in.width(); ++e)
                if (cells[e] != 0) add_multiple<Tier>(dst[e], cells[e], target.factor);
            }
            continue;
          }
          const int fixed = key.exponent(fixed_symbol);
          auto row_of = [&](Target& target, int v) {
            for (const auto& [value, index] : target.rows)
              if (value == v) return out.at(index);
            const std::uint32_t index = out.index(fixed_digit.outer(target.base, fixed - v));
            target.rows.push_back({v, index});
            return out.at(index);
          };
          for (std::size_t e = 0; e < in.width(); ++e) {
            if (cells[e] == 0) continue;
            const int v = lo + static_cast<int>(e);
            detail::reduce_circle_pair(inner_is_cos ? v : fixed, inner_is_cos ? fixed : v, 1,
                                       [&](int a, int k, std::int64_t f) {
                                         const int cell = inner_is_cos ? a : k, other = inner_is_cos ? k : a;
                                         if (cell < out_lo || cell > out_hi || other > kDigitMax) throw out_of_range();
                                         const auto at = static_cast<std::size_t>(cell - out_lo);
                                         for (auto& target : targets)
                                           add_multiple<Tier>(row_of(target, other)[at], cells[e],
                                                              detail::checked_product(f, target.factor));
                                       });
          }
        }
      });
  for (std::size_t t = 1; t < threads; ++t)
    outs[t].for_each([&](const Key& k, Acc* src) {
      Acc* dst = outs[0].row(k);
      for (std::size_t e = 0; e < out_width; ++e)
        if (src[e] != 0) Tier::add(dst[e], src[e], +1);
    });
  lo = out_lo;
  return std::move(outs[0]);
}

template <class Acc>
std::vector<Term> collect_rows(Rows<Acc>& rows, int lo, const InnerSymbol& inner, auto&& to_rational) {
  std::size_t nonzero = 0;
  rows.for_each([&](const Key&, Acc* row) {
    nonzero += static_cast<std::size_t>(std::count_if(row, row + rows.width(), [](const Acc& v) { return v != 0; }));
  });
  std::vector<Term> terms;
  terms.reserve(nonzero);
  rows.for_each([&](const Key& k, Acc* row) {
    for (std::size_t e = 0; e < rows.width(); ++e)
      if (row[e] != 0) terms.push_back({inner.outer(k, -(lo + static_cast<int>(e))), to_rational(row[e])});
  });
  std::sort(terms.begin(), terms.end(), [](const Term& x, const Term& y) { return x.key < y.key; });
  return terms;
}

template <class Tier>
std::vector<Term> accumulate(const std::vector<IntegerProduct<Tier>>& products, const typename Tier::Acc& D,
                             const std::vector<CirclePair>& circles, const std::optional<InnerSymbol>& inner) {
  using Acc = typename Tier::Acc;
  std::size_t pairs = 0, sizes = 0;
  for (const auto& p : products) {
    pairs += p.a->size() * p.b->size();
    sizes += p.a->size() + p.b->size();
  }
  const auto ratio = [&](const Acc& v) { return Tier::ratio(v, D); };
  const std::size_t expected = std::min(2 * pairs, 4 * sizes + 64);
  if (inner) {
    int lo = 0;
    Rows<Acc> rows = accumulate_grouped(products, *inner, sizes, lo);
    if (!circles.empty())
      rows = reduce_circle_rows<Tier>(rows, lo, *inner, circles, !many_pairs(pairs) ? 1 : detail::available_threads());
    return collect_rows(rows, lo, *inner, ratio);
  }
  KeyMap<Acc> raw(expected);
  accumulate_flat(products, pairs, sizes, raw);
  if (circles.empty()) return collect(raw, ratio);
  // Each distinct unreduced monomial is reduced once (see the top of this file).
  KeyMap<Acc> reduced(raw.size());
  const auto words = detail::circle_words(circles);
  raw.for_each([&](const Key& k, Acc& v) {
    if (v == 0) return;
    const Digits d = detail::unpack_circle_digits(k, words);
    if (detail::is_reduced(d, circles)) {
      Tier::add(reduced[k], v, +1);
      return;
    }
    detail::reduce_circles(k, d, circles, 0, 1,
                           [&](const Key& basis, std::int64_t f) { add_multiple<Tier>(reduced[basis], v, f); });
  });
  return collect(reduced, ratio);
}

// The machine-integer form of the fused sum; throws Overflow if numerators, scales or
// the common denominator do not fit in 64 bits.
std::vector<IntegerProduct<Int64Tier>> small_form(std::span<const ProductTerm> terms, std::int64_t& D) {
  std::vector<IntegerProduct<Int64Tier>> products;
  std::vector<std::int64_t> dens;
  D = 1;
  struct Cached {
    const Series* s;
    Numerators<std::int64_t> n;
    std::int64_t D;
  };
  std::vector<Cached> cache;  // once per distinct operand
  auto numerators = [&](const Series* s, Numerators<std::int64_t>& n, std::int64_t& d) {
    auto it = std::find_if(cache.begin(), cache.end(), [&](const Cached& c) { return c.s == s; });
    if (it == cache.end()) {
      std::vector<std::int64_t> v;
      std::int64_t D_s = 1;
      if (!integer_numerators(*s, v, D_s)) return false;
      cache.push_back({s, std::make_shared<const std::vector<std::int64_t>>(std::move(v)), D_s});
      it = cache.end() - 1;
    }
    n = it->n;
    d = it->D;
    return true;
  };
  for (const auto& t : terms) {
    IntegerProduct<Int64Tier> p{t.a, t.b, {}, {}, 1};
    std::int64_t Da, Db, den;
    if (!t.factor.is_small() || !numerators(t.a, p.na, Da) || !numerators(t.b, p.nb, Db) ||
        __builtin_mul_overflow(Da, Db, &den) || __builtin_mul_overflow(den, t.factor.small_den(), &den) ||
        __builtin_mul_overflow(den, std::int64_t{2}, &den) ||
        __builtin_mul_overflow(D / std::gcd(D, den), den, &D))
      throw Overflow{};
    dens.push_back(den);
    products.push_back(std::move(p));
  }
  for (std::size_t k = 0; k < products.size(); ++k)
    if (__builtin_mul_overflow(D / dens[k], terms[k].factor.small_num(), &products[k].scale)) throw Overflow{};
  return products;
}

std::vector<IntegerProduct<BigTier>> big_form(std::span<const ProductTerm> terms, mpz_class& D) {
  using Cached = OperandNumerators<mpz_class>;
  // Once per distinct operand, on all cores when they are large.
  const auto operands = distinct_operands(terms);
  const auto numerators = per_operand<Cached>(operands, [](const Series& s) {
    Cached c;
    mpz_class last = 1;
    for (const auto& t : s.terms()) {
      mpz_class den = t.coef.denominator();
      if (den == last) continue;
      mpz_lcm(c.D.get_mpz_t(), c.D.get_mpz_t(), den.get_mpz_t());
      last = std::move(den);
    }
    mpz_class den = 1, quotient = c.D;
    std::vector<mpz_class> n;
    n.reserve(s.size());
    for (const auto& t : s.terms()) {
      mpz_class d = t.coef.denominator();
      if (d != den) {
        den = std::move(d);
        quotient = c.D / den;
      }
      n.push_back(t.coef.numerator() * quotient);
    }
    c.n = std::make_shared<const std::vector<mpz_class>>(std::move(n));
    return c;
  });
  std::vector<IntegerProduct<BigTier>> products;
  std::vector<mpz_class> dens;
  D = 1;
  for (const auto& t : terms) {
    const Cached& a = numerators[operand_index(operands, t.a)];
    const Cached& b = numerators[operand_index(operands, t.b)];
    mpz_class den = a.D * b.D;
    den *= 2 * t.factor.denominator();
    mpz_lcm(D.get_mpz_t(), D.get_mpz_t(), den.get_mpz_t());
    dens.push_back(std::move(den));
    products.push_back({t.a, t.b, a.n, b.n, 1});
  }
  for (std::size_t k = 0; k < products.size(); ++k) products[k].scale = D / dens[k] * terms[k].factor.numerator();
  return products;
}

// The narrowest machine tier (64 or 128 bits) in which the largest single pair product
// fits; a narrower one would certainly overflow, so it is not even tried.
int pair_product_bits(const std::vector<IntegerProduct<Int64Tier>>& products) {
  int bits = 64;
  auto max_abs = [](const std::vector<std::int64_t>& v) {
    std::int64_t m = 0;
    for (auto x : v) m = std::max(m, x < 0 ? -x : x);  // |INT64_MIN| never occurs: small values exclude it
    return m;
  };
  for (const auto& p : products) {
    const i128 ca = static_cast<i128>(max_abs(*p.na)) * (p.scale < 0 ? -p.scale : p.scale);
    std::int64_t narrow;
    i128 wide;
    if (__builtin_mul_overflow(ca, static_cast<i128>(max_abs(*p.nb)), &wide)) return 256;
    if (ca > INT64_MAX || __builtin_mul_overflow(static_cast<std::int64_t>(ca), max_abs(*p.nb), &narrow)) bits = 128;
  }
  return bits;
}

// The big form with every numerator and scale in 126 bits and D in 255: the 256-bit tier's
// input; false otherwise.
bool wide_form(const std::vector<IntegerProduct<BigTier>>& big, const mpz_class& D,
               std::vector<IntegerProduct<Int256Tier>>& out, Wide& wide_D) {
  auto narrow = [](const mpz_class& z, int128& v) {
    if (mpz_sizeinbase(z.get_mpz_t(), 2) > 126) return false;
    std::uint64_t limbs[2] = {0, 0};
    mpz_export(limbs, nullptr, -1, sizeof(std::uint64_t), 0, 0, z.get_mpz_t());
    const int128 m = static_cast<int128>((static_cast<uint128>(limbs[1]) << 64) | limbs[0]);
    v = sgn(z) < 0 ? -m : m;
    return true;
  };
  if (mpz_sizeinbase(D.get_mpz_t(), 2) > 254) return false;
  mpz_export(wide_D.w.data(), nullptr, -1, sizeof(std::uint64_t), 0, 0, D.get_mpz_t());  // D > 0
  auto products = narrowed<Int256Tier>(big, narrow);
  if (!products) return false;
  out = std::move(*products);
  return true;
}

// The 256-bit tier's input straight from the coefficients: in the high orders their
// numerators over a common denominator exceed 64 bits but mostly fit in 126, so they are
// formed in 128 bits, without GMP (only the per-product denominators and scales use it).
// False if a numerator or scale needs more than 126 bits, or D more than 254.
bool direct_wide_form(std::span<const ProductTerm> terms, std::vector<IntegerProduct<Int256Tier>>& out, Wide& wide_D) {
  if (!std::all_of(terms.begin(), terms.end(), [](const ProductTerm& t) { return t.factor.is_small(); })) return false;
  using Cached = OperandNumerators<int128>;
  const auto operands = distinct_operands(terms);
  const auto numerators = per_operand<Cached>(operands, [](const Series& s) {
    Cached c;
    std::vector<int128> v;
    if (detail::integer_numerators_128(s, v, c.D)) c.n = std::make_shared<const std::vector<int128>>(std::move(v));
    return c;
  });
  if (!std::all_of(numerators.begin(), numerators.end(), [](const Cached& c) { return c.n != nullptr; })) return false;
  auto to_mpz_128 = [](int128 v) {
    const uint128 m = magnitude(v);
    mpz_class z(static_cast<unsigned long>(static_cast<std::uint64_t>(m >> 64)));
    z <<= 64;
    z += static_cast<unsigned long>(static_cast<std::uint64_t>(m));
    return v < 0 ? mpz_class(-z) : z;
  };
  mpz_class D = 1;
  std::vector<mpz_class> dens;
  for (const auto& t : terms) {
    const Cached& a = numerators[operand_index(operands, t.a)];
    const Cached& b = numerators[operand_index(operands, t.b)];
    mpz_class den = to_mpz_128(a.D) * to_mpz_128(b.D) * 2 * t.factor.small_den();
    mpz_lcm(D.get_mpz_t(), D.get_mpz_t(), den.get_mpz_t());
    dens.push_back(std::move(den));
    out.push_back({t.a, t.b, a.n, b.n, 0});
  }
  if (mpz_sizeinbase(D.get_mpz_t(), 2) > 254) return false;
  mpz_export(wide_D.w.data(), nullptr, -1, sizeof(std::uint64_t), 0, 0, D.get_mpz_t());  // D > 0
  for (std::size_t k = 0; k < out.size(); ++k) {
    const mpz_class scale = D / dens[k] * terms[k].factor.small_num();
    if (mpz_sizeinbase(scale.get_mpz_t(), 2) > 126) return false;
    std::uint64_t limbs[2] = {0, 0};
    mpz_export(limbs, nullptr, -1, sizeof(std::uint64_t), 0, 0, scale.get_mpz_t());
    const int128 m = static_cast<int128>((static_cast<uint128>(limbs[1]) << 64) | limbs[0]);
    out[k].scale = sgn(scale) < 0 ? -m : m;
  }
  return true;
}

// The 256-bit tier's input accumulated in 128 bits when every pair product fits in 126 bits
// (a sum that overflows all the same goes on to 256 bits); nothing otherwise.
std::optional<std::vector<Term>> accumulate_in_128_bits(const std::vector<IntegerProduct<Int256Tier>>& wide,
                                                        const Wide& D, const std::vector<CirclePair>& circles,
                                                        const std::optional<InnerSymbol>& inner) {
  if ((D.w[2] | D.w[3]) != 0 || (D.w[1] >> 63) != 0) return std::nullopt;
  const auto d = static_cast<int128>((static_cast<uint128>(D.w[1]) << 64) | D.w[0]);
  if (operand_bits(wide).pair > 126) return std::nullopt;
  try {
    return accumulate<Int128WideTier>(same_numerators<Int128WideTier>(wide), d, circles, inner);
  } catch (const Overflow&) {
    return std::nullopt;
  }
}

// The big form in 384 or 512 bits (as the sum's bound allows) when every numerator and
// scale fits in 256 bits and D in 382 or 510; nothing otherwise, or if a sum overflows all
// the same (then GMP).
template <class Tier>
std::optional<std::vector<Term>> accumulate_in_limbs(const std::vector<IntegerProduct<BigTier>>& big,
                                                     const mpz_class& D, const std::vector<CirclePair>& circles,
                                                     const std::optional<InnerSymbol>& inner) {
  auto narrow = [](const mpz_class& z, Big4& v) {
    if (mpz_sizeinbase(z.get_mpz_t(), 2) > 256) return false;
    v.m = {};
    mpz_export(v.m.data(), nullptr, -1, sizeof(std::uint64_t), 0, 0, z.get_mpz_t());
    v.negative = sgn(z) < 0;
    return true;
  };
  typename Tier::Acc d;
  if (mpz_sizeinbase(D.get_mpz_t(), 2) > 64 * d.w.size() - 2) return std::nullopt;
  mpz_export(d.w.data(), nullptr, -1, sizeof(std::uint64_t), 0, 0, D.get_mpz_t());  // D > 0
  const auto wide = narrowed<Tier>(big, narrow);
  if (!wide) return std::nullopt;
  try {
    return accumulate<Tier>(*wide, d, circles, inner);
  } catch (const Overflow&) {
    return std::nullopt;
  }
}

// The bound of the big form's sums (as in accumulate_grouped): bits of the largest pair
// product plus those of the number of pairs, plus one.
int big_form_bound(const std::vector<IntegerProduct<BigTier>>& big) {
  std::size_t pairs = 0;
  for (const auto& p : big) pairs += p.a->size() * p.b->size();
  return operand_bits(big).pair + bit_length(static_cast<uint128>(pairs)) + 1;
}

std::vector<Term> sum_terms(std::span<const ProductTerm> terms, const SymbolSet& symbols) {
  const auto& circles = symbols.circle_pairs();
  std::size_t pairs = 0;
  for (const auto& t : terms) pairs += t.a->size() * t.b->size();
  const std::optional<InnerSymbol> inner =
      pairs < kGroupedPairs ? std::nullopt : choose_inner_symbol(terms, symbols.symbol_count());
  try {
    std::int64_t D;
    auto small = small_form(terms, D);
    const int bits = pair_product_bits(small);
    if (bits > 128) throw Overflow{};
    try {
      if (bits > 64) throw Overflow{};
      return accumulate<Int64Tier>(small, D, circles, inner);
    } catch (const Overflow&) {
      return accumulate<Int128Tier>(same_numerators<Int128Tier>(small), D, circles, inner);
    }
  } catch (const Overflow&) {
    std::vector<IntegerProduct<Int256Tier>> wide;
    Wide wide_D;
    const bool direct = direct_wide_form(terms, wide, wide_D);
    if (direct) {
      if (auto r = accumulate_in_128_bits(wide, wide_D, circles, inner)) return std::move(*r);
      try {
        return accumulate<Int256Tier>(wide, wide_D, circles, inner);
      } catch (const Overflow&) {
      }
    }
    mpz_class D;
    const auto big = big_form(terms, D);
    wide.clear();
    if (!direct && wide_form(big, D, wide, wide_D)) {
      if (auto r = accumulate_in_128_bits(wide, wide_D, circles, inner)) return std::move(*r);
      try {
        return accumulate<Int256Tier>(wide, wide_D, circles, inner);
      } catch (const Overflow&) {
      }
    }
    if (big_form_bound(big) <= 383)
      if (auto r = accumulate_in_limbs<Int384Tier>(big, D, circles, inner)) return std::move(*r);
    if (auto r = accumulate_in_limbs<Int512Tier>(big, D, circles, inner)) return std::move(*r);
    return accumulate<BigTier>(big, D, circles, inner);
  }
}
}  // namespace

Series sum_of_products(std::span<const ProductTerm> terms) {
  if (terms.empty()) throw std::invalid_argument("sum_of_products needs at least one product");
  const SymbolSetPtr& symbols = terms[0].a->symbols();
  std::vector<ProductTerm> live;
  for (const auto& t : terms) {
    require_same_symbols(*terms[0].a, *t.a);
    require_same_symbols(*t.a, *t.b);
    if (t.a->is_zero() || t.b->is_zero() || t.factor.is_zero()) continue;
    live.push_back(t);
  }
  if (live.empty()) return Series(symbols);
  const auto operands = distinct_operands(live);
  const auto extremes = per_operand<Extremes>(operands, extremes_of);
  for (const auto& t : live)
    check_product_range(*symbols, extremes[operand_index(operands, t.a)], extremes[operand_index(operands, t.b)]);
  return Series::from_canonical(symbols, sum_terms(live, *symbols));
}

Series operator*(const Series& a, const Series& b) {
  const ProductTerm t{&a, &b, Rational(1)};
  return sum_of_products(std::span<const ProductTerm>(&t, 1));
}

}  // namespace deprit
