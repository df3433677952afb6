// The paper's Section 4 cases: the set-up (docs/units.md) reproduces the ten printed
// double-averaged initial states, each to within one unit of its last printed digit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deprit/io/json.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/theory.hpp"

namespace {
using namespace deprit;

// A printed value and the unit of its last printed digit.
struct Printed {
  double value, unit;
};

AndoyerState<double> paper_mean(const attitude::PaperCase& c, Gauge gauge) {
  const attitude::Theory theory = attitude::build_theory(4, gauge, {}, true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  AttitudePropagator<double, attitude::InterpretedTheory<double>> p(attitude::InterpretedTheory<double>(doc), c.parameters,
                                                                    c.osculating);
  return p.mean();
}

void expect_printed(double value, Printed printed, const char* what) {
  EXPECT_LE(std::fabs(value - printed.value), printed.unit)
      << what << ": " << value << " against the printed " << printed.value << ", "
      << (value - printed.value) / printed.unit << " units of the last digit";
}

// Section 4, the paragraph after Figure 2 (test1) and the one after Figure 4 (test2).
TEST(PaperCases, Test1ReproducesThePrintedDoubleAveragedState) {
  const auto m = paper_mean(attitude::paper_case("test1"), Gauge::paper);
  expect_printed(m.mu, {0.005824457466, 1e-12}, "mu''");
  expect_printed(m.nu, {-0.005932985721, 1e-12}, "nu''");
  expect_printed(m.ell, {1.0003166358, 1e-10}, "ell''");
  expect_printed(m.L, {0.34164643181, 1e-11}, "L''");
  // Printed M0' = 1.000000025, a zero short (docs/errata.md): M' − 1 is 2.5·10⁻⁹, and so
  // the printed digits are those of 1.0000000025.
  expect_printed(m.M, {1.0000000025, 1e-10}, "M' (erratum)");
  EXPECT_GT(std::fabs(m.M - 1.000000025), 2e-8) << "the printed M0' would be right after all";
}

TEST(PaperCases, Test2ReproducesThePrintedDoubleAveragedState) {
  const auto m = paper_mean(attitude::paper_case("test2"), Gauge::paper);
  expect_printed(m.mu, {0.00030577890713, 1e-14}, "mu''");
  expect_printed(m.nu, {-0.0005329981843, 1e-13}, "nu''");
  expect_printed(m.ell, {0.9999991669, 1e-10}, "ell''");
  expect_printed(m.M, {1.0000016387, 1e-10}, "M'");
  expect_printed(m.L, {0.577352484, 1e-9}, "L''");
}

// The candidates docs/units.md rejects miss the printed digits by far more than a unit.
TEST(PaperCases, TheOtherReadingsMissThePrintedStates) {
  const auto total = paper_mean(attitude::paper_case("test2", attitude::kPaperGM, attitude::SpinRate::total), Gauge::paper);
  EXPECT_GT(std::fabs(total.mu - 0.00030577890713), 1e-5);  // |ω| = 1 rpm: μ″ = 0.000413
  const auto iers = paper_mean(attitude::paper_case("test2", attitude::kEarthGM), Gauge::paper);
  EXPECT_GT(std::fabs(iers.mu - 0.00030577890713), 5e-14);  // 11 units of the last digit
  const auto zero_mean = paper_mean(attitude::paper_case("test1"), Gauge::zero_mean);
  EXPECT_GT(std::fabs(zero_mean.mu - 0.005824457466), 5e-12);  // 7.5 units
}

TEST(PaperCases, AxialSpinFixesTheAngularMomentumOfBothCases) {
  const double rpm = 2 * std::numbers::pi / 60;
  for (const char* name : {"test1", "test2"}) {
    const auto c = attitude::paper_case(name);
    EXPECT_DOUBLE_EQ(c.angular_momentum, 600 * rpm) << name;
    EXPECT_DOUBLE_EQ(c.parameters.a1, c.angular_momentum / 400) << name;
    EXPECT_DOUBLE_EQ(c.parameters.a3, c.angular_momentum / 600) << name;
  }
  // |ω| = 1 rpm: with ω₃ = M cos J / C and |ω⊥| = M sin J / A.
  const auto t = attitude::paper_case("test2", attitude::kPaperGM, attitude::SpinRate::total);
  const double cJ2 = 1.0 / 3, sJ2 = 2.0 / 3;
  EXPECT_NEAR(t.angular_momentum * std::sqrt(cJ2 / (600.0 * 600) + sJ2 / (400.0 * 400)), rpm, 1e-15);
}

TEST(PaperCases, RejectsBadInput) {
  EXPECT_THROW(attitude::paper_case("test3"), std::invalid_argument);
  EXPECT_THROW(attitude::paper_case("test1", -1), std::invalid_argument);
  EXPECT_THROW(attitude::paper_case("test1", std::nan("")), std::invalid_argument);
  EXPECT_THROW(attitude::parse_spin_rate("fast"), std::invalid_argument);
}

}  // namespace
