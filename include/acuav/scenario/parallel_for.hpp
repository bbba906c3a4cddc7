/// \file parallel_for.hpp
/// \brief A deterministic parallel loop: body(k) for k = 0 .. count-1 on a few threads, each k
///        exactly once, in increasing order of hand-out; results stored by k give the same bytes
///        for every number of threads. Needs the standard library only.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace acuav {

/// Runs body(k) for k = 0 .. count-1 on `jobs` threads (the calling thread is one of them),
/// each k exactly once, handed out in increasing order. When body throws, no further k is
/// handed out; the exception of the smallest k that threw is rethrown (every smaller k was
/// handed out before it, so this is the same k for every number of threads). `tick()` runs on
/// the calling thread after each of its items (progress reports).
template <typename Body, typename Tick>
void parallelFor(std::size_t count, unsigned jobs, Body&& body, Tick&& tick) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::size_t failed_k = std::numeric_limits<std::size_t>::max();
  std::exception_ptr failure;
  auto work = [&](bool main_thread) {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= count || stop.load()) return;
      try {
        body(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (k < failed_k) failed_k = k, failure = std::current_exception();
        stop = true;
      }
      if (main_thread) tick();
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < jobs; ++t) threads.emplace_back(work, false);
  work(true);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// parallelFor() without progress.
template <typename Body>
void parallelFor(std::size_t count, unsigned jobs, Body&& body) {
  parallelFor(count, jobs, std::forward<Body>(body), [] {});
}

}  // namespace acuav
