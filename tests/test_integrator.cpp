// Numerical integration of the non-averaged equations (emitted by the engine), in double
// and in quad (the reference of the Section 4 comparison), and the theory against it.
#include <gtest/gtest.h>

#include <boost/multiprecision/float128.hpp>
#include <random>

#include "deprit/io/json.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/attitude_integration.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/comparison.hpp"
#include "deprit/numerics/rate_evaluator.hpp"
#include "theory.hpp"

namespace {
using namespace deprit;
using Rates = attitude::CompiledRates<deprit_theory::Module>;
using Quad = boost::multiprecision::float128;

// The emitted rate_ell … rate_N in any floating type T (CompiledRates is double only).
template <class T>
class RatesOf {
 public:
  explicit RatesOf(const AttitudeParameters<double>& p) : p_{T(p.a1), T(p.a3), T(p.n), T(p.kappa)} {
    for (std::size_t v = 0; v < 6; ++v) {
      index_[v] = 0;
      while (deprit_theory::Module::names[index_[v]] != std::string("rate_") + names[v]) ++index_[v];
    }
  }
  AndoyerVectorOf<T> operator()(const AndoyerVectorOf<T>& x) const {
    const deprit_theory::Workspace<T> w(andoyer_symbols(AndoyerState<T>::from_array(x), p_), {x[0], x[1], x[2]});
    AndoyerVectorOf<T> r;
    for (std::size_t v = 0; v < 6; ++v) r[v] = deprit_theory::Module::evaluate(index_[v], w);
    return r;
  }

 private:
  static constexpr const char* names[] = {"ell", "mu", "nu", "L", "M", "N"};
  AttitudeParameters<T> p_;
  std::array<std::size_t, 6> index_{};
};

template <class T>
AndoyerVectorOf<T> in_type(const AndoyerVector& x) {
  AndoyerVectorOf<T> y;
  for (std::size_t i = 0; i < 6; ++i) y[i] = T(x[i]);
  return y;
}

Quad quad_energy(const AndoyerVectorOf<Quad>& x, const AttitudeParameters<double>& p) {
  static const SymbolSetPtr s = attitude::symbol_set();
  static const Series K = attitude::hamiltonian(s);
  const AttitudeParameters<Quad> q{Quad(p.a1), Quad(p.a3), Quad(p.n), Quad(p.kappa)};
  const auto sym = andoyer_symbols(AndoyerState<Quad>::from_array(x), q);
  const std::array<Quad, 3> angles{x[0], x[1], x[2]};
  return evaluate<Quad>(K, std::span<const Quad>(sym), std::span<const Quad>(angles));
}

// Largest |a − b| over the samples and the six variables.
template <class T>
double max_difference(const std::vector<AndoyerVectorOf<T>>& a, const std::vector<AndoyerVectorOf<T>>& b) {
  T m(0);
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < 6; ++i) m = std::max(m, T(abs(a[k][i] - b[k][i])));
  return static_cast<double>(m);
}

double energy(const AndoyerVector& x, const AttitudeParameters<double>& p) {
  static const SymbolSetPtr s = attitude::symbol_set();
  static const Series K = attitude::hamiltonian(s);
  const auto sym = andoyer_symbols(AndoyerState<double>{x[0], x[1], x[2], x[3], x[4], x[5]}, p);
  return evaluate<double>(K, std::vector<double>(sym.begin(), sym.end()), {x[0], x[1], x[2]});
}

AndoyerVector vector_of(const AndoyerState<double>& s) { return s.as_array(); }

// The unperturbed rotation of integrate_andoyer_split: the torque-free rates (κ = 0) at x₀.
std::array<long double, 3> torque_free_rates(const attitude::PaperCase& c) {
  AttitudeParameters<double> p = c.parameters;
  p.kappa = 0;
  const auto r = RatesOf<long double>(p)(in_type<long double>(c.osculating.as_array()));
  return {r[0], r[1], r[2]};
}

TEST(Integrator, ConservesTheHamiltonianAndN) {
  const auto c = attitude::paper_case("test1");
  IntegrationStats stats;
  const auto x0 = vector_of(c.osculating);
  const auto out = integrate_andoyer(Rates(c.parameters), x0, {c.orbital_period}, {1e-13, 0, 1.0, 0.5}, &stats);
  const double K0 = energy(x0, c.parameters), K1 = energy(out[0], c.parameters);
  EXPECT_LT(std::fabs(K1 - K0), 1e-11 * std::fabs(K0));
  EXPECT_EQ(out[0][5], x0[5]);  // ν is cyclic: N does not move at all
  EXPECT_GT(stats.accepted, 100);
}

TEST(Integrator, TwoSettingsAgree) {
  // A loose tolerance with 0.5 rad of the fastest argument per step against a tight one
  // with a quarter of that: the double integration over one orbit agrees to 1e-8.
  for (const char* name : {"test1", "test2"}) {
    const auto c = attitude::paper_case(name);
    const auto x0 = vector_of(c.osculating);
    const Rates rates(c.parameters);
    IntegrationOptions loose{1e-10, 0, 1.0, 0.5}, tight{1e-14, 0, 1.0, 0.125};
    const auto a = integrate_andoyer(rates, x0, {c.orbital_period}, loose);
    const auto b = integrate_andoyer(rates, x0, {c.orbital_period}, tight);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a[0][i], b[0][i], 1e-8) << name << " " << i;
  }
}

TEST(Integrator, NeverReturnsAStateOutsideTheDomain) {
  // test1 at J = 1e-3 with a loose tolerance and a huge first step: trial steps that cross
  // |N| = M must be rejected, not returned.
  const auto c = attitude::paper_case("test1");
  IntegrationStats stats;
  const auto out = integrate_andoyer(Rates(c.parameters), vector_of(c.osculating),
                                     {0.1 * c.orbital_period, 0.2 * c.orbital_period}, {1e-4, 0, 2000.0, 50.0}, &stats);
  for (const auto& x : out) EXPECT_TRUE(in_andoyer_domain(x));
  EXPECT_GT(stats.left_domain, 0);  // the situation did arise, and was handled
  EXPECT_THROW(integrate_andoyer(Rates(c.parameters), AndoyerVector{0, 0, 0, 0.5, 1, 1}, {1.0}), std::domain_error);
}

TEST(Integrator, FourthOrderTheoryFollowsTheIntegrationOverAnOrbit) {
  // Section 4: the full theory (secular and periodic terms) against the non-averaged
  // integration; the secular terms alone miss the periodic motion by orders of magnitude
  // more (about a degree in μ and ν for test1).
  const auto c = attitude::paper_case("test1");
  AttitudePropagator<double, attitude::CompiledTheory<deprit_theory::Module, double>> theory({}, c.parameters, c.osculating);
  const std::vector<double> times = {0.25 * c.orbital_period, 0.5 * c.orbital_period, c.orbital_period};
  const auto numerical = integrate_andoyer(Rates(c.parameters), vector_of(c.osculating), times);
  double full = 0, secular = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const auto f = theory.state(times[k], TheoryTerms::full).as_array();
    const auto s = theory.state(times[k], TheoryTerms::secular).as_array();
    for (std::size_t i : {1u, 2u}) {  // μ, ν
      full = std::max(full, std::fabs(f[i] - numerical[k][i]));
      secular = std::max(secular, std::fabs(s[i] - numerical[k][i]));
    }
  }
  EXPECT_LT(full, 1e-4);
  EXPECT_GT(secular, 100 * full);
}

TEST(Integrator, QuadAgreesWithDoubleToDoublesAccuracy) {
  // 0.05 periods of test1 (117 turns of μ): the double integration's own error here is
  // about 10⁻¹¹ rad (round-off in μ), so the two agree to that and no better is asked.
  const auto c = attitude::paper_case("test1");
  const std::vector<double> times = {0.02 * c.orbital_period, 0.05 * c.orbital_period};
  const auto x0 = vector_of(c.osculating);
  const auto d = integrate_andoyer(Rates(c.parameters), x0, times, {1e-13, 0, 1.0, 0.5});
  const auto q = integrate_andoyer(RatesOf<Quad>(c.parameters), in_type<Quad>(x0), times, {1e-20, 0, 1.0, 0.5});
  for (std::size_t k = 0; k < times.size(); ++k)
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_NEAR(d[k][i], static_cast<double>(q[k][i]), i < 3 ? 1e-10 : 1e-13) << "sample " << k << ", variable " << i;
}

TEST(Integrator, QuadTwoToleranceBoundIsFarBelowDoubles) {
  // The reference's error bound of deprit compare (src/model/comparison.cpp): the same
  // integration at a tolerance 100 times looser and 0.7 of the phase per step.
  const auto c = attitude::paper_case("test1");
  std::vector<double> times;
  for (int k = 1; k <= 5; ++k) times.push_back(0.01 * k * c.orbital_period);
  const auto x0 = vector_of(c.osculating);
  const auto d = integrate_andoyer(Rates(c.parameters), x0, times, {1e-13, 0, 1.0, 0.5});
  const auto d_check = integrate_andoyer(Rates(c.parameters), x0, times, {1e-11, 0, 1.0, 0.35});
  const RatesOf<Quad> rates(c.parameters);
  const auto q = integrate_andoyer(rates, in_type<Quad>(x0), times, {1e-20, 0, 1.0, 0.25});
  const auto q_check = integrate_andoyer(rates, in_type<Quad>(x0), times, {1e-18, 0, 1.0, 0.175});
  const double double_bound = max_difference(d, d_check), quad_bound = max_difference(q, q_check);
  EXPECT_GT(double_bound, 1e-13);  // round-off in μ ~ 10² rad
  EXPECT_LT(quad_bound, 1e-16);
  EXPECT_LT(quad_bound, 1e-5 * double_bound);
  // And the quad bound does bound the double integration's actual error from above by far:
  // the double integration's distance from the quad one is of the size of its own bound.
  std::vector<AndoyerVectorOf<Quad>> d_in_quad;
  for (const auto& x : d) d_in_quad.push_back(in_type<Quad>(x));
  const double double_error = max_difference(d_in_quad, q);
  EXPECT_GT(double_error, 1e3 * quad_bound);
  EXPECT_LT(double_error, 1e-9);
}

TEST(Integrator, QuadConservesTheHamiltonianAndN) {
  // K (2.9) to 10⁻²² relative over 0.05 periods in quad (10⁻¹⁴ in double); N exactly:
  // ν is cyclic in (2.9), rate_N is the zero series, so the integrator never moves N.
  const auto c = attitude::paper_case("test1");
  const auto x0 = in_type<Quad>(vector_of(c.osculating));
  std::vector<double> times;
  for (int k = 1; k <= 5; ++k) times.push_back(0.01 * k * c.orbital_period);
  const auto out = integrate_andoyer(RatesOf<Quad>(c.parameters), x0, times, {1e-20, 0, 1.0, 0.25});
  const Quad K0 = quad_energy(x0, c.parameters);
  for (const auto& x : out) {
    EXPECT_LT(static_cast<double>(abs(quad_energy(x, c.parameters) - K0) / abs(K0)), 1e-22);
    EXPECT_EQ(x[5], x0[5]);
  }
}

TEST(Integrator, QuadNeverReturnsAStateOutsideTheDomain) {
  // As in double: a loose tolerance and a huge first step near J = 1e-3 make trial steps
  // cross |N| = M; they are rejected in quad too.
  const auto c = attitude::paper_case("test1");
  IntegrationStats stats;
  const auto out = integrate_andoyer(RatesOf<Quad>(c.parameters), in_type<Quad>(vector_of(c.osculating)),
                                     {0.02 * c.orbital_period, 0.04 * c.orbital_period}, {1e-4, 0, 2000.0, 50.0},
                                     &stats);
  for (const auto& x : out) EXPECT_TRUE(in_andoyer_domain(x));
  EXPECT_GT(stats.left_domain, 0);
  EXPECT_THROW(integrate_andoyer(RatesOf<Quad>(c.parameters), AndoyerVectorOf<Quad>{0, 0, 0, 0.5, 1, 1}, {1.0}),
               std::domain_error);
}

// A motion with the reference's difficulty and a closed-form solution: μ turns at a₁M
// (0.16 rad/s, 7 × 10⁴ rad after 4.4 × 10⁵ s, as over 30 periods of test1) while M is
// forced through the slow angle ℓ = ℓ₀ − n t (from ℓ₀ = 0 μ departs from the rotation at
// a₁M₀ by at most 2a₁ε/n² = 0.35 rad, as μ does from its torque-free rotation in test1):
//     dM/dt = ε cos ℓ  ⇒  M = M₀ + ε (sin ℓ₀ − sin ℓ)/n,
//     dμ/dt = a₁M      ⇒  μ = μ₀ + a₁M₀t + a₁(ε/n)(t sin ℓ₀ − (cos ℓ − cos ℓ₀)/n),
//     dν/dt = −bN, L and N constant.
struct ForcedRotation {
  static constexpr double a1 = 0.157, b = 0.0524, n = 4.26e-4, eps = 2e-7;
  template <class T>
  AndoyerVectorOf<T> operator()(const AndoyerVectorOf<T>& x) const {
    using std::cos;
    return {T(-n), T(a1) * x[4], T(-b) * x[5], T(0), T(eps) * cos(x[0]), T(0)};
  }
  static AndoyerVectorOf<Quad> exact(const AndoyerVectorOf<Quad>& x0, double time) {
    const Quad t(time), ell = x0[0] - Quad(n) * t, e(eps), nn(n), a(a1);
    return {ell,
            x0[1] + a * x0[4] * t + a * (e / nn) * (t * sin(x0[0]) - (cos(ell) - cos(x0[0])) / nn),
            x0[2] - Quad(b) * x0[5] * t,
            x0[3],
            x0[4] + e * (sin(x0[0]) - sin(ell)) / nn,
            x0[5]};
  }
};

TEST(IntegratorSplit, FollowsAnExactlySolvableMotionOverSeventyThousandRadians) {
  const AndoyerVector x0{0.0, 0.3, -0.2, 0.34, 1.0, 0.6};
  const std::array<long double, 3> omega{-ForcedRotation::n, ForcedRotation::a1 * x0[4], -ForcedRotation::b * x0[5]};
  std::vector<double> times;
  for (int k = 1; k <= 30; ++k) times.push_back(k * 14751.0);
  const auto split =
      integrate_andoyer_split(ForcedRotation{}, in_type<long double>(x0), omega, times, {1e-15, 0, 1.0, 0.5});
  const auto plain = integrate_andoyer(ForcedRotation{}, in_type<long double>(x0), times, {1e-15, 0, 1.0, 0.5});
  std::vector<AndoyerVectorOf<Quad>> exact, split_q, plain_q;
  for (std::size_t k = 0; k < times.size(); ++k) {
    exact.push_back(ForcedRotation::exact(in_type<Quad>(x0), times[k]));
    split_q.push_back(in_type<Quad>(AndoyerVector{}));
    plain_q.push_back(in_type<Quad>(AndoyerVector{}));
    for (std::size_t i = 0; i < 6; ++i) {
      split_q[k][i] = Quad(split[k][i]);
      plain_q[k][i] = Quad(plain[k][i]);
    }
  }
  ASSERT_GT(static_cast<double>(exact.back()[1]), 6.9e4);
  // The split keeps the rounding of ω t and δ (10⁻¹⁴ rad); the same integration of μ
  // itself in long double accumulates an ulp of μ per step.
  EXPECT_LT(max_difference(split_q, exact), 1e-13);
  EXPECT_GT(max_difference(plain_q, exact), 1e-11);
}

TEST(IntegratorSplit, AgreesWithQuadOnTest1) {
  // 0.2 periods of test1 (460 rad of μ) with the emitted rates: the split long double
  // integration against the quad one (0.25 rad per step, 10⁻²⁰); the double integration
  // of the same settings is off by its round-off, a thousand times more.
  const auto c = attitude::paper_case("test1");
  std::vector<double> times;
  for (int k = 1; k <= 4; ++k) times.push_back(0.05 * k * c.orbital_period);
  const auto x0 = vector_of(c.osculating);
  const auto q = integrate_andoyer(RatesOf<Quad>(c.parameters), in_type<Quad>(x0), times, {1e-20, 0, 1.0, 0.25});
  IntegrationStats stats;
  const auto e = integrate_andoyer_split(RatesOf<long double>(c.parameters), in_type<long double>(x0),
                                         torque_free_rates(c), times,
                                         {1e-15, 0, 1.0, 0.5}, &stats);
  const auto d = integrate_andoyer(Rates(c.parameters), x0, times, {1e-13, 0, 1.0, 0.5});
  std::vector<AndoyerVectorOf<Quad>> e_q, d_q;
  for (std::size_t k = 0; k < times.size(); ++k) {
    e_q.push_back(in_type<Quad>(AndoyerVector{}));
    for (std::size_t i = 0; i < 6; ++i) e_q[k][i] = Quad(e[k][i]);
    d_q.push_back(in_type<Quad>(d[k]));
    EXPECT_TRUE(in_andoyer_domain(e[k]));
    EXPECT_EQ(e[k][5], static_cast<long double>(x0[5]));  // N exactly: rate_N = 0 and ω_N = 0
  }
  EXPECT_EQ(stats.rejected, 0);  // phase-limited, as in deprit compare
  const double extended_error = max_difference(e_q, q), double_error = max_difference(d_q, q);
  EXPECT_LT(extended_error, 1e-15);
  EXPECT_GT(double_error, 1e3 * extended_error);
}

TEST(IntegratorSplit, NeverReturnsAStateOutsideTheDomain) {
  const auto c = attitude::paper_case("test1");
  IntegrationStats stats;
  const auto out =
      integrate_andoyer_split(RatesOf<long double>(c.parameters), in_type<long double>(vector_of(c.osculating)),
                              torque_free_rates(c), {0.02 * c.orbital_period, 0.04 * c.orbital_period}, {1e-4, 0, 2000.0, 50.0}, &stats);
  for (const auto& x : out) EXPECT_TRUE(in_andoyer_domain(x));
  EXPECT_GT(stats.left_domain, 0);
  EXPECT_THROW(integrate_andoyer_split(RatesOf<long double>(c.parameters), AndoyerVectorOf<long double>{0, 0, 0, 0.5, 1, 1},
                                       torque_free_rates(c), {1.0}),
               std::domain_error);
  EXPECT_THROW(integrate_andoyer_split(RatesOf<long double>(c.parameters), in_type<long double>(vector_of(c.osculating)),
                                       torque_free_rates(c), {1.0}, {1e-12, 0, 1.0, 0}),
               std::invalid_argument);
}

TEST(RateEvaluator, EqualsTheSeriesEvaluatorAtRandomStates) {
  // The grouped evaluation with n, κ, a₁, a₃ folded into the coefficients against
  // SeriesEvaluator term by term, in long double (so that the difference is the
  // evaluator's, not double rounding) and in double.
  const auto c = attitude::paper_case("test2");
  const auto& p = c.parameters;
  const auto equations = attitude::equations_of_motion(attitude::symbol_set());
  std::array<const Series*, 6> series;
  std::vector<const Series*> list;
  for (std::size_t v = 0; v < 6; ++v) list.push_back(series[v] = &equations[v].second);
  const SeriesEvaluator<long double> reference(list);
  const RateEvaluator<long double, kAttitudeSymbols, 3> grouped(
      series, {{3, (long double)p.n}, {4, (long double)p.kappa}, {5, (long double)p.a1}, {6, (long double)p.a3}});
  const RateEvaluator<double, kAttitudeSymbols, 3> grouped_double(series, {{3, p.n}, {4, p.kappa}, {5, p.a1}, {6, p.a3}});
  const AttitudeParameters<long double> q{p.a1, p.a3, p.n, p.kappa};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-10, 10), ratio(-0.95, 0.95), M(0.5, 2);
  for (int k = 0; k < 200; ++k) {
    const double m = M(rng);
    const AndoyerState<long double> x{angle(rng), angle(rng), angle(rng), ratio(rng) * m, m, ratio(rng) * m};
    const auto sym = andoyer_symbols(x, q);
    const std::array<long double, 3> angles{x.ell, x.mu, x.nu};
    const auto want = reference(std::span<const long double>(sym), std::span<const long double>(angles));
    const auto got = grouped(sym, angles);
    std::array<double, 11> sym_d;
    for (std::size_t i = 0; i < 11; ++i) sym_d[i] = static_cast<double>(sym[i]);
    const auto got_d = grouped_double(sym_d, {double(x.ell), double(x.mu), double(x.nu)});
    for (std::size_t v = 0; v < 6; ++v) {
      const long double scale = std::max(1.0L, std::fabs(want[v]));
      EXPECT_LE(std::fabs(got[v] - want[v]), 1e-17L * scale) << "state " << k << ", rate " << v;
      EXPECT_LE(std::fabs(got_d[v] - want[v]), 1e-14L * scale) << "state " << k << ", rate " << v;
    }
  }
  EXPECT_THROW((RateEvaluator<double, kAttitudeSymbols, 3>(series, {{11, 1.0}})), std::invalid_argument);
}

TEST(Comparison, ExtendedReferenceAgreesWithQuad) {
  // deprit compare's default reference over 0.1 periods of test1: its two-run bound, and
  // the independent check: its states against the quad reference's (both rounded to double
  // at the end, μ ~ 230 rad: an ulp is 3 × 10⁻¹⁴).
  ComparisonOptions o;
  o.order = 2;
  o.periods = 0.1;
  o.samples = 10;
  const ReferenceIntegration extended = integrate_reference(o);
  EXPECT_EQ(extended.run.type, Reference::extended);
  EXPECT_EQ(extended.check.type, Reference::extended);
  EXPECT_FALSE(extended.has_double);
  EXPECT_LT(extended.error_bound[0], 1e-14);
  EXPECT_LT(extended.run.energy_drift, 1e-17);
  EXPECT_EQ(extended.run.N_drift, 0);
  o.reference = Reference::quad;
  const ReferenceIntegration quad = integrate_reference(o);
  ASSERT_EQ(quad.states.size(), extended.states.size());
  double deviation = 0;
  for (std::size_t k = 0; k < quad.states.size(); ++k)
    for (std::size_t i = 0; i < 6; ++i) deviation = std::max(deviation, std::fabs(quad.states[k][i] - extended.states[k][i]));
  EXPECT_LT(deviation, 2e-13);
  // The double integration is off the quad one by its round-off: far more.
  EXPECT_GT(quad.double_deviation[0], 20 * deviation);
}

TEST(Integrator, RejectsBadOptionsAndTimes) {
  const auto c = attitude::paper_case("test1");
  const auto x0 = vector_of(c.osculating);
  EXPECT_THROW(integrate_andoyer(Rates(c.parameters), x0, {1.0}, {0, 0, 1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(integrate_andoyer(Rates(c.parameters), x0, {1.0}, {1e-12, 0, 1.0, -1}), std::invalid_argument);
  EXPECT_THROW(integrate_andoyer(Rates(c.parameters), x0, {std::nan("")}), std::invalid_argument);
  EXPECT_THROW(integrate_andoyer(Rates(c.parameters), x0, {2.0, 1.0}), std::invalid_argument);
}

TEST(Comparison, QuadReferenceReportsItsBoundAndConservation) {
  // deprit compare's reference over 0.02 periods of test1 (the theory is built at order 2
  // to keep it short): a quad reference with its two-tolerance bound, K and N conservation
  // for it and for the double integration, which sits at 10⁻¹¹ rad from it.
  ComparisonOptions o;
  o.order = 2;
  o.periods = 0.02;
  o.samples = 10;
  o.reference = Reference::quad;
  const ComparisonResult r = compare_with_integration(o);
  const ReferenceIntegration& ref = r.reference;
  EXPECT_EQ(ref.run.type, Reference::quad);
  EXPECT_EQ(ref.check.tolerance, 100 * ref.run.tolerance);
  EXPECT_TRUE(ref.has_double);
  EXPECT_LT(ref.error_bound[0], 1e-16);
  EXPECT_LT(ref.run.energy_drift, 1e-22);
  EXPECT_EQ(ref.run.N_drift, 0);
  EXPECT_EQ(ref.double_run.N_drift, 0);
  EXPECT_LT(ref.double_run.energy_drift, 1e-12);
  EXPECT_GT(ref.double_deviation[0], 1e3 * ref.error_bound[0]);
  EXPECT_LT(ref.double_deviation[0], 1e-9);
  EXPECT_EQ(r.numerical.size(), 11u);
  // The automatic choice: the extended reference, whatever the span.
  o.reference = Reference::automatic;
  EXPECT_EQ(resolved_reference(o), Reference::extended);
  o.periods = 30;
  EXPECT_EQ(resolved_reference(o), Reference::extended);
  EXPECT_EQ(parse_reference("quad"), Reference::quad);
  EXPECT_EQ(parse_reference("extended"), Reference::extended);
  EXPECT_EQ(parse_reference("auto"), Reference::automatic);
  EXPECT_THROW(parse_reference("single"), std::invalid_argument);
  o.quad_tolerance = -1;
  EXPECT_THROW(integrate_reference(o), std::invalid_argument);
}

// Figure 3's torque-free differences against the secular-only errors, through the identity
// (numerical − μ̃) = (n_μ − a₁M′)t − (secular − numerical), and likewise for ν and λ: the
// torque-free rotation and the secular theory share the double-averaged initial state.
TEST(Comparison, TorqueFreeDifferencesMatchTheSecularErrors) {
  ComparisonOptions o;
  o.case_name = "test2";
  o.order = 3;
  o.periods = 0.05;
  o.samples = 20;
  o.reference = Reference::double_precision;
  const ComparisonResult r = compare_with_integration(o);
  const auto q = attitude::paper_case("test2").parameters;
  const auto& m = r.mean_elements;
  ASSERT_EQ(r.torque_free.size(), r.secular.size());
  for (std::size_t k = 0; k < r.secular.size(); ++k) {
    const double t = r.secular[k].t;
    EXPECT_NEAR(r.torque_free[k].mu, (r.frequencies[0] - q.a1 * m[4]) * t - r.secular[k].mu, 1e-12);
    EXPECT_NEAR(r.torque_free[k].nu, (r.frequencies[1] + (q.a1 - q.a3) * m[5]) * t - r.secular[k].nu, 1e-12);
    EXPECT_NEAR(r.torque_free[k].lambda, (r.frequencies[2] + q.n) * t - r.secular[k].lambda, 1e-12);
  }
  // Near (3.10) the motion is close to torque-free: differences of the size of the periodic terms.
  EXPECT_LT(r.torque_free_summary.max_abs[0], 1e-3);
  EXPECT_GT(r.torque_free_summary.max_abs[0], 1e-6);
}

TEST(IntegratorSlow, QuadReferenceOverOnePeriod) {
  // One orbit of test1 (1 700 rad of μ) with the settings of deprit compare's quad
  // reference (0.25 rad per step: RKF 7(8)'s error estimate is blind to the error of longer
  // steps here): the double integration is off by some 10⁻¹⁰ rad (the saturation of the
  // order sweep with a double reference), the quad one's bound is below 10⁻¹⁷.
  const auto c = attitude::paper_case("test1");
  const std::vector<double> times = {0.5 * c.orbital_period, c.orbital_period};
  const auto x0 = vector_of(c.osculating);
  const RatesOf<Quad> rates(c.parameters);
  const auto q = integrate_andoyer(rates, in_type<Quad>(x0), times, {1e-20, 0, 1.0, 0.25});
  const auto q_check = integrate_andoyer(rates, in_type<Quad>(x0), times, {1e-18, 0, 1.0, 0.175});
  const auto d = integrate_andoyer(Rates(c.parameters), x0, times, {1e-13, 0, 1.0, 0.5});
  std::vector<AndoyerVectorOf<Quad>> d_in_quad;
  for (const auto& x : d) d_in_quad.push_back(in_type<Quad>(x));
  EXPECT_LT(max_difference(q, q_check), 1e-17);
  EXPECT_GT(max_difference(d_in_quad, q), 1e-11);
  EXPECT_LT(max_difference(d_in_quad, q), 1e-8);
}

}  // namespace
