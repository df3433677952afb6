// The Cartesian rigid body (Euler's equations, a quaternion) against the Andoyer model
// (2.7)–(2.9): the rotation sequence, the conversions, the Hamiltonian, Hamilton's equations
// pointwise, and the two integrations over an orbital period of test1 and test2.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/attitude_integration.hpp"
#include "deprit/model/rigid_body.hpp"
#include "paper_equations.hpp"

namespace {
using namespace deprit;
using namespace deprit::rigid_body;
using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double pi = std::numbers::pi;

// Hamilton's equations rate_ell … rate_N as the engine derives them from (2.9), interpreted.
class EngineRates {
 public:
  explicit EngineRates(const AttitudeParameters<double>& p) : p_(p), evaluator_(pointers()) {}
  AndoyerVector operator()(const AndoyerVector& x) const {
    const auto sym = andoyer_symbols(AndoyerState<double>::from_array(x), p_);
    const std::array<double, 3> angles{x[0], x[1], x[2]};
    const auto v = evaluator_(sym, angles);
    return {v[0], v[1], v[2], v[3], v[4], v[5]};
  }

 private:
  static std::vector<const Series*> pointers() {
    static const auto rates = attitude::equations_of_motion(attitude::symbol_set());
    std::vector<const Series*> v;
    for (const auto& [name, s] : rates) v.push_back(&s);
    return v;
  }
  AttitudeParameters<double> p_;
  SeriesEvaluator<double> evaluator_;
};

// K of (2.9) as the engine builds it.
double hamiltonian_29(const AndoyerVector& x, const AttitudeParameters<double>& p) {
  static const Series K = attitude::hamiltonian(attitude::symbol_set());
  const auto sym = andoyer_symbols(AndoyerState<double>::from_array(x), p);
  return evaluate<double>(K, std::vector<double>(sym.begin(), sym.end()), {x[0], x[1], x[2]});
}

double wrapped(double a) { return std::remainder(a, 2 * pi); }

// The angle of the rotation between two attitudes (rad).
double attitude_difference(const Quaterniond& a, const Quaterniond& b) {
  return a.normalized().angularDistance(b.normalized());
}

class RigidBodyTest : public ::testing::Test {
 protected:
  std::mt19937 rng{2012};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  // Away from sin I = 0 and sin J = 0, where the round trip is the identity.
  AndoyerVector random_andoyer() {
    const double M = uniform(0.5, 2), I = uniform(0.2, pi - 0.2), J = uniform(0.2, pi - 0.2);
    return {uniform(-pi, pi), uniform(-pi, pi), uniform(-pi, pi), M * std::cos(I), M, M * std::cos(J)};
  }
  AttitudeParameters<double> random_parameters() {
    // A strong torque (κ comparable with a₁M and n), so that every term of (2.9) shows.
    return {uniform(1, 2), uniform(0.3, 0.9), uniform(0.1, 0.5), uniform(-0.5, 0.5)};
  }
};

TEST_F(RigidBodyTest, RotationGivesTheMomentum25AndTheDirectionCosine27) {
  for (int k = 0; k < 200; ++k) {
    const AndoyerVector x = random_andoyer();
    const double ell = x[0], mu = x[1], M = x[4], cI = x[3] / M, cJ = x[5] / M;
    const double sI = std::sqrt(1 - cI * cI), sJ = std::sqrt(1 - cJ * cJ);
    const CartesianState s = cartesian_from_andoyer(x);
    // The angular momentum is fixed along the invariant plane's normal, whose components on
    // the orbital frame give L = M cos I (and on the body frame N = M cos J).
    const Vector3d m = s.attitude * s.angular_momentum;
    EXPECT_NEAR(m.x(), M * sI * std::sin(ell), 1e-14);
    EXPECT_NEAR(m.y(), -M * sI * std::cos(ell), 1e-14);
    EXPECT_NEAR(m.z(), x[3], 1e-14);
    EXPECT_NEAR(s.angular_momentum.z(), x[5], 1e-15);
    // (2.7): γ is the body-axis component of u, which is the orbital x axis.
    const double gamma = (s.attitude.conjugate() * Vector3d::UnitX()).z();
    const double printed = sJ * std::cos(ell) * std::sin(mu) + (cJ * sI + sJ * cI * std::cos(mu)) * std::sin(ell);
    EXPECT_NEAR(gamma, printed, 1e-14);
    // (2.6) for A = B.
    const double A = 1.7, C = 2.9;
    const Vector3d& G = s.angular_momentum;
    const double T = (G.x() * G.x() + G.y() * G.y()) / (2 * A) + G.z() * G.z() / (2 * C);
    EXPECT_NEAR(T, (M * M - x[5] * x[5]) / (2 * A) + x[5] * x[5] / (2 * C), 1e-14);
  }
}

TEST_F(RigidBodyTest, AndoyerRoundTripIsTheIdentity) {
  double worst_angle = 0, worst_momentum = 0;
  for (int k = 0; k < 1000; ++k) {
    const AndoyerVector x = random_andoyer();
    const AndoyerVector y = andoyer_from_cartesian(cartesian_from_andoyer(x));
    for (std::size_t i = 0; i < 3; ++i) worst_angle = std::max(worst_angle, std::abs(wrapped(y[i] - x[i])));
    for (std::size_t i = 3; i < 6; ++i) worst_momentum = std::max(worst_momentum, std::abs(y[i] - x[i]));
  }
  EXPECT_LT(worst_angle, 1e-13);
  EXPECT_LT(worst_momentum, 1e-14);
}

TEST_F(RigidBodyTest, CartesianRoundTripIsTheIdentity) {
  double worst_attitude = 0, worst_momentum = 0;
  for (int k = 0; k < 1000; ++k) {
    const Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));  // not normalised
    const Vector3d G(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const CartesianState back = cartesian_from_andoyer(andoyer_from_cartesian({q, G}));
    worst_attitude = std::max(worst_attitude, attitude_difference(back.attitude, q));
    worst_momentum = std::max(worst_momentum, (back.angular_momentum - G).norm() / G.norm());
  }
  EXPECT_LT(worst_attitude, 1e-13);
  EXPECT_LT(worst_momentum, 1e-14);
}

TEST_F(RigidBodyTest, SingularStatesMapBackToTheSameAttitude) {
  // At sin J = 0 only μ + ν is defined, at sin I = 0 only ℓ + μ (Section 2's last remark):
  // the attitude survives the round trip all the same.
  for (const AndoyerVector& x : {AndoyerVector{0.4, 0.3, 0.2, 0.5, 1, 1}, AndoyerVector{0.4, 0.3, 0.2, 0.5, 1, -1},
                                 AndoyerVector{0.4, 0.3, 0.2, 1, 1, 0.5}, AndoyerVector{0.4, 0.3, 0.2, -1, 1, 1}}) {
    const CartesianState s = cartesian_from_andoyer(x);
    const AndoyerVector y = andoyer_from_cartesian(s);
    for (double v : y) EXPECT_TRUE(std::isfinite(v));
    const CartesianState back = cartesian_from_andoyer(y);
    EXPECT_LT(attitude_difference(back.attitude, s.attitude), 1e-15);
    EXPECT_LT((back.angular_momentum - s.angular_momentum).norm(), 1e-15);
  }
  // Exactly at I = J = 0 (G and the orbit normal along the body axis) the conversion takes
  // ℓ = ν = 0 and puts the whole angle about the axis into μ.
  const AndoyerVector y = andoyer_from_cartesian({andoyer_rotation(0, 0, 0.7, 0, 0), Vector3d(0, 0, 1.5)});
  EXPECT_EQ(y[0], 0);
  EXPECT_NEAR(y[1], 0.7, 1e-15);
  EXPECT_EQ(y[2], 0);
  EXPECT_EQ(y[3], 1.5);
  EXPECT_EQ(y[4], 1.5);
  EXPECT_EQ(y[5], 1.5);
}

TEST_F(RigidBodyTest, BadInputThrows) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cartesian_from_andoyer({nan, 0, 0, 0.5, 1, 0.5}), std::domain_error);
  EXPECT_THROW(cartesian_from_andoyer({0, 0, 0, 0.5, inf, 0.5}), std::domain_error);
  EXPECT_THROW(cartesian_from_andoyer({0, 0, 0, 0.5, 0, 0}), std::domain_error);
  EXPECT_THROW(cartesian_from_andoyer({0, 0, 0, 1.5, 1, 0.5}), std::domain_error);
  EXPECT_THROW(cartesian_from_andoyer({0, 0, 0, 0.5, 1, -1.5}), std::domain_error);
  const Vector3d G(0.1, 0.2, 0.3);
  EXPECT_THROW(andoyer_from_cartesian({Quaterniond(0, 0, 0, 0), G}), std::domain_error);
  EXPECT_THROW(andoyer_from_cartesian({Quaterniond(1, nan, 0, 0), G}), std::domain_error);
  EXPECT_THROW(andoyer_from_cartesian({Quaterniond(1, 0, 0, 0), Vector3d::Zero()}), std::domain_error);
  EXPECT_THROW(andoyer_from_cartesian({Quaterniond(1, 0, 0, 0), Vector3d(0, inf, 0)}), std::domain_error);
  EXPECT_THROW(orbital_from_inertial({Quaterniond(1, 0, 0, 0), G}, nan, 1), std::domain_error);
  EXPECT_THROW(from_parameters({0, 1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(from_parameters({1, nan, 1, 1}), std::invalid_argument);
  EXPECT_THROW(from_parameters({1, 1, 1, 1}), std::invalid_argument);  // C = A, κ ≠ 0
  EXPECT_EQ(from_parameters({1, 1, 1, 0}).gravity_gradient, 0);
  const RigidBody body{1, 1, 2, 0.1, 0.01};
  EXPECT_THROW(integrate_cartesian(body, {Quaterniond(0, 0, 0, 0), G}, {1.0}), std::domain_error);
  EXPECT_THROW(integrate_cartesian(body, {Quaterniond(1, 0, 0, 0), G}, {2.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(integrate_cartesian(body, {Quaterniond(1, 0, 0, 0), G}, {nan}), std::invalid_argument);
  EXPECT_THROW(integrate_cartesian({1, -1, 2, 0.1, 0.01}, {Quaterniond(1, 0, 0, 0), G}, {1.0}), std::invalid_argument);
  EXPECT_THROW(cartesian_rates(body, {0, 0, 0, 0, 0.1, 0.2, 0.3}, 0), std::domain_error);
  EXPECT_THROW(cartesian_rates(body, {1, 0, 0, 0, nan, 0.2, 0.3}, 0), std::domain_error);
  CartesianOptions no_tolerance;
  no_tolerance.absolute_tolerance = 0;
  EXPECT_THROW(integrate_cartesian(body, {Quaterniond(1, 0, 0, 0), G}, {1.0}, no_tolerance), std::invalid_argument);
}

TEST_F(RigidBodyTest, JacobiIntegralIsTheHamiltonian29) {
  // T + V − nΛ from (2.2), (2.3) in the inertial frame at time t, against the engine's K at
  // the Andoyer state with ℓ = λ − nt: (2.4), (2.7), (2.8) and (2.9) together.
  for (int k = 0; k < 200; ++k) {
    const AttitudeParameters<double> p = random_parameters();
    const RigidBody body = from_parameters(p);
    const AndoyerVector x = random_andoyer();
    const double t = uniform(-50, 50);
    const CartesianVector c = to_vector(inertial_from_orbital(cartesian_from_andoyer(x), p.n, t));
    const double K = hamiltonian_29(x, p);
    EXPECT_NEAR(jacobi_integral(body, c, t), K, 1e-13 * (1 + std::abs(K)));
  }
}

TEST_F(RigidBodyTest, EulersEquationsAreHamiltonsEquationsOf29) {
  // The Andoyer rates of the Cartesian flow — d/dt of the conversion of the inertial state,
  // by a fourth-order central difference along the vector field — against rate_ell …
  // rate_N, which the engine derives from (2.9), and against the hand transcription of
  // (2.11). A strong torque makes every term count. The printed dℓ/dt, without the terms in
  // sin 2J cos(2ℓ ± μ) of docs/errata.md, is not the Cartesian flow's.
  double worst = 0, worst_211 = 0, printed_ell = 0;
  for (int k = 0; k < 100; ++k) {
    const AttitudeParameters<double> p = random_parameters();
    const RigidBody body = from_parameters(p);
    const AndoyerVector x = random_andoyer();
    const double t = uniform(-50, 50);
    const CartesianVector c = to_vector(inertial_from_orbital(cartesian_from_andoyer(x), p.n, t));
    const CartesianVector dc = cartesian_rates(body, c, t);
    auto along = [&](double h) {
      CartesianVector y = c;
      for (std::size_t i = 0; i < 7; ++i) y[i] += h * dc[i];
      return andoyer_from_cartesian(orbital_from_inertial(from_vector(y), p.n, t + h));
    };
    const double h = 1e-4;  // truncation error ∝ h⁴ (2e-8 at h = 1e-3), rounding ∝ 1/h
    const AndoyerVector f1 = along(h), b1 = along(-h), f2 = along(2 * h), b2 = along(-2 * h);
    AndoyerVector numerical;
    for (std::size_t i = 0; i < 6; ++i) {
      const auto d = [&](const AndoyerVector& a, const AndoyerVector& b) {
        return i < 3 ? wrapped(a[i] - b[i]) : a[i] - b[i];
      };
      numerical[i] = (8 * d(f1, b1) - d(f2, b2)) / (12 * h);
    }
    const AndoyerVector engine = EngineRates(p)(x);
    const auto r = deprit::testing::paper::equations_211({x[0], x[1], x[2], x[3], x[4], x[5]}, {p.n, p.kappa, p.a1, p.a3});
    const AndoyerVector paper{r.dell, r.dmu, r.dnu, r.dL, r.dM, 0};
    for (std::size_t i = 0; i < 6; ++i) {
      worst = std::max(worst, std::abs(numerical[i] - engine[i]));
      worst_211 = std::max(worst_211, std::abs(numerical[i] - paper[i]));
      EXPECT_NEAR(numerical[i], engine[i], 1e-9) << "rate " << i << " at sample " << k;
    }
    const double M = x[4], cI = x[3] / M, sI = std::sqrt(1 - cI * cI), cJ = x[5] / M, sJ = std::sqrt(1 - cJ * cJ);
    const double missing = -3 * p.kappa / (4 * M) * 2 * sJ * cJ *
                           ((cI * (1 + cI) / sI - sI) * std::cos(2 * x[0] + x[1]) -
                            (cI * (1 - cI) / sI + sI) * std::cos(2 * x[0] - x[1]));
    printed_ell = std::max(printed_ell, std::abs(numerical[0] - (r.dell - missing)));
  }
  std::printf("max |Andoyer rate of the Cartesian flow - engine rate| = %.2e, - (2.11) with the erratum = %.2e, "
              "- printed dell/dt = %.2e\n", worst, worst_211, printed_ell);
  EXPECT_LT(worst_211, 1e-9);
  EXPECT_GT(printed_ell, 1e-2);
}

TEST(RigidBody, TriaxialBodyKeepsItsJacobiIntegral) {
  // Euler's equations with A < B < C, where (2.9) does not apply: T + V − nΛ is still
  // conserved and |q| stays 1 to the integration's accuracy.
  const RigidBody body{1.0, 1.3, 1.9, 0.05, 0.02};
  const CartesianState s0{andoyer_rotation(0.3, 1.1, 0.7, 0.9, 0.2), Vector3d(0.4, -0.8, 0.5)};
  const auto r = integrate_cartesian(body, s0, {200.0});
  const double K0 = jacobi_integral(body, to_vector(s0), 0), K1 = jacobi_integral(body, to_vector(r.states[0]), 200);
  EXPECT_LT(std::abs(K1 - K0), 1e-10 * std::abs(K0));
  EXPECT_LT(r.max_norm_drift, 1e-10);
  std::printf("triaxial, 200 s: |K - K0| = %.2e, max ||q| - 1| = %.2e\n", std::abs(K1 - K0), r.max_norm_drift);
}

struct Agreement {
  double attitude = 0, momentum = 0;  // rad, units of M
  AndoyerVector andoyer{};            // |Δ| of ℓ, μ, ν (mod 2π), L, M, N
  double mu_plus_nu = 0;
  double jacobi = 0, norm_drift = 0;
  IntegrationStats andoyer_stats, cartesian_stats;
};

// Both integrations of a paper case at tolerance `tolerance`, sampled `samples` times over
// `periods` orbital periods.
Agreement integrate_both(const char* name, double tolerance, double periods, int samples) {
  const auto c = attitude::paper_case(name);
  const RigidBody body = from_parameters(c.parameters);
  const double n = c.parameters.n;
  std::vector<double> times;
  for (int k = 1; k <= samples; ++k) times.push_back(k * periods * c.orbital_period / samples);
  const AndoyerVector x0 = c.osculating.as_array();
  Agreement a;
  IntegrationOptions ao;
  ao.absolute_tolerance = tolerance;
  const auto andoyer = integrate_andoyer(EngineRates(c.parameters), x0, times, ao, &a.andoyer_stats);
  CartesianOptions co;
  co.absolute_tolerance = tolerance;
  const CartesianState s0 = cartesian_from_andoyer(x0);  // orbital = inertial at t = 0
  const CartesianIntegration cart = integrate_cartesian(body, s0, times, co);
  a.cartesian_stats = cart.stats;
  a.norm_drift = cart.max_norm_drift;
  const double K0 = jacobi_integral(body, to_vector(s0), 0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const CartesianState orbital = orbital_from_inertial(cart.states[k], n, times[k]);
    const CartesianState from_andoyer = cartesian_from_andoyer(andoyer[k]);
    a.attitude = std::max(a.attitude, attitude_difference(orbital.attitude, from_andoyer.attitude));
    a.momentum = std::max(a.momentum, (orbital.angular_momentum - from_andoyer.angular_momentum).norm());
    const AndoyerVector y = andoyer_from_cartesian(orbital);
    for (std::size_t i = 0; i < 6; ++i)
      a.andoyer[i] = std::max(a.andoyer[i], std::abs(i < 3 ? wrapped(y[i] - andoyer[k][i]) : y[i] - andoyer[k][i]));
    a.mu_plus_nu = std::max(a.mu_plus_nu, std::abs(wrapped(y[1] + y[2] - andoyer[k][1] - andoyer[k][2])));
    a.jacobi = std::max(a.jacobi, std::abs(jacobi_integral(body, to_vector(cart.states[k]), times[k]) - K0));
  }
  std::printf(
      "%s, %.3g periods, tolerance %.0e: max |attitude difference| = %.2e rad, max |dG| = %.2e M; "
      "|d ell| %.2e, |d mu| %.2e, |d nu| %.2e, |d(mu + nu)| %.2e, |dL| %.2e, |dM| %.2e, |dN| %.2e; "
      "Cartesian: |K - K0| %.2e, max ||q| - 1| %.2e; steps: Andoyer %ld (+%ld rejected), Cartesian %ld (+%ld)\n",
      name, periods, tolerance, a.attitude, a.momentum, a.andoyer[0], a.andoyer[1], a.andoyer[2], a.mu_plus_nu,
      a.andoyer[3], a.andoyer[4], a.andoyer[5], a.jacobi, a.norm_drift, a.andoyer_stats.accepted,
      a.andoyer_stats.rejected, a.cartesian_stats.accepted, a.cartesian_stats.rejected);
  return a;
}

// Both at the default absolute tolerance 10⁻¹²: about 3 × 10⁻¹⁰ rad in the attitude (test2)
// and 5 × 10⁻¹⁰ (test1), which is the Andoyer integration's own error (its steps are
// limited by the phase of 2μ, not by the tolerance, see the next test).
TEST(RigidBody, Test2AgreesWithTheAndoyerIntegrationOverAnOrbit) {
  const Agreement a = integrate_both("test2", 1e-12, 1, 16);
  EXPECT_LT(a.attitude, 5e-9);
  EXPECT_LT(a.momentum, 1e-10);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(a.andoyer[i], 5e-9) << i;
  for (std::size_t i = 3; i < 6; ++i) EXPECT_LT(a.andoyer[i], 1e-11) << i;
  EXPECT_LT(a.jacobi, 1e-13);
  EXPECT_LT(a.norm_drift, 1e-9);
}

TEST(RigidBody, Test1AgreesInCartesianQuantitiesOverAnOrbit) {
  // J = 10⁻³: ν and μ are individually ill-conditioned (an error δ in G₁, G₂ moves ν by
  // δ/(M sin J)), so the attitude, G and the well-conditioned ℓ, L, M, N and μ + ν are
  // compared. |ΔG| (2 × 10⁻¹¹) is ΔM (2 × 10⁻¹⁴) amplified by cot J in M sin J.
  const Agreement a = integrate_both("test1", 1e-12, 1, 16);
  EXPECT_LT(a.attitude, 5e-9);
  EXPECT_LT(a.momentum, 1e-10);
  EXPECT_LT(a.andoyer[0], 5e-9);
  EXPECT_LT(a.mu_plus_nu, 5e-9);
  for (std::size_t i = 3; i < 6; ++i) EXPECT_LT(a.andoyer[i], 1e-11) << i;
  EXPECT_LT(a.jacobi, 1e-13);
  EXPECT_LT(a.norm_drift, 1e-9);
}

TEST(RigidBody, DifferenceIsTheIntegrationError) {
  // The difference follows the Cartesian integration's tolerance (10⁻¹⁰: 4 × 10⁻⁸ rad) down
  // to the Andoyer integration's own error (10⁻¹³: 1.2 × 10⁻¹⁰ rad); a fault of the model
  // would leave a floor independent of both.
  const Agreement loose = integrate_both("test2", 1e-10, 1, 16), tight = integrate_both("test2", 1e-13, 1, 16);
  EXPECT_GT(loose.attitude, 30 * tight.attitude);
  EXPECT_LT(tight.attitude, 1e-9);
}

}  // namespace
