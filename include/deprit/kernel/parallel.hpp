// Independent jobs on the machine's cores: the large products of the kernel, the diagonals
// of Deprit's triangle and the transformation triangles of a theory. Every result is exact
// and stored in a place fixed by its job, so nothing depends on the scheduling.
//
// The threads are one persistent pool, started on first use: its workers sleep between
// parallel regions (after a short spin), so a region costs a wake-up, not a thread start.
// Regions nest without multiplying threads: a region opened inside a job gets only the
// pool's idle threads (none may be), and a thread that waits for its region's helpers helps
// whatever region is still open. So at most hardware_threads() threads ever run deprit's
// jobs, however deep the nesting.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <type_traits>

namespace deprit {

// What the pool measured when it started (see hardware_threads()).
struct ParallelInfo {
  std::size_t cores = 1;         // the processors this process may use (affinity), in [1, 8]
  std::size_t threads = 1;       // the threads deprit uses, the caller's among them
  bool forced = false;           // set by DEPRIT_THREADS
  double scaling = 0;            // two threads' throughput over one's on the probe, from each job's
                                 // CPU time in trials where both ran at once (0: never seen)
  int scaling_trials = 0;        // the trials in which both ran at once
  double probe_ns = 0;           // the probe job alone, CPU time (the rational loop, 2^13 steps)
  double dispatch_ns = 0;        // a region of two jobs that a spinning worker joins
  double wake_ns = 0;            // the same with the worker asleep (the usual case)
};

// Counters over the process's life (for the benchmarks: the serial fraction).
struct ParallelStats {
  std::uint64_t regions = 0;        // regions run on the pool (not those run serially)
  std::uint64_t helped = 0;         // times a thread joined another thread's region
  std::uint64_t worker_busy_ns = 0;  // time the pool's workers spent in jobs
};

// The threads to use (at most 8): the cores, unless the pool found at start-up that two
// threads do not pay on this host (then 1), or DEPRIT_THREADS=N says otherwise (N in 1…64).
// The first call starts the pool and measures it (a few milliseconds).
std::size_t hardware_threads();
const ParallelInfo& parallel_info();
ParallelStats parallel_stats();

// Whether `work_ns` nanoseconds of work (estimated, on this host) pays for a parallel region:
// the host's measured region cost times a margin. Thresholds in units of work (term pairs,
// terms) are made from it by the callers with their measured cost per unit.
bool parallel_pays(double work_ns);
// This host's time for the probe over the reference host's (the AMD EPYC of
// docs/performance.md): above 1, slower (clamped to [0.25, 4]).
double host_speed();
// The fewest units of work, each taking `reference_ns_per_unit` on the reference host (so
// host_speed() times that here), that pay for a parallel region; SIZE_MAX on one thread.
std::size_t parallel_min_units(double reference_ns_per_unit);
// Whether `units` of work, each about `reference_ns_per_unit` on the reference host, pay for a
// parallel region here; min_units() is the caller's cached parallel_min_units of that cost.
// Work too small to pay on any host (20 × 5 µs at a quarter of the reference cost) is refused
// without asking, so that small operations never start the pool and its measurements.
template <class MinUnits>
bool parallel_worth(std::size_t units, double reference_ns_per_unit, MinUnits&& min_units) {
  if (static_cast<double>(units) * reference_ns_per_unit * 4 < 1e5) return false;
  return units >= min_units();
}

namespace detail {
// One parallel region: `jobs` calls of call(context, k), taken in order by the caller and by
// up to `helpers_wanted` threads of the pool.
struct ParallelRegion {
  void (*call)(void*, std::size_t) = nullptr;
  void* context = nullptr;
  std::size_t jobs = 0;
  std::size_t helpers_wanted = 0;
  std::exception_ptr* errors = nullptr;  // one per job
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t helpers = 0;  // threads inside work() besides the caller; guarded by the pool's mutex
  void work() noexcept {
    for (std::size_t k; !failed.load(std::memory_order_relaxed) && (k = next.fetch_add(1)) < jobs;) {
      try {
        call(context, k);
      } catch (...) {
        errors[k] = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
  }
};
// Runs the region on the caller and the pool's idle threads; returns when every job that
// started has finished.
void run_region(ParallelRegion& region);
// The threads that a region opened now would get, the caller's included: 1 inside a job when
// every other thread is busy. A hint for splitting work into per-thread accumulators (it may
// change at once; only the speed depends on it).
std::size_t available_threads();

// Fixed workloads for the pool's start-up probe and the calibration benchmark, returning a
// checksum: a scalar exact-rational loop (x ← x + 1/k in lowest terms, the 64-bit binary gcd
// of Rational's fast path), a dependent random walk with updates over a table of
// `table_words` (a power of two; memory latency), and `rounds` of 2000 steps of each.
std::uint64_t probe_rational_loop(std::size_t iterations);
std::uint64_t probe_hash_walk(std::size_t steps, std::uint64_t* table, std::size_t table_words);
std::uint64_t probe_workload(std::size_t rounds, std::uint64_t* table, std::size_t table_words);
}  // namespace detail

// Runs job(k) for k = 0 … jobs − 1 on up to `threads` threads, the caller's among them, each
// taking the next job as it frees up. After a job throws no new job starts; once all have
// stopped, the exception of the lowest-numbered failed job is rethrown. On one thread the
// jobs run in order on the caller.
template <class Job>
void parallel_for(std::size_t jobs, std::size_t threads, Job&& job) {
  threads = std::min({threads, jobs, hardware_threads()});
  if (threads <= 1) {
    for (std::size_t k = 0; k < jobs; ++k) job(k);
    return;
  }
  using J = std::remove_reference_t<Job>;
  std::unique_ptr<std::exception_ptr[]> errors(new std::exception_ptr[jobs]);
  detail::ParallelRegion region;
  region.call = [](void* c, std::size_t k) { (*static_cast<J*>(c))(k); };
  region.context = const_cast<void*>(static_cast<const void*>(std::addressof(job)));
  region.jobs = jobs;
  region.helpers_wanted = threads - 1;
  region.errors = errors.get();
  detail::run_region(region);
  for (std::size_t k = 0; k < jobs; ++k)
    if (errors[k]) std::rethrow_exception(errors[k]);
}

}  // namespace deprit
