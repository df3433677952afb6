// The double-averaged theory by order: both normal-form stages (K and W of the μ and ℓ′
// averagings, and the frequencies), and the same with the transformation equations (the
// 24 Lie triangles of the six Andoyer variables, both directions, both transformations).
//
// Counter `worker_share`: the time the pool's workers spent in jobs over the wall time of the
// iterations. On two threads 1 − worker_share is about the serial fraction: the share of the
// wall time in which only the main thread worked.
#include <benchmark/benchmark.h>

#include <chrono>

#include "deprit/kernel/parallel.hpp"
#include "deprit/model/theory.hpp"

namespace {
// Measures the workers' share of the wall time over a benchmark's iterations.
class WorkerShare {
 public:
  WorkerShare() : busy_(deprit::parallel_stats().worker_busy_ns), start_(std::chrono::steady_clock::now()) {}
  void report(benchmark::State& state) const {
    const double wall = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start_).count();
    state.counters["worker_share"] = static_cast<double>(deprit::parallel_stats().worker_busy_ns - busy_) / wall;
  }

 private:
  std::uint64_t busy_;
  std::chrono::steady_clock::time_point start_;
};

void BM_theory(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  std::size_t terms = 0;
  const WorkerShare share;
  for (auto _ : state) {
    auto t = deprit::attitude::build_theory(order);
    terms = 0;
    for (const auto* v : {&t.first.K, &t.first.W, &t.second.K, &t.second.W})
      for (const auto& s : *v) terms += s.size();
    benchmark::DoNotOptimize(terms);
  }
  state.counters["terms"] = static_cast<double>(terms);
  share.report(state);
}

void BM_theory_with_transformations(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  std::size_t terms = 0;
  const WorkerShare share;
  for (auto _ : state) {
    auto t = deprit::attitude::build_theory(order, deprit::Gauge::zero_mean, {}, true);
    terms = 0;
    for (const auto& [name, s] : t.transformations) terms += s.size();
    benchmark::DoNotOptimize(terms);
  }
  state.counters["transformation_terms"] = static_cast<double>(terms);
  share.report(state);
}
}  // namespace

BENCHMARK(BM_theory)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_theory_with_transformations)->Arg(4)->Arg(8)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
