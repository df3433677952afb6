// Independent jobs on the machine's cores: the large products of the kernel, the diagonals
// of Deprit's triangle and the transformation triangles of a theory. Every result is exact
// and stored in a place fixed by its job, so nothing depends on the scheduling.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace deprit {

// The cores to use (at most 8).
inline std::size_t hardware_threads() {
  return std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
}

// Runs job(k) for k = 0 … jobs − 1 on up to `threads` threads, the caller's among them, each
// taking the next job as it frees up. After a job throws no new job starts; once all have
// stopped, the exception of the lowest-numbered failed job is rethrown.
template <class Job>
void parallel_for(std::size_t jobs, std::size_t threads, Job&& job) {
  std::vector<std::exception_ptr> errors(jobs);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (std::size_t k; !failed && (k = next++) < jobs;) {
      try {
        job(k);
      } catch (...) {
        errors[k] = std::current_exception();
        failed = true;
      }
    }
  };
  {
    std::vector<std::jthread> workers;
    for (std::size_t t = 1; t < std::min(threads, jobs); ++t) workers.emplace_back(work);
    work();
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace deprit
