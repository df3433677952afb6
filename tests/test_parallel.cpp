// parallel_for: every job runs once, whatever the number of threads; a failure stops the
// queue and rethrows the exception of the lowest-numbered failed job.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "deprit/kernel/parallel.hpp"

namespace {
using deprit::parallel_for;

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
  parallel_for(5, 1, [&](std::size_t k) { order.push_back(k); });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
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
}  // namespace
