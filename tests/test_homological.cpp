// The quadrature solver of L₀ W = K − H̃ for L₀ = ω ∂/∂θ.
#include <gtest/gtest.h>

#include "deprit/engine/homological.hpp"
#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;

TEST(HomologicalSolver, SolvesTheEquationOnRandomSeries) {
  deprit::testing::RandomSeries random(11);
  const auto& s = random.symbols();
  const std::size_t mu = s->angle_index("mu");
  const Series omega = Series::constant(s, Rational(-3, 2)) * Series::symbol(s, "a1") * Series::symbol(s, "M");
  HomologicalSolver solver(mu, omega);
  for (int trial = 0; trial < 50; ++trial) {
    const Series known = random();
    const HomologicalSolution sol = solver.solve(known, trial + 1);
    EXPECT_TRUE(solver.apply(sol.W) == sol.K - known);                    // L₀W = K − H̃
    EXPECT_TRUE(partial_angle(sol.K, mu).is_zero());                      // K free of θ
    EXPECT_TRUE(average_over(sol.W, mu).is_zero());                       // zero-mean gauge
    EXPECT_TRUE(sol.K == known - periodic_part(known, mu));               // K = ⟨H̃⟩
  }
}

TEST(HomologicalSolver, FirstGeneratorOfTheMuAveragingByHand) {
  // For H̃ = κ cos(2ℓ + μ) and ω = −a₁M: W = κ sin(2ℓ + μ)/(a₁M), K = 0.
  const auto s = attitude::symbol_set();
  const int arg[] = {2, 1, 0};
  const Series kappa = Series::symbol(s, "kappa");
  HomologicalSolver solver(s->angle_index("mu"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  const HomologicalSolution sol = solver.solve(kappa * Series::cosine(s, arg), 2);
  EXPECT_TRUE(sol.K.is_zero());
  EXPECT_TRUE(sol.W == kappa * Series::sine(s, arg) * Series::symbol(s, "a1", -1) * Series::symbol(s, "M", -1));
}

TEST(HomologicalSolver, RejectsAFrequencyThatIsNotAMonomial) {
  const auto s = attitude::symbol_set();
  const int mu[] = {0, 1, 0};
  EXPECT_THROW(HomologicalSolver(1, Series::symbol(s, "M") + Series::symbol(s, "n")), std::invalid_argument);
  EXPECT_THROW(HomologicalSolver(1, Series::cosine(s, mu)), std::invalid_argument);
  EXPECT_THROW(HomologicalSolver(1, Series(s)), std::invalid_argument);
}

TEST(HomologicalSolver, GaugeRuleAddsItsPhiToTheZeroMeanGenerator) {
  // φ_m = m·κ cos 2ℓ/M (free of μ), for m the index the solver is given.
  deprit::testing::RandomSeries random(12);
  const auto& s = random.symbols();
  const std::size_t mu = s->angle_index("mu");
  const Series omega = -(Series::symbol(s, "a1") * Series::symbol(s, "M"));
  const int two_ell[] = {2, 0, 0};
  const Series phi = Series::symbol(s, "kappa") * Series::cosine(s, two_ell) * Series::symbol(s, "M", -1);
  std::vector<int> seen;
  HomologicalSolver gauged(mu, omega, [&](int m, const Series& W) {
    seen.push_back(m);
    EXPECT_TRUE(average_over(W, mu).is_zero());  // the rule is given the zero-mean term
    return phi * Rational(m);
  });
  const HomologicalSolver zero_mean(mu, omega);
  for (int m = 1; m <= 4; ++m) {
    const Series known = random();
    const HomologicalSolution a = gauged.solve(known, m), b = zero_mean.solve(known, m);
    EXPECT_TRUE(a.K == b.K);
    EXPECT_TRUE(a.W == b.W + phi * Rational(m));
    EXPECT_TRUE(gauged.apply(a.W) == a.K - known);  // still a solution: L₀φ = 0
  }
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4}));
}

TEST(HomologicalSolver, RejectsAGaugeThatDependsOnTheEliminatedAngle) {
  const auto s = attitude::symbol_set();
  const int mu_arg[] = {0, 1, 0};
  const HomologicalSolver solver(s->angle_index("mu"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")),
                                 [&](int, const Series&) { return Series::cosine(s, mu_arg); });
  EXPECT_THROW(solver.solve(Series::symbol(s, "kappa") * Series::cosine(s, mu_arg), 2), std::logic_error);
}

TEST(EvenHarmonicsAtZero, IsTheMeanOfTheValuesAtZeroAndPi) {
  // Checked by exact evaluation: at μ = 0 (cos, sin) = (1, 0), at μ = π (−1, 0); the result
  // is free of μ, so any μ gives its value.
  deprit::testing::RandomSeries random(13);
  const auto& s = random.symbols();
  const std::size_t mu = s->angle_index("mu");
  std::vector<Rational> x(s->symbol_count(), Rational(1));
  x[s->symbol_index("M")] = Rational(3, 2);
  x[s->symbol_index("n")] = Rational(-2, 7);
  x[s->symbol_index("cI")] = Rational(3, 5);
  x[s->symbol_index("sI")] = Rational(4, 5);
  x[s->symbol_index("cJ")] = Rational(5, 13);
  x[s->symbol_index("sJ")] = Rational(12, 13);
  auto at = [&](const Series& f, RationalAngle m) {
    std::vector<RationalAngle> a = {{Rational(8, 17), Rational(15, 17)}, m, {Rational(7, 25), Rational(24, 25)}};
    return evaluate_exact(f, x, a);
  };
  for (int trial = 0; trial < 30; ++trial) {
    const Series f = random();
    const Series e = even_harmonics_at_zero(f, mu);
    EXPECT_TRUE(partial_angle(e, mu).is_zero());
    const Rational expected = (at(f, {Rational(1), Rational(0)}) + at(f, {Rational(-1), Rational(0)})) / Rational(2);
    EXPECT_EQ(at(e, {Rational(3, 5), Rational(-4, 5)}), expected);
  }
  EXPECT_THROW(even_harmonics_at_zero(Series(s), 7), std::invalid_argument);
}

}  // namespace
