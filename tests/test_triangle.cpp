// Deprit's triangle: the Lie transform by a known generator against the Lie series, and
// the normal form against the transform of the original Hamiltonian.
#include <gtest/gtest.h>

#include "deprit/engine/triangle.hpp"
#include "random_series.hpp"
#include "textbook_triangle.hpp"

namespace {
using namespace deprit;

TEST(LieTransform, WithOneGeneratorTermIsTheLieSeries) {
  // With W = W₁ only, the transformation is the ε-flow of W₁ and the transformed function
  // is Σ εⁿ/n! Lⁿf with L f = {f, W₁}: in the m! convention its n-th term is Lⁿf.
  deprit::testing::RandomSeries random(5);
  const auto& s = random.symbols();
  const PhaseSpace space = attitude::phase_space(s);
  const auto small = deprit::testing::tiny_series();
  for (int trial = 0; trial < 3; ++trial) {
    const Series f = random(small), W1 = random(small);
    const std::vector<Series> out = lie_transform({f}, {W1}, space, 3);
    Series iterate = f;
    for (std::size_t n = 0; n < out.size(); ++n) {
      EXPECT_TRUE(out[n] == iterate) << "order " << n;
      iterate = poisson_bracket(iterate, W1, space);
    }
  }
}

TEST(LieTransform, FirstOrdersByHand) {
  // f = f₀ + ε f₁, W = W₁ + ε W₂: K₁ = f₁ + {f₀, W₁},
  // K₂ = {f₁, W₁} + {f₀, W₂} + {f₁ + {f₀, W₁}, W₁}   (Deprit 1969, the second row).
  deprit::testing::RandomSeries random(8);
  const auto& s = random.symbols();
  const PhaseSpace space = attitude::phase_space(s);
  auto small = deprit::testing::tiny_series();
  small.terms = 3;
  small.max_multiplier = 3;
  const Series f0 = random(small), f1 = random(small), W1 = random(small), W2 = random(small);
  auto br = [&](const Series& a, const Series& b) { return poisson_bracket(a, b, space); };
  const auto out = lie_transform({f0, f1}, {W1, W2}, space, 2);
  EXPECT_TRUE(out[0] == f0);
  EXPECT_TRUE(out[1] == f1 + br(f0, W1));
  EXPECT_TRUE(out[2] == br(f1, W1) + br(f0, W2) + br(f1 + br(f0, W1), W1));
}

TEST(DepritNormalForm, NewHamiltonianIsTheTransformOfTheOldOne) {
  const auto s = attitude::symbol_set();
  const PhaseSpace space = attitude::phase_space(s);
  const auto h = attitude::ordered_hamiltonian(s);
  const std::vector<Series> H(h.begin(), h.end());
  HomologicalSolver solver(s->angle_index("mu"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  const NormalForm nf = deprit_normal_form(H, space, solver, 4);
  const auto transformed = lie_transform(H, nf.W, space, 4);
  ASSERT_EQ(transformed.size(), nf.K.size());
  for (std::size_t m = 0; m < nf.K.size(); ++m) EXPECT_TRUE(transformed[m] == nf.K[m]) << "order " << m;
}

TEST(DepritNormalForm, RejectsASolverInconsistentWithH0) {
  // L₀ = −a₁M ∂/∂ℓ does not match {H₀, ·} for H₀ = K₀,₀ of (3.1): an error, not a theory.
  const auto s = attitude::symbol_set();
  const PhaseSpace space = attitude::phase_space(s);
  const auto h = attitude::ordered_hamiltonian(s);
  HomologicalSolver wrong(s->angle_index("ell"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  EXPECT_THROW(deprit_normal_form({h.begin(), h.end()}, space, wrong, 2), std::logic_error);
  EXPECT_THROW(deprit_normal_form({h.begin(), h.end()}, space, wrong, -1), std::invalid_argument);
}

TEST(DepritNormalForm, RejectsAGeneratorAlongAnotherAngleThatH0Drives) {
  // K₀,₀ of (3.1) depends on N, so {H_0, W} has a −∂H_0/∂N ∂W/∂ν part that ω ∂W/∂μ lacks: a
  // perturbation along μ + ν makes a W_2 that depends on ν, and the plan is inconsistent
  // (the quick check fails and the full bracket decides).
  const auto s = attitude::symbol_set();
  const PhaseSpace space = attitude::phase_space(s);
  const auto h = attitude::ordered_hamiltonian(s);
  const int m[] = {0, 1, 1};
  const std::vector<Series> H = {h[0], Series(s), Series::symbol(s, "kappa") * Series::cosine(s, m)};
  HomologicalSolver solver(s->angle_index("mu"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  EXPECT_THROW(deprit_normal_form(H, space, solver, 2), std::logic_error);
  const int along_mu[] = {0, 1, 0};
  const std::vector<Series> fine = {h[0], Series(s), Series::symbol(s, "kappa") * Series::cosine(s, along_mu)};
  EXPECT_NO_THROW(deprit_normal_form(fine, space, solver, 2));
}

// --- The upper diagonals in combinations (docs/engine.md) ----------------------------------
// The engine computes the top diagonals of the triangle only in the linear combinations
// that the later diagonals and the outputs need; the textbook triangle computes every
// entry. At order 11 diagonals 9–11 are combinations when W_1 = 0 (11 takes diagonal 9's
// through W_2), and 11 only otherwise.

TEST(LieTransform, AgreesWithTheTextbookTriangleAtOrderEleven) {
  const deprit::testing::SmallPhaseSpace small;
  std::mt19937 rng(2026);
  for (bool w1_zero : {true, false}) {
    const std::vector<Series> f = {small.random(rng, 2), small.random(rng, 1), small.random(rng, 1)};
    std::vector<Series> W;
    for (int m = 1; m <= 11; ++m) W.push_back(m == 1 && w1_zero ? Series(small.s) : small.random(rng, m <= 2 ? 2 : 1));
    const int N = 11;
    const auto engine = lie_transform(f, W, small.space, N);
    const auto textbook = deprit::testing::textbook_triangle(f, W, small.space, N);
    ASSERT_EQ(engine.size(), textbook.size());
    for (int n = 0; n <= N; ++n)
      EXPECT_TRUE(engine[static_cast<std::size_t>(n)] == textbook[static_cast<std::size_t>(n)])
          << "order " << n << (w1_zero ? ", W_1 = 0" : ", W_1 != 0");
  }
}

TEST(DepritNormalForm, AgreesWithTheTextbookTriangleAtOrderEight) {
  // The μ averaging of (3.1): the new Hamiltonian is the textbook triangle of the old one
  // with the generator the normal form found.
  const auto s = attitude::symbol_set();
  const PhaseSpace space = attitude::phase_space(s);
  const auto h = attitude::ordered_hamiltonian(s);
  const std::vector<Series> H(h.begin(), h.end());
  HomologicalSolver solver(s->angle_index("mu"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  const int N = 8;
  const NormalForm nf = deprit_normal_form(H, space, solver, N);
  const auto textbook = deprit::testing::textbook_triangle(H, nf.W, space, N);
  for (int m = 0; m <= N; ++m)
    EXPECT_TRUE(nf.K[static_cast<std::size_t>(m)] == textbook[static_cast<std::size_t>(m)]) << "order " << m;
}

// --- Other conventions for the generator, with zero-mean generators (issue 3) --------------
// With W_1 = 0 — the first-order term −nL of (3.1) is free of μ — every difference between
// these conventions is a bracket of two generator terms of order ≥ 2, so none of them can
// change the first transformation below the order where such a bracket first enters.

std::vector<Series> attitude_H(const SymbolSetPtr& s) {
  const auto h = attitude::ordered_hamiltonian(s);
  return {h.begin(), h.end()};
}

TEST(LieSeries, HoriZeroMeanGeneratorAgreesWithDepritThroughFifthOrder) {
  // Hori's form: K = exp(L_S) H = Σ_k L_S^k H / k! with S = Σ εʲ S_j (plain powers), each S_j
  // of zero mean over μ. Its Deprit generator is S′ + ½{S′, S} + …, the same as the zero-mean
  // W up to W_4 (W_m = m! S_m); the first bracket, {S_3, S_2}, enters W_5 and so K_6.
  const auto s = attitude::symbol_set();
  const PhaseSpace space = attitude::phase_space(s);
  const std::vector<Series> H = attitude_H(s);
  HomologicalSolver solver(s->angle_index("mu"), -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  const int N = 6;
  const NormalForm deprit = deprit_normal_form(H, space, solver, N);
  std::vector<Series> h(N + 1, Series(s)), S(N + 1, Series(s));  // ε-coefficients; S[0] unused
  Rational factorial(1);
  for (int m = 0; m < static_cast<int>(H.size()); ++m) {
    if (m > 0) factorial *= Rational(m);
    h[static_cast<std::size_t>(m)] = H[static_cast<std::size_t>(m)] / factorial;
  }
  factorial = Rational(1);
  for (int m = 1; m <= N; ++m) {
    // The ε^m coefficient of exp(L_S) h with S_m = 0 so far; S_m enters it as {h_0, S_m}.
    std::vector<Series> power = h, total = h;
    for (int k = 1; k <= m; ++k) {
      std::vector<Series> next(N + 1, Series(s));
      for (int i = 0; i < m; ++i)
        for (int j = 1; i + j <= m; ++j)
          next[static_cast<std::size_t>(i + j)] += poisson_bracket(power[static_cast<std::size_t>(i)], S[static_cast<std::size_t>(j)], space);
      for (int i = 0; i <= m; ++i) {
        power[static_cast<std::size_t>(i)] = next[static_cast<std::size_t>(i)] / Rational(k);
        total[static_cast<std::size_t>(i)] += power[static_cast<std::size_t>(i)];
      }
    }
    const HomologicalSolution sol = solver.solve(total[static_cast<std::size_t>(m)], m);
    S[static_cast<std::size_t>(m)] = sol.W;
    factorial *= Rational(m);
    const Series K = sol.K * factorial;  // back to the convention K = Σ K_m/m!
    EXPECT_EQ(K == deprit.K[static_cast<std::size_t>(m)], m <= 5) << "order " << m;
    if (m <= 4) {
      EXPECT_TRUE(sol.W * factorial == deprit.W[static_cast<std::size_t>(m - 1)]) << "W_" << m << " = m! S_m";
    }
  }
}

TEST(LieTransform, InverseGeneratorIsMinusTheGeneratorOnTheTransformation) {
  // The inverse map (old → new) of the Deprit transformation generated by W(·, ε) is itself a
  // Deprit transformation, generated by W̃(·, ε) = −W(Φ_ε(·), ε): the Lie transform of the
  // new Hamiltonian by W̃ is the old one. For the μ averaging of (3.1) with zero-mean W,
  // W̃_m = −W_m up to m = 4 — so "zero mean of the inverse generator" is the same gauge
  // through W_4 — and W̃_5 has a μ-free part.
  const auto s = attitude::symbol_set();
  const PhaseSpace space = attitude::phase_space(s);
  const std::vector<Series> H = attitude_H(s);
  const std::size_t mu = s->angle_index("mu");
  HomologicalSolver solver(mu, -(Series::symbol(s, "a1") * Series::symbol(s, "M")));
  const int N = 6;
  const NormalForm nf = deprit_normal_form(H, space, solver, N);
  std::vector<Series> inverse;  // W(Φ_ε, ε) = Σ εᵐ/m! (its m-th term), so W̃_{m+1} = −(that term)
  for (const Series& term : lie_transform(nf.W, nf.W, space, N - 1)) inverse.push_back(-term);
  const auto back = lie_transform(nf.K, inverse, space, N);
  for (int m = 0; m <= N; ++m)
    EXPECT_TRUE(back[static_cast<std::size_t>(m)] == (m < static_cast<int>(H.size()) ? H[static_cast<std::size_t>(m)] : Series(s)))
        << "order " << m;
  for (std::size_t m = 0; m < 4; ++m) EXPECT_TRUE(inverse[m] == -nf.W[m]) << "W~_" << m + 1;
  EXPECT_FALSE(average_over(inverse[4], mu).is_zero());
}

}  // namespace
