// The double-averaged theory against the paper, transcribed by hand from
// ../shared/paper (equations (3.5), (3.7), (3.9)–(3.12)) as kernel expressions, separate
// from the engine. Errata found here are recorded in docs/errata.md.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "deprit/engine/transformation.hpp"
#include "deprit/io/text.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/kernel/substitute.hpp"
#include "deprit/model/theory.hpp"

namespace {
using namespace deprit;

class PaperFormulas {
  SymbolSetPtr s_;  // first: the members below are built from it

 public:
  explicit PaperFormulas(SymbolSetPtr s) : s_(std::move(s)) {}
  Series sym(const char* name, int e = 1) const { return Series::symbol(s_, name, e); }
  Series num(std::int64_t p, std::int64_t q = 1) const { return Series::constant(s_, Rational(p, q)); }
  Series cos_ell(int k) const {
    const int m[] = {k, 0, 0};
    return Series::cosine(s_, m);
  }
  Series M = sym("M"), n = sym("n"), kappa = sym("kappa"), a1 = sym("a1"), a3 = sym("a3");
  Series cI = sym("cI"), sI = sym("sI"), cJ = sym("cJ"), sJ = sym("sJ");
  Series N = M * cJ, L = M * cI;
  Series iM = sym("M", -1), in = sym("n", -1), ia1 = sym("a1", -1);
  Series one = num(1);
  Series P = one - num(3) * cJ * cJ;  // 1 − 3cos²J, everywhere in (3.5)–(3.9)

  // (3.5)
  Series K0_2() const { return num(2) * num(1, 4) * kappa * P * (one - num(3) * cI * cI - num(3) * sI * sI * cos_ell(2)); }
  Series K0_4_kappa2() const {  // the κ² part of K_{0,4}
    const Series c2 = cI * cI, c4 = c2 * c2, j2 = cJ * cJ, j4 = j2 * j2;
    const Series A = num(5) - num(126) * j2 + num(153) * j4;
    const Series bracket =
        one + num(26) * j2 + num(5) * j4 + (num(6) - num(356) * j2 + num(414) * j4) * c2 -
        A * (num(3) * c4 + sI * sI * sI * sI * cos_ell(4)) -
        num(4) * (one + num(26) * j2 - num(27) * j4 + A * c2) * sI * sI * cos_ell(2);
    return num(24) * a1 * M * M * num(1, 2) * num(3, 64) * (-(num(3) * kappa * kappa * ia1 * ia1 * pow(iM, 4))) * bracket;
  }
  Series K0_4() const {  // all of the printed K_{0,4}: the n²κ cos 2ℓ′ term and the κ² part
    return num(24) * a1 * M * M * num(1, 2) * num(3, 64) * num(32) * n * n * ia1 * ia1 * iM * iM * kappa * ia1 * iM * iM *
               (one + cI * cI) * sJ * sJ * cos_ell(2) +
           K0_4_kappa2();
  }
  // The μ-free term that, added to the zero-mean W_3, turns the engine's K_{0,4} into the
  // printed one (docs/errata.md): 4{K_{0,1}, φ_3} = 4n ∂φ_3/∂ℓ′ is the n²κ term above.
  Series phi_3() const {
    const int two_ell[] = {2, 0, 0};
    return num(9, 4) * n * kappa * ia1 * ia1 * iM * iM * (one + cI * cI) * sJ * sJ * Series::sine(s_, two_ell);
  }
  // (3.7)
  Series K_0() const { return num(1, 2) * a1 * M * M - num(1, 2) * (a1 - a3) * N * N; }
  Series K_1() const { return -(n * L); }
  Series K_2() const { return num(2) * num(1, 4) * kappa * P * (one - num(3) * cI * cI); }
  Series K_3() const { return -(num(6) * num(9, 16) * kappa * kappa * iM * in * cI * sI * sI * P * P); }
  Series K_4() const {
    const Series c2 = cI * cI, c4 = c2 * c2, j2 = cJ * cJ, j4 = j2 * j2;
    const Series k3 = num(3) * pow(kappa, 3) * ia1 * pow(iM, 4) * in * in * P * P * P * sI * sI * (one - num(5) * c2);
    const Series k2 = kappa * kappa * ia1 * ia1 * pow(iM, 4) *
                      (one + num(26) * j2 + num(5) * j4 + (num(6) - num(356) * j2 + num(414) * j4) * c2 -
                       num(3) * (num(5) - num(126) * j2 + num(153) * j4) * c4);
    return -(num(24) * a1 * M * M * num(1, 2) * num(9, 64) * (k3 + k2));
  }

  // (3.9), with −(a₁ − a₃)N in n_ν (the printed −(a₃ − a₁)N is a sign erratum; see
  // docs/errata.md and the test SecularFrequenciesNuSign below).
  Series n_mu() const {
    const Series c2 = cI * cI, c4 = c2 * c2, j2 = cJ * cJ, j4 = j2 * j2;
    return a1 * M + num(3, 2) * kappa * iM * (j2 + (one - num(6) * j2) * c2) +
           num(9, 8) * kappa * kappa * iM * iM * in * cI * P * (one - num(9) * j2 - num(2) * (one - num(6) * j2) * c2) +
           num(9, 64) * kappa * kappa * pow(iM, 3) * ia1 *
               (one + num(52) * j2 + num(15) * j4 + num(12) * (one - num(89) * j2 + num(138) * j4) * c2 -
                num(9) * (num(5) - num(168) * j2 + num(255) * j4) * c4) +
           num(27, 64) * pow(kappa, 3) * pow(iM, 3) * in * in * P * P *
               (one - num(12) * j2 - (num(12) - num(90) * j2) * c2 + num(15) * (one - num(6) * j2) * c4);
  }
  Series n_nu() const {
    const Series c2 = cI * cI, c4 = c2 * c2, j2 = cJ * cJ;
    return -((a1 - a3) * N) - num(3, 2) * kappa * iM * (one - num(3) * c2) * cJ +
           num(27, 4) * kappa * kappa * iM * iM * in * cI * sI * sI * cJ * P -
           num(9, 32) * kappa * kappa * pow(iM, 3) * ia1 * cJ *
               (num(13) + num(5) * j2 - (num(178) - num(414) * j2) * c2 + num(27) * (num(7) - num(17) * j2) * c4) +
           num(243, 64) * pow(kappa, 3) * pow(iM, 3) * in * in * cJ * P * P * (one - num(5) * c2) * sI * sI;
  }
  Series n_ell() const {
    const Series c2 = cI * cI, j2 = cJ * cJ, j4 = j2 * j2;
    return -n - num(3, 2) * kappa * iM * cI * P - num(9, 16) * kappa * kappa * iM * iM * in * (one - num(3) * c2) * P * P -
           num(9, 32) * kappa * kappa * ia1 * pow(iM, 3) * cI *
               (num(3) - num(178) * j2 + num(207) * j4 - num(3) * (num(5) - num(126) * j2 + num(153) * j4) * c2) +
           num(27, 32) * pow(kappa, 3) * pow(iM, 3) * in * in * P * P * P * (num(3) - num(5) * c2) * cI;
  }

};

const attitude::Theory& order4() {
  static const attitude::Theory t = attitude::build_theory(4);
  return t;
}

void expect_same(const Series& engine, const Series& paper, const char* what) {
  EXPECT_TRUE(engine == paper) << what << "\n engine: " << to_text(engine) << "\n paper:  " << to_text(paper)
                               << "\n engine - paper: " << to_text(engine - paper);
}

// Keeps the terms of f whose exponent of `symbol` is exactly e.
Series with_exponent(const Series& f, const char* symbol, int e) {
  const std::size_t i = f.symbols()->symbol_index(symbol);
  return truncate(f, i, e) - truncate(f, i, e - 1);
}

TEST(Theory, FirstTransformationMatches35UpToThirdOrder) {
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  expect_same(t.first.K[0], p.K_0(), "K_{0,0}");
  expect_same(t.first.K[1], p.K_1(), "K_{0,1}");
  expect_same(t.first.K[2], p.K0_2(), "K_{0,2}");
  expect_same(t.first.K[3], Series(t.symbols), "K_{0,3}");
}

TEST(Theory, FirstTransformationFourthOrderKappaSquaredMatches35) {
  // With zero-mean generators the κ² part of K_{0,4} is the printed one, and the n²κ cos 2ℓ′
  // term of the printed (3.5) is absent: it depends on the gauge (see the gauge tests below).
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  expect_same(with_exponent(t.first.K[4], "kappa", 2), p.K0_4_kappa2(), "kappa^2 part of K_{0,4}");
  expect_same(with_exponent(t.first.K[4], "kappa", 1), Series(t.symbols), "kappa^1 part of K_{0,4} (zero-mean gauge)");
}

// --- The generator gauge of the first transformation (issue 3; docs/errata.md) ---------------
//
// L₀W_m = K_{0,m} − H̃_m fixes W_m only up to φ_m free of μ. The engine's gauge is φ_m = 0
// (zero mean over μ). These tests run the first transformation with other gauges,
// independently of the engine's triangle driver: H̃_m is the m-th term of the Lie transform of
// (3.1) by W_1 … W_{m−1} (W_m enters it only through {K_{0,0}, W_m} = L₀W_m, which φ_m
// leaves unchanged), the engine's solver gives K_{0,m} and the zero-mean W_m, and the gauge
// adds φ_m(W_m).
using GaugeRule = std::function<Series(int m, const Series& zero_mean_W)>;

struct FirstStage {
  std::vector<Series> K, W;
};

FirstStage first_stage_in_gauge(const attitude::Theory& t, int order, const GaugeRule& gauge) {
  const PhaseSpace space = attitude::phase_space(t.symbols);
  const std::vector<Series> H(t.H.begin(), t.H.end());
  const HomologicalSolver solver(t.symbols->angle_index("mu"), t.first.omega);  // (3.4)
  FirstStage stage{{H[0]}, {}};
  for (int m = 1; m <= order; ++m) {
    stage.W.emplace_back(t.symbols);  // W_m = 0 while H̃_m is computed
    const Series known = lie_transform(H, stage.W, space, m)[static_cast<std::size_t>(m)];
    HomologicalSolution sol = solver.solve(known, m);
    stage.W.back() = sol.W + gauge(m, sol.W);
    stage.K.push_back(std::move(sol.K));
  }
  return stage;
}

// f at μ = q·π/2, exactly: cos(a + kqπ/2) and sin(a + kqπ/2) expanded.
Series at_mu(const Series& f, int q) {
  const std::size_t mu = f.symbols()->angle_index("mu");
  std::vector<TermSpec> out;
  for (const auto& term : f.terms()) {
    TermSpec t = f.unpack(term);
    const int k = mu < t.multipliers.size() ? t.multipliers[mu] : 0;
    if (mu < t.multipliers.size()) t.multipliers[mu] = 0;
    const int turn = ((k * q) % 4 + 4) % 4;  // the shift is turn·π/2
    const int c = turn == 0 ? 1 : turn == 2 ? -1 : 0, s = turn == 1 ? 1 : turn == 3 ? -1 : 0;
    if (c != 0) {  // cos(a + x) = cos a cos x − sin a sin x, sin(a + x) = sin a cos x + cos a sin x
      TermSpec u = t;
      u.coef *= Rational(c);
      out.push_back(std::move(u));
    }
    if (s != 0) {
      TermSpec u = t;
      u.is_sin = !t.is_sin;
      u.coef *= Rational(t.is_sin ? s : -s);
      out.push_back(std::move(u));
    }
  }
  return Series(f.symbols(), out);
}

struct DoubleAveraged {
  std::vector<Series> K;
  Series n_mu, n_nu, n_ell;
};

// The second transformation (ℓ′) on a first-stage normal form, and the frequencies (3.9).
DoubleAveraged double_average(const std::vector<Series>& K1, int order) {
  const SymbolSetPtr& s = K1[0].symbols();
  const PhaseSpace space = attitude::phase_space(s);
  AveragingStage second = average_angle(K1, s->angle_index("ell"), space, order);
  Series K(s);
  Rational factorial(1);
  for (std::size_t m = 0; m < second.K.size(); ++m) {
    if (m > 0) factorial *= Rational(static_cast<std::int64_t>(m));
    K += second.K[m] / factorial;
  }
  return {second.K, partial_momentum(K, s->symbol_index("M"), space), partial_momentum(K, s->symbol_index("N"), space),
          partial_momentum(K, s->symbol_index("L"), space)};
}

TEST(Theory, PrintedK04IsTheZeroMeanOnePlusOneMuFreeTermOfW3) {
  // The φ_3 of docs/errata.md is the value at μ = 0 of the even harmonics of the zero-mean
  // W_3, ½[W_3(0) + W_3(π)]; added to W_3 (and nothing else changed), it gives (3.5) exactly,
  // the n²κ cos 2ℓ′ term included.
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  expect_same((at_mu(t.first.W[2], 0) + at_mu(t.first.W[2], 2)) / Rational(2), p.phi_3(), "phi_3");
  const FirstStage stage = first_stage_in_gauge(t, 4, [&](int m, const Series&) { return m == 3 ? p.phi_3() : Series(t.symbols); });
  expect_same(stage.K[0], p.K_0(), "K_{0,0}");
  expect_same(stage.K[1], p.K_1(), "K_{0,1}");
  expect_same(stage.K[2], p.K0_2(), "K_{0,2}");
  expect_same(stage.K[3], Series(t.symbols), "K_{0,3}");
  expect_same(stage.K[4], p.K0_4(), "K_{0,4}, all of (3.5)");
  // The gauged generator is a normal form: the Lie transform of (3.1) by it is K_{0,0} … K_{0,4}.
  const auto transformed = lie_transform({t.H.begin(), t.H.end()}, stage.W, attitude::phase_space(t.symbols), 4);
  for (std::size_t m = 0; m < stage.K.size(); ++m) EXPECT_TRUE(transformed[m] == stage.K[m]) << "order " << m;
}

const Series& transformation(const attitude::Theory& t, const std::string& name) {
  for (const auto& [n, f] : t.transformations)
    if (n == name) return f;
  throw std::out_of_range("no transformation " + name);
}

TEST(Theory, PaperGaugeReproduces35) {
  // build_theory(…, Gauge::paper), as `deprit generate --gauge paper`: the first
  // transformation's generator that (3.5) implies (model/gauge.hpp). Its K_{0,0} … K_{0,4}
  // are the printed ones, the n²κ cos 2ℓ′ term included; its generator is the zero-mean one
  // plus the φ_3 transcribed from the paper, the same as the test's own construction above;
  // (3.7), (3.9) and their continuation do not change, the transformation equations do.
  const auto& zero_mean = order4();
  const attitude::Theory t = attitude::build_theory(4, Gauge::paper, {}, true);
  PaperFormulas p(t.symbols);
  EXPECT_EQ(t.gauge, Gauge::paper);
  expect_same(t.first.K[0], p.K_0(), "K_{0,0}");
  expect_same(t.first.K[1], p.K_1(), "K_{0,1}");
  expect_same(t.first.K[2], p.K0_2(), "K_{0,2}");
  expect_same(t.first.K[3], Series(t.symbols), "K_{0,3}");
  expect_same(t.first.K[4], p.K0_4(), "K_{0,4}, all of (3.5)");
  EXPECT_TRUE(t.first.W[0] == zero_mean.first.W[0]);
  EXPECT_TRUE(t.first.W[1] == zero_mean.first.W[1]);
  expect_same(t.first.W[2] - zero_mean.first.W[2], p.phi_3(), "phi_3");
  EXPECT_TRUE(average_over(t.first.W[3], t.symbols->angle_index("mu")).is_zero());  // zero mean from W_4 on
  const FirstStage stage =
      first_stage_in_gauge(zero_mean, 4, [&](int m, const Series&) { return m == 3 ? p.phi_3() : Series(t.symbols); });
  for (std::size_t m = 0; m < stage.W.size(); ++m) EXPECT_TRUE(t.first.W[m] == stage.W[m]) << "W_" << m + 1;
  for (std::size_t m = 0; m < t.second.K.size(); ++m) EXPECT_TRUE(t.second.K[m] == zero_mean.second.K[m]) << "K_" << m;
  EXPECT_TRUE(t.n_mu == zero_mean.n_mu);
  EXPECT_TRUE(t.n_nu == zero_mean.n_nu);
  EXPECT_TRUE(t.n_ell == zero_mean.n_ell);
  const attitude::Theory zero_mean_with_transforms = attitude::build_theory(4, Gauge::zero_mean, {}, true);
  EXPECT_FALSE(transformation(t, "T1_direct_L") == transformation(zero_mean_with_transforms, "T1_direct_L"));
  EXPECT_FALSE(transformation(t, "T1_inverse_ell") == transformation(zero_mean_with_transforms, "T1_inverse_ell"));
  EXPECT_TRUE(transformation(t, "T1_direct_M") == transformation(zero_mean_with_transforms, "T1_direct_M"));  // ΔM = −∂W/∂μ
  // And at order 6, where φ_3 reaches K_{0,5}, K_{0,6} and the second stage's input.
  const attitude::Theory six = attitude::build_theory(6), six_paper = attitude::build_theory(6, Gauge::paper);
  EXPECT_FALSE(six_paper.first.K[5] == six.first.K[5]);
  ASSERT_EQ(six_paper.second.K.size(), six.second.K.size());
  for (std::size_t m = 0; m < six.second.K.size(); ++m) EXPECT_TRUE(six_paper.second.K[m] == six.second.K[m]) << "K_" << m;
  EXPECT_TRUE(six_paper.n_mu == six.n_mu);
  EXPECT_TRUE(six_paper.n_nu == six.n_nu);
  EXPECT_TRUE(six_paper.n_ell == six.n_ell);
}

TEST(Theory, NoRuleOnTheValuesOfWAlongMuReproduces35AtEveryOrder) {
  // Rules on the values of W_m along μ, applied at every order, give W_2 a μ-free part that
  // depends on ℓ′, and then K_{0,3} = 3n ∂φ_2/∂ℓ′ ≠ 0 against the printed K_{0,3} = 0: the
  // definite integral from μ = 0 (W_m(μ = 0) = 0), the even-harmonic rule ½[W_m(0) + W_m(π)]
  // that gives the right φ_3, and the definite integral from μ = π/2. They also change the κ²
  // part of K_{0,4}. (docs/errata.md lists the other candidates and why none can work.)
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  const std::vector<std::pair<const char*, GaugeRule>> rules = {
      {"W(0) = 0", [](int, const Series& W) { return -at_mu(W, 0); }},
      {"(W(0) + W(pi))/2", [](int, const Series& W) { return (at_mu(W, 0) + at_mu(W, 2)) / Rational(2); }},
      {"W(pi/2) = 0", [](int, const Series& W) { return -at_mu(W, 1); }}};
  for (const auto& [name, rule] : rules) {
    const FirstStage stage = first_stage_in_gauge(t, 4, rule);
    EXPECT_TRUE(stage.K[2] == p.K0_2()) << name;
    EXPECT_FALSE(stage.K[3].is_zero()) << name;
    EXPECT_FALSE(with_exponent(stage.K[4], "kappa", 2) == p.K0_4_kappa2()) << name;
  }
}

TEST(Theory, DoubleAveragedTheoryDoesNotDependOnTheGauge) {
  // K_m of (3.7) and the frequencies (3.9) — and their continuation to order 6 — are the same
  // exact series whatever the gauge of the first transformation, while K_{0,m≥4} and the
  // transformation equations change with it.
  for (int order : {4, 6}) {
    const attitude::Theory t = attitude::build_theory(order);
    PaperFormulas p(t.symbols);
    const std::vector<std::pair<const char*, GaugeRule>> gauges = {
        {"phi_3 of (3.5)", [&](int m, const Series&) { return m == 3 ? p.phi_3() : Series(t.symbols); }},
        {"W(0) = 0", [](int, const Series& W) { return -at_mu(W, 0); }},
        {"(W(0) + W(pi))/2", [](int, const Series& W) { return (at_mu(W, 0) + at_mu(W, 2)) / Rational(2); }}};
    const CanonicalCoordinate L{CanonicalCoordinate::momentum, 0};  // the pair (ℓ, L)
    const PhaseSpace space = attitude::phase_space(t.symbols);
    const auto zero_mean_L = direct_transformation(L, t.first.W, space, order);
    for (const auto& [name, gauge] : gauges) {
      SCOPED_TRACE(std::string(name) + ", order " + std::to_string(order));
      const FirstStage stage = first_stage_in_gauge(t, order, gauge);
      EXPECT_FALSE(stage.K[4] == t.first.K[4]);  // K_{0,4} depends on the gauge
      const auto gauged_L = direct_transformation(L, stage.W, space, order);
      EXPECT_FALSE(gauged_L[2] == zero_mean_L[2]);  // so does ΔL at third order (−∂W_3/∂ℓ)
      const DoubleAveraged d = double_average(stage.K, order);
      ASSERT_EQ(d.K.size(), t.second.K.size());
      for (std::size_t m = 0; m < d.K.size(); ++m) EXPECT_TRUE(d.K[m] == t.second.K[m]) << "K_" << m;
      EXPECT_TRUE(d.n_mu == t.n_mu);
      EXPECT_TRUE(d.n_nu == t.n_nu);
      EXPECT_TRUE(d.n_ell == t.n_ell);
      if (order == 4) {  // and they are (3.7) and (3.9)
        expect_same(d.K[4], p.K_4(), "K_4");
        expect_same(d.n_mu, p.n_mu(), "n_mu");
        expect_same(d.n_nu, p.n_nu(), "n_nu");
        expect_same(d.n_ell, p.n_ell(), "n_ell");
      }
    }
  }
}

TEST(Theory, DoubleAveragedHamiltonianMatches37) {
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  ASSERT_EQ(t.second.K.size(), 5u);
  expect_same(t.second.K[0], p.K_0(), "K_0");
  expect_same(t.second.K[1], p.K_1(), "K_1");
  expect_same(t.second.K[2], p.K_2(), "K_2");
  expect_same(t.second.K[3], p.K_3(), "K_3");
  expect_same(t.second.K[4], p.K_4(), "K_4");
}

TEST(Theory, SecularFrequenciesMatch39) {
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  expect_same(t.n_mu, p.n_mu(), "n_mu");
  expect_same(t.n_nu, p.n_nu(), "n_nu");
  expect_same(t.n_ell, p.n_ell(), "n_ell");
}

TEST(Theory, SecondStageIsDrivenByTheCoriolisTerm) {
  const auto& t = order4();
  EXPECT_EQ(t.first.inert_terms, 0);
  EXPECT_EQ(t.second.inert_terms, 1);  // K_{0,0} is inert; −nL′ drives, L₀ = n ∂/∂ℓ′ (3.6)
  EXPECT_TRUE(t.second.omega == Series::symbol(t.symbols, "n"));
  EXPECT_TRUE(t.first.omega == -(Series::symbol(t.symbols, "a1") * Series::symbol(t.symbols, "M")));  // (3.4)
  EXPECT_EQ(t.first.W.size(), 4u);   // W_1 … W_4
  EXPECT_EQ(t.second.W.size(), 3u);  // W_1 … W_3: the ℓ′ transformation reaches order N − 1
}

// f at cos I = cos J = 1/√3 (so sin² = 2/3), as X + Y/√3 with X, Y series in the other
// symbols: exact arithmetic in Q(√3) by parity of the total power of the cosines.
std::pair<Series, Series> at_critical_inclinations(const Series& f) {
  const auto& syms = *f.symbols();
  const std::size_t cI = syms.symbol_index("cI"), sI = syms.symbol_index("sI"), cJ = syms.symbol_index("cJ"),
                    sJ = syms.symbol_index("sJ");
  std::vector<TermSpec> even, odd;
  for (const auto& term : f.terms()) {
    TermSpec t = f.unpack(term);
    if (t.exponents[sI] % 2 != 0 || t.exponents[sJ] % 2 != 0) throw std::domain_error("odd power of a sine");
    const int c = t.exponents[cI] + t.exponents[cJ];
    t.coef *= pow(Rational(1, 3), c / 2) * pow(Rational(2, 3), (t.exponents[sI] + t.exponents[sJ]) / 2);
    t.exponents[cI] = t.exponents[sI] = t.exponents[cJ] = t.exponents[sJ] = 0;
    (c % 2 == 0 ? even : odd).push_back(std::move(t));
  }
  return {Series(f.symbols(), even), Series(f.symbols(), odd)};
}

// f at cos I = cos J = 0, sin I = sin J = 1 (exact rational substitution).
Series at_polar_inclinations(const Series& f) {
  const auto& s = f.symbols();
  return substitute(f, {{"cI", Series(s)}, {"sI", Series::constant(s, 1)}, {"cJ", Series(s)}, {"sJ", Series::constant(s, 1)}});
}

TEST(Theory, SpecialConfigurations310And311AtThirdOrder) {
  const auto t = attitude::build_theory(3);
  PaperFormulas p(t.symbols);
  const Series zero(t.symbols);
  // (3.10): cos²I = cos²J = 1/3 — torque-free frequencies up to third order.
  auto [mu_x, mu_y] = at_critical_inclinations(t.n_mu);
  auto [nu_x, nu_y] = at_critical_inclinations(t.n_nu);
  auto [ell_x, ell_y] = at_critical_inclinations(t.n_ell + p.n);
  auto [free_nu_x, free_nu_y] = at_critical_inclinations(-((p.a1 - p.a3) * p.N));
  expect_same(mu_x, p.a1 * p.M, "(3.10) n_mu");
  expect_same(mu_y, zero, "(3.10) n_mu, 1/sqrt(3) part");
  expect_same(nu_x, free_nu_x, "(3.10) n_nu");
  expect_same(nu_y, free_nu_y, "(3.10) n_nu, 1/sqrt(3) part");
  expect_same(ell_x, zero, "(3.10) n_ell + n");
  expect_same(ell_y, zero, "(3.10) n_ell + n, 1/sqrt(3) part");
  // (3.11): cos I = cos J = 0 — λ precesses: n_ell + n = −9κ²/(16M′²n).
  expect_same(at_polar_inclinations(t.n_mu), p.a1 * p.M, "(3.11) n_mu");
  expect_same(at_polar_inclinations(t.n_nu), zero, "(3.11) n_nu (N = M cos J = 0)");
  expect_same(at_polar_inclinations(t.n_ell + p.n), -(p.num(9, 16) * p.kappa * p.kappa * p.iM * p.iM * p.in),
              "(3.11) n_ell + n");
}

TEST(Theory, SpecialConfiguration312AtFourthOrder) {
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  const Series zero(t.symbols);
  const Series k2 = p.kappa * p.kappa * pow(p.iM, 3) * p.ia1;  // κ²/(M′³a₁)
  auto [mu_x, mu_y] = at_critical_inclinations(t.n_mu);
  auto [nu_x, nu_y] = at_critical_inclinations(t.n_nu);
  auto [ell_x, ell_y] = at_critical_inclinations(t.n_ell + p.n);
  auto [free_nu_x, free_nu_y] = at_critical_inclinations(-((p.a1 - p.a3) * p.N));
  // n_μ = a₁M′ − 3κ²/(2M′³a₁)
  expect_same(mu_x, p.a1 * p.M - p.num(3, 2) * k2, "(3.12) n_mu");
  expect_same(mu_y, zero, "(3.12) n_mu, 1/sqrt(3) part");
  // n_ν = −(a₁−a₃)N − √3κ²/(2M′³a₁), and √3 = 3/√3.
  expect_same(nu_x, free_nu_x, "(3.12) n_nu");
  expect_same(nu_y, free_nu_y - p.num(3, 2) * k2, "(3.12) n_nu, 1/sqrt(3) part");
  // n_ℓ + n = 5√3κ²/(4M′³a₁)
  expect_same(ell_x, zero, "(3.12) n_ell + n");
  expect_same(ell_y, p.num(15, 4) * k2, "(3.12) n_ell + n, 1/sqrt(3) part");
}

TEST(Theory, FrequencyOfNuIsMinusA1MinusA3TimesN) {
  // Erratum of (3.9): the printed n_ν = −(a₃ − a₁)N + … has the wrong sign. From (3.7),
  // K_0 = ½a₁M′² − ½(a₁ − a₃)N², so ∂K_0/∂N = −(a₁ − a₃)N, as (3.10)–(3.12) print it.
  const auto& t = order4();
  PaperFormulas p(t.symbols);
  const PhaseSpace space = attitude::phase_space(t.symbols);
  const Series dK0 = partial_momentum(p.K_0(), t.symbols->symbol_index("N"), space);
  expect_same(dK0, -((p.a1 - p.a3) * p.N), "dK_0/dN");
  const Series at_zero_kappa = substitute(t.n_nu, {{"kappa", Series(t.symbols)}});
  expect_same(at_zero_kappa, -((p.a1 - p.a3) * p.N), "n_nu at kappa = 0");
}

// An Andoyer state (ℓ, μ, ν, L, M, N) and the physical parameters, in 50 digits.
using Real = boost::multiprecision::cpp_bin_float_50;
struct State {
  std::array<Real, 6> x;  // ell, mu, nu, L, M, N
};
struct Parameters {
  Real n, kappa, a1, a3;
};

// ξ + Δξ(ξ) for one transformation and direction, all six variables at once.
State apply(const attitude::Theory& t, int stage, bool direct, const State& s, const Parameters& p) {
  using std::sqrt;
  const Real M = s.x[4], cI = s.x[3] / M, cJ = s.x[5] / M;
  const std::vector<Real> symbols = {M, s.x[5], s.x[3], p.n, p.kappa, p.a1, p.a3, cI, sqrt(1 - cI * cI), cJ,
                                     sqrt(1 - cJ * cJ)};
  const std::vector<Real> angles = {s.x[0], s.x[1], s.x[2]};
  State out = s;
  const std::string prefix = "T" + std::to_string(stage) + (direct ? "_direct_" : "_inverse_");
  for (std::size_t v = 0; v < 6; ++v)
    for (const auto& [name, series] : t.transformations)
      if (name == prefix + attitude::kVariables[v]) out.x[v] += evaluate<Real>(series, symbols, angles);
  return out;
}

Real distance(const State& a, const State& b) {
  Real d = 0;
  for (std::size_t v = 0; v < 6; ++v) d = std::max(d, Real(abs(a.x[v] - b.x[v])));
  return d;
}

TEST(Theory, TransformationEquationsInvertEachOtherToTheirOrder) {
  // Direct then inverse returns the state up to the truncation: O(ε^{N+1}) for the first
  // transformation (order N), O(ε^N) for the second (order N − 1). With n ∝ λ (first order)
  // and κ ∝ λ² (second order), halving λ divides the residual by about 2^{N+1} and 2^N.
  const int N = 4;
  const auto t = attitude::build_theory(N, Gauge::zero_mean, {}, true);
  ASSERT_EQ(t.transformations.size(), 24u);
  State mean;
  mean.x = {Real(1), Real("0.3"), Real("0.2"), Real(cos(Real("1.2"))), Real(1), Real(cos(Real("0.7")))};
  std::map<int, std::vector<Real>> residuals;
  for (Real lambda : {Real("0.02"), Real("0.01"), Real("0.005")}) {
    const Parameters p{lambda * Real("0.5"), lambda * lambda * Real("0.3"), Real(1), Real(2) / 3};
    for (int stage : {1, 2})
      residuals[stage].push_back(distance(apply(t, stage, false, apply(t, stage, true, mean, p), p), mean));
  }
  for (int stage : {1, 2}) {
    const double expected = std::pow(2.0, stage == 1 ? N + 1 : N);
    for (std::size_t k = 0; k + 1 < residuals[stage].size(); ++k) {
      const double ratio = static_cast<double>(residuals[stage][k] / residuals[stage][k + 1]);
      EXPECT_GT(ratio, 0.8 * expected) << "stage " << stage << " residual " << residuals[stage][k];
      EXPECT_LT(ratio, 1.25 * expected) << "stage " << stage << " residual " << residuals[stage][k];
    }
  }
}

TEST(Theory, RejectsInvalidOrders) {
  EXPECT_THROW(attitude::build_theory(0), std::invalid_argument);
  EXPECT_THROW(attitude::build_theory(-3), std::invalid_argument);
}

}  // namespace
