#include "deprit/io/formula.hpp"

#include <algorithm>
#include <optional>
#include <string_view>
#include <utility>

#include "deprit/io/json.hpp"

namespace deprit {

namespace {
constexpr int kMaxDepth = 200;       // nesting: hostile input cannot exhaust the stack
constexpr long kMaxExponent = 10000;  // of a power
bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::optional<Formula::Op> function_named(std::string_view name) {
  using Op = Formula::Op;
  static constexpr std::pair<std::string_view, Op> functions[] = {
      {"sqrt", Op::sqrt}, {"cos", Op::cos}, {"sin", Op::sin}, {"acos", Op::acos},
      {"asin", Op::asin}, {"atan", Op::atan}, {"exp", Op::exp}, {"log", Op::log}};
  for (const auto& [n, op] : functions)
    if (n == name) return op;
  return std::nullopt;
}
bool is_function(Formula::Op op) { return op >= Formula::Op::sqrt; }
}  // namespace

// Recursive descent straight into postfix code.
class FormulaParser {
 public:
  FormulaParser(std::string_view text, const std::vector<std::string>& names, const TextOrigin& origin, Formula& out)
      : text_(text), names_(names), origin_(origin), out_(out) {}

  void parse() {
    skip_space();
    if (at_end()) fail(pos_, "expected a formula");
    sum(0);
    skip_space();
    if (!at_end()) fail(pos_, "expected an operator or the end of the formula");
    std::sort(out_.uses_.begin(), out_.uses_.end());
    out_.uses_.erase(std::unique(out_.uses_.begin(), out_.uses_.end()), out_.uses_.end());
  }

 private:
  std::string_view text_;
  const std::vector<std::string>& names_;
  const TextOrigin& origin_;
  Formula& out_;
  std::size_t pos_ = 0;
  std::size_t stack_ = 0;

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    std::size_t line = origin_.line, column = origin_.column;
    for (std::size_t i = 0; i < at && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) {
        ++column;
      }
    }
    throw ParseError(origin_.source, line, column, message);
  }
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  void skip_space() {
    while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(pos_, std::string("expected '") + c + "'");
    ++pos_;
  }
  void emit(Formula::Op op, std::size_t index = 0, int exponent = 0) {
    out_.program_.push_back({op, index, exponent});
    if (op == Formula::Op::number || op == Formula::Op::name) out_.depth_ = std::max(out_.depth_, ++stack_);
    else if (op != Formula::Op::negate && op != Formula::Op::power && !is_function(op)) --stack_;
  }
  void nest(int depth) const {
    if (depth > kMaxDepth) fail(pos_, "the formula is nested too deeply");
  }

  void sum(int depth) {
    nest(depth);
    term(depth);
    for (;;) {
      if (accept('+')) {
        term(depth);
        emit(Formula::Op::add);
      } else if (accept('-')) {
        term(depth);
        emit(Formula::Op::subtract);
      } else {
        return;
      }
    }
  }
  void term(int depth) {
    factor(depth);
    for (;;) {
      if (accept('*')) {
        factor(depth);
        emit(Formula::Op::multiply);
      } else if (accept('/')) {
        factor(depth);
        emit(Formula::Op::divide);
      } else {
        return;
      }
    }
  }
  void factor(int depth) {
    nest(depth);
    if (accept('-')) {
      factor(depth + 1);
      emit(Formula::Op::negate);
    } else if (accept('+')) {
      factor(depth + 1);
    } else {
      power(depth);
    }
  }
  void power(int depth) {
    primary(depth);
    if (!accept('^')) return;
    skip_space();
    const bool parenthesised = accept('(');
    skip_space();
    bool negative = false;
    if (peek() == '+' || peek() == '-') negative = text_[pos_++] == '-';
    const std::size_t at = pos_;
    if (!is_digit(peek())) fail(at, "the exponent must be an integer");
    long value = 0;
    while (is_digit(peek())) {
      value = value * 10 + (text_[pos_++] - '0');
      if (value > kMaxExponent) fail(at, "the exponent is too large");
    }
    if (peek() == '.' || peek() == 'e' || peek() == 'E') fail(at, "the exponent must be an integer");
    if (parenthesised) expect(')');
    emit(Formula::Op::power, 0, static_cast<int>(negative ? -value : value));
  }
  void primary(int depth) {
    skip_space();
    const std::size_t at = pos_;
    const char c = peek();
    if (c == '(') {
      ++pos_;
      sum(depth + 1);
      expect(')');
      return;
    }
    if (is_digit(c) || (c == '.' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))) {
      out_.constants_.push_back(number());
      emit(Formula::Op::number, out_.constants_.size() - 1);
      return;
    }
    if (is_letter(c)) {
      std::size_t end = pos_;
      while (end < text_.size() && (is_letter(text_[end]) || is_digit(text_[end]) || text_[end] == '_')) ++end;
      const std::string_view name = text_.substr(pos_, end - pos_);
      pos_ = end;
      // A function's name followed by '(' (a name is never followed by one otherwise), so
      // that a model may still call a symbol "log".
      const auto f = function_named(name);
      if (f && (skip_space(), peek() == '(' || std::find(names_.begin(), names_.end(), name) == names_.end())) {
        expect('(');
        sum(depth + 1);
        expect(')');
        emit(*f);
        return;
      }
      const auto it = std::find(names_.begin(), names_.end(), name);
      if (it == names_.end()) fail(at, "unknown name '" + std::string(name) + "' (a formula may use " + [&] {
                                         std::string list;
                                         for (const auto& n : names_) list += (list.empty() ? "" : ", ") + n;
                                         return list.empty() ? std::string("no name") : list;
                                       }() + ")");
      const auto index = static_cast<std::size_t>(it - names_.begin());
      out_.uses_.push_back(index);
      emit(Formula::Op::name, index);
      return;
    }
    fail(at, "expected a number, a name, '(' or a function (sqrt, cos, sin, acos, asin, atan, exp, log)");
  }
  Rational number() {
    DecimalScan d = scan_decimal(text_, pos_);
    if (!d.value) fail(d.error_at, d.error);
    if (is_letter(peek()) || peek() == '_') fail(pos_, "a number must be followed by an operator");
    return std::move(*d.value);
  }
};

Formula::Formula(std::string_view text, const std::vector<std::string>& names, const TextOrigin& origin)
    : text_(text) {
  FormulaParser(text, names, origin, *this).parse();
}

}  // namespace deprit
