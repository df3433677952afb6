// The attitude model: the Hamiltonian (2.9) built from (3.1), checked against direct
// double-precision transcriptions of the paper, and Hamilton's equations (2.10)-(2.11). The
// model is models/attitude.toml compiled into the library: the embedded bytes are the file's.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <random>
#include <vector>

#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/model/attitude.hpp"
#include "paper_equations.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;
using namespace deprit::testing;
using namespace deprit::testing::paper;

// The gravity-gradient potential of (2.4), κ(1 − 3γ²), with the direction cosine (2.7)
// (λ − nt = ℓ): an independent route to the κ part of (2.9).
double mac_cullagh(const State& s, const Params& p) {
  const double J = std::acos(s.N / s.M), I = std::acos(s.L / s.M);
  const double gamma = std::sin(J) * std::cos(s.ell) * std::sin(s.mu) +
                       (std::cos(J) * std::sin(I) + std::sin(J) * std::cos(I) * std::cos(s.mu)) * std::sin(s.ell);
  return p.kappa * (1 - 3 * gamma * gamma);
}

class AttitudeTest : public ::testing::Test {
 protected:
  SymbolSetPtr S = attitude::symbol_set();
  PhaseSpace P = attitude::phase_space(S);
  Series K = attitude::hamiltonian(S);
  std::mt19937 rng{2012};
  std::size_t ell = 0, mu = 1, nu = 2, iM = 0, iN = 1, iL = 2;

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  State random_state() {
    const double M = uniform(0.5, 2.5), I = uniform(0.25, std::numbers::pi - 0.25), J = uniform(0.25, std::numbers::pi - 0.25);
    return {uniform(-3.1, 3.1), uniform(-3.1, 3.1), uniform(-3.1, 3.1), M * std::cos(I), M, M * std::cos(J)};
  }
  Params random_params() { return {uniform(0.1, 2), uniform(-2, 2), uniform(0.2, 2), uniform(0.2, 2)}; }
  // In the symbol order of attitude::symbol_set(): M, N, L, n, kappa, a1, a3, cI, sI, cJ, sJ.
  Point point(const State& s, const Params& p) const {
    const double J = std::acos(s.N / s.M), I = std::acos(s.L / s.M);
    return {{s.M, s.N, s.L, p.n, p.kappa, p.a1, p.a3, std::cos(I), std::sin(I), std::cos(J), std::sin(J)},
            {s.ell, s.mu, s.nu}};
  }
  Series sym(const char* name, int e = 1) const { return Series::symbol(S, name, e); }
  Series num(std::int64_t a, std::int64_t b = 1) const { return Series::constant(S, Rational(a, b)); }
};

TEST_F(AttitudeTest, SymbolSetAndPhaseSpace) {
  EXPECT_EQ(S->symbols(), (std::vector<std::string>{"M", "N", "L", "n", "kappa", "a1", "a3", "cI", "sI", "cJ", "sJ"}));
  EXPECT_EQ(S->angles(), (std::vector<std::string>{"ell", "mu", "nu"}));
  ASSERT_EQ(S->circle_pairs().size(), 2u);
  EXPECT_EQ(S->circle_pairs()[0], (CirclePair{7, 8}));
  EXPECT_EQ(S->circle_pairs()[1], (CirclePair{9, 10}));
  ASSERT_EQ(P.pairs().size(), 3u);
  for (const auto& [q, p] : std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}, {1, 0}, {2, 1}}) {
    bool found = false;
    for (const auto& cp : P.pairs()) found = found || (cp.angle == q && cp.momentum == p);
    EXPECT_TRUE(found) << "pair (" << S->angles()[q] << ", " << S->symbols()[p] << ")";
  }
}

TEST_F(AttitudeTest, OrderedPartsByHand) {
  const auto h = attitude::ordered_hamiltonian(S);
  // K00 = 1/2 a1 M^2 - 1/2 (a1 - a3) N^2 with N = M cJ
  EXPECT_EQ(h[0], series_of(S, {term(S, Rational(1, 2), {{"a1", 1}, {"M", 2}}),
                                term(S, Rational(-1, 2), {{"a1", 1}, {"M", 2}, {"cJ", 2}}),
                                term(S, Rational(1, 2), {{"a3", 1}, {"M", 2}, {"cJ", 2}})}));
  // K10 = -n L with L = M cI
  EXPECT_EQ(h[1], series_of(S, {term(S, Rational(-1), {{"n", 1}, {"M", 1}, {"cI", 1}})}));
  EXPECT_EQ(K, h[0] + h[1] + h[2] * Rational(1, 2));
  for (const Series* s : std::vector<const Series*>{&h[0], &h[1], &h[2], &K}) {
    EXPECT_EQ(normal_form_violation(*s), "");
    for (const auto& t : s->terms()) {
      const TermSpec u = s->unpack(t);
      EXPECT_EQ(u.exponents[iN], 0);  // N and L are eliminated
      EXPECT_EQ(u.exponents[iL], 0);
      EXPECT_EQ(u.multipliers[nu], 0);  // nu is cyclic
    }
  }
}

TEST_F(AttitudeTest, HamiltonianMatchesHandTranscriptionOf29) {
  const auto h = attitude::ordered_hamiltonian(S);
  for (int iter = 0; iter < 200; ++iter) {
    const State s = random_state();
    const Params p = random_params();
    const Point x = point(s, p);
    const double scale = 1 + magnitude(K, x);
    ASSERT_NEAR(evaluate_at(K, x), K29(s, p), 1e-13 * scale) << "iteration " << iter;
    ASSERT_NEAR(evaluate_at(h[0], x), p.a1 / 2 * s.M * s.M - (p.a1 - p.a3) / 2 * s.N * s.N, 1e-13 * scale);
    ASSERT_NEAR(evaluate_at(h[1], x), -p.n * s.L, 1e-13 * scale);
    // The gravity-gradient part agrees with κ(1 − 3γ²) of (2.4) and (2.7).
    ASSERT_NEAR(evaluate_at(h[2], x) / 2, mac_cullagh(s, p), 1e-13 * scale) << "iteration " << iter;
  }
}

TEST_F(AttitudeTest, HamiltonEquationsAgainstFiniteDifferences) {
  const Series dK_ell = partial_angle(K, ell), dK_mu = partial_angle(K, mu), dK_nu = partial_angle(K, nu);
  const Series dK_L = partial_momentum(K, iL, P), dK_M = partial_momentum(K, iM, P), dK_N = partial_momentum(K, iN, P);
  EXPECT_TRUE(dK_nu.is_zero());  // dN/dt = 0
  const double h = 1e-6;
  for (int iter = 0; iter < 100; ++iter) {
    const State s = random_state();
    const Params p = random_params();
    const Point x = point(s, p);
    auto fd = [&](double State::*v, double step) {
      State a = s, b = s;
      a.*v += step;
      b.*v -= step;
      return (K29(a, p) - K29(b, p)) / (2 * step);
    };
    const double tol = 1e-6 * (1 + magnitude(K, x) / std::min(1.0, s.M));
    ASSERT_NEAR(evaluate_at(dK_ell, x), fd(&State::ell, h), tol) << iter;
    ASSERT_NEAR(evaluate_at(dK_mu, x), fd(&State::mu, h), tol) << iter;
    ASSERT_NEAR(evaluate_at(dK_L, x), fd(&State::L, h * s.M), tol) << iter;
    ASSERT_NEAR(evaluate_at(dK_M, x), fd(&State::M, h * s.M), tol) << iter;
    ASSERT_NEAR(evaluate_at(dK_N, x), fd(&State::N, h * s.M), tol) << iter;
  }
}

TEST_F(AttitudeTest, HamiltonEquationsMatch211) {
  // (2.10) with the canonical pairs (ell, L), (mu, M), (nu, N):
  //   dM/dt = -∂K/∂mu, dL/dt = -∂K/∂ell, dmu/dt = ∂K/∂M, dnu/dt = ∂K/∂N, dell/dt = ∂K/∂L.
  const Series dM = -partial_angle(K, mu), dL = -partial_angle(K, ell);
  const Series dmu = partial_momentum(K, iM, P), dnu = partial_momentum(K, iN, P), dell = partial_momentum(K, iL, P);
  // The same rates as Poisson brackets {x, K} (exact series identities).
  EXPECT_EQ(poisson_bracket(sym("M"), K, P), dM);
  EXPECT_EQ(poisson_bracket(sym("L"), K, P), dL);
  EXPECT_TRUE(poisson_bracket(sym("N"), K, P).is_zero());
  const int m_mu[] = {0, 1, 0};
  EXPECT_EQ(poisson_bracket(Series::cosine(S, m_mu), K, P), -(Series::sine(S, m_mu) * dmu));  // d cos mu/dt
  for (int iter = 0; iter < 100; ++iter) {
    const State s = random_state();
    const Params p = random_params();
    const Point x = point(s, p);
    const Rates r = equations_211(s, p);
    const double tol = 1e-12 * (1 + magnitude(K, x) / std::min(1.0, s.M * s.M));
    ASSERT_NEAR(evaluate_at(dM, x), r.dM, tol) << iter;
    ASSERT_NEAR(evaluate_at(dL, x), r.dL, tol) << iter;
    ASSERT_NEAR(evaluate_at(dmu, x), r.dmu, tol) << iter;
    ASSERT_NEAR(evaluate_at(dnu, x), r.dnu, tol) << iter;
    ASSERT_NEAR(evaluate_at(dell, x), r.dell, tol) << iter;
  }
}

TEST_F(AttitudeTest, AveragesOfTheGravityGradientTerm) {
  const auto h = attitude::ordered_hamiltonian(S);
  const Series cI2 = sym("cI", 2), sI2 = sym("sI", 2), cJ2 = sym("cJ", 2), kappa = sym("kappa");
  const int m2ell[] = {2, 0, 0};
  // (3.5): K_{0,2} = 2! κ/4 (1 − 3cos²J)(1 − 3cos²I − 3 sin²I cos 2ℓ), the μ-average of K_{2,0}.
  const Series K02 = num(2) * num(1, 4) * kappa * (num(1) - num(3) * cJ2) *
                     (num(1) - num(3) * cI2 - num(3) * sI2 * Series::cosine(S, m2ell));
  EXPECT_EQ(average_over(h[2], mu), K02);
  // (3.7): K_2 = 2! κ/4 (1 − 3cos²J)(1 − 3cos²I), the ℓ-average of K_{0,2}.
  const Series K2 = num(2) * num(1, 4) * kappa * (num(1) - num(3) * cJ2) * (num(1) - num(3) * cI2);
  EXPECT_EQ(average_over(K02, ell), K2);
  EXPECT_EQ(average_over(average_over(h[2], ell), mu), K2);
}


// --- The model is the file -------------------------------------------------------------------

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

TEST(AttitudeModel, TheEmbeddedTextIsModelsAttitudeToml) {
  const std::string file = file_bytes(DEPRIT_MODELS_DIR "/attitude.toml");
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(std::string(attitude::model_text()), file);
}

TEST(AttitudeModel, TheProblemIsReadOnceFromTheEmbeddedText) {
  const Problem& p = attitude::problem();
  EXPECT_EQ(&p, &attitude::problem());
  EXPECT_EQ(p.text, std::string(attitude::model_text()));
  EXPECT_EQ(p.name, "attitude");
  EXPECT_EQ(attitude::symbol_set(), p.symbols);  // one shared set
  // The round trip through the file on disk gives the same problem.
  const Problem q = read_model_file(DEPRIT_MODELS_DIR "/attitude.toml");
  EXPECT_EQ(*q.symbols, *p.symbols);
  EXPECT_EQ(q.pairs, p.pairs);
  EXPECT_EQ(q.gauges, p.gauges);
  EXPECT_EQ(q.text, p.text);
  ASSERT_EQ(q.hamiltonian.size(), p.hamiltonian.size());
  for (std::size_t m = 0; m < p.hamiltonian.size(); ++m) EXPECT_EQ(q.hamiltonian[m], p.hamiltonian[m]) << m;
}

TEST(AttitudeModel, FunctionsOfAnEqualSymbolSetAndRefusalOfAnother) {
  // A set of one's own, equal to the model's, gets the model's series on it.
  const SymbolSetPtr own = SymbolSet::make({"M", "N", "L", "n", "kappa", "a1", "a3", "cI", "sI", "cJ", "sJ"},
                                           {"ell", "mu", "nu"}, {{"cI", "sI"}, {"cJ", "sJ"}});
  ASSERT_NE(own, attitude::symbol_set());
  const auto h = attitude::ordered_hamiltonian(own);
  EXPECT_EQ(h[1].symbols(), own);
  EXPECT_EQ(h[2], attitude::ordered_hamiltonian(attitude::symbol_set())[2]);
  const PhaseSpace space = attitude::phase_space(own);
  EXPECT_EQ(space.symbols(), own);
  EXPECT_EQ(partial_momentum(Series::symbol(own, "cJ"), own->symbol_index("N"), space), Series::symbol(own, "M", -1));
  const SymbolSetPtr other = SymbolSet::make({"M", "N", "L"}, {"ell", "mu", "nu"});
  EXPECT_THROW(attitude::phase_space(other), std::invalid_argument);
  EXPECT_THROW(attitude::ordered_hamiltonian(other), std::invalid_argument);
}

}  // namespace
