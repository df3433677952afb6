// Kernel internals shared by the series operations: an open-addressing map keyed by
// packed keys, the circle-pair reduction to the normal form, and a builder that turns an
// arbitrary sum of terms into a canonical series.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "deprit/kernel/key.hpp"
#include "deprit/kernel/series.hpp"

namespace deprit::detail {

// Open addressing with linear probing. Canonical trig words are >= 0, so trig == -1
// marks an empty slot.
template <class V>
class KeyMap {
 public:
  struct Slot {
    Key key;
    V value;
  };
  explicit KeyMap(std::size_t expected = 16) { rehash(capacity_for(expected)); }

  V& operator[](const Key& k) { return find_or_insert(k, KeyHash{}(k)); }
  // The same with k's hash already computed (h = KeyHash{}(k)).
  V& find_or_insert(const Key& k, std::size_t h) {
    if ((size_ + 1) * 4 > slots_.size() * 3) rehash(slots_.size() * 2);
    std::size_t i = h & mask_;
    while (true) {
      Slot& s = slots_[i];
      if (s.key.trig == -1) {
        s.key = k;
        ++size_;
        return s.value;
      }
      if (s.key == k) return s.value;
      i = (i + 1) & mask_;
    }
  }
  std::size_t size() const noexcept { return size_; }
  // Starts loading the first slot of a key of hash h, so that a look-up issued a little
  // later finds it cached.
  void prefetch(std::size_t h) const noexcept { __builtin_prefetch(&slots_[h & mask_]); }
  // Room for n keys without growing. (A table larger than its contents costs its page
  // faults when it is first written, so callers size it from a count, not a bound.)
  void reserve(std::size_t n) {
    if (capacity_for(n) > slots_.size()) rehash(capacity_for(n));
  }
  template <class F>
  void for_each(F&& f) {
    for (auto& s : slots_)
      if (s.key.trig != -1) f(s.key, s.value);
  }

 private:
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c * 3 < n * 4 + 4) c *= 2;
    return c;
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{Key{{0, 0}, -1}, V{}});
    mask_ = capacity - 1;
    size_ = 0;
    for (auto& s : old)
      if (s.key.trig != -1) (*this)[s.key] = std::move(s.value);
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

// Integer numerators n_i with c_i = n_i / D; false if they do not fit in 64 bits. (The
// terms of a series share few denominators: each distinct one costs a gcd and a division.)
inline bool integer_numerators(const Series& s, std::vector<std::int64_t>& nums, std::int64_t& D) {
  D = 1;
  std::int64_t last = 1;
  for (const auto& t : s.terms()) {
    if (!t.coef.is_small()) return false;
    const std::int64_t d = t.coef.small_den();
    if (d == last || D % d == 0) continue;
    last = d;
    const std::int64_t g = std::gcd(D, d);
    if (__builtin_mul_overflow(D / g, d, &D)) return false;
  }
  nums.clear();
  nums.reserve(s.size());
  std::int64_t den = 1, quotient = D;
  for (const auto& t : s.terms()) {
    if (t.coef.small_den() != den) {
      den = t.coef.small_den();
      quotient = D / den;
    }
    std::int64_t n;
    if (__builtin_mul_overflow(t.coef.small_num(), quotient, &n)) return false;
    nums.push_back(n);
  }
  return true;
}

// The same in 128 bits, for coefficients (small or not) whose numerators and common
// denominator D fit in 126 bits: the numerators of the series of orders 9 to 14.
inline bool integer_numerators_128(const Series& s, std::vector<int128>& nums, int128& D) {
  constexpr int128 kLimit = int128(1) << 126;
  auto gcd128 = [](int128 a, int128 b) {  // positive arguments; once per distinct denominator
    while (b != 0) a = std::exchange(b, a % b);
    return a;
  };
  D = 1;
  int128 last = 1, n, d;
  for (const auto& t : s.terms()) {
    if (!t.coef.to_wide(n, d)) return false;
    if (d == last || D % d == 0) continue;
    last = d;
    if (__builtin_mul_overflow(D / gcd128(D, d), d, &D) || D >= kLimit) return false;
  }
  nums.clear();
  nums.reserve(s.size());
  int128 den = 1, quotient = D;
  for (const auto& t : s.terms()) {
    t.coef.to_wide(n, d);
    if (d != den) {
      den = d;
      quotient = D / den;
    }
    if (__builtin_mul_overflow(n, quotient, &n) || n >= kLimit || n <= -kLimit) return false;
    nums.push_back(n);
  }
  return true;
}

using Digits = std::array<int, kMaxSymbols>;

inline Digits unpack_monomial(const Key& k) {
  Digits d{};
  for (std::size_t w = 0; w < kMonomialWords; ++w) {
    auto part = unpack_word(k.mono[w]);
    std::copy(part.begin(), part.end(), d.begin() + static_cast<std::ptrdiff_t>(w * kDigitsPerWord));
  }
  return d;
}

// The words of a monomial that hold some digit of the circle pairs.
inline std::array<bool, kMonomialWords> circle_words(const std::vector<CirclePair>& circles) {
  std::array<bool, kMonomialWords> w{};
  for (const auto& p : circles) w[p.cos_index / kDigitsPerWord] = w[p.sin_index / kDigitsPerWord] = true;
  return w;
}
// The digits of those words only (the others left 0): all that is_reduced and the circle
// reduction of a packed key read.
inline Digits unpack_circle_digits(const Key& k, const std::array<bool, kMonomialWords>& words) {
  Digits d{};
  for (std::size_t w = 0; w < kMonomialWords; ++w)
    if (words[w]) {
      const auto part = unpack_word(k.mono[w]);
      std::copy(part.begin(), part.end(), d.begin() + static_cast<std::ptrdiff_t>(w * kDigitsPerWord));
    }
  return d;
}

inline std::array<std::int64_t, kMonomialWords> pack_monomial(const Digits& d) {
  std::array<std::int64_t, kMonomialWords> m{};
  for (std::size_t w = 0; w < kMonomialWords; ++w)
    m[w] = pack_word(std::span<const int>(d.data() + w * kDigitsPerWord, kDigitsPerWord));
  return m;
}

inline bool is_reduced(const Digits& d, const std::vector<CirclePair>& circles) {
  for (const auto& p : circles) {
    int a = d[p.cos_index], k = d[p.sin_index];
    if (a < 0 || (k >= 0 && k > 1) || (k < 0 && a > 1)) return false;
  }
  return true;
}

std::int64_t binomial(int n, int k);

inline std::int64_t checked_product(std::int64_t x, std::int64_t y) {
  std::int64_t r;
  if (__builtin_mul_overflow(x, y, &r)) throw std::overflow_error("circle reduction factor overflow");
  return r;
}

// Rewrites c^a s^k of one circle pair (c² + s² = 1) in the basis
// {c^a, c^a s : a >= 0} ∪ {s^k, c s^k : k < 0}, calling emit(a', k', integer factor) for each
// basis monomial c^a' s^k'. Throws std::domain_error for a negative power of the cosine,
// which is not in Q[c, s, 1/s].
template <class Emit>
void reduce_circle_pair(int a, int k, std::int64_t factor, Emit&& emit) {
  if (a < 0) throw std::domain_error("negative power of a circle cosine is outside Q[c, s, 1/s]");
  // s^k with k >= 0: s^(k mod 2) (1 - c^2)^(k div 2).
  auto reduce_sine_power = [&](int ca, int sk, std::int64_t f) {
    const int q = sk / 2, r = sk % 2;
    for (int j = 0; j <= q; ++j) emit(ca + 2 * j, r, checked_product(f, (j % 2 ? -1 : 1) * binomial(q, j)));
  };
  if (k >= 0) {
    reduce_sine_power(a, k, factor);
  } else if (a <= 1) {
    emit(a, k, factor);
  } else {
    // c^a = c^(a mod 2) (1 - s^2)^(a div 2); powers of s that become >= 0 reduce again.
    const int q = a / 2, r = a % 2;
    for (int j = 0; j <= q; ++j) {
      const std::int64_t f = checked_product(factor, (j % 2 ? -1 : 1) * binomial(q, j));
      if (k + 2 * j < 0)
        emit(r, k + 2 * j, f);
      else
        reduce_sine_power(r, k + 2 * j, f);
    }
  }
}

// The same for every circle pair from `from` on, calling emit(digits, integer factor).
template <class Emit>
void reduce_circles(const Digits& d, const std::vector<CirclePair>& circles, std::size_t from, std::int64_t factor,
                    Emit&& emit) {
  if (from == circles.size()) {
    emit(d, factor);
    return;
  }
  const CirclePair p = circles[from];
  Digits e = d;
  reduce_circle_pair(d[p.cos_index], d[p.sin_index], factor, [&](int a, int k, std::int64_t f) {
    e[p.cos_index] = a;
    e[p.sin_index] = k;
    reduce_circles(e, circles, from + 1, f, emit);
  });
}

// The digit `symbol` of a packed key moved by delta (the packing is linear in the digits;
// the caller keeps the digit in range).
inline void shift_digit(Key& k, std::size_t symbol, int delta) {
  k.mono[symbol / kDigitsPerWord] += delta * digit_weight(symbol % kDigitsPerWord);
}

// The same reduction on a packed key whose digits are d (only the circle pairs' are read),
// calling emit(key, integer factor): the basis keys are the key with its circle digits
// moved, without repacking the monomial.
template <class Emit>
void reduce_circles(const Key& key, const Digits& d, const std::vector<CirclePair>& circles, std::size_t from,
                    std::int64_t factor, Emit&& emit) {
  if (from == circles.size()) {
    emit(key, factor);
    return;
  }
  const CirclePair p = circles[from];
  const int a0 = d[p.cos_index], k0 = d[p.sin_index];
  reduce_circle_pair(a0, k0, factor, [&](int a, int k, std::int64_t f) {
    if (a > kDigitMax) throw std::overflow_error("exponent of a circle cosine would leave [-127, 127]");
    Key r = key;
    shift_digit(r, p.cos_index, a - a0);
    shift_digit(r, p.sin_index, k - k0);
    reduce_circles(r, d, circles, from + 1, f, emit);
  });
}

// The canonical trigonometric word of ±argument: cos(−x) = cos x, sin(−x) = −sin x, and
// sin 0 = 0. Returns false for a vanishing term; sets `negate` when the sign flips.
inline bool canonical_trig(std::int64_t argument, bool is_sin, std::int64_t& trig, bool& negate) {
  negate = argument < 0 && is_sin;
  if (argument < 0) argument = -argument;
  if (argument == 0 && is_sin) return false;
  trig = Key::make_trig(argument, is_sin);
  return true;
}

// Accumulates terms given with unreduced monomials and any trig sign; finish() returns
// the canonical series.
class SeriesBuilder {
 public:
  explicit SeriesBuilder(SymbolSetPtr symbols, std::size_t expected = 16)
      : symbols_(std::move(symbols)), map_(expected) {}
  // multipliers: packed trig argument of any sign.
  void add(const Digits& exponents, std::int64_t argument, bool is_sin, const Rational& coef);
  void add_canonical(const Key& key, const Rational& coef) { map_[key] += coef; }
  // A key with a canonical trigonometric word and a monomial of digits d, maybe unreduced.
  void add_unreduced(const Key& key, const Digits& d, const Rational& coef);
  Series finish();

 private:
  SymbolSetPtr symbols_;
  KeyMap<Rational> map_;
};

}  // namespace deprit::detail
