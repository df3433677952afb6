#include "deprit/io/expression.hpp"

#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace deprit {

bool is_reserved_word(std::string_view name) { return name == "cos" || name == "sin"; }

namespace {

// Deeper nesting is refused, so that hostile input cannot exhaust the stack.
constexpr int kMaxDepth = 200;
// A larger exponent (of a number, or of 10 in a decimal) is refused before it is computed.
constexpr long kMaxExponent = 10000;

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// coef · Π x_i^e_i as written, before the circle reduction: s^2 of a circle pair (c, s)
// stays one monomial here although its canonical form is 1 − c², so that 1/s^2 divides by a
// monomial.
struct Monomial {
  Rational coef;
  std::vector<int> exponents;
};

// The value of a sub-expression: a series, or a linear combination of angles (which may
// only end up inside cos or sin).
struct Value {
  Series series;
  std::optional<Monomial> monomial;        // when the series is a monomial as written
  bool is_angle = false;
  std::vector<Rational> angle;             // coefficients per angle, when is_angle
  std::vector<std::size_t> angle_position; // where each angle first appears (npos: absent)
};

class Parser {
 public:
  Parser(std::string_view text, const SymbolSetPtr& symbols, const TextOrigin& origin)
      : text_(text), symbols_(symbols), origin_(origin) {}

  Series parse() {
    skip_space();
    if (at_end()) fail(pos_, "expected an expression");
    Value v = expression(0);
    skip_space();
    if (!at_end()) fail(pos_, found("expected an operator or the end of the expression", pos_));
    require_series(v);
    return std::move(v.series);
  }

 private:
  std::string_view text_;
  const SymbolSetPtr& symbols_;
  const TextOrigin& origin_;
  std::size_t pos_ = 0;

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    std::size_t line = origin_.line, column = origin_.column;
    for (std::size_t i = 0; i < at && i < text_.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(text_[i]);
      if (c == '\n') {
        ++line;
        column = 1;
      } else if ((c & 0xC0) != 0x80) {
        ++column;
      }
    }
    throw ParseError(origin_.source, line, column, message);
  }

  // message + ", found '<token>'", appended piecewise: GCC 12 misreports -Wrestrict on a + chain.
  std::string found(std::string message, std::size_t at) const {
    message += ", found ";
    message += describe(at);
    return message;
  }
  std::string describe(std::size_t at) const {
    if (at >= text_.size()) return "the end";
    std::size_t end = at + 1;
    if (is_letter(text_[at]) || is_digit(text_[at]))
      while (end < text_.size() && (is_letter(text_[end]) || is_digit(text_[end]) || text_[end] == '_')) ++end;
    std::string out = "'";  // appended piecewise: GCC 12 misreports -Wrestrict on a + chain
    out += text_.substr(at, end - at);
    out += '\'';
    return out;
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  void skip_space() {
    while (!at_end() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  void expect(char c, const std::string& what) {
    skip_space();
    if (peek() != c) fail(pos_, found("expected " + what, pos_));
    ++pos_;
  }

  // Runs a kernel operation, reporting what it refuses at `at`.
  template <class F>
  Series kernel(std::size_t at, F&& f) const {
    try {
      return f();
    } catch (const ParseError&) {
      throw;
    } catch (const std::exception& e) {
      fail(at, e.what());
    }
  }

  Value of_series(Series s, std::optional<Monomial> m = std::nullopt) const {
    Value v{std::move(s), std::move(m), false, {}, {}};
    return v;
  }
  Value number(const Rational& q) const {
    return of_series(Series::constant(symbols_, q), Monomial{q, std::vector<int>(symbols_->symbol_count(), 0)});
  }

  void require_series(const Value& v) const {
    if (!v.is_angle) return;
    for (std::size_t j = 0; j < v.angle.size(); ++j)
      if (v.angle_position[j] != std::string_view::npos)
        fail(v.angle_position[j], "the angle '" + symbols_->angles()[j] +
                                      "' is outside cos(...) and sin(...): a Poisson series holds angles only there");
    fail(pos_, "an angle outside cos(...) and sin(...)");
  }

  // The value of a constant series, if it is one.
  static std::optional<Rational> constant_of(const Series& s) {
    if (s.is_zero()) return Rational(0);
    if (s.size() != 1) return std::nullopt;
    const TermSpec t = s.unpack(s.terms()[0]);
    if (t.is_sin) return std::nullopt;
    for (int e : t.exponents)
      if (e != 0) return std::nullopt;
    for (int m : t.multipliers)
      if (m != 0) return std::nullopt;
    return t.coef;
  }

  Value make_angle(std::size_t j, std::size_t at) const {
    Value v = of_series(Series(symbols_));
    v.is_angle = true;
    v.angle.assign(symbols_->angle_count(), Rational(0));
    v.angle_position.assign(symbols_->angle_count(), std::string_view::npos);
    v.angle[j] = Rational(1);
    v.angle_position[j] = at;
    return v;
  }

  static void scale_angle(Value& v, const Rational& k) {
    for (auto& a : v.angle) a *= k;
  }

  // a ± b.
  Value add(Value a, Value b, bool subtract, std::size_t at) const {
    if (a.is_angle || b.is_angle) {
      // An angle plus a constant phase is not an integer combination of angles; only 0 is.
      for (const Value* side : {&a, &b})
        if (!side->is_angle) {
          const auto c = constant_of(side->series);
          if (!c) require_series(a.is_angle ? a : b);
          if (!c->is_zero()) fail(at, "cos and sin take an integer combination of angles, without a constant phase");
        }
      if (!b.is_angle) return a;
      if (subtract) scale_angle(b, Rational(-1));
      if (!a.is_angle) return b;
      for (std::size_t j = 0; j < a.angle.size(); ++j) {
        a.angle[j] += b.angle[j];
        if (a.angle_position[j] == std::string_view::npos) a.angle_position[j] = b.angle_position[j];
      }
      return a;
    }
    Series s = kernel(at, [&] { return subtract ? std::move(a.series) - b.series : std::move(a.series) + b.series; });
    return of_series(std::move(s));
  }

  Value multiply(Value a, Value b, std::size_t at) const {
    if (a.is_angle && b.is_angle) require_series(b);
    if (a.is_angle || b.is_angle) {
      Value& angle = a.is_angle ? a : b;
      const Value& other = a.is_angle ? b : a;
      const auto c = constant_of(other.series);
      if (!c) require_series(angle);
      scale_angle(angle, *c);
      return std::move(angle);
    }
    std::optional<Monomial> m;
    if (a.monomial && b.monomial) {
      m = Monomial{a.monomial->coef * b.monomial->coef, a.monomial->exponents};
      for (std::size_t i = 0; i < m->exponents.size(); ++i) m->exponents[i] += b.monomial->exponents[i];
    }
    Series s = kernel(at, [&] { return a.series * b.series; });
    return of_series(std::move(s), std::move(m));
  }

  Value divide(Value a, Value b, std::size_t at, std::size_t divisor_at) const {
    if (b.is_angle) require_series(b);
    if (!b.monomial) {
      const auto c = constant_of(b.series);
      if (c && c->is_zero()) fail(divisor_at, "division by zero");
      if (!c)
        fail(divisor_at, "division by a sum or by a cos or sin is not a Poisson series: divide only by a number or a monomial");
      b.monomial = Monomial{*c, std::vector<int>(symbols_->symbol_count(), 0)};
    }
    if (b.monomial->coef.is_zero()) fail(divisor_at, "division by zero");
    const Rational inverse = Rational(1) / b.monomial->coef;
    if (a.is_angle) {
      for (int e : b.monomial->exponents)
        if (e != 0) require_series(a);
      scale_angle(a, inverse);
      return a;
    }
    std::optional<Monomial> m;
    if (a.monomial) {
      m = Monomial{a.monomial->coef * inverse, a.monomial->exponents};
      for (std::size_t i = 0; i < m->exponents.size(); ++i) m->exponents[i] -= b.monomial->exponents[i];
    }
    Series s = kernel(at, [&] { return divide_by_monomial(std::move(a.series), b.monomial->exponents) * inverse; });
    return of_series(std::move(s), std::move(m));
  }

  Value power(Value base, long exponent, std::size_t at, std::size_t base_at) const {
    if (base.is_angle) require_series(base);
    if (exponent < 0 && !base.monomial) {
      const auto c = constant_of(base.series);
      if (!c) fail(base_at, "a negative power of a sum or of a cos or sin is not a Poisson series: only of a monomial");
      base.monomial = Monomial{*c, std::vector<int>(symbols_->symbol_count(), 0)};
    }
    if (base.monomial) {
      Monomial m = *base.monomial;
      if (m.coef.is_zero() && exponent < 0) fail(at, "division by zero");
      for (auto& e : m.exponents) {
        const long p = static_cast<long>(e) * exponent;
        if (p < -127 || p > 127) fail(at, "the power leaves the exponent range [-127, 127]");
        e = static_cast<int>(p);
      }
      Rational coef(1);
      for (long k = 0; k < (exponent < 0 ? -exponent : exponent); ++k) coef *= base.monomial->coef;
      if (exponent < 0) coef = Rational(1) / coef;
      m.coef = coef;
      Series s = kernel(at, [&] { return multiply_by_monomial(Series::constant(symbols_, coef), m.exponents); });
      return of_series(std::move(s), std::move(m));
    }
    if (exponent > 127) fail(at, "the exponent of a sum must be at most 127");
    Series s = kernel(at, [&] { return pow(base.series, static_cast<int>(exponent)); });
    return of_series(std::move(s));
  }

  Value trig(bool is_sin, Value arg, std::size_t arg_at) const {
    const std::size_t na = symbols_->angle_count();
    std::vector<int> m(na, 0);
    if (!arg.is_angle) {
      const auto c = constant_of(arg.series);
      if (!c) {
        std::string name;
        const TermSpec t = arg.series.unpack(arg.series.terms()[0]);
        for (std::size_t i = 0; i < t.exponents.size() && name.empty(); ++i)
          if (t.exponents[i] != 0) name = symbols_->symbols()[i];
        fail(arg_at, std::string(is_sin ? "sin" : "cos") + " of " + (name.empty() ? "a cos or sin" : "'" + name + "'") +
                         ", which is not an angle: the argument must be an integer combination of angles");
      }
      if (!c->is_zero())
        fail(arg_at, std::string(is_sin ? "sin" : "cos") +
                         " of a number other than 0 is not exact: the argument must be an integer combination of angles");
    } else {
      for (std::size_t j = 0; j < na; ++j) {
        const Rational& k = arg.angle[j];
        const std::size_t at = arg.angle_position[j] == std::string_view::npos ? arg_at : arg.angle_position[j];
        if (!k.is_integer())
          fail(at, "the multiple " + k.to_string() + " of the angle '" + symbols_->angles()[j] +
                       "' is not an integer: cos and sin take integer combinations of angles");
        if (!k.is_small() || k.small_num() < -127 || k.small_num() > 127)
          fail(at, "the multiple of the angle '" + symbols_->angles()[j] + "' is outside [-127, 127]");
        m[j] = static_cast<int>(k.small_num());
      }
    }
    Series s = kernel(arg_at, [&] { return is_sin ? Series::sine(symbols_, m) : Series::cosine(symbols_, m); });
    return of_series(std::move(s));
  }

  Value expression(int depth) {
    if (depth > kMaxDepth) fail(pos_, "the expression is nested too deeply");
    skip_space();
    Value v = term(depth);
    for (;;) {
      skip_space();
      const std::size_t at = pos_;
      if (accept('+'))
        v = add(std::move(v), term(depth), false, at);
      else if (accept('-'))
        v = add(std::move(v), term(depth), true, at);
      else
        return v;
    }
  }

  Value term(int depth) {
    Value v = factor(depth);
    for (;;) {
      skip_space();
      const std::size_t at = pos_;
      if (accept('*')) {
        v = multiply(std::move(v), factor(depth), at);
      } else if (accept('/')) {
        skip_space();
        const std::size_t divisor_at = pos_;
        v = divide(std::move(v), factor(depth), at, divisor_at);
      } else {
        return v;
      }
    }
  }

  Value factor(int depth) {
    if (depth > kMaxDepth) fail(pos_, "the expression is nested too deeply");
    skip_space();
    const std::size_t at = pos_;
    if (accept('+')) return factor(depth + 1);
    if (accept('-')) {
      Value v = factor(depth + 1);
      if (v.is_angle) {
        scale_angle(v, Rational(-1));
        return v;
      }
      if (v.monomial) v.monomial->coef = -v.monomial->coef;
      v.series = kernel(at, [&] { return -v.series; });
      return v;
    }
    skip_space();
    const std::size_t base_at = pos_;
    Value base = primary(depth);
    skip_space();
    const std::size_t caret = pos_;
    if (!accept('^')) return base;
    const long exponent = integer_exponent();
    skip_space();
    if (peek() == '^') fail(pos_, "a power of a power needs parentheses: (a^b)^c");
    return power(std::move(base), exponent, caret, base_at);
  }

  long integer_exponent() {
    skip_space();
    const bool parenthesised = accept('(');
    skip_space();
    bool negative = false;
    if (accept('-'))
      negative = true;
    else
      accept('+');
    skip_space();
    const std::size_t at = pos_;
    if (!is_digit(peek())) fail(at, found("the exponent must be an integer", at));
    long value = 0;
    while (is_digit(peek())) {
      value = value * 10 + (peek() - '0');
      if (value > kMaxExponent) fail(at, "the exponent is too large");
      ++pos_;
    }
    if (peek() == '.' || peek() == 'e' || peek() == 'E') fail(at, "the exponent must be an integer");
    if (parenthesised) {
      skip_space();
      if (peek() == '/' || peek() == '*') fail(at, "the exponent must be an integer");
      expect(')', "')'");
    }
    return negative ? -value : value;
  }

  Value primary(int depth) {
    skip_space();
    const std::size_t at = pos_;
    const char c = peek();
    if (c == '(') {
      ++pos_;
      Value v = expression(depth + 1);
      expect(')', "')'");
      return v;
    }
    if (is_digit(c) || (c == '.' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))) return number(read_number());
    if (is_letter(c)) {
      std::size_t end = pos_;
      while (end < text_.size() && (is_letter(text_[end]) || is_digit(text_[end]) || text_[end] == '_')) ++end;
      const std::string_view name = text_.substr(pos_, end - pos_);
      pos_ = end;
      if (is_reserved_word(name)) {
        skip_space();
        if (peek() != '(') fail(pos_, "expected '(' after " + std::string(name));
        ++pos_;
        skip_space();
        const std::size_t arg_at = pos_;
        Value arg = expression(depth + 1);
        expect(')', "')'");
        return trig(name == "sin", std::move(arg), arg_at);
      }
      if (const auto s = symbols_->find_symbol(name)) {
        std::vector<int> e(symbols_->symbol_count(), 0);
        e[*s] = 1;
        return of_series(Series::symbol(symbols_, name), Monomial{Rational(1), std::move(e)});
      }
      if (const auto j = symbols_->find_angle(name)) return make_angle(*j, at);
      fail(at, "unknown symbol '" + std::string(name) + "'");
    }
    fail(at, found("expected a number, a symbol, '(' or cos/sin", at));
  }

  Rational read_number() {
    DecimalScan d = scan_decimal(text_, pos_);
    if (!d.value) fail(d.error_at, d.error);
    if (is_letter(peek()) || peek() == '_') fail(pos_, found("a number must be followed by an operator", pos_));
    return std::move(*d.value);
  }
};

}  // namespace

DecimalScan scan_decimal(std::string_view text, std::size_t& pos) {
  auto digit = [&] { return pos < text.size() && is_digit(text[pos]); };
  std::string digits;
  long decimals = 0;
  while (digit()) digits += text[pos++];
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    while (digit()) {
      digits += text[pos++];
      ++decimals;
    }
  }
  if (digits.empty()) return {std::nullopt, pos, "expected a digit"};
  long exponent = 0;
  if (pos < text.size() && (text[pos] == 'e' || text[pos] == 'E')) {
    const std::size_t at = pos++;
    bool negative = false;
    if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) negative = text[pos++] == '-';
    if (!digit()) return {std::nullopt, at, "expected the digits of an exponent"};
    while (digit()) {
      exponent = exponent * 10 + (text[pos++] - '0');
      if (exponent > kMaxExponent) return {std::nullopt, at, "the exponent of the number is too large"};
    }
    if (negative) exponent = -exponent;
  }
  const long shift = exponent - decimals;
  std::string ten(static_cast<std::size_t>(shift < 0 ? -shift : shift) + 1, '0');
  ten[0] = '1';
  const Rational mantissa = Rational::parse(digits);
  return {shift >= 0 ? mantissa * Rational::parse(ten) : mantissa / Rational::parse(ten)};
}

Series parse_expression(std::string_view text, const SymbolSetPtr& symbols, const TextOrigin& origin) {
  if (!symbols) throw std::invalid_argument("parse_expression: no symbol set");
  return Parser(text, symbols, origin).parse();
}

}  // namespace deprit
