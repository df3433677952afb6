// The generic Propagator (numerics/propagator.hpp) on a problem of one canonical pair: the
// Duffing oscillator of models/duffing.toml, H = J + βJ² sin⁴θ in the action–angle variables
// (θ, J) of its linear part, q = √(2J) sin θ, p = √(2J) cos θ. Its theory is interpreted
// from the series build_theory names, through layout_of(problem), with a Coordinates of a
// few lines; the propagated (θ, J) are checked against an RK4 integration of Hamilton's
// equations q̇ = p, ṗ = −q − βq³ in (q, p), which knows nothing of the theory.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/model/problem.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"

namespace {
using namespace deprit;

const std::string kModels = DEPRIT_MODELS_DIR;

// The symbols of the Duffing theory are (J, beta); the state is (theta, J), J > 0.
class DuffingCoordinates {
 public:
  explicit DuffingCoordinates(double beta) : beta_(beta) {}
  std::size_t symbol_count() const { return 2; }
  void symbols(const CanonicalState<double, 1>& x, std::span<double> out) const {
    if (!std::isfinite(x[0]) || !std::isfinite(x[1])) throw std::domain_error("theta and J must be finite");
    if (!(x[1] > 0)) throw std::domain_error("J must be positive");
    out[0] = x[1];
    out[1] = beta_;
  }

 private:
  double beta_;
};

struct DuffingTheory {
  Problem problem;
  SeriesDocument doc;
  TheoryLayout layout;
};

DuffingTheory duffing(int order) {
  DuffingTheory d{read_model_file(kModels + "/duffing.toml"), {}, {}};
  const Theory theory = build_theory(d.problem, order, {}, true);
  d.doc = SeriesDocument{theory.symbols, named_series(theory)};
  d.layout = layout_of(d.problem);
  return d;
}

using Evaluator = InterpretedTheory<double, 1>;
using DuffingPropagator = Propagator<double, Evaluator, DuffingCoordinates, 1>;

DuffingPropagator propagator(const DuffingTheory& d, double beta, const CanonicalState<double, 1>& x,
                             MeanMethod method = MeanMethod::newton) {
  return DuffingPropagator(Evaluator(d.doc, d.layout), DuffingCoordinates(beta), x, method);
}

// RK4 on q̇ = p, ṗ = −q − βq³ from (θ₀, J₀), in steps of h, sampled every `every` steps;
// the samples as (θ, J) with θ = atan2(q, p) and J = (q² + p²)/2.
std::vector<std::array<double, 2>> rk4(double beta, double theta0, double J0, double h, int every, int samples) {
  auto f = [beta](const std::array<double, 2>& y) {
    return std::array<double, 2>{y[1], -y[0] - beta * y[0] * y[0] * y[0]};
  };
  std::array<double, 2> y{std::sqrt(2 * J0) * std::sin(theta0), std::sqrt(2 * J0) * std::cos(theta0)};
  std::vector<std::array<double, 2>> out;
  for (int k = 0; k <= samples; ++k) {
    out.push_back({std::atan2(y[0], y[1]), (y[0] * y[0] + y[1] * y[1]) / 2});
    for (int s = 0; s < every; ++s) {
      const auto k1 = f(y);
      const auto k2 = f({y[0] + h / 2 * k1[0], y[1] + h / 2 * k1[1]});
      const auto k3 = f({y[0] + h / 2 * k2[0], y[1] + h / 2 * k2[1]});
      const auto k4 = f({y[0] + h * k3[0], y[1] + h * k3[1]});
      for (std::size_t i = 0; i < 2; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  return out;
}

// The largest |Δθ| (mod 2π) and |ΔJ| between the theory and the integration over the samples
// t_k = k·h·every.
std::array<double, 2> largest_error(const DuffingPropagator& p, const std::vector<std::array<double, 2>>& numerical,
                                    double h, int every, TheoryTerms terms = TheoryTerms::full) {
  std::array<double, 2> e{};
  for (std::size_t k = 0; k < numerical.size(); ++k) {
    const auto x = p.state(static_cast<double>(k) * every * h, terms);
    e[0] = std::max(e[0], std::fabs(std::remainder(x[0] - numerical[k][0], 2 * std::numbers::pi)));
    e[1] = std::max(e[1], std::fabs(x[1] - numerical[k][1]));
  }
  return e;
}

TEST(GenericPropagator, DuffingLayoutNamesTheProblemsSeries) {
  const auto d = duffing(2);
  ASSERT_EQ(d.problem.symbols->symbols(), (std::vector<std::string>{"J", "beta"}));
  EXPECT_EQ(d.layout.pairs(), 1u);
  EXPECT_EQ(d.layout.stages, 1);
  EXPECT_EQ(d.layout.transformation(1, true, 0), "T1_direct_theta");
  EXPECT_EQ(d.layout.transformation(1, false, 1), "T1_inverse_J");
  EXPECT_EQ(d.layout.frequency(0), "n_theta");
  EXPECT_EQ(d.layout.rate(1), "rate_J");
  for (const char* name : {"T1_direct_theta", "T1_direct_J", "T1_inverse_theta", "T1_inverse_J", "n_theta", "rate_J"})
    EXPECT_NE(d.doc.find(name), nullptr) << name;
}

TEST(GenericPropagator, DuffingReturnsTheOsculatingStateAtTheEpoch) {
  const auto d = duffing(4);
  for (const double beta : {0.01, 0.1}) {
    const CanonicalState<double, 1> x{0.3, 0.5};
    const auto p = propagator(d, beta, x);
    EXPECT_GT(p.newton_iterations(), 0);
    const auto back = p.state(0.0);
    EXPECT_NEAR(back[0], x[0], 1e-14) << beta;
    EXPECT_NEAR(back[1], x[1], 1e-14) << beta;
    const auto again = p.direct(p.mean());
    EXPECT_EQ(again, back);
    // The hardening spring: the mean action differs from the osculating one, and the
    // frequency exceeds the linear oscillator's 1 by about (3/4)βJ.
    EXPECT_NEAR(p.frequencies()[0], 1 + 0.75 * beta * p.mean()[1], 2 * beta * beta);
  }
}

TEST(GenericPropagator, DuffingAgreesWithHamiltonsEquationsToTheTheorysAccuracy) {
  // β = 0.01, J = 0.5 (an amplitude of 1 in q): βJ = 0.005, over 8 periods. RK4 with
  // h = 10⁻³ is exact to 2 × 10⁻¹³ here (as with h/2); the theory's error falls by some
  // factor 100 per order (measured: θ 1.0e-3, 9.1e-6, 1.2e-9, 1.7e-11, 2.1e-13 rad at orders
  // 1, 2, 4, 5, 6), until the order-6 theory is as exact as the integration.
  constexpr double beta = 0.01, h = 1e-3;
  constexpr int every = 1000, samples = 50;
  const auto numerical = rk4(beta, 0.3, 0.5, h, every, samples);
  std::array<double, 2> error[7];
  for (int order : {1, 2, 4, 6}) {
    const auto p = propagator(duffing(order), beta, {0.3, 0.5});
    error[order] = largest_error(p, numerical, h, every);
  }
  EXPECT_LT(error[4][0], 3e-9);
  EXPECT_LT(error[4][1], 1e-10);
  EXPECT_LT(error[6][0], 1e-12);
  EXPECT_LT(error[6][1], 1e-13);
  EXPECT_GT(error[1][0], 30 * error[2][0]);
  EXPECT_GT(error[2][0], 1000 * error[4][0]);
  EXPECT_GT(error[4][0], 1000 * error[6][0]);
  // The periodic terms matter: the secular state alone is off by ~βJ².
  const auto p = propagator(duffing(4), beta, {0.3, 0.5});
  const auto secular = largest_error(p, numerical, h, every, TheoryTerms::secular);
  EXPECT_GT(secular[0], 1e-4);
  EXPECT_GT(secular[1], 1e-4);
}

TEST(GenericPropagator, SeriesInverseIsCloseToNewtonAtSmallBeta) {
  const auto d = duffing(4);
  const auto n = propagator(d, 0.01, {0.3, 0.5});
  const auto s = propagator(d, 0.01, {0.3, 0.5}, MeanMethod::series);
  EXPECT_EQ(s.newton_iterations(), 0);
  EXPECT_NEAR(s.mean()[0], n.mean()[0], 1e-10);
  EXPECT_NEAR(s.mean()[1], n.mean()[1], 1e-10);
}

TEST(GenericPropagator, DomainErrorsAreDomainErrors) {
  const auto d = duffing(4);
  try {
    propagator(d, 0.01, {0.3, -0.1});
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_EQ(std::string(e.what()), "J must be positive");  // the user's state: its own message
  }
  EXPECT_THROW(propagator(d, 0.01, {std::nan(""), 0.5}), std::domain_error);
  const auto p = propagator(d, 0.01, {0.3, 0.5});
  EXPECT_THROW(p.state(std::numeric_limits<double>::infinity()), std::domain_error);
  EXPECT_THROW(p.state(std::numeric_limits<double>::quiet_NaN(), TheoryTerms::secular), std::domain_error);
  EXPECT_THROW(p.direct({0.3, 0.0}), std::domain_error);
  // Far outside the theory's range (βJ = 50) the transformations leave J > 0 or Newton's
  // iteration fails: an exception, never a silent NaN.
  EXPECT_THROW(propagator(d, 100.0, {0.3, 0.5}), std::domain_error);
}

TEST(GenericPropagator, EvaluatorsRefuseAMismatchedLayout) {
  const auto d = duffing(2);
  EXPECT_THROW((InterpretedTheory<double, 2>(d.doc, d.layout)), std::invalid_argument);
  TheoryLayout missing = d.layout;
  missing.stages = 2;  // there is no T2_*
  EXPECT_THROW((InterpretedTheory<double, 1>(d.doc, missing)), std::invalid_argument);
  TheoryLayout renamed = d.layout;
  renamed.angles = {"phi"};
  EXPECT_THROW((InterpretedTheory<double, 1>(d.doc, renamed)), std::invalid_argument);
}

}  // namespace
