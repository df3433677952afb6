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

// The propagator before it was generic (AttitudePropagator of commit 378eb93, which
// inverted and applied the two transformations itself), on the compiled order-4 theory:
// its Newton iterations, mean elements, frequencies (n_mu, n_nu, n_ell), the mean elements
// of the series inverse, and the full and secular states at t = 0, 0.37, 7.3 and 30 orbital
// periods, as hexadecimal floating literals (GCC 12, glibc, x86-64 SSE2: IEEE arithmetic, no
// contraction). The generic Propagator on the attitude coordinates must reproduce them to
// the bit.
struct Before {
  const char* path;
  const char* name;
  int iterations;
  double mean[6];
  double frequencies[3];
  double series_mean[6];
  double states[8][6];  // at each time: full, then secular
};
const Before kBefore[] = {
    {"straight_line", "test1", 2,
     {0x1.0014c0449ebb1p+0, 0x1.7db62e5d37da9p-8, -0x1.84d2fbab28aap-8, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
     {0x1.41b2df665e69p-3, -0x1.acedfa7c3c1bcp-5, -0x1.bef2599e93e71p-12},
     {0x1.0014c0449e351p+0, 0x1.7db8cc275f275p-8, -0x1.84d59977ba75ep-8, 0x1.5dd88feda0de7p-2, 0x1.0000000ae3bbfp+0, 0x1.ffffef390876cp-1},
     {
      {0x1p+0, 0x1p-58, -0x1.4p-58, 0x1.5e3a8748a0bf6p-2, 0x1p+0, 0x1.ffffef390876cp-1}, {0x1.0014c0449ebb1p+0, 0x1.7db62e5d37da9p-8, -0x1.84d2fbab28aap-8, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
      {-0x1.536f28c00ef5bp+0, 0x1.acaaaba2dbfc9p+9, -0x1.1dc7b07c476c8p+8, 0x1.5ea825d3142c1p-2, 0x1.0000001bfcb97p+0, 0x1.ffffef390876cp-1}, {-0x1.5379e65031ab1p+0, 0x1.acaac1ba13bb4p+9, -0x1.1dc7d8fbd17edp+8, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
      {-0x1.673020ccba31ap+5, 0x1.084b772b7e2d3p+14, -0x1.606454c7a3d38p+12, 0x1.5e157c7a120b3p-2, 0x1.0000000d79436p+0, 0x1.ffffef390876cp-1}, {-0x1.6730d121642d7p+5, 0x1.084b70620f3eep+14, -0x1.606439290de33p+12, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
      {-0x1.7740dc950023fp+7, 0x1.0f891b91d3fdap+16, -0x1.6a0bbb21120b7p+14, 0x1.5dffbd31029f5p-2, 0x1.fffffffdbb22bp-1, 0x1.ffffef390876cp-1}, {-0x1.7740af95f21efp+7, 0x1.0f891aa93b58dp+16, -0x1.6a0bb79d84576p+14, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1}}},
    {"straight_line", "test2", 1,
     {0x1.ffffe40baabe6p-1, 0x1.40a1e67eade0bp-12, -0x1.1771ce2995ebbp-11, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
     {0x1.41b319f66f2a6p-3, -0x1.ef49c3f6b66dcp-6, -0x1.bea2d3eff0919p-12},
     {0x1.ffffe40baabe2p-1, 0x1.40a1e66b52d1ep-12, -0x1.1771ce196a0b4p-11, 0x1.279abeadce82cp-1, 0x1.00001b7e58e38p+0, 0x1.279a74590331cp-1},
     {
      {0x1p+0, 0x1.7fp-63, -0x1.f4p-65, 0x1.279a74590331cp-1, 0x1.fffffffffffffp-1, 0x1.279a74590331bp-1}, {0x1.ffffe40baabe6p-1, 0x1.40a1e67eade0bp-12, -0x1.1771ce2995ebbp-11, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
      {-0x1.5324a9e0318c9p+0, 0x1.acaa6029326afp+9, -0x1.49fcdf272182bp+7, 0x1.279b1da70c006p-1, 0x1.00003a5199eefp+0, 0x1.279a74590331bp-1}, {-0x1.5324bde95c581p+0, 0x1.acaa5aecffcd4p+9, -0x1.49fcbac30cad3p+7, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
      {-0x1.66f02277e11f8p+5, 0x1.084b9b2e51949p+14, -0x1.96e8a397d1eb8p+11, 0x1.279af42489f1bp-1, 0x1.00002bf8c1ef7p+0, 0x1.279a74590331bp-1}, {-0x1.66f022880cf53p+5, 0x1.084b9ad83e1d6p+14, -0x1.96e89ee55fbafp+11, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
      {-0x1.76fdba1302336p+7, 0x1.0f894a99772bbp+16, -0x1.a20e89b7465dp+13, 0x1.279adc4d98764p-1, 0x1.00002bf3a0685p+0, 0x1.279a74590331bp-1}, {-0x1.76fdb9eeb6da4p+7, 0x1.0f894aade13a5p+16, -0x1.a20e8ad05823p+13, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1}}},
    {"tables", "test1", 2,
     {0x1.0014c0449ebb1p+0, 0x1.7db62e5d37da9p-8, -0x1.84d2fbab28aap-8, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
     {0x1.41b2df665e69p-3, -0x1.acedfa7c3c1bcp-5, -0x1.bef2599e93e71p-12},
     {0x1.0014c0449e351p+0, 0x1.7db8cc275f275p-8, -0x1.84d59977ba75ep-8, 0x1.5dd88feda0de7p-2, 0x1.0000000ae3bbfp+0, 0x1.ffffef390876cp-1},
     {
      {0x1p+0, 0x1p-58, -0x1.4p-58, 0x1.5e3a8748a0bf6p-2, 0x1p+0, 0x1.ffffef390876cp-1}, {0x1.0014c0449ebb1p+0, 0x1.7db62e5d37da9p-8, -0x1.84d2fbab28aap-8, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
      {-0x1.536f28c00ef5bp+0, 0x1.acaaaba2dbfc9p+9, -0x1.1dc7b07c476c8p+8, 0x1.5ea825d3142c1p-2, 0x1.0000001bfcb97p+0, 0x1.ffffef390876cp-1}, {-0x1.5379e65031ab1p+0, 0x1.acaac1ba13bb4p+9, -0x1.1dc7d8fbd17edp+8, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
      {-0x1.673020ccba31ap+5, 0x1.084b772b7e2d3p+14, -0x1.606454c7a3d38p+12, 0x1.5e157c7a120b3p-2, 0x1.0000000d79436p+0, 0x1.ffffef390876cp-1}, {-0x1.6730d121642d7p+5, 0x1.084b70620f3eep+14, -0x1.606439290de33p+12, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1},
      {-0x1.7740dc950023fp+7, 0x1.0f891b91d3fdap+16, -0x1.6a0bbb21120b7p+14, 0x1.5dffbd31029f5p-2, 0x1.fffffffdbb22bp-1, 0x1.ffffef390876cp-1}, {-0x1.7740af95f21efp+7, 0x1.0f891aa93b58dp+16, -0x1.6a0bb79d84576p+14, 0x1.5dd88fed97d77p-2, 0x1.0000000ae3e44p+0, 0x1.ffffef390876cp-1}}},
    {"tables", "test2", 1,
     {0x1.ffffe40baabe6p-1, 0x1.40a1e67eade0bp-12, -0x1.1771ce2995ebbp-11, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
     {0x1.41b319f66f2a6p-3, -0x1.ef49c3f6b66dcp-6, -0x1.bea2d3eff0919p-12},
     {0x1.ffffe40baabe2p-1, 0x1.40a1e66b52d1ep-12, -0x1.1771ce196a0b4p-11, 0x1.279abeadce82cp-1, 0x1.00001b7e58e38p+0, 0x1.279a74590331cp-1},
     {
      {0x1p+0, 0x1.7fp-63, -0x1.f4p-65, 0x1.279a74590331cp-1, 0x1.fffffffffffffp-1, 0x1.279a74590331bp-1}, {0x1.ffffe40baabe6p-1, 0x1.40a1e67eade0bp-12, -0x1.1771ce2995ebbp-11, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
      {-0x1.5324a9e0318c9p+0, 0x1.acaa6029326afp+9, -0x1.49fcdf272182bp+7, 0x1.279b1da70c006p-1, 0x1.00003a5199eefp+0, 0x1.279a74590331bp-1}, {-0x1.5324bde95c581p+0, 0x1.acaa5aecffcd4p+9, -0x1.49fcbac30cad3p+7, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
      {-0x1.66f02277e11f8p+5, 0x1.084b9b2e51949p+14, -0x1.96e8a397d1eb8p+11, 0x1.279af42489f1bp-1, 0x1.00002bf8c1ef7p+0, 0x1.279a74590331bp-1}, {-0x1.66f022880cf53p+5, 0x1.084b9ad83e1d6p+14, -0x1.96e89ee55fbafp+11, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1},
      {-0x1.76fdba1302336p+7, 0x1.0f894a99772bbp+16, -0x1.a20e89b7465dp+13, 0x1.279adc4d98764p-1, 0x1.00002bf3a0685p+0, 0x1.279a74590331bp-1}, {-0x1.76fdb9eeb6da4p+7, 0x1.0f894aade13a5p+16, -0x1.a20e8ad05823p+13, 0x1.279abeadce2bcp-1, 0x1.00001b7e58be8p+0, 0x1.279a74590331bp-1}}}
};

template <class Theory>
void expect_as_before(const Before& b) {
  const auto c = attitude::paper_case(b.name);
  const double times[] = {0.0, 0.37, 7.3, 30.0};
  auto expect_bits = [&](const std::array<double, 6>& got, const double (&want)[6], const std::string& what) {
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(got[i], want[i]) << b.path << " " << b.name << " " << what << " " << i;
  };
  // The wrapper, with its historical API…
  AttitudePropagator<double, Theory> p({}, c.parameters, c.osculating);
  EXPECT_EQ(p.newton_iterations(), b.iterations);
  expect_bits(p.mean().as_array(), b.mean, "mean");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(p.frequencies()[i], b.frequencies[i]) << b.name << " frequency " << i;
  const AttitudePropagator<double, Theory> s({}, c.parameters, c.osculating, MeanMethod::series);
  expect_bits(s.mean().as_array(), b.series_mean, "series mean");
  // …and the generic Propagator on AttitudeCoordinates directly, frequencies in pair order.
  const Propagator<double, Theory, AttitudeCoordinates<double>, 3> g({}, AttitudeCoordinates<double>(c.parameters),
                                                                     c.osculating.as_array());
  expect_bits(g.mean(), b.mean, "generic mean");
  EXPECT_EQ(g.frequencies()[0], b.frequencies[2]);
  EXPECT_EQ(g.frequencies()[1], b.frequencies[0]);
  EXPECT_EQ(g.frequencies()[2], b.frequencies[1]);
  for (std::size_t k = 0; k < 4; ++k) {
    const double t = times[k] * c.orbital_period;
    const std::string at = "at " + std::to_string(times[k]) + " P";
    expect_bits(p.state(t).as_array(), b.states[2 * k], "full " + at);
    expect_bits(p.state(t, TheoryTerms::secular).as_array(), b.states[2 * k + 1], "secular " + at);
    expect_bits(g.state(t), b.states[2 * k], "generic full " + at);
    expect_bits(g.state(t, TheoryTerms::secular), b.states[2 * k + 1], "generic secular " + at);
  }
}

TEST(Propagator, GenericPropagatorOnTheAttitudeCoordinatesIsBitIdenticalToBefore) {
  for (const Before& b : kBefore) {
    if (std::string(b.path) == "straight_line") expect_as_before<Compiled<double>>(b);
    else expect_as_before<attitude::CompiledTheory<deprit_theory::Module, double, CompiledPath::tables>>(b);
  }
}

// The evaluators rearrange angles given in pair order into the series' order: the attitude
// theory with its pairs listed as (mu, M), (nu, N), (ell, L) gives the same Δ and
// frequencies, permuted.
TEST(Propagator, EvaluatorsTakeThePairsInAnyOrder) {
  const auto doc = read_series_file(DEPRIT_THEORY_JSON);
  const TheoryLayout standard = attitude::theory_layout();
  const TheoryLayout permuted{{"mu", "nu", "ell"}, {"M", "N", "L"}, 2, {"ell", "mu", "nu"}};
  const std::array<std::size_t, 3> from{1, 2, 0};  // permuted pair k is standard pair from[k]
  const auto c = attitude::paper_case("test2");
  const auto sym = andoyer_symbols(c.osculating, c.parameters);
  const std::array<double, 3> angles{0.4, -1.3, 2.2};  // ell, mu, nu
  const std::array<double, 3> angles_p{angles[1], angles[2], angles[0]};
  const InterpretedTheory<double, 3> is(doc, standard), ip(doc, permuted);
  const CompiledTheory<deprit_theory::Module, double, 3> cs(standard), cp(permuted);
  for (int stage : {1, 2})
    for (bool direct : {true, false}) {
      const auto a = is.delta(stage, direct, sym, angles), b = ip.delta(stage, direct, sym, angles_p);
      const auto e = cs.delta(stage, direct, sym, angles), f = cp.delta(stage, direct, sym, angles_p);
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(b[k], a[from[k]]) << stage << direct << " angle " << k;
        EXPECT_EQ(b[3 + k], a[3 + from[k]]) << stage << direct << " momentum " << k;
        EXPECT_EQ(f[k], e[from[k]]) << stage << direct << " angle " << k;
        EXPECT_EQ(f[3 + k], e[3 + from[k]]) << stage << direct << " momentum " << k;
      }
    }
  const auto fs = cs.frequencies(sym, angles), fp = cp.frequencies(sym, angles_p);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(fp[k], fs[from[k]]) << k;
  const auto fixed = cp.fixed_delta(2, true, sym);
  ASSERT_TRUE(fixed.has_value());
  const auto d = (*fixed)(angles_p), want = cs.delta(2, true, sym, angles);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(d[k], want[from[k]]) << k;
  EXPECT_THROW((CompiledTheory<deprit_theory::Module, double, 3>(
                   TheoryLayout{{"mu", "nu", "ell"}, {"M", "N", "L"}, 2, {"ell", "mu", "psi"}})),
               std::invalid_argument);
  EXPECT_THROW((CompiledTheory<deprit_theory::Module, double, 3>(TheoryLayout{{"ell", "mu", "nu"}, {"L", "M", "N"}, 3, {}})),
               std::invalid_argument);  // no T3_*
  EXPECT_THROW(cs.delta(3, true, sym, angles), std::out_of_range);
}

}  // namespace
