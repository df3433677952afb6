// A model's coordinates for the generic propagator (numerics/problem_coordinates.hpp): the
// symbols from the model's [values] against the same values written in C++
// (andoyer_symbols), its refusals, and Newton's chart of its [chart] — the attitude model's
// inclinations, which the built-in attitude propagator also solves for (AttitudeCoordinates)
// and without which Newton's iteration fails at the paper's test1 (J = 10⁻³ rad).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/numerics/problem_coordinates.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"

namespace {
using namespace deprit;
using Coordinates = ProblemCoordinates<double, 3>;

std::vector<std::pair<std::string, double>> named(const AttitudeParameters<double>& p) {
  return {{"n", p.n}, {"kappa", p.kappa}, {"a1", p.a1}, {"a3", p.a3}};
}

TEST(ProblemCoordinates, TheAttitudeModelsValuesAreTheAndoyerSymbols) {
  const auto c = attitude::paper_case("test2");
  const Coordinates coordinates(attitude::problem(), named(c.parameters));
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> angle(-10, 10), ratio(-0.99, 0.99);
  for (int k = 0; k < 50; ++k) {
    const double M = 0.5 + ratio(random) * ratio(random);
    const AndoyerState<double> x{angle(random), angle(random), angle(random), M * ratio(random), M, M * ratio(random)};
    std::array<double, kAttitudeSymbols> s{};
    coordinates.symbols(x.as_array(), s);
    EXPECT_EQ(s, andoyer_symbols(x, c.parameters));  // the same arithmetic, to the bit
  }
}

TEST(ProblemCoordinates, ChartIsTheInclinationsAndInvertsItself) {
  const auto c = attitude::paper_case("test1");
  const Coordinates coordinates(attitude::problem(), named(c.parameters));
  const auto x = c.osculating.as_array();
  const auto u = coordinates.to_chart(x);
  EXPECT_DOUBLE_EQ(u[3], 70 * std::numbers::pi / 180);  // I
  EXPECT_NEAR(u[5], 1e-3, 1e-12);                       // J, resolved to ε/sin J by N = cos J
  EXPECT_EQ(u[4], x[4]);
  const auto back = coordinates.from_chart(u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(back[i], x[i], 4e-16) << i;
  // A model without a [chart]: the identity.
  Problem plain = attitude::problem();
  plain.chart.clear();
  const Coordinates identity(plain, named(c.parameters));
  EXPECT_EQ(identity.to_chart(x), x);
  EXPECT_EQ(identity.from_chart(x), x);
}

TEST(ProblemCoordinates, RefusalsNameWhatIsWrong) {
  const auto c = attitude::paper_case("test2");
  const Problem& problem = attitude::problem();
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  auto params = named(c.parameters);
  params.pop_back();
  EXPECT_EQ(message([&] { Coordinates(problem, params); }),
            "no value for the parameter 'a3' (give n, kappa, a1, a3)");
  params.emplace_back("a3", std::nan(""));
  EXPECT_EQ(message([&] { Coordinates(problem, params); }), "the parameter 'a3' is not finite");
  const Coordinates coordinates(problem, named(c.parameters));
  std::array<double, kAttitudeSymbols> s{};
  EXPECT_EQ(message([&] { coordinates.symbols({0, 0, 0, 1.5, 1, 0.5}, s); }),
            "sI = sqrt(1 - cI^2) is not a real number at this state");
  EXPECT_EQ(message([&] { coordinates.to_chart({0, 0, 0, 0.5, 1, 1.5}); }),
            "sJ = sqrt(1 - cJ^2) is not a real number at this state");
  EXPECT_EQ(message([&] { coordinates.symbols({0, std::nan(""), 0, 0.5, 1, 0.5}, s); }), "mu is not finite");
}

// The order-6 theory of the model file, interpreted, through the model's coordinates and
// through the attitude model's own (AttitudeCoordinates, its chart written in C++).
class Test1Newton : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Theory theory = build_theory(attitude::problem(), 6, {}, true);
    doc_ = new SeriesDocument{theory.symbols, named_series(theory)};
  }
  static void TearDownTestSuite() { delete doc_; }
  static SeriesDocument* doc_;
  using Generic = Propagator<double, InterpretedTheory<double, 3>, Coordinates, 3>;
  static Generic generic(const Problem& problem, const attitude::PaperCase& c) {
    return Generic(InterpretedTheory<double, 3>(*doc_, layout_of(problem)), Coordinates(problem, named(c.parameters)),
                   c.osculating.as_array());
  }
};
SeriesDocument* Test1Newton::doc_ = nullptr;

TEST_F(Test1Newton, TheModelsChartSolvesForTheMeanStateAsTheBuiltInOneDoes) {
  const auto c = attitude::paper_case("test1");
  const Generic g = generic(attitude::problem(), c);
  EXPECT_GT(g.newton_iterations(), 0);
  const auto at_epoch = g.state(0.0);
  const auto x = c.osculating.as_array();
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(at_epoch[i], x[i], 8 * 2.3e-16) << i;

  AttitudePropagator<double, attitude::InterpretedTheory<double>> builtin(attitude::InterpretedTheory<double>(*doc_),
                                                                          c.parameters, c.osculating);
  for (int k = 0; k <= 20; ++k) {
    const double t = 30 * c.orbital_period * k / 20;
    const auto a = g.state(t), b = builtin.state(t).as_array();
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-13 * std::max(1.0, std::fabs(b[i]))) << k << " " << i;
  }
}

TEST_F(Test1Newton, WithoutTheChartNewtonFailsWithAClearError) {
  // In (L, N) the difference steps cross |N| = M and M's rounding moves J by ε/sin J, so
  // the residual stalls above rounding: an exception, never a silent bad mean state.
  Problem plain = attitude::problem();
  plain.chart.clear();
  try {
    generic(plain, attitude::paper_case("test1"));
    FAIL() << "Newton's iteration converged without the chart";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge (residual"), std::string::npos) << e.what();
  }
}

}  // namespace
