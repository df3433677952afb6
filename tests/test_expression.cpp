// The infix expression reader: exact values, canonical expansion, the refusals with their
// positions, and two properties over random input — the text form reads back to the same
// series, and random expression trees read to series that evaluate to the trees' values.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "deprit/io/expression.hpp"
#include "deprit/io/text.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;
using deprit::testing::RandomSeries;

// Concatenation without a + chain of temporaries, which GCC 12 misreports (-Wrestrict).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out += ... += parts);
  return out;
}

// A problem-neutral symbol set: momenta x, y, a parameter k, a circle pair (c, s); angles a, b.
SymbolSetPtr generic_symbols() { return SymbolSet::make({"x", "y", "k", "c", "s"}, {"a", "b"}, {{"c", "s"}}); }

Series num(const SymbolSetPtr& s, std::int64_t p, std::int64_t q = 1) { return Series::constant(s, Rational(p, q)); }
Series cosine(const SymbolSetPtr& s, int a, int b) {
  const int m[] = {a, b};
  return Series::cosine(s, m);
}
Series sine(const SymbolSetPtr& s, int a, int b) {
  const int m[] = {a, b};
  return Series::sine(s, m);
}

TEST(Expression, ReadsNumbersExactly) {
  const auto s = generic_symbols();
  EXPECT_EQ(parse_expression("3/4", s), num(s, 3, 4));
  EXPECT_EQ(parse_expression("0.1", s), num(s, 1, 10));
  EXPECT_EQ(parse_expression(".25", s), num(s, 1, 4));
  EXPECT_EQ(parse_expression("1.5e-3", s), num(s, 3, 2000));
  EXPECT_EQ(parse_expression("2E2", s), num(s, 200));
  EXPECT_EQ(parse_expression("-0", s), Series(s));
  EXPECT_EQ(parse_expression("123456789012345678901234567890", s),
            Series::constant(s, Rational::parse("123456789012345678901234567890")));
}

TEST(Expression, ExpandsProductsPowersAndTrigonometry) {
  const auto s = generic_symbols();
  const Series x = Series::symbol(s, "x"), y = Series::symbol(s, "y"), k = Series::symbol(s, "k");
  EXPECT_EQ(parse_expression("-k*x*c", s), -(k * x * Series::symbol(s, "c")));
  EXPECT_EQ(parse_expression("(x + y)^2", s), x * x + num(s, 2) * x * y + y * y);
  EXPECT_EQ(parse_expression("(x - y)*(x + y)", s), x * x - y * y);
  // sin²a = (1 − cos 2a)/2, and sin a cos b = [sin(a + b) + sin(a − b)]/2.
  EXPECT_EQ(parse_expression("sin(a)^2", s), num(s, 1, 2) - num(s, 1, 2) * cosine(s, 2, 0));
  EXPECT_EQ(parse_expression("sin(a)*cos(b)", s), num(s, 1, 2) * (sine(s, 1, 1) + sine(s, 1, -1)));
  // Integer combinations, in any arrangement, with the canonical sign.
  EXPECT_EQ(parse_expression("cos(2*(a - b))", s), cosine(s, 2, -2));
  EXPECT_EQ(parse_expression("cos(-2*a + 2*b)", s), cosine(s, 2, -2));
  EXPECT_EQ(parse_expression("sin(b*3 - a)", s), -sine(s, 1, -3));
  EXPECT_EQ(parse_expression("cos(a - a)", s), num(s, 1));
  EXPECT_EQ(parse_expression("sin(0)", s), Series(s));
  EXPECT_EQ(parse_expression("cos(4/2*a)", s), cosine(s, 2, 0));
  // c² + s² = 1 is known.
  EXPECT_EQ(parse_expression("c^2 + s^2", s), num(s, 1));
  // Unary signs and precedence: -x^2 is -(x^2); 2^-1 is 1/2.
  EXPECT_EQ(parse_expression("-x^2", s), -(x * x));
  EXPECT_EQ(parse_expression("2^-1 + 2^(-1)", s), num(s, 1));
  EXPECT_EQ(parse_expression("- - x", s), x);
  EXPECT_EQ(parse_expression("2*-x", s), num(s, -2) * x);
  EXPECT_EQ(parse_expression("x\n  + y", s), x + y);
}

TEST(Expression, DividesByNumbersAndMonomials) {
  const auto s = generic_symbols();
  const Series x = Series::symbol(s, "x"), ix = Series::symbol(s, "x", -1), is = Series::symbol(s, "s", -1);
  EXPECT_EQ(parse_expression("(x + 1)/x", s), num(s, 1) + ix);
  EXPECT_EQ(parse_expression("x^-3", s), Series::symbol(s, "x", -3));
  EXPECT_EQ(parse_expression("(2*x)^-2", s), num(s, 1, 4) * Series::symbol(s, "x", -2));
  // s² is 1 − c² in the canonical basis, but as written it is a monomial: 1/s² is s⁻².
  EXPECT_EQ(parse_expression("1/s^2", s), is * is);
  EXPECT_EQ(parse_expression("c^2/(x*s)", s), (num(s, 1) - Series::symbol(s, "s") * Series::symbol(s, "s")) * ix * is);
  EXPECT_EQ(parse_expression("x/(3/4)", s), num(s, 4, 3) * x);
}

// The position of the error, as "line:column: message".
std::string error_of(std::string_view text, const TextOrigin& origin = {}) {
  try {
    parse_expression(text, generic_symbols(), origin);
  } catch (const ParseError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message();
  }
  return "no error";
}

void expect_error(std::string_view text, const std::string& position, const std::string& words) {
  const std::string e = error_of(text);
  EXPECT_EQ(e.substr(0, position.size() + 1), position + ":") << text << " -> " << e;
  EXPECT_NE(e.find(words), std::string::npos) << text << " -> " << e;
}

TEST(Expression, RefusesWhatIsNotAFinitePoissonSeriesAtItsPosition) {
  expect_error("", "1:1", "expected an expression");
  expect_error("x + zeta", "1:5", "unknown symbol 'zeta'");
  expect_error("cos(x)", "1:5", "'x', which is not an angle");
  expect_error("1 + sin(k*a)", "1:11", "the angle 'a' is outside");
  expect_error("cos(a/2)", "1:5", "multiple 1/2 of the angle 'a' is not an integer");
  expect_error("cos(b + 0.5*a)", "1:13", "multiple 1/2 of the angle 'a'");
  expect_error("x*a", "1:3", "the angle 'a' is outside cos(...) and sin(...)");
  expect_error("a", "1:1", "the angle 'a' is outside");
  expect_error("cos(a + 1)", "1:7", "without a constant phase");
  expect_error("cos(1)", "1:5", "number other than 0");
  expect_error("x/(x + y)", "1:3", "division by a sum");
  expect_error("x/cos(a)", "1:3", "division by a sum or by a cos or sin");
  expect_error("x/0", "1:3", "division by zero");
  expect_error("(x + y)^-1", "1:1", "negative power of a sum");
  expect_error("x^0.5", "1:3", "the exponent must be an integer");
  expect_error("x^(1/2)", "1:4", "the exponent must be an integer");
  expect_error("x^y", "1:3", "the exponent must be an integer");
  expect_error("x^2^3", "1:4", "a power of a power");
  expect_error("2x", "1:2", "a number must be followed by an operator");
  expect_error("x y", "1:3", "expected an operator or the end of the expression, found 'y'");
  expect_error("(x + y", "1:7", "expected ')'");
  expect_error("cos a", "1:5", "expected '(' after cos");
  expect_error("x + * y", "1:5", "expected a number, a symbol");
  expect_error("1/c", "1:2", "circle");                    // a negative power of a circle cosine
  expect_error("x^200", "1:2", "exponent range");          // outside the packed keys
  expect_error("cos(200*a)", "1:9", "outside [-127, 127]");
  expect_error(cat(std::string(300, '('), "x", std::string(300, ')')), "1:202", "nested too deeply");
}

TEST(Expression, ErrorPositionsFollowTheOriginAndTheLines) {
  EXPECT_EQ(error_of("x +\n  cos(y)", {"model.toml", 7, 12}).substr(0, 4), "8:7:");
  EXPECT_EQ(error_of("x + zeta", {"model.toml", 7, 12}).substr(0, 5), "7:16:");
  try {
    parse_expression("zeta", generic_symbols(), {"m.toml", 3, 9});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "m.toml:3:9: unknown symbol 'zeta'");
  }
}

TEST(Expression, IdentifiersCosAndSinAreReserved) {
  EXPECT_TRUE(is_reserved_word("cos"));
  EXPECT_TRUE(is_reserved_word("sin"));
  EXPECT_FALSE(is_reserved_word("cosine"));
  const auto s = SymbolSet::make({"cosx", "sin_2"}, {"t"});
  EXPECT_EQ(parse_expression("cosx*sin_2", s), Series::symbol(s, "cosx") * Series::symbol(s, "sin_2"));
}

// Property: the text form of any canonical series reads back to the same series.
TEST(Expression, TextFormReadsBackToTheSameSeries) {
  RandomSeries g(1515);
  for (int i = 0; i < 300; ++i) {
    const Series f = g();
    EXPECT_EQ(parse_expression(to_text(f), g.symbols()), f) << to_text(f);
  }
}

// Property: a random expression tree, written as text and evaluated in long double,
// against the series read from the text evaluated at the same point.
class RandomTree {
 public:
  explicit RandomTree(unsigned seed) : rng_(seed) {
    const double phi = real(0.3, 2.8);
    values_ = {real(0.5, 1.5), real(-1.5, -0.5), real(0.7, 1.3), std::cos(phi), std::sin(phi)};
    angles_ = {real(-3, 3), real(-3, 3)};
  }
  struct Node {
    std::string text;
    long double value;
  };

  Node make(int depth) {
    if (depth == 0 || pick(0, 3) == 0) return leaf();
    switch (pick(0, 6)) {
      case 0: {
        Node a = make(depth - 1), b = make(depth - 1);
        return {cat("(", a.text, " + ", b.text, ")"), a.value + b.value};
      }
      case 1: {
        Node a = make(depth - 1), b = make(depth - 1);
        return {cat(a.text, " - (", b.text, ")"), a.value - b.value};
      }
      case 2: {
        Node a = make(depth - 1), b = make(depth - 1);
        return {cat("(", a.text, ")*(", b.text, ")"), a.value * b.value};
      }
      case 3: {  // division by a number or a monomial
        Node a = make(depth - 1), m = monomial();
        return {cat("(", a.text, ")/(", m.text, ")"), a.value / m.value};
      }
      case 4: {  // a small power of a sub-expression
        Node a = make(depth - 1);
        const int n = pick(0, 3);
        return {cat("(", a.text, ")^", std::to_string(n)), std::pow(a.value, static_cast<long double>(n))};
      }
      case 5: {  // a negative power of a monomial
        Node m = monomial();
        const int n = pick(1, 2);
        return {cat("(", m.text, ")^-", std::to_string(n)), std::pow(m.value, static_cast<long double>(-n))};
      }
      default: {
        Node a = make(depth - 1);
        return {cat("-(", a.text, ")"), -a.value};
      }
    }
  }

  std::vector<double> symbol_values() const { return {values_.begin(), values_.end()}; }
  std::vector<double> angle_values() const { return {angles_.begin(), angles_.end()}; }

 private:
  std::mt19937 rng_;
  std::vector<long double> values_, angles_;
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  Node number() {
    switch (pick(0, 2)) {
      case 0: {
        const int n = pick(1, 9);
        return {std::to_string(n), static_cast<long double>(n)};
      }
      case 1: {
        const int p = pick(1, 9), q = pick(1, 9);
        return {cat("(", std::to_string(p), "/", std::to_string(q), ")"), static_cast<long double>(p) / q};
      }
      default: {
        const int n = pick(1, 999);
        return {cat("0.", std::to_string(1000 + n).substr(1)), n / 1000.0L};
      }
    }
  }
  Node monomial() {
    static const char* names[] = {"x", "y", "k", "s"};  // not c: no negative powers of a circle cosine
    static const int index[] = {0, 1, 2, 4};
    const int i = pick(0, 3);
    Node n = number();
    return {cat(n.text, "*", names[i]), n.value * values_[static_cast<std::size_t>(index[i])]};
  }
  Node leaf() {
    static const char* names[] = {"x", "y", "k", "c", "s"};
    switch (pick(0, 2)) {
      case 0:
        return number();
      case 1: {
        const int i = pick(0, 4);
        return {names[i], values_[static_cast<std::size_t>(i)]};
      }
      default: {
        const int p = pick(-3, 3), q = pick(-3, 3);
        const bool is_sin = pick(0, 1) == 1;
        const std::string arg = cat(std::to_string(p), "*a + ", std::to_string(q), "*b");
        const long double x = p * angles_[0] + q * angles_[1];
        return {cat(is_sin ? "sin(" : "cos(", arg, ")"), is_sin ? std::sin(x) : std::cos(x)};
      }
    }
  }
};

TEST(Expression, RandomTreesEvaluateToTheirValues) {
  const auto s = generic_symbols();
  for (unsigned seed = 0; seed < 400; ++seed) {
    RandomTree t(seed);
    const auto node = t.make(4);
    const Series f = parse_expression(node.text, s);
    const double v = evaluate<double>(f, t.symbol_values(), t.angle_values());
    // The tree's value is computed in long double, the series' in double from exact
    // coefficients: they agree to rounding, relative to the size of the terms.
    double scale = 1;
    for (const auto& term : f.terms()) {
      const TermSpec u = f.unpack(term);
      double m = std::abs(u.coef.to_double());
      for (std::size_t i = 0; i < u.exponents.size(); ++i) m *= std::pow(std::abs(t.symbol_values()[i]), u.exponents[i]);
      scale += m;
    }
    EXPECT_NEAR(v, static_cast<double>(node.value), 1e-12 * scale) << node.text;
  }
}

}  // namespace
