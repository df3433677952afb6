// Transformation equations of the canonical coordinates.
#include <gtest/gtest.h>

#include "deprit/engine/transformation.hpp"
#include "deprit/engine/triangle.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "random_series.hpp"
#include "textbook_triangle.hpp"

namespace {
using namespace deprit;
using Coordinate = CanonicalCoordinate;

struct Space {
  SymbolSetPtr s = attitude::symbol_set();
  PhaseSpace space = attitude::phase_space(s);
};

TEST(Transformation, OneGeneratorTermIsTheFlowAndItsInverse) {
  // With W = W₁ only the direct map is the ε-flow of W₁: ξ^{(n)} = Lⁿξ, L f = {f, W₁};
  // the inverse is the flow backwards: G_n = (−1)ⁿ Lⁿξ.
  Space sp;
  deprit::testing::RandomSeries random(21, sp.s);
  const Series W1 = random(deprit::testing::tiny_series());
  for (std::size_t pair = 0; pair < sp.space.pairs().size(); ++pair)
    for (auto kind : {Coordinate::angle, Coordinate::momentum}) {
      const CanonicalPair p = sp.space.pairs()[pair];
      Series iterate = kind == Coordinate::angle ? partial_momentum(W1, p.momentum, sp.space) : -partial_angle(W1, p.angle);
      const auto direct = direct_transformation({kind, pair}, {W1}, sp.space, 3);
      const auto inverse = inverse_transformation({kind, pair}, {W1}, sp.space, 3);
      for (std::size_t n = 0; n < 3; ++n) {
        EXPECT_TRUE(direct[n] == iterate) << "pair " << pair << " order " << n + 1;
        EXPECT_TRUE(inverse[n] == (n % 2 == 0 ? -iterate : iterate)) << "pair " << pair << " order " << n + 1;
        iterate = poisson_bracket(iterate, W1, sp.space);
      }
    }
}

TEST(Transformation, MomentumEquationsAreTheLieTransformOfTheMomentum) {
  // M is itself a Poisson series, so its direct equation is the Lie transform of f = M.
  Space sp;
  deprit::testing::RandomSeries random(4, sp.s);
  const std::vector<Series> W = {random(deprit::testing::tiny_series()), random(deprit::testing::tiny_series()), random(deprit::testing::tiny_series())};
  const std::size_t mu_pair = 1;  // (mu, M)
  const auto direct = direct_transformation({Coordinate::momentum, mu_pair}, W, sp.space, 3);
  const auto transformed = lie_transform({Series::symbol(sp.s, "M")}, W, sp.space, 3);
  for (std::size_t n = 0; n < 3; ++n) EXPECT_TRUE(direct[n] == transformed[n + 1]) << "order " << n + 1;
}

TEST(Transformation, InverseUndoesDirectToTheTruncationOrder) {
  // The inverse equation G = M + Σ εⁿ/n! G_n is the function of the old variables equal
  // to the new momentum M′, so the forward triangle (with M a plain series, not the
  // coordinate bracket) must turn it into exactly M, with no higher terms.
  Space sp;
  deprit::testing::RandomSeries random(9, sp.s);
  const std::vector<Series> W = {random(deprit::testing::tiny_series()), random(deprit::testing::tiny_series())};
  const auto G = inverse_transformation({Coordinate::momentum, 1}, W, sp.space, 2);
  const auto back = lie_transform({Series::symbol(sp.s, "M"), G[0], G[1]}, W, sp.space, 2);
  EXPECT_TRUE(back[0] == Series::symbol(sp.s, "M"));
  EXPECT_TRUE(back[1].is_zero());
  EXPECT_TRUE(back[2].is_zero());
}

TEST(Transformation, DirectAndInverseAgreeWithTheTextbookTriangleAtOrderEleven) {
  // The engine computes the upper diagonals only in combinations; the textbook triangle
  // computes every entry, with {q, W} = ∂W/∂p and {p, W} = −∂W/∂q for a coordinate.
  const deprit::testing::SmallPhaseSpace small;
  std::mt19937 rng(17);
  std::vector<Series> W;
  for (int m = 1; m <= 11; ++m) W.push_back(small.random(rng, 2));
  const int N = 11;
  const std::size_t p = small.s->symbol_index("p");
  const auto angle = deprit::testing::textbook_triangle({Series(small.s)}, W, small.space, N,
                                                        [&](const Series& w) { return partial_momentum(w, p, small.space); });
  const auto momentum = deprit::testing::textbook_triangle({Series::symbol(small.s, "p")}, W, small.space, N);
  const auto direct_q = direct_transformation({Coordinate::angle, 0}, W, small.space, N);
  const auto direct_p = direct_transformation({Coordinate::momentum, 0}, W, small.space, N);
  const auto inverse_q = inverse_transformation({Coordinate::angle, 0}, W, small.space, N);
  for (int n = 1; n <= N; ++n) {
    EXPECT_TRUE(direct_q[static_cast<std::size_t>(n - 1)] == angle[static_cast<std::size_t>(n)]) << "q, order " << n;
    EXPECT_TRUE(direct_p[static_cast<std::size_t>(n - 1)] == momentum[static_cast<std::size_t>(n)]) << "p, order " << n;
  }
  // The inverse G = q + Σ εⁿ/n! G_n is carried by the textbook triangle into q itself.
  std::vector<Series> G = {Series(small.s)};
  G.insert(G.end(), inverse_q.begin(), inverse_q.end());
  const auto back = deprit::testing::textbook_triangle(G, W, small.space, N,
                                                       [&](const Series& w) { return partial_momentum(w, p, small.space); });
  for (int n = 1; n <= N; ++n) EXPECT_TRUE(back[static_cast<std::size_t>(n)].is_zero()) << "inverse, order " << n;
}

TEST(Transformation, TheHookBetweenOrdersSeesEveryOrderAndMayStopTheTriangle) {
  Space sp;
  deprit::testing::RandomSeries random(5, sp.s);
  const std::vector<Series> W = {random(deprit::testing::tiny_series()), random(deprit::testing::tiny_series()),
                                 random(deprit::testing::tiny_series())};
  const auto gradients = generator_gradients(W, sp.space);
  for (const bool direct : {true, false}) {
    int calls = 0;
    const Series delta = transformation_delta({Coordinate::angle, 1}, gradients, sp.space, 3, direct, [&] { ++calls; });
    EXPECT_EQ(calls, 3);
    EXPECT_TRUE(delta == transformation_delta({Coordinate::angle, 1}, gradients, sp.space, 3, direct));
    struct Stop {};
    calls = 0;
    EXPECT_THROW(transformation_delta({Coordinate::momentum, 0}, gradients, sp.space, 3, direct,
                                      [&] {
                                        if (++calls == 2) throw Stop{};
                                      }),
                 Stop);
    EXPECT_EQ(calls, 2);
  }
}

TEST(Transformation, RejectsBadArguments) {
  Space sp;
  EXPECT_THROW(direct_transformation({Coordinate::angle, 7}, std::vector<Series>{}, sp.space, 2), std::invalid_argument);
  EXPECT_THROW(inverse_transformation({Coordinate::angle, 0}, std::vector<Series>{}, sp.space, -1), std::invalid_argument);
}

}  // namespace
