// The host's calibration, and the fixed costs of the kernel's small operations.
//
// Calibration (a fixed workload, the same on every host and every version of deprit, so that
// the figures of docs/performance.md can be read as ratios to it):
//   BM_calibration_rational   2^16 steps of x ← x + 1/k in lowest terms (64-bit binary gcd,
//                             the Rational fast path): scalar integer speed;
//   BM_calibration_hash_walk  2^16 dependent random look-ups and updates in a 1 MiB table
//                             (a hash map of the products, in L2/L3) and in a 64 MiB one
//                             (in memory): memory latency;
//   BM_calibration_two_threads the 1 MiB walk and the rational loop on one thread, then the
//                             same on each of two threads at once: whether two threads scale.
// Fixed costs:
//   BM_parallel_for_empty     parallel_for of 2 empty jobs on 2 threads (the pool);
//   BM_parallel_for_rendezvous the same, the jobs waiting for each other: a region that the
//                             second thread really joins;
//   BM_thread_start           one std::jthread started and joined (what each parallel_for
//                             cost per worker before the pool);
//   BM_K20_squared_allocations K₂,₀² (221 terms) with its heap allocations counted.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numeric>
#include <thread>
#include <vector>

#include "deprit/kernel/parallel.hpp"
#include "deprit/kernel/series.hpp"
#include "deprit/model/attitude.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0}, g_bytes{0};
}  // namespace

// Counts the C++ heap allocations of the process (GMP's own malloc calls are not counted).
// Not inlined: GCC would then see free() meet a pointer from operator new.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(n, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {
using namespace deprit;

constexpr std::size_t kSteps = 1u << 16;

void BM_calibration_rational(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(detail::probe_rational_loop(kSteps));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSteps));
}

void BM_calibration_hash_walk(benchmark::State& state) {
  const std::size_t words = static_cast<std::size_t>(state.range(0)) << 17;  // range(0) MiB
  std::vector<std::uint64_t> table(words);
  std::iota(table.begin(), table.end(), std::uint64_t{1});
  for (auto _ : state) benchmark::DoNotOptimize(detail::probe_hash_walk(kSteps, table.data(), words));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSteps));
}

// Arg 1: one thread; arg 2: the same job on each of two threads at once (its own table
// each). Equal times mean that two threads do twice the work.
void BM_calibration_two_threads(benchmark::State& state) {
  const std::size_t threads = static_cast<std::size_t>(state.range(0));
  constexpr std::size_t kWords = 1u << 17;
  std::vector<std::vector<std::uint64_t>> tables(threads, std::vector<std::uint64_t>(kWords));
  for (auto& t : tables) std::iota(t.begin(), t.end(), std::uint64_t{1});
  for (auto _ : state) {
    std::vector<std::jthread> others;
    for (std::size_t t = 1; t < threads; ++t)
      others.emplace_back([&, t] { benchmark::DoNotOptimize(detail::probe_workload(16, tables[t].data(), kWords)); });
    benchmark::DoNotOptimize(detail::probe_workload(16, tables[0].data(), kWords));
  }
}

void BM_parallel_for_empty(benchmark::State& state) {
  for (auto _ : state) parallel_for(2, 2, [](std::size_t k) { benchmark::DoNotOptimize(k); });
}

void BM_parallel_for_rendezvous(benchmark::State& state) {
  for (auto _ : state) {
    std::atomic<int> arrived{0};
    parallel_for(2, 2, [&](std::size_t) {
      arrived.fetch_add(1);
      for (int spins = 0; arrived.load() < 2 && spins < 10'000'000; ++spins) {
      }
    });
  }
}

void BM_thread_start(benchmark::State& state) {
  for (auto _ : state) {
    std::jthread t([] { benchmark::ClobberMemory(); });
  }
}

void BM_K20_squared_allocations(benchmark::State& state) {
  const auto symbols = attitude::symbol_set();
  const Series K20 = attitude::ordered_hamiltonian(symbols)[2];
  Series r(symbols);
  const std::size_t a0 = g_allocations.load(), b0 = g_bytes.load();
  for (auto _ : state) benchmark::DoNotOptimize(r = K20 * K20);
  const double n = static_cast<double>(state.iterations());
  state.counters["allocations"] = static_cast<double>(g_allocations.load() - a0) / n;
  state.counters["bytes"] = static_cast<double>(g_bytes.load() - b0) / n;
}
}  // namespace

BENCHMARK(BM_calibration_rational)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_calibration_hash_walk)->Arg(1)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_calibration_two_threads)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_parallel_for_empty)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_parallel_for_rendezvous)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_thread_start)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_K20_squared_allocations)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const auto& info = deprit::parallel_info();
  std::printf("deprit pool: %zu cores, %zu threads%s; probe %.0f us (host speed %.2f of the reference), "
              "two-thread scaling %.2f (CPU time, %d trials together), region %.1f us (worker spinning) / %.1f us (asleep)\n",
              info.cores, info.threads, info.forced ? " (DEPRIT_THREADS)" : "", info.probe_ns / 1e3,
              deprit::host_speed(), info.scaling, info.scaling_trials, info.dispatch_ns / 1e3, info.wake_ns / 1e3);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
