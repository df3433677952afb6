// The analytical propagator against numerical integration, side by side in one run, on the
// paper's test1 (docs/performance.md, "Propagation"):
//  * one full-theory state at an arbitrary epoch (mean elements moved along the secular
//    frequencies, both direct transformations, the six Andoyer variables and λ = ℓ + n t):
//    the emitted module's straight-line double code and its tables, and the interpreted
//    series, at orders 4 and 8;
//  * the 3000-sample ephemeris over 30 orbital periods: the theory (mean elements included)
//    against Odeint's dense-output Dormand–Prince 5(4) and against the project's RKF78 landing
//    on each output time (integrate_andoyer), both on the straight-line equations of motion;
//  * one state at one epoch (17.3 periods) by integrating to it;
//  * deprit compare's reference integrations over the same 30 periods: double, extended
//    (alone, and with its check run as compare runs them), and quad over one period.
// Every result is measured against a reference integration — RKF78 with the state and the
// time in long double (the equations of motion in double), tolerance 1e-15, at most 0.25 rad
// of 2μ per step — and the accuracies are printed first; the dense-output tolerance is
// chosen so that the integration's error in the angles μ, ν is that of the order-4 theory.
// The ratios are printed last, from the medians of the real times.
//
//   build/bench/bench_propagation [--benchmark_repetitions=5] [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "deprit/io/json.hpp"
#include "deprit/model/attitude_integration.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/comparison.hpp"
#include "theory.hpp"   // order 4: codegen/order-4, namespace deprit_theory
#include "theory8.hpp"  // order 8: emitted at build time, namespace deprit_theory8

namespace {
using namespace deprit;
namespace odeint = boost::numeric::odeint;

constexpr int kSamples = 3000;  // t_k = k · 30 P / 3000, k = 1 … 3000
constexpr double kPeriods = 30;
constexpr int kEpochSample = 1730;  // the one-epoch integration ends at t_1730 = 17.3 P
// Dormand–Prince with dense output: the absolute tolerance at which its largest error in μ
// and ν over the ephemeris is that of the order-4 theory (2.3e-7 rad; see the accuracy
// table). The error does not fall monotonically with the tolerance near there: 1e-9 gives
// 6.6e-7, 8e-10 2.4e-7, 5e-10 2.6e-7, 4e-10 1.1e-7 rad.
constexpr double kDenseTolerance = 5e-10;

enum class Variant { compiled4, tables4, interpreted4, compiled8, tables8, interpreted8 };

const SeriesDocument& document(int order) {
  static const SeriesDocument d4 = read_series_file(DEPRIT_ORDER4_JSON);
  if (order == 4) return d4;
  static const SeriesDocument d8 = read_series_file(DEPRIT_ORDER8_JSON);
  return d8;
}

template <Variant V>
auto make_theory() {
  using attitude::CompiledTheory;
  using attitude::InterpretedTheory;
  if constexpr (V == Variant::compiled4) return CompiledTheory<deprit_theory::Module, double>();
  else if constexpr (V == Variant::tables4) return CompiledTheory<deprit_theory::Module, double, CompiledPath::tables>();
  else if constexpr (V == Variant::interpreted4) return InterpretedTheory<double>(document(4));
  else if constexpr (V == Variant::compiled8) return CompiledTheory<deprit_theory8::Module, double>();
  else if constexpr (V == Variant::tables8) return CompiledTheory<deprit_theory8::Module, double, CompiledPath::tables>();
  else return InterpretedTheory<double>(document(8));
}
template <Variant V>
using Propagator = AttitudePropagator<double, decltype(make_theory<V>())>;

using Rates = attitude::CompiledRates<deprit_theory::Module>;  // straight-line equations of motion (2.10)

// Odeint's dense-output Dormand–Prince 5(4) (make_dense_output), the states at the given
// times interpolated. Near J = 0 a trial stage can leave |N| < M, where the rates are NaN;
// Odeint's controller would accept such a step (a NaN error estimate is not > 1), so it is
// undone here and retried with half the step.
std::vector<AndoyerVector> dense_output(const Rates& rates, const AndoyerVector& x0, const std::vector<double>& times,
                                        double tolerance, long* steps = nullptr) {
  auto system = [&](const AndoyerVector& s, AndoyerVector& dsdt, double) {
    if (in_andoyer_domain(s))
      dsdt = rates(s);
    else
      dsdt.fill(std::numeric_limits<double>::quiet_NaN());
  };
  auto stepper = odeint::make_dense_output(tolerance, 0.0, odeint::runge_kutta_dopri5<AndoyerVector>());
  stepper.initialize(x0, 0.0, 1.0);
  std::vector<AndoyerVector> out(times.size());
  std::size_t k = 0;
  long accepted = 0;
  while (k < times.size()) {
    const AndoyerVector before = stepper.current_state();
    const double t_before = stepper.current_time(), dt_before = stepper.current_time_step();
    const auto interval = stepper.do_step(system);
    if (!in_andoyer_domain(stepper.current_state())) {
      stepper.initialize(before, t_before, dt_before / 2);
      continue;
    }
    ++accepted;
    for (; k < times.size() && times[k] <= interval.second; ++k) stepper.calc_state(times[k], out[k]);
  }
  if (steps) *steps = accepted;
  return out;
}

// The reference: RKF78 with the state and the time in long double (the rates in double:
// their rounding is relative 1e-16 and averages out; the accumulation of the steps into
// the angles — μ reaches 5e4 rad — is what needs the extra precision). Self-consistent to
// 5e-10 rad in μ over the 30 periods (1e-17 and 0.1 rad per step against 1e-15 and 0.25).
// GCC 12 misreports the copy of Odeint's default-constructed stepper into the controller as
// a use of uninitialised members (as in integrator.hpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
std::vector<AndoyerVector> reference(const Rates& rates, const AndoyerVector& x0, const std::vector<double>& times) {
  using LongVector = std::array<long double, 6>;
  auto to_double = [](const LongVector& x) {
    AndoyerVector y;
    for (std::size_t i = 0; i < 6; ++i) y[i] = static_cast<double>(x[i]);
    return y;
  };
  auto system = [&](const LongVector& s, LongVector& dsdt, long double) {
    const AndoyerVector x = to_double(s);
    if (!in_andoyer_domain(x)) {
      dsdt.fill(std::numeric_limits<long double>::quiet_NaN());
      return;
    }
    const AndoyerVector r = rates(x);
    for (std::size_t i = 0; i < 6; ++i) dsdt[i] = r[i];
  };
  using Stepper = odeint::runge_kutta_fehlberg78<LongVector, long double, LongVector, long double>;
  odeint::controlled_runge_kutta<Stepper> stepper(
      odeint::default_error_checker<long double, odeint::array_algebra, odeint::default_operations>(1e-15L, 0.0L));
  LongVector x;
  for (std::size_t i = 0; i < 6; ++i) x[i] = x0[i];
  const AndoyerVector r0 = rates(x0);
  const long double max_step = 0.25L / (2 * std::max({std::fabs(r0[0]), std::fabs(r0[1]), std::fabs(r0[2])}));
  long double t = 0, dt = std::min(1.0L, max_step);
  std::vector<AndoyerVector> out;
  for (const double target_time : times) {
    const long double target = target_time;
    while (t < target) {
      const long double attempted = std::min({dt, max_step, target - t});
      const bool last = attempted == target - t;
      const LongVector before = x;
      const long double t_before = t;
      long double step = attempted;
      if (stepper.try_step(system, x, t, step) == odeint::success) {
        if (!in_andoyer_domain(to_double(x))) {
          x = before;
          t = t_before;
          dt = attempted / 2;
          continue;
        }
        if (last) t = target;
        dt = last ? std::max(dt, step) : step;
      } else {
        dt = step;
      }
    }
    out.push_back(to_double(x));
  }
  return out;
}
#pragma GCC diagnostic pop

// Largest errors against the reference: μ, ν, λ (that of ℓ: λ = ℓ + n t on both sides)
// in rad, M and L relative.
struct Errors {
  double mu = 0, nu = 0, lambda = 0, M = 0, L = 0;
};
Errors errors(const std::vector<AndoyerVector>& x, const std::vector<AndoyerVector>& ref, std::size_t first = 0) {
  Errors e;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto& a = x[k];
    const auto& b = ref[first + k];
    e.mu = std::max(e.mu, std::fabs(a[1] - b[1]));
    e.nu = std::max(e.nu, std::fabs(a[2] - b[2]));
    e.lambda = std::max(e.lambda, std::fabs(a[0] - b[0]));
    e.M = std::max(e.M, std::fabs(a[4] - b[4]) / std::fabs(b[4]));
    e.L = std::max(e.L, std::fabs(a[3] - b[3]) / std::fabs(b[3]));
  }
  return e;
}

template <Variant V>
std::vector<AndoyerVector> theory_ephemeris(const attitude::PaperCase& c, const std::vector<double>& times) {
  const Propagator<V> p(make_theory<V>(), c.parameters, c.osculating);
  std::vector<AndoyerVector> out;
  out.reserve(times.size());
  for (const double t : times) out.push_back(p.state(t).as_array());
  return out;
}

struct Setup {
  attitude::PaperCase c = attitude::paper_case("test1");
  Rates rates{c.parameters};
  std::vector<double> times, epochs;
  double epoch = 0;
  std::vector<AndoyerVector> ref;
  Errors theory4, theory8, dense, landing, dense_epoch, landing_epoch;
  long dense_steps = 0, landing_steps = 0;

  Setup() {
    for (int k = 1; k <= kSamples; ++k) times.push_back(k * kPeriods * c.orbital_period / kSamples);
    epoch = times[kEpochSample - 1];
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0, kPeriods * c.orbital_period);
    for (int k = 0; k < 1024; ++k) epochs.push_back(u(rng));
    ref = reference(rates, c.osculating.as_array(), times);
    theory4 = errors(theory_ephemeris<Variant::compiled4>(c, times), ref);
    theory8 = errors(theory_ephemeris<Variant::compiled8>(c, times), ref);
    dense = errors(dense_output(rates, c.osculating.as_array(), times, kDenseTolerance, &dense_steps), ref);
    IntegrationStats stats;
    landing = errors(integrate_andoyer(rates, c.osculating.as_array(), times, {}, &stats), ref);
    landing_steps = stats.accepted;
    dense_epoch = errors(dense_output(rates, c.osculating.as_array(), {epoch}, kDenseTolerance), ref, kEpochSample - 1);
    landing_epoch = errors(integrate_andoyer(rates, c.osculating.as_array(), std::vector<double>{epoch}), ref,
                           kEpochSample - 1);
  }
};
const Setup& setup() {
  static const Setup s;
  return s;
}

void accuracy(benchmark::State& state, const Errors& e) {
  state.counters["dmu"] = e.mu;
  state.counters["dnu"] = e.nu;
  state.counters["dlambda"] = e.lambda;
  state.counters["relM"] = e.M;
  state.counters["relL"] = e.L;
}

// ---- the theory ----

template <Variant V>
void BM_state(benchmark::State& state) {
  const auto& s = setup();
  const Propagator<V> p(make_theory<V>(), s.c.parameters, s.c.osculating);
  std::size_t k = 0;
  for (auto _ : state) {
    const double t = s.epochs[k++ % s.epochs.size()];
    const auto x = p.state(t);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(p.lambda(x, t));
  }
}

template <Variant V>
void BM_mean_elements(benchmark::State& state) {
  const auto& s = setup();
  for (auto _ : state) {
    const Propagator<V> p(make_theory<V>(), s.c.parameters, s.c.osculating);
    benchmark::DoNotOptimize(p.mean());
  }
}

// The ephemeris from the osculating state: mean elements (Newton), then 3000 states and λ.
template <Variant V>
void BM_ephemeris(benchmark::State& state) {
  const auto& s = setup();
  std::vector<std::array<double, 7>> out(s.times.size());
  for (auto _ : state) {
    const Propagator<V> p(make_theory<V>(), s.c.parameters, s.c.osculating);
    for (std::size_t k = 0; k < s.times.size(); ++k) {
      const auto x = p.state(s.times[k]);
      out[k] = {x.ell, x.mu, x.nu, x.L, x.M, x.N, p.lambda(x, s.times[k])};
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  if constexpr (V == Variant::compiled4) accuracy(state, s.theory4);
  if constexpr (V == Variant::compiled8) accuracy(state, s.theory8);
}

// One state at the epoch of the one-epoch integration, from the osculating state at t = 0:
// mean elements and the state.
void BM_epoch_theory_from_scratch(benchmark::State& state) {
  const auto& s = setup();
  for (auto _ : state) {
    const Propagator<Variant::compiled4> p(make_theory<Variant::compiled4>(), s.c.parameters, s.c.osculating);
    benchmark::DoNotOptimize(p.state(s.epoch));
  }
}

// ---- the numerical integrations ----

void BM_ephemeris_dopri5_dense(benchmark::State& state) {
  const auto& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(dense_output(s.rates, s.c.osculating.as_array(), s.times, kDenseTolerance));
  accuracy(state, s.dense);
  state.counters["steps"] = static_cast<double>(s.dense_steps);
}

void BM_ephemeris_rkf78_landing(benchmark::State& state) {
  const auto& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(integrate_andoyer(s.rates, s.c.osculating.as_array(), s.times));
  accuracy(state, s.landing);
  state.counters["steps"] = static_cast<double>(s.landing_steps);
}

void BM_epoch_dopri5(benchmark::State& state) {
  const auto& s = setup();
  for (auto _ : state)
    benchmark::DoNotOptimize(dense_output(s.rates, s.c.osculating.as_array(), {s.epoch}, kDenseTolerance));
  accuracy(state, s.dense_epoch);
}

void BM_epoch_rkf78(benchmark::State& state) {
  const auto& s = setup();
  for (auto _ : state)
    benchmark::DoNotOptimize(integrate_andoyer(s.rates, s.c.osculating.as_array(), std::vector<double>{s.epoch}));
  accuracy(state, s.landing_epoch);
}

// ---- the reference integrations of deprit compare ----
// Each as compare runs it (integrate_case: the engine's rates, the case at the GM of
// docs/numerics.md's tables, 3000 samples), over the same 30 periods; quad over one period
// only (its cost is linear in the span: 30 times this is its 30-period figure).

ComparisonOptions reference_options(double periods) {
  ComparisonOptions o;
  o.case_name = "test1";
  o.gm = 398600.4418;
  o.periods = periods;
  o.samples = static_cast<int>(100 * periods);
  return o;
}

void reference_run(benchmark::State& state, Reference type, double periods) {
  const ComparisonOptions o = reference_options(periods);
  IntegrationRun run;
  for (auto _ : state) benchmark::DoNotOptimize(integrate_case(o, type, &run));
  state.counters["steps"] = static_cast<double>(run.steps);
  state.counters["periods"] = periods;
}
void BM_reference_double(benchmark::State& state) { reference_run(state, Reference::double_precision, kPeriods); }
void BM_reference_extended(benchmark::State& state) { reference_run(state, Reference::extended, kPeriods); }
void BM_reference_quad_1P(benchmark::State& state) { reference_run(state, Reference::quad, 1); }
// What deprit compare integrates: the extended reference and its check run, concurrently.
void BM_reference_extended_with_check(benchmark::State& state) {
  const ComparisonOptions o = reference_options(kPeriods);
  for (auto _ : state) {
    const ReferenceIntegration r = integrate_reference(o);
    state.counters["bound_mu"] = r.error_bound[0];
  }
}

// The equations of motion once, as the integrators call them.
void BM_rates(benchmark::State& state) {
  const auto& s = setup();
  AndoyerVector x = s.c.osculating.as_array();
  for (auto _ : state) {
    x[1] += 0.1;
    benchmark::DoNotOptimize(s.rates(x));
  }
}

// Collects the real time per iteration of every run, for the ratios printed at the end.
class Collector : public benchmark::ConsoleReporter {
 public:
  // Colours on a terminal only; the counters (accuracies, steps) inline.
  Collector() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Color : OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.error_occurred) continue;
      const double s = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      if (r.run_type == Run::RT_Iteration) seconds_[r.run_name.function_name].push_back(s);
      else if (r.aggregate_name == "median") medians_[r.run_name.function_name] = s;  // --benchmark_report_aggregates_only
    }
    ConsoleReporter::ReportRuns(runs);
  }
  // The median over the repetitions, or 0 if the benchmark did not run.
  double median(const std::string& name) const {
    if (const auto m = medians_.find(name); m != medians_.end()) return m->second;
    const auto it = seconds_.find(name);
    if (it == seconds_.end()) return 0;
    auto v = it->second;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
  }

 private:
  std::map<std::string, std::vector<double>> seconds_;
  std::map<std::string, double> medians_;
};

void print_accuracy(const Setup& s) {
  std::printf("test1: %d samples over %g orbital periods (P = %.1f s); one epoch at t = %.1f P.\n", kSamples, kPeriods,
              s.c.orbital_period, s.epoch / s.c.orbital_period);
  std::printf("Largest errors against the reference (RKF78, state and time in long double, 1e-15, <= 0.25 rad of 2mu per "
              "step):\n");
  std::printf("  %-44s %10s %10s %10s %10s %10s\n", "", "mu (rad)", "nu (rad)", "lambda", "M (rel)", "L (rel)");
  auto row = [](const char* name, const Errors& e) {
    std::printf("  %-44s %10.2e %10.2e %10.2e %10.2e %10.2e\n", name, e.mu, e.nu, e.lambda, e.M, e.L);
  };
  row("theory, order 4 (ephemeris)", s.theory4);
  row("theory, order 8 (ephemeris)", s.theory8);
  char name[96];
  std::snprintf(name, sizeof name, "dopri5 dense output, tol %g (%ld steps)", kDenseTolerance, s.dense_steps);
  row(name, s.dense);
  std::snprintf(name, sizeof name, "RKF78 landing, tol 1e-12, 0.5 rad (%ld steps)", s.landing_steps);
  row(name, s.landing);
  row("dopri5 to the one epoch", s.dense_epoch);
  row("RKF78 to the one epoch", s.landing_epoch);
  std::printf("\n");
}

void print_ratios(const Collector& c) {
  auto t = [&](const char* name) { return c.median(name); };
  auto ratio = [&](const char* what, const char* slow, const char* fast) {
    const double a = t(slow), b = t(fast);
    if (a > 0 && b > 0) std::printf("  %-62s %10.3g  (%s / %s)\n", what, a / b, slow, fast);
  };
  std::printf("\nRatios of the median real times:\n");
  ratio("one state, order 4: tables / straight-line", "state/tables4", "state/compiled4");
  ratio("one state, order 4: interpreted / straight-line", "state/interpreted4", "state/compiled4");
  ratio("one state, order 8: tables / straight-line", "state/tables8", "state/compiled8");
  ratio("one state, order 8: interpreted / straight-line", "state/interpreted8", "state/compiled8");
  ratio("ephemeris: dopri5 dense output / theory order 4", "ephemeris/dopri5_dense", "ephemeris/compiled4");
  ratio("ephemeris: dopri5 dense output / theory order 8", "ephemeris/dopri5_dense", "ephemeris/compiled8");
  ratio("ephemeris: RKF78 landing / theory order 4", "ephemeris/rkf78_landing", "ephemeris/compiled4");
  ratio("one epoch: dopri5 to it / one state, order 4", "epoch/dopri5", "state/compiled4");
  ratio("one epoch: dopri5 to it / one state, order 8", "epoch/dopri5", "state/compiled8");
  ratio("one epoch: dopri5 to it / mean elements + state, order 4", "epoch/dopri5", "epoch/theory_from_scratch");
  ratio("one epoch: RKF78 to it / one state, order 4", "epoch/rkf78", "state/compiled4");
  ratio("30 periods: double reference / extended reference", "reference/double_30P", "reference/extended_30P");
  if (t("reference/quad_1P") > 0 && t("reference/extended_30P") > 0)
    std::printf("  %-62s %10.3g  (30 x reference/quad_1P / reference/extended_30P)\n",
                "30 periods: quad reference / extended reference", 30 * t("reference/quad_1P") / t("reference/extended_30P"));
}

template <class F>
benchmark::internal::Benchmark* add(const char* name, F f, benchmark::TimeUnit unit) {
  return benchmark::RegisterBenchmark(name, f)->Unit(unit)->UseRealTime();
}
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  using benchmark::kMicrosecond;
  using benchmark::kMillisecond;
  using benchmark::kNanosecond;
  using benchmark::kSecond;
  add("state/compiled4", BM_state<Variant::compiled4>, kNanosecond);
  add("state/tables4", BM_state<Variant::tables4>, kNanosecond);
  add("state/interpreted4", BM_state<Variant::interpreted4>, kNanosecond);
  add("state/compiled8", BM_state<Variant::compiled8>, kNanosecond);
  add("state/tables8", BM_state<Variant::tables8>, kNanosecond);
  add("state/interpreted8", BM_state<Variant::interpreted8>, kNanosecond);
  add("mean_elements/compiled4", BM_mean_elements<Variant::compiled4>, kMicrosecond);
  add("mean_elements/compiled8", BM_mean_elements<Variant::compiled8>, kMicrosecond);
  add("ephemeris/compiled4", BM_ephemeris<Variant::compiled4>, kMillisecond);
  add("ephemeris/tables4", BM_ephemeris<Variant::tables4>, kMillisecond);
  add("ephemeris/interpreted4", BM_ephemeris<Variant::interpreted4>, kMillisecond);
  add("ephemeris/compiled8", BM_ephemeris<Variant::compiled8>, kMillisecond);
  add("ephemeris/dopri5_dense", BM_ephemeris_dopri5_dense, kMillisecond);
  add("ephemeris/rkf78_landing", BM_ephemeris_rkf78_landing, kMillisecond);
  add("epoch/theory_from_scratch", BM_epoch_theory_from_scratch, kMicrosecond);
  add("epoch/dopri5", BM_epoch_dopri5, kMillisecond);
  add("epoch/rkf78", BM_epoch_rkf78, kMillisecond);
  add("rates", BM_rates, kNanosecond);
  // Seconds each: one iteration per repetition.
  add("reference/double_30P", BM_reference_double, kSecond)->Iterations(1);
  add("reference/extended_30P", BM_reference_extended, kSecond)->Iterations(1);
  add("reference/extended_with_check_30P", BM_reference_extended_with_check, kSecond)->Iterations(1);
  add("reference/quad_1P", BM_reference_quad_1P, kSecond)->Iterations(1);
  print_accuracy(setup());
  Collector collector;
  benchmark::RunSpecifiedBenchmarks(&collector);
  print_ratios(collector);
  benchmark::Shutdown();
}
