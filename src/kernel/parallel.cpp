// The persistent thread pool behind parallel_for (include/deprit/kernel/parallel.hpp).
//
// One mutex guards the list of open regions and each region's helper count. A worker takes
// the newest open region that still has jobs and room for a helper, runs its jobs, and looks
// again; with none it spins for a few microseconds (a region often follows another at once:
// the products of one step of the triangle) and then sleeps on a condition variable. The
// caller of a region runs its jobs too, closes the region (no new helper can join), then
// waits for the helpers inside it, helping any other open region meanwhile: so a region
// opened inside a job runs on the threads that are free, and the thread count never grows.
#include "deprit/kernel/parallel.hpp"

#include <chrono>
#include <array>
#include <condition_variable>
#include <ctime>
#include <sched.h>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define DEPRIT_PAUSE() _mm_pause()
#else
#define DEPRIT_PAUSE() std::this_thread::yield()
#endif

namespace deprit {

namespace detail {
// The probe's time on the reference host (AMD EPYC 2.6 GHz of docs/performance.md).
constexpr std::size_t kProbeIterations = 1u << 13;
constexpr double kReferenceProbeNs = 130000;

std::uint64_t probe_rational_loop(std::size_t iterations) {
  // x ← x + 1/k in lowest terms, restarted when the denominator would pass 2^31: the
  // 64-bit gcd normalisation of the Rational fast path (binary gcd, as in rational.cpp). A
  // copy on purpose: the calibration must measure the host, not a later change to the kernel.
  std::int64_t p = 0, q = 1;
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < iterations; ++i) {
    const std::int64_t k = static_cast<std::int64_t>(i % 61) + 2;
    std::int64_t np = p * k + q, nq = q * k;
    std::uint64_t a = static_cast<std::uint64_t>(np < 0 ? -np : np), b = static_cast<std::uint64_t>(nq);
    if (a == 0) {
      b = 1;
    } else {
      const int shift = __builtin_ctzll(a | b);
      a >>= __builtin_ctzll(a);
      do {
        b >>= __builtin_ctzll(b);
        if (a > b) std::swap(a, b);
        b -= a;
      } while (b != 0);
      b = a << shift;
    }
    np /= static_cast<std::int64_t>(b);
    nq /= static_cast<std::int64_t>(b);
    sum += static_cast<std::uint64_t>(np) ^ static_cast<std::uint64_t>(nq);
    if (nq > (std::int64_t{1} << 31)) {
      p = 0;
      q = 1;
    } else {
      p = np;
      q = nq;
    }
  }
  return sum;
}

std::uint64_t probe_hash_walk(std::size_t steps, std::uint64_t* table, std::size_t table_words) {
  // A dependent walk: each load's address is the hash of the value loaded before, so the
  // loads cannot overlap (a hash-map look-up that misses the cache, one after the other).
  std::uint64_t x = 0x9E3779B97F4A7C15ull, sum = 0;
  const std::size_t mask = table_words - 1;  // a power of two
  for (std::size_t i = 0; i < steps; ++i) {
    x = (x ^ table[x & mask]) * 0xBF58476D1CE4E5B9ull;
    x ^= x >> 31;
    table[(x >> 17) & mask] += i;
    sum += x;
  }
  return sum;
}

std::uint64_t probe_workload(std::size_t rounds, std::uint64_t* table, std::size_t table_words) {
  std::uint64_t sum = 0;
  for (std::size_t r = 0; r < rounds; ++r) {
    sum += probe_rational_loop(2000);
    sum += probe_hash_walk(2000, table, table_words);
  }
  return sum;
}

namespace {
using Clock = std::chrono::steady_clock;
double ns_since(Clock::time_point t0) { return std::chrono::duration<double, std::nano>(Clock::now() - t0).count(); }

// How long a worker that found nothing to do spins before it sleeps.
constexpr double kSpinNs = 30e3;
// Below this throughput of two threads over one (the probe), the host's second thread does
// not pay (a busy or hyper-threaded sibling) and the pool runs everything on the caller.
constexpr double kMinScaling = 1.2;

// The threads asked for: the processors this process may run on (taskset, cgroups'
// cpusets), at most 8, or DEPRIT_THREADS. Fills info's cores and forced.
std::size_t requested_threads(ParallelInfo& info) {
  std::size_t cores = std::thread::hardware_concurrency();
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) cores = std::min<std::size_t>(cores, static_cast<std::size_t>(CPU_COUNT(&set)));
  info.cores = std::clamp<std::size_t>(cores, 1, 8);
  std::size_t want = info.cores;
  if (const char* env = std::getenv("DEPRIT_THREADS"); env && *env) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end && *end == '\0' && n >= 1 && n <= 64) {
      want = static_cast<std::size_t>(n);
      info.forced = true;
    }
  }
  return want;
}

// The threads before the pool has started (it starts, and measures the host, only when a
// parallel region or a threshold first needs it), then the pool's.
std::atomic<std::size_t> g_threads{0};

// How deep this thread is in regions' jobs (0: in none).
thread_local int tl_depth = 0;

class Pool {
 public:
  static Pool& get() {
    static Pool pool;
    return pool;
  }
  const ParallelInfo& info() const { return info_; }
  // The threads not running jobs now, plus the caller (a hint: it changes at any time).
  std::size_t available() const {
    const int others = running_.load(std::memory_order_relaxed) - (tl_depth > 0 ? 1 : 0);
    const int free = static_cast<int>(info_.threads) - std::max(others, 0);
    return static_cast<std::size_t>(std::max(free, 1));
  }
  ParallelStats stats() {
    std::lock_guard lock(m_);
    return stats_;
  }

  void run(ParallelRegion& r) {
    {
      std::lock_guard lock(m_);
      open_.push_back(&r);
      ++stats_.regions;
      epoch_.fetch_add(1, std::memory_order_release);
    }
    work_cv_.notify_all();
    work(r);
    std::unique_lock lock(m_);
    open_.erase(std::find(open_.begin(), open_.end(), &r));
    while (r.helpers > 0) {
      if (ParallelRegion* other = find_open()) {
        help(lock, *other, false);
        continue;
      }
      done_cv_.wait(lock);
    }
  }

  ~Pool() { stop(); }

 private:
  Pool() {
    const std::size_t want = requested_threads(info_);
    start(want);
    probe();
    if (!info_.forced && want > 1 && info_.scaling_trials >= 3 && info_.scaling < kMinScaling) stop();
    info_.threads = workers_.size() + 1;
    g_threads.store(info_.threads, std::memory_order_release);
  }

  void start(std::size_t threads) {
    for (std::size_t t = 1; t < threads; ++t) workers_.emplace_back([this] { worker(); });
  }
  void stop() {
    {
      std::lock_guard lock(m_);
      stop_ = true;
    }
    work_cv_.notify_all();
    for (auto& w : workers_) w.join();
    workers_.clear();
    stop_ = false;
  }

  // The host's speed and the threads' scaling on a fixed job (the rational loop of
  // probe_rational_loop: scalar integer work, which other processes' use of the caches does
  // not slow down), and the cost of a region.
  //
  // The scaling is judged on each job's own CPU time (CLOCK_THREAD_CPUTIME_ID) in trials
  // where the two jobs really ran at the same time: then other processes on the host, which
  // delay a thread without slowing it, do not count, while a second thread that shares the
  // core (a hyper-threaded sibling) shows as a longer CPU time. Two threads are dropped only
  // if every one of at least three such trials says they do not pay.
  void probe() {
    std::atomic<std::uint64_t> sink{0};
    auto region = [&](std::size_t jobs, auto&& job) {
      std::vector<std::exception_ptr> errors(jobs);
      ParallelRegion r;
      using J = std::remove_reference_t<decltype(job)>;
      r.call = [](void* c, std::size_t k) { (*static_cast<J*>(c))(k); };
      r.context = &job;
      r.jobs = jobs;
      r.helpers_wanted = 1;
      r.errors = errors.data();
      run(r);
    };
    auto cpu_now = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
    };
    constexpr std::size_t kIterations = kProbeIterations;  // about 0.13 ms on the reference host
    double alone = 1e300, best_scaling = 0;
    int together = 0;
    for (int trial = 0; trial < 6; ++trial) {
      const double c0 = cpu_now();
      sink += probe_rational_loop(kIterations);
      alone = std::min(alone, cpu_now() - c0);
      if (workers_.empty()) {
        if (trial >= 2) break;
        continue;
      }
      std::array<double, 2> cpu{}, begin{}, end{};
      const auto t0 = Clock::now();
      region(2, [&](std::size_t k) {
        begin[k] = ns_since(t0);
        const double c = cpu_now();
        sink += probe_rational_loop(kIterations);
        cpu[k] = cpu_now() - c;
        end[k] = ns_since(t0);
      });
      const double overlap = std::min(end[0], end[1]) - std::max(begin[0], begin[1]);
      if (overlap > 0.8 * std::max(end[0] - begin[0], end[1] - begin[1])) {
        ++together;
        best_scaling = std::max(best_scaling, 2 * alone / std::max(cpu[0], cpu[1]));
      }
      if (best_scaling >= kMinScaling || (trial >= 2 && together == 0)) break;
    }
    info_.probe_ns = alone;
    if (workers_.empty()) return;
    info_.scaling = together > 0 ? best_scaling : 0;  // 0: never seen running together
    info_.scaling_trials = together;
    // The cost of a region that a worker joins: two jobs that wait for each other (at most
    // 0.1 ms, beyond what the thresholds count), so that the region lasts until the second thread has taken its job; with the
    // worker spinning (regions back to back), then asleep.
    auto rendezvous = [&] {
      std::atomic<int> arrived{0};
      const auto t0 = Clock::now();
      region(2, [&](std::size_t) {
        arrived.fetch_add(1);
        const auto start = Clock::now();
        while (arrived.load() < 2 && ns_since(start) < 1e5) DEPRIT_PAUSE();
      });
      return ns_since(t0);
    };
    double hot = 1e300, cold = 1e300;
    for (int trial = 0; trial < 2; ++trial) hot = std::min(hot, rendezvous());
    for (int trial = 0; trial < 1; ++trial) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      cold = std::min(cold, rendezvous());
    }
    info_.dispatch_ns = hot;
    info_.wake_ns = cold;
    if (sink.load() == 42) info_.probe_ns += 1e-9;  // keeps the work
  }

  ParallelRegion* find_open() {
    for (auto it = open_.rbegin(); it != open_.rend(); ++it) {
      ParallelRegion* r = *it;
      if (r->helpers < r->helpers_wanted && !r->failed.load(std::memory_order_relaxed) &&
          r->next.load(std::memory_order_relaxed) < r->jobs)
        return r;
    }
    return nullptr;
  }

  // Runs r's jobs on this thread, counted as running.
  void work(ParallelRegion& r) {
    if (tl_depth++ == 0) running_.fetch_add(1, std::memory_order_relaxed);
    r.work();
    if (--tl_depth == 0) running_.fetch_sub(1, std::memory_order_relaxed);
  }

  // Runs r's jobs as a helper; called and returns with the lock held.
  void help(std::unique_lock<std::mutex>& lock, ParallelRegion& r, bool worker) {
    ++r.helpers;
    ++stats_.helped;
    lock.unlock();
    const auto t0 = Clock::now();
    work(r);
    const auto busy = static_cast<std::uint64_t>(ns_since(t0));
    lock.lock();
    if (worker) stats_.worker_busy_ns += busy;
    if (--r.helpers == 0) done_cv_.notify_all();
  }

  void worker() {
    std::unique_lock lock(m_);
    while (true) {
      if (ParallelRegion* r = find_open()) {
        help(lock, *r, true);
        continue;
      }
      if (stop_) return;
      const std::uint64_t seen = epoch_.load(std::memory_order_relaxed);
      lock.unlock();
      const auto t0 = Clock::now();
      for (int i = 1; epoch_.load(std::memory_order_acquire) == seen; ++i) {
        DEPRIT_PAUSE();
        if (i % 64 == 0 && ns_since(t0) > kSpinNs) break;
      }
      lock.lock();
      work_cv_.wait(lock, [&] { return stop_ || epoch_.load(std::memory_order_relaxed) != seen; });
    }
  }

  std::mutex m_;
  std::condition_variable work_cv_, done_cv_;
  std::vector<ParallelRegion*> open_;  // guarded by m_
  std::atomic<std::uint64_t> epoch_{0};  // written under m_: one more per region opened
  std::atomic<int> running_{0};          // threads inside a region's work()
  bool stop_ = false;                    // guarded by m_
  ParallelStats stats_;                  // guarded by m_
  std::vector<std::thread> workers_;
  ParallelInfo info_;
};
}  // namespace

void run_region(ParallelRegion& region) { Pool::get().run(region); }
std::size_t available_threads() { return hardware_threads() <= 1 ? 1 : Pool::get().available(); }
}  // namespace detail

const ParallelInfo& parallel_info() { return detail::Pool::get().info(); }
std::size_t hardware_threads() {
  if (const std::size_t n = detail::g_threads.load(std::memory_order_acquire)) return n;
  static const std::size_t requested = [] {
    ParallelInfo info;
    return detail::requested_threads(info);
  }();
  return requested;
}
ParallelStats parallel_stats() { return detail::Pool::get().stats(); }

namespace {
// The cost of a region as the thresholds count it: the measured wake-up of a sleeping
// worker, within bounds (on a loaded host the probe's worker may not run within its 2 ms,
// and a region costs its caller only the post, about a microsecond, when no worker comes:
// the caller then runs every job itself).
double region_cost_ns() {
  const ParallelInfo& info = parallel_info();
  return std::clamp(info.wake_ns, 5e3, 50e3);
}
}  // namespace

bool parallel_pays(double work_ns) {
  // A second thread saves at most half the work and costs a region, its accumulators and
  // their merge: worth it when the work is many regions' cost.
  return parallel_info().threads > 1 && work_ns > 20 * region_cost_ns();
}

double host_speed() {
  const ParallelInfo& info = parallel_info();
  return info.probe_ns > 0 ? std::clamp(info.probe_ns / detail::kReferenceProbeNs, 0.25, 4.0) : 1.0;
}

std::size_t parallel_min_units(double reference_ns_per_unit) {
  if (parallel_info().threads <= 1) return SIZE_MAX;
  const double ns = reference_ns_per_unit * host_speed();
  return static_cast<std::size_t>(20 * region_cost_ns() / ns) + 1;
}

}  // namespace deprit
