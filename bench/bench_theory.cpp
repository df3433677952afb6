// The double-averaged theory by order: both normal-form stages (K and W of the μ and ℓ′
// averagings, and the frequencies), and the same with the transformation equations (the
// 24 Lie triangles of the six Andoyer variables, both directions, both transformations).
#include <benchmark/benchmark.h>

#include "deprit/model/theory.hpp"

namespace {
void BM_theory(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  std::size_t terms = 0;
  for (auto _ : state) {
    auto t = deprit::attitude::build_theory(order);
    terms = 0;
    for (const auto* v : {&t.first.K, &t.first.W, &t.second.K, &t.second.W})
      for (const auto& s : *v) terms += s.size();
    benchmark::DoNotOptimize(terms);
  }
  state.counters["terms"] = static_cast<double>(terms);
}

void BM_theory_with_transformations(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  std::size_t terms = 0;
  for (auto _ : state) {
    auto t = deprit::attitude::build_theory(order, deprit::Gauge::zero_mean, {}, true);
    terms = 0;
    for (const auto& [name, s] : t.transformations) terms += s.size();
    benchmark::DoNotOptimize(terms);
  }
  state.counters["transformation_terms"] = static_cast<double>(terms);
}
}  // namespace

BENCHMARK(BM_theory)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_theory_with_transformations)->Arg(4)->Arg(8)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
