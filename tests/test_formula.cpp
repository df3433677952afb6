// Numeric formulas (io/formula.hpp): their values against the same arithmetic written in
// C++, the order of operations, and each kind of error at its line:column.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "deprit/io/formula.hpp"
#include "deprit/io/json.hpp"

namespace {
using namespace deprit;

const std::vector<std::string> kNames = {"L", "M", "cI"};

double value(const char* text, std::vector<double> v) {
  return Formula(text, kNames)(std::span<const double>(v));
}

TEST(Formula, ValuesAgreeWithTheArithmeticWrittenOut) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 100; ++k) {
    const double L = u(random), M = 3 + u(random), c = u(random) / 2;
    EXPECT_DOUBLE_EQ(value("L/M", {L, M, c}), L / M);
    EXPECT_DOUBLE_EQ(value("sqrt(1 - cI^2)", {L, M, c}), std::sqrt(1 - c * c));
    EXPECT_DOUBLE_EQ(value("-L^2*M/(2*M - 1.5e-1) + 3/4", {L, M, c}), -(L * L) * M / (2 * M - 0.15) + 0.75);
    EXPECT_DOUBLE_EQ(value("M^(-2) - -L", {L, M, c}), 1 / (M * M) + L);
    EXPECT_DOUBLE_EQ(value("M*cos(acos(cI))", {L, M, c}), M * std::cos(std::acos(c)));
    EXPECT_DOUBLE_EQ(value("sin(L) + asin(cI)/2", {L, M, c}), std::sin(L) + std::asin(c) / 2);
    EXPECT_DOUBLE_EQ(value("atan(L/M) - exp(cI)*log(M)", {L, M, c}), std::atan(L / M) - std::exp(c) * std::log(M));
  }
}

TEST(Formula, AFunctionsNameIsASymbolsUnlessAParenthesisFollows) {
  const std::vector<std::string> names = {"log", "x"};
  const std::vector<double> v = {2, 0.5};
  EXPECT_EQ(Formula("log*x", names)(std::span<const double>(v)), 1);
  EXPECT_EQ(Formula("log (x)", names)(std::span<const double>(v)), std::log(0.5));
}

TEST(Formula, PrecedenceAndSigns) {
  EXPECT_EQ(value("-2^2", {0, 0, 0}), -4);         // -(2^2)
  EXPECT_EQ(value("2*3^2 - 4/2/2", {0, 0, 0}), 17);  // left to right
  EXPECT_EQ(value("+(1 + 2) * .5", {0, 0, 0}), 1.5);
}

TEST(Formula, UsesListsTheNamesOnce) {
  EXPECT_EQ(Formula("cI*L + L/cI", kNames).uses(), (std::vector<std::size_t>{0, 2}));
  EXPECT_TRUE(Formula("1/3", kNames).uses().empty());
}

TEST(Formula, ExactConstantsInEveryType) {
  const std::vector<long double> v = {0, 0, 0};
  EXPECT_EQ(Formula("1/3", kNames)(std::span<const long double>(v)), 1.0L / 3);
  EXPECT_EQ(Formula("0.1", kNames)(std::span<const long double>(v)), 1.0L / 10);
}

TEST(Formula, OutsideTheDomainGivesNonFiniteValues) {
  EXPECT_TRUE(std::isnan(value("sqrt(1 - cI^2)", {0, 0, 2})));
  EXPECT_FALSE(std::isfinite(value("L/M", {1, 0, 0})));
  EXPECT_TRUE(std::isnan(value("acos(cI)", {0, 0, 1.5})));
  EXPECT_TRUE(std::isnan(value("asin(cI)", {0, 0, -1.5})));
  EXPECT_TRUE(std::isnan(value("log(cI)", {0, 0, -1})));
  EXPECT_FALSE(std::isfinite(value("log(cI)", {0, 0, 0})));
  EXPECT_EQ(value("acos(cI)", {0, 0, 1}), 0);
}

void expect_error(const char* text, std::size_t line, std::size_t column, const std::string& words) {
  try {
    Formula(text, kNames, TextOrigin{"m.toml", 3, 8});
    ADD_FAILURE() << "no error for " << text;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(e.message().find(words), std::string::npos) << e.what();
  }
}

TEST(Formula, ErrorsAtTheirPosition) {
  expect_error("", 3, 8, "expected a formula");
  expect_error("L/", 3, 10, "expected a number, a name");
  expect_error("L + theta", 3, 12, "unknown name 'theta'");
  expect_error("L^0.5", 3, 10, "the exponent must be an integer");
  expect_error("sqrt L", 3, 13, "expected '('");
  expect_error("cos", 3, 11, "expected '('");
  expect_error("tan(L)", 3, 8, "unknown name 'tan'");
  expect_error("(L", 3, 10, "expected ')'");
  expect_error("L\n  M", 4, 3, "expected an operator");
  expect_error("2L", 3, 9, "a number must be followed by an operator");
  expect_error(std::string(300, '(').c_str(), 3, 8 + 201, "nested too deeply");
}

}  // namespace
