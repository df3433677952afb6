// What the Python package runs, in C++, for the Python/C++ ratios of issue #17 ("Speed";
// python/bench_propagator.py prints them, docs/performance.md "The Python propagator"):
//  * generic_ephemeris_test1: the generic Propagator<double, InterpretedTheory<double, 3>,
//    ProblemCoordinates<double, 3>, 3> built as python/src/module.cpp's PairsPropagator<3>
//    builds it — the order-6 theory generated from models/attitude.toml, the mean state by
//    the inverse series (method="series", as docs/examples/python/section4.py needs for
//    test1) — then state(t) at test1's 3000 times t_k = k · 30 P / 3000, k = 1 … 3000, into
//    one row-major array, as Propagator.states(times) fills its NumPy array;
//  * for context, the same times through the attitude propagator (Newton on the paper's
//    chart) with the emitted modules bench_propagation links, orders 4 and 8 (there is no
//    emitted order-6 module), the straight-line code;
//  * series_evaluate_1e6: one series of that theory at 10⁶ points, by the loop of
//    module.cpp's evaluate_at (Series.__call__): a SeriesEvaluator made per call, every
//    symbol and angle copied from its column per point.
// The theory is generated once, before any timing. The setup prints the last state and
// the sum of the series' values, to 17 digits, so that the Python side can show it computed
// the same numbers.
//
//   build/bench/bench_generic_propagation [--benchmark_repetitions=5] [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/problem.hpp"
#include "deprit/numerics/problem_coordinates.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"
#include "deprit/numerics/theory_layout.hpp"
#include "theory.hpp"   // order 4: codegen/order-4, namespace deprit_theory
#include "theory8.hpp"  // order 8: emitted at build time, namespace deprit_theory8

namespace {
using namespace deprit;

constexpr int kOrder = 6;
constexpr int kSamples = 3000;
constexpr double kPeriods = 30;
constexpr std::size_t kPairs = 3;
constexpr std::size_t kPoints = 1000000;
// A frequency: 132 terms at order 6, none with an angle, so that 10⁶ points take about a
// second and repetitions stay affordable on a shared host (T1_direct_mu has 2406 terms).
constexpr const char* kSeries = "n_mu";

using Generic = deprit::Propagator<double, InterpretedTheory<double, kPairs>, ProblemCoordinates<double, kPairs>, kPairs>;

struct Setup {
  attitude::PaperCase c = attitude::paper_case("test1");
  Problem problem = read_model_file(DEPRIT_ATTITUDE_MODEL);
  SeriesDocument doc;
  std::vector<double> times;
  // The columns of the series' symbols then angles, kPoints values each.
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  Setup() {
    // deprit.generate(deprit.models.attitude(), 6) (module.cpp's generate).
    const Theory theory = build_theory(problem, kOrder, {}, true, kZeroMeanGauge);
    doc = SeriesDocument{theory.symbols, named_series(theory),
                         {{"order", std::to_string(kOrder)}, {"gauge", kZeroMeanGauge}, {"model", problem.text}}};
    // The times of bench_propagation and of python/bench_propagator.py, bit for bit.
    for (int k = 1; k <= kSamples; ++k) times.push_back(k * kPeriods * c.orbital_period / kSamples);
    const auto& syms = *doc.symbols;
    names = syms.symbols();
    names.insert(names.end(), syms.angles().begin(), syms.angles().end());
    for (const auto& name : names) columns.push_back(column(name));
  }

  // Test1's parameters in the order of section4.py's test1() (a Python dict's order).
  std::vector<std::pair<std::string, double>> parameters() const {
    return {{"n", c.parameters.n}, {"kappa", c.parameters.kappa}, {"a1", c.parameters.a1}, {"a3", c.parameters.a3}};
  }
  std::vector<std::pair<std::string, double>> state() const {
    const auto& x = c.osculating;
    return {{"ell", x.ell}, {"mu", x.mu}, {"nu", x.nu}, {"L", x.L}, {"M", x.M}, {"N", x.N}};
  }

  // The Python side builds the same columns as start + k · step with NumPy (the same
  // operations in the same order, so the same doubles): the momenta, the inclinations and
  // the angles sweep ranges around test1's values, the parameters are test1's.
  std::vector<double> column(const std::string& name) const {
    const auto sweep = [](double start, double stop) {
      std::vector<double> v(kPoints);
      const double step = (stop - start) / static_cast<double>(kPoints - 1);
      for (std::size_t k = 0; k < kPoints; ++k) v[k] = static_cast<double>(k) * step + start;
      return v;
    };
    const double cI = c.osculating.L, cJ = c.osculating.N;
    if (name == "M") return sweep(0.9, 1.1);
    if (name == "N") return sweep(0.9 * cJ, 1.1 * cJ);
    if (name == "L") return sweep(0.9 * cI, 1.1 * cI);
    if (name == "cI") return sweep(0.3, 0.4);
    if (name == "sI") return sweep(std::sqrt(1 - 0.3 * 0.3), std::sqrt(1 - 0.4 * 0.4));
    if (name == "cJ") return sweep(0.5, 0.9);
    if (name == "sJ") return sweep(std::sqrt(1 - 0.5 * 0.5), std::sqrt(1 - 0.9 * 0.9));
    if (name == "ell" || name == "mu" || name == "nu") return sweep(0, 2 * std::numbers::pi);
    for (const auto& [p, value] : parameters())
      if (name == p) return std::vector<double>(kPoints, value);
    throw std::invalid_argument("bench_generic_propagation: no column for '" + name + "'");
  }
};
const Setup& setup() {
  static const Setup s;
  return s;
}

// PairsPropagator<3>::make.
Generic make_generic(const Setup& s) {
  std::vector<const Series*> evaluated;
  for (const auto& [name, series] : s.doc.series) {
    const bool frequency = name.rfind("n_", 0) == 0;
    const bool transformation = name.size() > 1 && name[0] == 'T' &&
                                (name.find("_direct_") != std::string::npos || name.find("_inverse_") != std::string::npos);
    if (frequency || transformation) evaluated.push_back(&series);
  }
  ProblemCoordinates<double, kPairs> coordinates(s.problem, s.parameters(), divisor_symbols(evaluated));
  const auto& names = coordinates.coordinate_names();
  CanonicalState<double, kPairs> x{};
  for (const auto& [name, value] : s.state())
    x[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())] = value;
  InterpretedTheory<double, kPairs> evaluator(s.doc, layout_of(s.problem));
  return Generic(std::move(evaluator), std::move(coordinates), x, MeanMethod::series);
}

// PairsPropagator<3>::states with secular = false.
void generic_states(const Generic& p, const std::vector<double>& times, double* out) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    const auto x = p.state(times[k], TheoryTerms::full);
    for (std::size_t c = 0; c < 2 * kPairs; ++c) out[k * 2 * kPairs + c] = x[c];
  }
}

// evaluate_at after its NumPy broadcast: the kernel's evaluate_columns, which the binding calls.
void evaluate_columns(const Series& f, const std::vector<std::vector<double>>& columns, double* result) {
  std::vector<const double*> inputs;
  for (const auto& c : columns) inputs.push_back(c.data());
  deprit::evaluate_columns(f, inputs, kPoints, result);
}

void per_state(benchmark::State& state) {
  state.counters["per_state"] = benchmark::Counter(static_cast<double>(state.iterations()) * kSamples,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_generic_ephemeris_test1(benchmark::State& state) {
  const auto& s = setup();
  const Generic p = make_generic(s);
  std::vector<double> out(s.times.size() * 2 * kPairs);
  for (auto _ : state) {
    generic_states(p, s.times, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_state(state);
}

// The attitude propagator's own ephemeris (AttitudePropagator, Newton's mean state on the
// paper's chart, constructed outside the loop as the generic one is).
template <class Module>
void BM_compiled_ephemeris_test1(benchmark::State& state) {
  const auto& s = setup();
  using Theory = attitude::CompiledTheory<Module, double>;
  const AttitudePropagator<double, Theory> p(Theory(), s.c.parameters, s.c.osculating);
  std::vector<double> out(s.times.size() * 2 * kPairs);
  for (auto _ : state) {
    for (std::size_t k = 0; k < s.times.size(); ++k) {
      const auto x = p.state(s.times[k]).as_array();
      for (std::size_t c = 0; c < 2 * kPairs; ++c) out[k * 2 * kPairs + c] = x[c];
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_state(state);
}

void BM_series_evaluate_1e6(benchmark::State& state) {
  const auto& s = setup();
  const Series& f = *s.doc.find(kSeries);
  std::vector<double> out(kPoints);
  for (auto _ : state) {
    evaluate_columns(f, s.columns, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["terms"] = static_cast<double>(f.size());
}

void print_check(const Setup& s) {
  const Generic p = make_generic(s);
  std::vector<double> out(s.times.size() * 2 * kPairs);
  generic_states(p, s.times, out.data());
  std::printf("check: state at t_%d:", kSamples);
  for (std::size_t c = 0; c < 2 * kPairs; ++c) std::printf(" %.17g", out[(s.times.size() - 1) * 2 * kPairs + c]);
  const Series& f = *s.doc.find(kSeries);
  std::vector<double> values(kPoints);
  evaluate_columns(f, s.columns, values.data());
  double sum = 0;
  for (const double v : values) sum += v;
  std::printf("\ncheck: %s (%zu terms) summed over the %zu points: %.17g\n", kSeries, f.size(), kPoints, sum);
}

template <class F>
benchmark::internal::Benchmark* add(const char* name, F f, benchmark::TimeUnit unit) {
  return benchmark::RegisterBenchmark(name, f)->Unit(unit)->UseRealTime();
}
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  add("BM_generic_ephemeris_test1", BM_generic_ephemeris_test1, benchmark::kMillisecond);
  add("BM_compiled4_ephemeris_test1", BM_compiled_ephemeris_test1<deprit_theory::Module>, benchmark::kMillisecond);
  add("BM_compiled8_ephemeris_test1", BM_compiled_ephemeris_test1<deprit_theory8::Module>, benchmark::kMillisecond);
  add("BM_series_evaluate_1e6", BM_series_evaluate_1e6, benchmark::kMillisecond);
  print_check(setup());
  std::fflush(stdout);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
