/// \file sweep_design.hpp
/// \brief The design of a sweep: which values each run gets, and the order the runs are run
///        and reported in. A grid (GridPlan: the Cartesian product of --vary axes) times N
///        Monte-Carlo samples (sampling::SamplePlan of --sample); run r = g N + s is grid point g
///        with sample s. Each value reaches its path by =, *= or += (override_op.hpp) from the
///        scenario's value there. A shard K/N runs the runs r with r % N = K - 1.
///
/// The paths are names here: io/sweep_plan.hpp binds them to a scenario document and turns a
/// point into a Scenario; io/sweep_csv.hpp writes the rows. Writes no files.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "acuav/scenario/override_op.hpp"
#include "acuav/scenario/parallel_for.hpp"
#include "acuav/scenario/sampling.hpp"
#include "acuav/scenario/sweep.hpp"

namespace acuav {

constexpr std::size_t kSweepMaxRuns = 1'000'000'000;       ///< grid points in all
constexpr std::size_t kSweepMaxRowsInMemory = 10'000'000;  ///< rows one process holds (a shard, a merge)
constexpr std::size_t kSweepMaxSamples = 10'000'000;       ///< Monte-Carlo samples (--runs)

/// The Monte-Carlo part of a sweep; no sampled parameter: one "sample" with no values.
struct SweepSampling {
  sampling::SamplePlan plan;
  std::vector<OverrideOp> ops;  ///< one per parameter: how a draw becomes the value at PATH
  std::vector<double> base;     ///< the scenario's value at each path (for *= and +=)

  bool active() const { return !plan.params.empty(); }
  /// Runs per grid point.
  std::size_t perPoint() const { return active() ? plan.samples : 1; }
  /// The values of sample `s` at the paths (the draws through *= and +=).
  std::vector<double> point(std::size_t s) const {
    std::vector<double> v = plan.point(s);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = applyOverrideOp(ops[k], base[k], v[k]);
    return v;
  }
};

/// What every run of a sweep gets: the grid's values, then the sampled ones.
struct SweepDesign {
  GridPlan grid;
  std::vector<OverrideOp> ops;  ///< one per grid axis: =, *= or +=
  std::vector<double> bases;    ///< one per grid axis: the scenario's value (*=, +=)
  SweepSampling sampling;
  std::size_t runs = 1;         ///< grid points times samples per point

  /// The canonical paths, one per value of a point: the grid axes', then the sampled ones.
  std::vector<std::string> paths() const {
    std::vector<std::string> p;
    for (const SweepAxis& ax : grid.axes) p.push_back(ax.path);
    for (const sampling::SampledParameter& s : sampling.plan.params) p.push_back(s.path);
    return p;
  }

  /// The values of grid point `g` at the paths (the listed values through =, *= or +=).
  std::vector<double> gridPoint(std::size_t g) const {
    std::vector<double> v = grid.point(g);
    for (std::size_t a = 0; a < v.size(); ++a) v[a] = applyOverrideOp(ops[a], bases[a], v[a]);
    return v;
  }

  /// The values of run `index` = g N + s: grid point g with sample s of the N per point.
  std::vector<double> point(std::size_t index) const {
    const std::size_t per = sampling.perPoint();
    std::vector<double> v = gridPoint(index / per);
    if (sampling.active()) {
      const std::vector<double> drawn = sampling.point(index % per);
      v.insert(v.end(), drawn.begin(), drawn.end());
    }
    return v;
  }
};

/// The K-th of N round-robin slices of a sweep (1 <= K <= N): the runs K - 1, K - 1 + N, ...
struct SweepShard {
  std::size_t k = 1, n = 1;

  /// How many of `runs` runs the slice has.
  std::size_t count(std::size_t runs) const { return k - 1 < runs ? (runs - k) / n + 1 : 0; }
  /// The run index of the slice's j-th run.
  std::size_t index(std::size_t j) const { return k - 1 + j * n; }
};

/// The threads for `count` runs when `requested` are asked for (0: one per core): at least 1,
/// at most `count`.
inline unsigned sweepThreads(unsigned requested, std::size_t count) {
  const unsigned wanted = requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(wanted, count)));
}

/// Runs handed to the threads at a time, per thread: their rows are emitted, in run order,
/// before the next are run, so memory does not grow with the number of runs.
constexpr std::size_t kSweepChunkPerJob = 256;

/// Runs the `count` runs of `shard` on `jobs` threads (parallelFor()), a chunk at a time:
/// row = make(index) on any thread, then emit(std::move(row)) on the calling thread in run
/// order, so that the emitted sequence is the same for every `jobs`. `tick()` runs on the calling
/// thread after each of its runs (progress). An exception of make() stops the sweep: the one of
/// the smallest run that threw is rethrown (the same for every `jobs`).
template <typename Row, typename Make, typename Emit, typename Tick>
void runSweepShard(std::size_t count, SweepShard shard, unsigned jobs, Make&& make, Emit&& emit, Tick&& tick) {
  const std::size_t chunk = kSweepChunkPerJob * jobs;
  std::vector<Row> rows(std::min(chunk, count));
  for (std::size_t from = 0; from < count; from += chunk) {
    const std::size_t n = std::min(chunk, count - from);
    parallelFor(n, jobs, [&](std::size_t k) { rows[k] = make(shard.index(from + k)); }, tick);
    for (std::size_t k = 0; k < n; ++k) emit(std::move(rows[k]));
  }
}

}  // namespace acuav
