// The shipped models against independent answers.
//  * models/attitude.toml: exactly the built-in attitude theory (the interchange documents
//    compared byte for byte) at orders 4 (both gauges) and 8, and the same notation.
//  * models/pendulum.toml and models/duffing.toml: one degree of freedom, so the normal form
//    K(J′) is unique — the energy as a function of the action. The test computes that
//    relation without any Lie transform, in exact rationals: the action
//    J(E) = (1/2π)∮p dq of H = p²/2 + V(q) by the substitution V(q) = u²/2, which makes
//    J(E) = (1/π)∫ √(2E − u²) q′(u) du a sum of beta integrals, then series reversion to
//    E(J). K1_m is compared exactly for m ≤ 12, and the frequency ω = dK/dJ′ with the
//    period of a numerical integration of Hamilton's equations in (q, p).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/io/text.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/theory.hpp"

#include "theory_documents.hpp"

namespace {
using namespace deprit;
using test_support::builtin_json;
using test_support::generic_json;
using test_support::expect_attitude_notation;

const std::string kModels = DEPRIT_MODELS_DIR;

// --- The shipped models ----------------------------------------------------------------------

TEST(ShippedModels, AttitudeFileIsThePapersProblem) {
  const Problem p = read_model_file(kModels + "/attitude.toml");
  EXPECT_EQ(*p.symbols, *attitude::symbol_set());
  const auto H = attitude::ordered_hamiltonian(p.symbols);
  ASSERT_EQ(p.hamiltonian.size(), 3u);
  for (std::size_t m = 0; m < 3; ++m) EXPECT_TRUE(p.hamiltonian[m] == H[m]) << "H_" << m;
  EXPECT_EQ(p.gauges, (std::vector<std::string>{"zero-mean", "paper"}));
  expect_attitude_notation(p);
}

TEST(ShippedModels, AttitudeFileGivesTheBuiltInTheoryAtOrder4InBothGauges) {
  const Problem p = read_model_file(kModels + "/attitude.toml");
  EXPECT_EQ(generic_json(p, 4, "zero-mean"), builtin_json(4, Gauge::zero_mean));
  EXPECT_EQ(generic_json(p, 4, "paper"), builtin_json(4, Gauge::paper));
}

TEST(ShippedModels, AttitudeFileGivesTheBuiltInTheoryAtOrder8) {
  const Problem p = read_model_file(kModels + "/attitude.toml");
  EXPECT_EQ(generic_json(p, 8, "zero-mean"), builtin_json(8, Gauge::zero_mean));
}

TEST(ShippedModels, PendulumIsTruncatedAtOrder16) {
  const Problem p = read_model_file(kModels + "/pendulum.toml");
  EXPECT_FALSE(p.complete);
  EXPECT_EQ(p.hamiltonian.size(), 17u);
  EXPECT_THROW(build_theory(p, 17), std::invalid_argument);
}

// --- The energy–action relation of H = p²/2 + V(q), V even, V = q²/2 + O(q⁴) -------------------

// Power series c_0 + c_1 x + … + c_D x^D in exact rationals.
using PowerSeries = std::vector<Rational>;
constexpr std::size_t kDegree = 30;  // q′(u) to u^28: the action to E^15, enough for K1_12

PowerSeries multiply(const PowerSeries& a, const PowerSeries& b) {
  PowerSeries r(kDegree + 1, Rational(0));
  for (std::size_t i = 0; i <= kDegree; ++i) {
    if (a[i].is_zero()) continue;
    for (std::size_t j = 0; i + j <= kDegree; ++j) r[i + j] += a[i] * b[j];
  }
  return r;
}

// √s for s_0 = 1: r_0 = 1, 2r_n = s_n − Σ_{0<k<n} r_k r_{n−k}.
PowerSeries sqrt_one_plus(const PowerSeries& s) {
  PowerSeries r(kDegree + 1, Rational(0));
  r[0] = Rational(1);
  for (std::size_t n = 1; n <= kDegree; ++n) {
    Rational t = s[n];
    for (std::size_t k = 1; k < n; ++k) t -= r[k] * r[n - k];
    r[n] = t / Rational(2);
  }
  return r;
}

// f(g(x)) for g_0 = 0, by Horner's rule.
PowerSeries compose(const PowerSeries& f, const PowerSeries& g) {
  PowerSeries r(kDegree + 1, Rational(0));
  for (std::size_t i = kDegree + 1; i-- > 0;) {
    r = multiply(r, g);
    r[0] += f[i];
  }
  return r;
}

// The inverse g of f = x + f_2 x² + …: each g_n fixed by the x^n coefficient of f(g(x)).
PowerSeries revert(const PowerSeries& f) {
  PowerSeries g(kDegree + 1, Rational(0));
  g[1] = Rational(1);
  for (std::size_t n = 2; n <= kDegree; ++n) g[n] -= compose(f, g)[n];
  return g;
}

Rational factorial(int n) {
  Rational r(1);
  for (int i = 2; i <= n; ++i) r *= Rational(i);
  return r;
}

// E(J) = Σ e_n J^n from the potential's coefficients V(q) = Σ v_k q^k.
PowerSeries energy_of_action(const PowerSeries& v) {
  // u = √(2V) = q √(2V/q²), then q(u) by reversion and its derivative q′(u) = Σ d_n uⁿ.
  PowerSeries w(kDegree + 1, Rational(0));
  for (std::size_t j = 0; j + 2 <= kDegree; ++j) w[j] = Rational(2) * v[j + 2];
  const PowerSeries root = sqrt_one_plus(w);
  PowerSeries u(kDegree + 1, Rational(0));
  for (std::size_t k = 1; k <= kDegree; ++k) u[k] = root[k - 1];
  const PowerSeries q = revert(u);
  // J = (1/π) Σ_n d_{2n} ∫_{−R}^{R} √(R² − u²) u^{2n} du with R² = 2E, and that integral is
  // R^{2n+2} B(n + ½, 3/2) = π R^{2n+2} (2n)! / (2·4ⁿ n! (n+1)!), so
  // J = Σ_n d_{2n} E^{n+1} (2n)! / (2ⁿ n! (n+1)!).
  PowerSeries J(kDegree + 1, Rational(0));
  for (int n = 0; 2 * n + 1 <= static_cast<int>(kDegree) && n + 1 <= static_cast<int>(kDegree); ++n) {
    const Rational d = Rational(2 * n + 1) * q[static_cast<std::size_t>(2 * n + 1)];
    Rational two_n(1);
    for (int i = 0; i < n; ++i) two_n *= Rational(2);
    J[static_cast<std::size_t>(n + 1)] = d * factorial(2 * n) / (two_n * factorial(n) * factorial(n + 1));
  }
  return revert(J);
}

PowerSeries pendulum_potential() {  // 1 − cos q = Σ_{k≥1} (−1)^{k+1} q^{2k}/(2k)!
  PowerSeries v(kDegree + 1, Rational(0));
  for (int k = 1; 2 * k <= static_cast<int>(kDegree); ++k)
    v[static_cast<std::size_t>(2 * k)] = Rational(k % 2 == 1 ? 1 : -1) / factorial(2 * k);
  return v;
}

PowerSeries duffing_potential() {  // q²/2 + q⁴/4, with β = 1: the β^m follow from the grading
  PowerSeries v(kDegree + 1, Rational(0));
  v[2] = Rational(1, 2);
  v[4] = Rational(1, 4);
  return v;
}

TEST(EnergyAction, FirstTermsAreTheKnownOnes) {
  // Checks of the construction itself: the pendulum's E = J − J²/16 − J³/256 − 5J⁴/8192 and
  // Duffing's E = J + (3/8)βJ² − (17/64)β²J³ (first terms by hand: ⟨sin⁴⟩ = 3/8).
  const PowerSeries p = energy_of_action(pendulum_potential()), d = energy_of_action(duffing_potential());
  EXPECT_TRUE(p[1] == Rational(1) && p[2] == Rational(-1, 16) && p[3] == Rational(-1, 256) && p[4] == Rational(-5, 8192));
  EXPECT_TRUE(d[1] == Rational(1) && d[2] == Rational(3, 8) && d[3] == Rational(-17, 64));
}

// With H = J + Σ εᵐ/m! H_m, H_m ∝ J^{m+1} (the q^{2m+2} term; for Duffing also β^m), the
// normal form is graded the same way: K_m/m! = e_{m+1} J^{m+1} (β^m).
void expect_normal_form(const Problem& problem, const PowerSeries& e, const char* parameter) {
  const Theory t = build_theory(problem, 12);
  const auto& K = t.stages.at(0).K;
  ASSERT_EQ(K.size(), 13u);
  for (int m = 0; m <= 12; ++m) {
    Series expected = Series::constant(t.symbols, factorial(m) * e[static_cast<std::size_t>(m + 1)]) *
                      Series::symbol(t.symbols, "J", m + 1);
    if (parameter) expected = expected * pow(Series::symbol(t.symbols, parameter), m);
    EXPECT_TRUE(K[static_cast<std::size_t>(m)] == expected)
        << "K1_" << m << ": " << to_text(K[static_cast<std::size_t>(m)]) << " expected " << to_text(expected);
  }
}

TEST(ShippedModels, PendulumNormalFormIsTheEnergyOfTheAction) {
  expect_normal_form(read_model_file(kModels + "/pendulum.toml"), energy_of_action(pendulum_potential()), nullptr);
}

TEST(ShippedModels, DuffingNormalFormIsTheEnergyOfTheAction) {
  expect_normal_form(read_model_file(kModels + "/duffing.toml"), energy_of_action(duffing_potential()), "beta");
}

// --- The frequency against a numerical period ---------------------------------------------------

// The period of q'' = −V′(q) through (q, p) = (0, √(2E)): four times the time to the turning
// point p = 0 (V is even), by RK4 in long double with the crossing located on the cubic
// Hermite interpolant of p over the last step.
template <class Force>
long double numerical_period(long double energy, Force force) {
  constexpr long double h = 1e-4L;
  long double q = 0, p = std::sqrt(2 * energy), t = 0;
  for (;;) {
    const long double k1q = p, k1p = force(q);
    const long double k2q = p + h / 2 * k1p, k2p = force(q + h / 2 * k1q);
    const long double k3q = p + h / 2 * k2p, k3p = force(q + h / 2 * k2q);
    const long double k4q = p + h * k3p, k4p = force(q + h * k3q);
    const long double q1 = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q), p1 = p + h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    if (p1 <= 0) {
      // p(t + sh) on [0, 1] from p, p′ = force(q) at both ends; its root by bisection.
      const long double m0 = h * force(q), m1 = h * force(q1);
      auto hermite = [&](long double s) {
        const long double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * p + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
      };
      long double lo = 0, hi = 1;
      for (int i = 0; i < 80; ++i) {
        const long double mid = (lo + hi) / 2;
        (hermite(mid) > 0 ? lo : hi) = mid;
      }
      return 4 * (t + h * (lo + hi) / 2);
    }
    q = q1;
    p = p1;
    t += h;
  }
}

long double sum_series(const PowerSeries& e, long double J, long double beta = 1) {
  long double total = 0, power = 1, b = 1;
  for (std::size_t n = 1; n < e.size(); ++n) {
    power *= J;
    total += static_cast<long double>(e[n].to_double()) * power * b;
    b *= beta;
  }
  return total;
}

double frequency(const Theory& t, double J, double beta = 0) {
  for (const auto& [name, f] : t.frequencies)
    if (name == "n_theta") {
      std::vector<double> symbols = {J};
      if (t.symbols->symbol_count() == 2) symbols.push_back(beta);
      return evaluate<double>(f, symbols, std::vector<double>{0.0});
    }
  ADD_FAILURE() << "no n_theta";
  return 0;
}

TEST(ShippedModels, PendulumFrequencyMatchesTheNumericalPeriod) {
  const Theory t = build_theory(read_model_file(kModels + "/pendulum.toml"), 12);
  const PowerSeries e = energy_of_action(pendulum_potential());
  for (double J : {0.08, 0.2}) {
    const long double T = numerical_period(sum_series(e, J), [](long double q) { return -std::sin(q); });
    const double omega = static_cast<double>(2 * 3.14159265358979323846264338327950288L / T);
    EXPECT_NEAR(frequency(t, J), omega, 1e-11) << "J = " << J;
    EXPECT_GT(std::abs(1 - omega), 1e-3);  // far from the linear frequency: the test has teeth
  }
}

TEST(ShippedModels, DuffingFrequencyMatchesTheNumericalPeriod) {
  const Theory t = build_theory(read_model_file(kModels + "/duffing.toml"), 12);
  const PowerSeries e = energy_of_action(duffing_potential());
  for (double beta : {0.1, 0.3}) {
    const double J = 0.2;
    const long double T = numerical_period(sum_series(e, J, beta), [beta](long double q) { return -q - beta * q * q * q; });
    const double omega = static_cast<double>(2 * 3.14159265358979323846264338327950288L / T);
    EXPECT_NEAR(frequency(t, J, beta), omega, 1e-11) << "beta = " << beta;
    EXPECT_GT(std::abs(1 - omega), 1e-2);
  }
}

}  // namespace
