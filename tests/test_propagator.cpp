// The propagation module on the compiled order-4 theory (codegen/order-4), checked against
// the interpreted series of series/order-4/theory.json, its straight-line double code
// against its tables, and against its own contract.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <limits>

#include "deprit/io/json.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "theory.hpp"

namespace {
using namespace deprit;
using mp50 = boost::multiprecision::cpp_bin_float_50;
template <class T>
using Compiled = attitude::CompiledTheory<deprit_theory::Module, T>;

double distance(const AndoyerState<double>& a, const AndoyerState<double>& b) {
  double d = 0;
  const auto x = a.as_array(), y = b.as_array();
  for (std::size_t i = 0; i < 6; ++i) d = std::max(d, std::fabs(x[i] - y[i]));
  return d;
}

TEST(Propagator, NewtonMeanElementsReturnTheOsculatingStateAtTheEpoch) {
  for (const char* name : {"test1", "test2"}) {
    const auto c = attitude::paper_case(name);
    AttitudePropagator<double, Compiled<double>> p({}, c.parameters, c.osculating);
    EXPECT_LT(distance(p.state(0.0), c.osculating), 1e-14) << name;
    EXPECT_TRUE(p.warnings().empty()) << name;
    EXPECT_GT(p.newton_iterations(), 0) << name;
  }
}

TEST(Propagator, WorksInFiftyDigits) {
  const auto c = attitude::paper_case("test2");
  const AttitudeParameters<mp50> pm{c.parameters.a1, c.parameters.a3, c.parameters.n, c.parameters.kappa};
  const auto& o = c.osculating;
  const AndoyerState<mp50> om{o.ell, o.mu, o.nu, o.L, o.M, o.N};
  AttitudePropagator<mp50, Compiled<mp50>> p({}, pm, om);
  const auto back = p.state(mp50(0)).as_array(), x = om.as_array();
  for (std::size_t i = 0; i < 6; ++i) EXPECT_LT(abs(back[i] - x[i]), mp50("1e-45")) << i;
}

TEST(Propagator, CompiledAndInterpretedTheoriesAgree) {
  const auto doc = read_series_file(DEPRIT_THEORY_JSON);
  const auto c = attitude::paper_case("test1");
  AttitudePropagator<double, Compiled<double>> compiled({}, c.parameters, c.osculating);
  AttitudePropagator<double, attitude::InterpretedTheory<double>> interpreted(attitude::InterpretedTheory<double>(doc),
                                                                              c.parameters, c.osculating);
  for (double t : {0.0, 0.37 * c.orbital_period, 30 * c.orbital_period}) {
    for (auto terms : {TheoryTerms::secular, TheoryTerms::full}) {
      const auto a = compiled.state(t, terms).as_array(), b = interpreted.state(t, terms).as_array();
      for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * (1 + std::fabs(b[i]))) << i << " at " << t;
    }
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(compiled.frequencies()[i], interpreted.frequencies()[i], 1e-15);
}

TEST(Propagator, DoubleUsesTheStraightLineCodeOtherTypesTheTables) {
  EXPECT_TRUE(Compiled<double>().straight_line());
  EXPECT_FALSE((attitude::CompiledTheory<deprit_theory::Module, double, CompiledPath::tables>().straight_line()));
  EXPECT_FALSE(Compiled<long double>().straight_line());
  EXPECT_FALSE(Compiled<mp50>().straight_line());
  const auto c = attitude::paper_case("test1");
  EXPECT_TRUE(attitude::CompiledRates<deprit_theory::Module>(c.parameters).straight_line());
  EXPECT_FALSE((attitude::CompiledRates<deprit_theory::Module, CompiledPath::tables>(c.parameters).straight_line()));
}

TEST(Propagator, StraightLineAndTablePathsAgree) {
  using Tables = attitude::CompiledTheory<deprit_theory::Module, double, CompiledPath::tables>;
  for (const char* name : {"test1", "test2"}) {
    const auto c = attitude::paper_case(name);
    AttitudePropagator<double, Compiled<double>> fast({}, c.parameters, c.osculating);
    AttitudePropagator<double, Tables> tables({}, c.parameters, c.osculating);
    EXPECT_LT(distance(fast.mean(), tables.mean()), 1e-13) << name;
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_NEAR(fast.frequencies()[i], tables.frequencies()[i], 1e-15 * std::fabs(tables.frequencies()[i])) << name;
    for (double t : {0.0, 0.37 * c.orbital_period, 7.3 * c.orbital_period, 30 * c.orbital_period}) {
      const auto a = fast.state(t).as_array(), b = tables.state(t).as_array();
      for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * (1 + std::fabs(b[i]))) << name << " " << i << " at " << t;
    }
    const attitude::CompiledRates<deprit_theory::Module> rf(c.parameters);
    const attitude::CompiledRates<deprit_theory::Module, CompiledPath::tables> rt(c.parameters);
    const auto x = c.osculating.as_array();
    const auto a = rf(x), b = rt(x);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-15 * (std::fabs(b[i]) + 1)) << name << " rate " << i;
  }
}

TEST(Propagator, CachedSecondTransformationGivesTheSameStates) {
  // state(t) evaluates the second transformation from coefficients computed once at the
  // mean momenta; direct() evaluates it afresh.
  const auto c = attitude::paper_case("test1");
  AttitudePropagator<double, Compiled<double>> p({}, c.parameters, c.osculating);
  for (double t : {0.0, 0.37 * c.orbital_period, 12.9 * c.orbital_period, 30 * c.orbital_period}) {
    const auto a = p.state(t).as_array(), b = p.direct(p.mean_at(t)).as_array();
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(a[i], b[i]) << i << " at " << t;
  }
  EXPECT_THROW(p.state(std::numeric_limits<double>::infinity()), std::domain_error);
  const auto fixed = Compiled<double>().fixed_delta(2, true, andoyer_symbols(p.mean(), c.parameters));
  ASSERT_TRUE(fixed.has_value());
  EXPECT_FALSE(Compiled<long double>().fixed_delta(2, true, {}).has_value());
}

TEST(Propagator, SeriesInverseIsWorseNearTheAndoyerSingularity) {
  // The truncated inverse series carries 1/sin J: near J = 0 it misses the osculating state
  // at the epoch by far more than elsewhere, while Newton's inversion stays at rounding.
  auto miss = [](double J) {
    auto c = attitude::paper_case("test1");
    c.osculating.N = std::cos(J);
    AttitudePropagator<double, Compiled<double>> s({}, c.parameters, c.osculating, MeanMethod::series);
    AttitudePropagator<double, Compiled<double>> n({}, c.parameters, c.osculating, MeanMethod::newton);
    EXPECT_LT(distance(n.state(0.0), c.osculating), 1e-13) << J;
    return distance(s.state(0.0), c.osculating);
  };
  const double near = miss(1e-3), far = miss(0.7);
  EXPECT_GT(near, 1e3 * far) << "near J = 0: " << near << ", at J = 0.7: " << far;
}

TEST(Propagator, RejectsSingularAndNonFiniteStates) {
  auto c = attitude::paper_case("test1");
  using P = AttitudePropagator<double, Compiled<double>>;
  auto with = [&](auto change) {
    auto s = c.osculating;
    auto p = c.parameters;
    change(s, p);
    return P({}, p, s);
  };
  EXPECT_THROW(with([](auto& s, auto&) { s.N = s.M; }), std::domain_error);       // sin J = 0
  EXPECT_THROW(with([](auto& s, auto&) { s.L = -s.M; }), std::domain_error);      // sin I = 0
  EXPECT_THROW(with([](auto& s, auto&) { s.M = 0; }), std::domain_error);
  EXPECT_THROW(with([](auto& s, auto&) { s.mu = NAN; }), std::domain_error);
  EXPECT_THROW(with([](auto&, auto& p) { p.kappa = INFINITY; }), std::domain_error);
}

// The user's state is fine; the transformations driven far out of their range of validity
// (a GM of 1e300 km^3/s^2) are not: the message must say so, not blame sin I.
TEST(Propagator, ATransformationLeavingItsDomainIsTheTheorysFault) {
  const auto c = attitude::paper_case("test1", 1e300);
  try {
    AttitudePropagator<double, Compiled<double>> p({}, c.parameters, c.osculating);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_EQ(std::string(e.what()), kLeavesDomain);
  }
  // The user's own state is still judged as such.
  auto s = c.osculating;
  s.L = s.M;
  try {
    AttitudePropagator<double, Compiled<double>> p({}, c.parameters, s);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("sin I = 0", 0), 0u) << e.what();
  }
}

TEST(Propagator, WarnsWhenTheSpinIsNotFast) {
  auto c = attitude::paper_case("test2");
  c.parameters.n = 0.5 * c.parameters.a1;  // n/(a1 M) = 0.5
  c.parameters.kappa *= 1e-6;
  AttitudePropagator<double, Compiled<double>> p({}, c.parameters, c.osculating);
  ASSERT_EQ(p.warnings().size(), 1u);
  EXPECT_NE(p.warnings()[0].find("not fast"), std::string::npos);
}

}  // namespace
