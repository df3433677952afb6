// Packed keys of Poisson-series terms.
//
// A term is  coef * x_0^e_0 ... x_{k-1}^e_{k-1} * cos|sin(m_0 θ_0 + ... + m_{a-1} θ_{a-1}).
// Exponents and multipliers are packed by Kronecker substitution in balanced radix
// R = 255 (digits in [-127, 127]), seven digits to a 64-bit word, the first symbol (or
// angle) in the most significant digit. Two facts make this fast and canonical:
//  * the product of monomials is the sum of their packed words, and cos(a ± b) needs the
//    packed a ± b, as long as no digit leaves [-127, 127] (checked before every product);
//  * in balanced radix the sign of a packed word is the sign of its most significant
//    non-zero digit, so the canonical trigonometric form (first non-zero multiplier
//    positive) is "packed >= 0", and canonicalising is a sign test and a negation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

namespace deprit {

inline constexpr int kDigitMax = 127;
inline constexpr std::int64_t kRadix = 2 * kDigitMax + 1;
inline constexpr std::size_t kDigitsPerWord = 7;
inline constexpr std::size_t kMonomialWords = 2;  // Key, KeyHash and the product assume two words
inline constexpr std::size_t kMaxSymbols = kDigitsPerWord * kMonomialWords;
inline constexpr std::size_t kMaxAngles = kDigitsPerWord;

// Weight of digit d (0 = most significant) in a word.
constexpr std::int64_t digit_weight(std::size_t d) {
  std::int64_t w = 1;
  for (std::size_t i = d + 1; i < kDigitsPerWord; ++i) w *= kRadix;
  return w;
}

// Balanced-radix digits of a word, most significant first. Adding 127 to every digit (the
// constant kDigitOffset) turns the balanced digits into ordinary ones in [0, 254], below
// 255^7 < 2^63: then each digit is one unsigned division by the constant 255 (a multiply).
inline constexpr std::uint64_t kDigitOffset = [] {
  std::uint64_t o = 0;
  for (std::size_t i = 0; i < kDigitsPerWord; ++i) o = o * static_cast<std::uint64_t>(kRadix) + kDigitMax;
  return o;
}();
inline std::array<int, kDigitsPerWord> unpack_word(std::int64_t w) noexcept {
  std::array<int, kDigitsPerWord> d{};
  std::uint64_t u = static_cast<std::uint64_t>(w) + kDigitOffset;
  for (std::size_t i = kDigitsPerWord; i-- > 0;) {
    const std::uint64_t q = u / static_cast<std::uint64_t>(kRadix);
    d[i] = static_cast<int>(u - q * static_cast<std::uint64_t>(kRadix)) - kDigitMax;
    u = q;
  }
  return d;
}

inline std::int64_t pack_word(std::span<const int> digits) {
  std::int64_t w = 0;
  for (std::size_t i = 0; i < kDigitsPerWord; ++i) {
    int v = i < digits.size() ? digits[i] : 0;
    if (v > kDigitMax || v < -kDigitMax) throw std::overflow_error("exponent or multiplier outside [-127, 127]");
    w = w * kRadix + v;
  }
  return w;
}

struct Key {
  std::array<std::int64_t, kMonomialWords> mono{};  // packed exponents
  std::int64_t trig = 0;  // 2 * packed multipliers (>= 0, canonical) + 1 for sin, 0 for cos

  bool is_sin() const noexcept { return (trig & 1) != 0; }
  std::int64_t argument() const noexcept { return trig >> 1; }
  static std::int64_t make_trig(std::int64_t argument, bool sin) noexcept { return 2 * argument + (sin ? 1 : 0); }

  int exponent(std::size_t symbol) const noexcept {
    return unpack_word(mono[symbol / kDigitsPerWord])[symbol % kDigitsPerWord];
  }
  int multiplier(std::size_t angle) const noexcept { return unpack_word(argument())[angle]; }
  bool is_constant_monomial() const noexcept { return mono[0] == 0 && mono[1] == 0; }

  // Spelled out: the defaulted form compiles to a memcmp call on this hot path.
  friend bool operator==(const Key& a, const Key& b) noexcept {
    return a.trig == b.trig && a.mono[0] == b.mono[0] && a.mono[1] == b.mono[1];
  }
  // Terms are ordered by trigonometric argument (cos before sin), then by monomial:
  // a deterministic order that groups the terms of one argument together.
  friend bool operator<(const Key& a, const Key& b) noexcept {
    if (a.trig != b.trig) return a.trig < b.trig;
    if (a.mono[0] != b.mono[0]) return a.mono[0] < b.mono[0];
    return a.mono[1] < b.mono[1];
  }
};

struct KeyHash {
  std::size_t operator()(const Key& k) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(k.trig) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.mono[0]) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.mono[1]) * 0xD6E8FEB86659FD93ull + (h << 6) + (h >> 2);
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};

}  // namespace deprit
