// The generic theory pipeline: the paper's problem described as a Problem in C++ gives,
// through build_theory(problem), exactly the built-in attitude theory (the interchange
// documents compared byte for byte); the refusals name the stage and its angle; the
// notation reproduces attitude::latex_notation.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "deprit/io/json.hpp"
#include "deprit/model/problem.hpp"
#include "deprit/model/theory.hpp"

#include "theory_documents.hpp"

namespace {
using namespace deprit;
using test_support::builtin_json;
using test_support::generic_json;
using test_support::expect_attitude_notation;

// The paper's problem, written out from Section 2–3 independently of the model file: the
// symbols in the interchange order, (ℓ, L), (μ, M), (ν, N), the derivatives (3.3) and the
// Hamiltonian (3.1) (taken from the attitude model, which test_attitude checks against the
// paper), the plan μ then ℓ, and the paper's gauge φ_3 = even harmonics of W1_3 at μ = 0.
Problem attitude_problem() {
  Problem p;
  p.name = "attitude";
  p.symbols = attitude::symbol_set();
  const auto& s = p.symbols;
  p.momenta = {"M", "N", "L"};
  p.parameters = {"n", "kappa", "a1", "a3"};
  p.state_functions = {"cI", "sI", "cJ", "sJ"};
  p.pairs = {{"ell", "L"}, {"mu", "M"}, {"nu", "N"}};
  const Series iM = Series::symbol(s, "M", -1);
  for (auto [c, sn, q] : {std::array<const char*, 3>{"cI", "sI", "L"}, std::array<const char*, 3>{"cJ", "sJ", "N"}}) {
    const Series cq = Series::symbol(s, c), isq = Series::symbol(s, sn, -1);
    p.state_function_rules.push_back({c, {{"M", -(cq * iM)}, {q, iM}}});
    p.state_function_rules.push_back({sn, {{"M", cq * cq * iM * isq}, {q, -(cq * iM * isq)}}});
  }
  const auto H = attitude::ordered_hamiltonian(s);
  p.hamiltonian.assign(H.begin(), H.end());
  p.complete = true;
  p.plan = {{"mu", {{"paper", StageGauge{{3}}}}}, {"ell", {}}};
  p.gauges = {kZeroMeanGauge, "paper"};
  p.notation.circle_angles = {{"cI", "I"}, {"cJ", "J"}};
  p.notation.max_primes = {{"M", 1}, {"N", 0}, {"cJ", 1}};
  p.notation.factor_order = {"kappa", "a1", "a3", "n", "M", "N", "L"};
  return p;
}

TEST(Problem, AttitudeProblemGivesTheBuiltInTheoryAtOrder4InBothGauges) {
  const Problem p = attitude_problem();
  EXPECT_EQ(generic_json(p, 4, "zero-mean"), builtin_json(4, Gauge::zero_mean));
  EXPECT_EQ(generic_json(p, 4, "paper"), builtin_json(4, Gauge::paper));
}

TEST(Problem, AttitudeProblemGivesTheBuiltInTheoryAtOrder8) {
  const Problem p = attitude_problem();
  const auto t0 = std::chrono::steady_clock::now();
  const std::string generic = generic_json(p, 8, "zero-mean");
  const auto t1 = std::chrono::steady_clock::now();
  const std::string builtin = builtin_json(8, Gauge::zero_mean);
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_EQ(generic, builtin);
  std::printf("order 8 with transformations: generic %.2f s, built-in %.2f s\n",
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
}

TEST(Problem, NamesFollowTheProblem) {
  const Theory t = build_theory(attitude_problem(), 2, {}, true);
  std::vector<std::string> names;
  for (const auto& [n, f] : named_series(t)) names.push_back(n);
  const std::vector<std::string> expected = {
      "H_0", "H_1", "H_2", "K1_0", "K1_1", "K1_2", "W1_1", "W1_2", "K2_0", "K2_1", "K2_2", "W2_1",
      // frequencies in the order of the momenta in the symbol list (M, N, L)
      "n_mu", "n_nu", "n_ell",
      // the equations of motion and the transformations in pair order, angles then momenta
      "rate_ell", "rate_mu", "rate_nu", "rate_L", "rate_M", "rate_N",
      "T1_direct_ell", "T1_direct_mu", "T1_direct_nu", "T1_direct_L", "T1_direct_M", "T1_direct_N",
      "T1_inverse_ell", "T1_inverse_mu", "T1_inverse_nu", "T1_inverse_L", "T1_inverse_M", "T1_inverse_N",
      "T2_direct_ell", "T2_direct_mu", "T2_direct_nu", "T2_direct_L", "T2_direct_M", "T2_direct_N",
      "T2_inverse_ell", "T2_inverse_mu", "T2_inverse_nu", "T2_inverse_L", "T2_inverse_M", "T2_inverse_N"};
  EXPECT_EQ(names, expected);
}

TEST(Problem, NotationReproducesTheAttitudeModels) {
  const Problem p = attitude_problem();
  expect_attitude_notation(p);
}

TEST(Problem, DefaultLatexNames) {
  EXPECT_EQ(default_latex_name("theta"), "\\theta");
  EXPECT_EQ(default_latex_name("J"), "J");
  EXPECT_EQ(default_latex_name("a1"), "a_1");
  EXPECT_EQ(default_latex_name("omega12"), "\\omega_{12}");
  EXPECT_EQ(default_latex_name("omega_0"), "\\omega_0");
  EXPECT_EQ(default_latex_name("x_beta"), "x_{\\beta}");
  EXPECT_EQ(default_latex_name("ell"), "\\ell");
  EXPECT_EQ(default_latex_name("Jz"), "\\mathrm{Jz}");
}

// --- Refusals ------------------------------------------------------------------------------

// Two degrees of freedom (θ, J), (φ, I), a parameter b; H_0 given, H_1 = bJ² cos θ.
Problem two_pairs(const std::string& H0, const std::vector<std::string>& plan) {
  Problem p;
  p.name = "test";
  p.symbols = SymbolSet::make({"J", "I", "b"}, {"theta", "phi"});
  p.momenta = {"J", "I"};
  p.parameters = {"b"};
  p.pairs = {{"theta", "J"}, {"phi", "I"}};
  const Series J = Series::symbol(p.symbols, "J"), I = Series::symbol(p.symbols, "I"),
               b = Series::symbol(p.symbols, "b");
  const int m[] = {1, 0};
  const Series perturbation = b * J * J * Series::cosine(p.symbols, m);  // free of I
  if (H0 == "J") p.hamiltonian = {J, perturbation};
  if (H0 == "J+JI") p.hamiltonian = {J + J * I, perturbation};
  if (H0 == "b") p.hamiltonian = {b, perturbation};
  for (const auto& a : plan) p.plan.push_back({a, {}});
  p.gauges = {kZeroMeanGauge};
  return p;
}

std::string refusal(const Problem& p, int order, const std::string& gauge = kZeroMeanGauge) {
  try {
    build_theory(p, order, {}, false, gauge);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

void expect_contains(const std::string& text, const std::string& words) {
  EXPECT_NE(text.find(words), std::string::npos) << text;
}

TEST(Problem, RefusesAStageWhoseAngleWasAlreadyAveraged) {
  expect_contains(refusal(two_pairs("J", {"theta", "theta"}), 2), "stage 2 averages 'theta', which stage 1 already eliminated");
}

TEST(Problem, RefusesAnAngleTheHamiltonianDoesNotRotate) {
  // Neither H_0 = J nor H_1 = bJ² cos θ depends on I: nothing rotates φ.
  expect_contains(refusal(two_pairs("J", {"phi"}), 2), "stage 1 (averaging 'phi'): no term of the Hamiltonian up to order 2 rotates 'phi'");
  expect_contains(refusal(two_pairs("b", {"theta"}), 1), "stage 1 (averaging 'theta')");
}

TEST(Problem, RefusesADrivingFrequencyThatIsNotAMonomial) {
  // ω = −∂(J + JI)/∂J = −1 − I: two frequencies, small divisors 1 + I.
  expect_contains(refusal(two_pairs("J+JI", {"theta"}), 2), "stage 1 (averaging 'theta'): the driving frequency");
  expect_contains(refusal(two_pairs("J+JI", {"theta"}), 2), "is not a monomial");
}

TEST(Problem, WrapsTheEnginesRefusalsWithTheStage) {
  // Averaging ℓ first in (3.1): H_0 is not inert with respect to H_2, which depends on μ.
  Problem p = attitude_problem();
  p.plan = {{"ell", {}}};
  expect_contains(refusal(p, 2), "stage 1 (averaging 'ell'): averaging over 'ell'");
}

TEST(Problem, RefusesOrdersBeyondAnIncompleteHamiltonian) {
  Problem p = two_pairs("J", {"theta"});
  p.complete = false;
  expect_contains(refusal(p, 2), "known only to order 1");
  EXPECT_EQ(refusal(p, 1), "no error");
  expect_contains(refusal(p, 0), "between 1 and 30");
  expect_contains(refusal(p, 1, "paper"), "unknown gauge 'paper'");
}

TEST(Problem, ValidatesTheRoles) {
  Problem p = two_pairs("J", {"theta"});
  p.parameters.clear();
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = two_pairs("J", {"theta"});
  p.pairs.pop_back();
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    expect_contains(e.what(), "the momentum 'I' has no conjugate angle");
  }
  p = two_pairs("J", {});
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    expect_contains(e.what(), "the averaging plan names no stage");
  }
}

}  // namespace
