/// \file sweep_plan.hpp
/// \brief The plan of `acuav sweep`: the scenario document read once, and the grid of its
///        `--vary PATH=SPEC` axes (paths of io/json_path.hpp: scenario keys, the plant's
///        "params.NAME", the controller's "controller.params.NAME", gains, targets, ...). A run
///        index maps to a point (scenario/sweep.hpp GridPlan) and the point to a Scenario.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/io/json_path.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/sweep.hpp"
#include "common.hpp"
#include "scenario_source.hpp"

namespace acuav::cli {

constexpr std::size_t kSweepMaxRuns = 1'000'000'000;       ///< grid points in all
constexpr std::size_t kSweepMaxRowsInMemory = 10'000'000;  ///< rows one process holds (a shard, a merge)

/// A whole number in [lo, hi]; `what` names it in the message.
inline std::size_t parseCount(const std::string& what, const std::string& text, std::size_t lo, std::size_t hi) {
  const bool digits = !text.empty() && text.size() <= 10 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const unsigned long long v = digits ? std::stoull(text) : 0;
  if (!digits || v < lo || v > hi)
    throw UsageError(what + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'");
  return static_cast<std::size_t>(v);
}

/// SPEC: "a:b:n" (n values from a to b, both ends included) or "v1,v2,...".
inline void parseSweepSpec(const std::string& flag, const std::string& spec, SweepAxis& axis) {
  std::vector<std::string> parts;
  const bool range = spec.find(':') != std::string::npos;
  std::stringstream ss(spec);
  for (std::string p; std::getline(ss, p, range ? ':' : ',');) parts.push_back(p);
  if (spec.empty() || spec.back() == (range ? ':' : ',')) parts.emplace_back();
  if (range) {
    if (parts.size() != 3)
      throw UsageError(flag + ": expected SPEC a:b:n (n values from a to b) or v1,v2,..., got '" + spec + "'");
    const double a = parseFiniteNumber(flag + ": a of a:b:n", parts[0]);
    const double b = parseFiniteNumber(flag + ": b of a:b:n", parts[1]);
    const std::size_t n = parseCount(flag + ": n of a:b:n", parts[2], 1, kSweepMaxRowsInMemory);
    if (n == 1 && a != b) throw UsageError(flag + ": a:b:1 gives one value, so a and b must be equal; got '" + spec + "'");
    for (std::size_t k = 0; k < n; ++k)
      axis.values.push_back(k + 1 == n ? b : a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1));
    axis.spec = io::formatNumber(a) + ":" + io::formatNumber(b) + ":" + std::to_string(n);
  } else {
    if (parts.size() > kSweepMaxRowsInMemory) throw UsageError(flag + ": more than 1e7 values");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      axis.values.push_back(parseFiniteNumber(flag + ": value " + std::to_string(k + 1), parts[k]));
      axis.spec += (k ? "," : "") + io::formatNumber(axis.values.back());
    }
  }
}

/// Everything a run needs; shared read-only by the threads.
struct SweepPlan {
  ScenarioSource source;                 ///< the document, params materialized for the paths
  std::vector<io::JsonPath> paths;       ///< one per axis
  GridPlan grid;
  std::optional<double> t_end;           ///< --t-end
  std::size_t runs = 1;

  /// The scenario of one point. \throws what the loader throws (the caller names the run).
  Scenario scenarioAt(const std::vector<double>& point) const {
    nlohmann::json j = source.doc;
    for (std::size_t a = 0; a < point.size(); ++a) io::assignNumber(j, paths[a], point[a]);
    Scenario s = io::scenarioFromJson(j, source.path, source.base_dir);
    if (t_end) {
      if (*t_end < s.t0)
        throw UsageError("--t-end: expected a time >= t0 = " + io::formatNumber(s.t0) + " s, got " + io::formatNumber(*t_end));
      s.t_end = *t_end;
    }
    validateScenario(s);
    return s;
  }
};

/// Adds one `--vary PATH=SPEC` axis to the plan. A path to a key the file does not have is
/// accepted when the scenario with that key (at the first value) loads; otherwise the message
/// says which key is missing and what the loader says.
/// \throws UsageError naming the flag.
inline void addSweepAxis(SweepPlan& plan, const std::string& arg) {
  const std::string flag = "--vary '" + arg + "'";
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos) throw UsageError(flag + ": expected PATH=SPEC, e.g. torques.T1c3.points[1][1]=0:1e-4:200");
  const io::JsonPath p = resolveScenarioPath(flag, plan.source, arg.substr(0, eq), /*any_type=*/false);
  SweepAxis axis;
  axis.path = p.canonical;
  parseSweepSpec(flag, arg.substr(eq + 1), axis);
  for (const SweepAxis& other : plan.grid.axes)
    if (other.path == axis.path) throw UsageError(flag + ": the path '" + axis.path + "' is varied twice");
  if (!p.exists) {
    nlohmann::json j = plan.source.doc;
    io::assignNumber(j, p, axis.values.front());
    try {
      (void)io::scenarioFromJson(j, plan.source.path, plan.source.base_dir);
    } catch (const std::exception& e) {
      throw UsageError(flag + ": path '" + p.text + "': " + p.missing + ", and the scenario does not take it: " + e.what());
    }
  }
  const std::size_t n = axis.values.size();
  if (plan.runs > kSweepMaxRuns / n) throw UsageError("--vary: the grid has more than 1e9 points");
  plan.runs *= n;
  plan.paths.push_back(p);
  plan.grid.axes.push_back(std::move(axis));
}

/// 64-bit FNV-1a, to tell the scenario files of two shards apart.
inline std::string sweepDigest(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace acuav::cli
