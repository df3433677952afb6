// parallel_for: every job runs once, whatever the number of threads; a failure stops the
// queue and rethrows the exception of the lowest-numbered failed job. The pool behind it is
// started once: repeated and nested regions share its threads and never multiply them.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "deprit/kernel/parallel.hpp"

namespace {
using deprit::hardware_threads;
using deprit::parallel_for;

// Four threads whatever the host (the start-up probe may find that two threads do not pay on
// a busy machine): the pool's sharing is what is tested. DEPRIT_THREADS set by the caller wins.
const bool kForced = [] {
  setenv("DEPRIT_THREADS", "4", 0);
  return true;
}();

// The threads seen running jobs, and the most running at once.
struct Census {
  std::mutex m;
  std::set<std::thread::id> ids;
  std::atomic<int> running{0}, most{0};
  void enter() {
    const int now = ++running;
    for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
    }
    std::lock_guard lock(m);
    ids.insert(std::this_thread::get_id());
  }
  void leave() { --running; }
  static void spin() {  // long enough for the other threads to join
    volatile unsigned x = 0;
    for (unsigned i = 0; i < 20000; ++i) x = x + i;
  }
};

TEST(Parallel, EveryJobRunsOnceOnAnyNumberOfThreads) {
  for (std::size_t threads : {1u, 2u, 3u, 8u, 64u})
    for (std::size_t jobs : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<std::atomic<int>> runs(jobs);
      parallel_for(jobs, threads, [&](std::size_t k) { ++runs[k]; });
      for (std::size_t k = 0; k < jobs; ++k) ASSERT_EQ(runs[k].load(), 1) << threads << " threads, job " << k;
    }
}

TEST(Parallel, OneThreadRunsTheJobsInOrderOnTheCaller) {
  std::vector<std::size_t> order;
  const auto caller = std::this_thread::get_id();
  bool on_caller = true;
  parallel_for(5, 1, [&](std::size_t k) {
    order.push_back(k);
    on_caller = on_caller && std::this_thread::get_id() == caller;
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(on_caller);
}

TEST(Parallel, ThePoolStartsOnceAndIsReused) {
  EXPECT_GE(hardware_threads(), 1u);
  EXPECT_LE(hardware_threads(), 64u);
  EXPECT_EQ(hardware_threads(), deprit::parallel_info().threads);
  // Many regions one after the other: the same threads every time, not new ones per call
  // (the old parallel_for started a std::jthread per worker per call).
  Census census;
  for (int call = 0; call < 200; ++call)
    parallel_for(4, 64, [&](std::size_t) {
      census.enter();
      Census::spin();
      census.leave();
    });
  EXPECT_LE(census.ids.size(), hardware_threads());
  EXPECT_LE(static_cast<std::size_t>(census.most.load()), hardware_threads());
  if (hardware_threads() > 1) {
    EXPECT_GT(deprit::parallel_stats().regions, 0u);
  }
}

TEST(Parallel, NestedRegionsShareThePoolAndDoNotMultiplyThreads) {
  // Three levels, each asking for 64 threads: with a std::jthread per worker per call this
  // ran up to 64³ threads; on the pool, never more than hardware_threads() at once, and
  // never other threads than the pool's and the caller.
  Census census;
  std::vector<std::atomic<int>> runs(8 * 8 * 8);
  parallel_for(8, 64, [&](std::size_t i) {
    parallel_for(8, 64, [&](std::size_t j) {
      parallel_for(8, 64, [&](std::size_t k) {
        census.enter();
        Census::spin();
        ++runs[(i * 8 + j) * 8 + k];
        census.leave();
      });
    });
  });
  for (std::size_t n = 0; n < runs.size(); ++n) ASSERT_EQ(runs[n].load(), 1) << n;
  EXPECT_LE(census.ids.size(), hardware_threads());
  EXPECT_LE(static_cast<std::size_t>(census.most.load()), hardware_threads());
}

TEST(Parallel, RegionsFromSeveralCallerThreadsShareThePool) {
  // Two threads of the user's, each running nested regions: the jobs run on those two and
  // the pool's workers only.
  Census census;
  std::atomic<int> total{0};
  {
    std::vector<std::jthread> users;
    for (int u = 0; u < 2; ++u)
      users.emplace_back([&] {
        for (int call = 0; call < 20; ++call)
          parallel_for(4, 64, [&](std::size_t) {
            parallel_for(4, 64, [&](std::size_t) {
              census.enter();
              Census::spin();
              ++total;
              census.leave();
            });
          });
      });
  }
  EXPECT_EQ(total.load(), 2 * 20 * 4 * 4);
  EXPECT_LE(census.ids.size(), hardware_threads() + 1);  // the pool's workers and both users
}

TEST(Parallel, ResultsStoredByJobDoNotDependOnTheThreads) {
  auto run = [](std::size_t threads) {
    std::vector<std::uint64_t> out(300);
    parallel_for(out.size(), threads, [&](std::size_t k) {
      std::vector<std::uint64_t> inner(16);
      parallel_for(inner.size(), threads, [&](std::size_t j) { inner[j] = (k + 1) * 1000003u ^ (j * 7919u); });
      for (auto v : inner) out[k] = out[k] * 31 + v;
    });
    return out;
  };
  const auto serial = run(1);
  for (int trial = 0; trial < 5; ++trial) EXPECT_EQ(run(64), serial);
}

TEST(Parallel, TheLowestFailedJobsExceptionIsRethrown) {
  // On one thread the queue stops at the first failure: job 3 throws, 4… never start.
  std::vector<int> ran(10, 0);
  try {
    parallel_for(10, 1, [&](std::size_t k) {
      ran[k] = 1;
      if (k == 3 || k == 6) throw std::runtime_error("job " + std::to_string(k));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 3");
  }
  EXPECT_EQ(ran, (std::vector<int>{1, 1, 1, 1, 0, 0, 0, 0, 0, 0}));
  // On several threads jobs already started finish; the lowest failure is reported.
  for (int trial = 0; trial < 20; ++trial)
    EXPECT_THROW(parallel_for(50, 4,
                              [&](std::size_t k) {
                                if (k % 7 == 2) throw std::invalid_argument(std::to_string(k));
                              }),
                 std::invalid_argument);
  try {
    parallel_for(2, 2, [](std::size_t k) { throw std::runtime_error("job " + std::to_string(k)); });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    // Job 1 may not have started if job 0 failed first; job 0 always runs and is the lowest.
    EXPECT_STREQ(e.what(), "job 0");
  }
}

TEST(Parallel, ExceptionsOfNestedRegionsPropagateToTheOuterCaller) {
  for (int trial = 0; trial < 10; ++trial) {
    std::atomic<int> finished{0};
    try {
      parallel_for(6, 64, [&](std::size_t i) {
        parallel_for(6, 64, [&](std::size_t j) {
          if (i == 2 && j == 4) throw std::runtime_error("inner 2.4");
          Census::spin();
        });
        ++finished;
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "inner 2.4");
    }
    EXPECT_LE(finished.load(), 5);
  }
  // And the pool still works afterwards.
  std::atomic<int> runs{0};
  parallel_for(100, 64, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 100);
}
}  // namespace
