/// \file sweep_sample.hpp
/// \brief The Monte-Carlo part of `acuav sweep`: `--sample PATH=SPEC` (repeatable), `--runs N`
///        and `--seed S` make a sampling::SamplePlan; with a grid (`--vary`) every grid point
///        gets the same N samples, run r = g N + s (docs/cli.md, "Sampling").
///        `PATH=SPEC` sets the value to the draw, `PATH*=SPEC` to the scenario's value times the
///        draw (relative uncertainty), `PATH+=SPEC` to the scenario's value plus the draw
///        (io/scenario_override.hpp, the same rule as --vary).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "acuav/io/json_path.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/scenario/sampling.hpp"
#include "acuav/scenario/scenario.hpp"
#include "acuav/state.hpp"
#include "command.hpp"
#include "sweep_plan.hpp"

namespace acuav::cli {

constexpr std::size_t kSweepMaxSamples = 10'000'000;  ///< --runs

/// What `--sample`, `--runs` and `--seed` give; no --sample: one "sample" with no parameters.
struct SweepSampling {
  sampling::SamplePlan plan;
  std::vector<io::OverrideOp> ops;  ///< one per parameter: how a draw becomes the value at PATH
  std::vector<double> base;   ///< the scenario's value at each path (for *= and +=)

  bool active() const { return !plan.params.empty(); }
  /// Runs per grid point.
  std::size_t perPoint() const { return active() ? plan.samples : 1; }
  /// The words of the sweep's first line: " sample=PATH=SPEC ... samples=N seed=S" (none
  /// without --sample), so shards of different plans do not merge.
  std::string describe() const {
    if (!active()) return {};
    std::string d;
    for (std::size_t k = 0; k < plan.params.size(); ++k)
      d += " sample=" + plan.params[k].path + io::overrideOpText(ops[k]) + plan.params[k].dist.text;
    return d + " samples=" + std::to_string(plan.samples) + " seed=" + std::to_string(plan.seed);
  }
  /// The values of sample `s` at the paths (the draws through *= and +=).
  std::vector<double> point(std::size_t s) const {
    std::vector<double> v = plan.point(s);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = io::applyOverrideOp(ops[k], base[k], v[k]);
    return v;
  }
};

/// A whole number 0 ... 2^64 - 1 for --seed.
inline std::uint64_t parseSweepSeed(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 20 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  std::uint64_t v = 0;
  bool overflow = false;
  for (char c : digits ? text : std::string()) {
    const auto d = static_cast<std::uint64_t>(c - '0');
    overflow = overflow || v > (UINT64_MAX - d) / 10;
    v = v * 10 + d;
  }
  if (!digits || overflow)
    throw UsageError("--seed: expected a whole number from 0 to 18446744073709551615, got '" + text + "'");
  return v;
}

/// Builds the plan from the options. `resolve(flag, path, need_value)` checks PATH against the
/// scenario and returns {its canonical form, the number there (when need_value: *= and +=
/// need one)}; it throws UsageError naming `flag`. `varied` holds the canonical --vary paths,
/// which a --sample must not repeat.
/// \throws UsageError naming the option and the spec.
template <typename Resolve>
SweepSampling parseSweepSampling(const std::vector<std::string>& samples, const std::string& runs,
                                 const std::string& seed, const std::vector<std::string>& varied, Resolve&& resolve) {
  SweepSampling out;
  if (samples.empty()) {
    if (!runs.empty()) throw UsageError("--runs " + runs + ": no --sample PATH=SPEC to draw");
    if (!seed.empty()) throw UsageError("--seed " + seed + ": no --sample PATH=SPEC to draw");
    return out;
  }
  if (runs.empty()) throw UsageError("--sample: give the number of samples with --runs N");
  {
    const bool digits = runs.size() <= 9 && std::all_of(runs.begin(), runs.end(), [](char c) { return c >= '0' && c <= '9'; });
    const unsigned long long n = digits && !runs.empty() ? std::stoull(runs) : 0;
    if (n < 1 || n > kSweepMaxSamples)
      throw UsageError("--runs: expected a whole number from 1 to " + std::to_string(kSweepMaxSamples) + ", got '" + runs + "'");
    out.plan.samples = static_cast<std::size_t>(n);
  }
  out.plan.seed = seed.empty() ? 0 : parseSweepSeed(seed);
  for (const std::string& arg : samples) {
    const std::string flag = "--sample '" + arg + "'";
    const std::optional<io::OverrideText> t = io::splitOverride(arg);
    if (!t) throw UsageError(flag + ": expected PATH=SPEC, PATH*=SPEC or PATH+=SPEC, e.g. params.m1*=uniform(0.9,1.1)");
    const io::OverrideOp op = t->op;
    sampling::SampledParameter p;
    const auto [path, value] = resolve(flag, t->path, op != io::OverrideOp::kSet);
    p.path = path;
    try {
      p.dist = sampling::parseDistribution(t->value);
    } catch (const InvalidInputError& e) {
      throw UsageError(flag + ": " + e.what());
    }
    if (std::find(varied.begin(), varied.end(), p.path) != varied.end())
      throw UsageError(flag + ": the path '" + p.path + "' is also a --vary axis");
    for (const sampling::SampledParameter& other : out.plan.params)
      if (other.path == p.path) throw UsageError(flag + ": the path '" + p.path + "' is sampled twice");
    out.plan.params.push_back(std::move(p));
    out.ops.push_back(op);
    out.base.push_back(value);
  }
  return out;
}

/// The --sample parameters of `plan`'s scenario: resolves every PATH like --vary does (the rule
/// of io/scenario_override.hpp: params.NAME the plant only, controller.params.NAME the
/// controller's model, model.NAME both), appends the paths to plan.paths after the grid's, and
/// multiplies plan.runs by --runs. The value at PATH that *= and += start from is
/// scenarioValueAt(). A key the file lacks is accepted when the scenario takes it. Needs
/// plan.full. \throws UsageError naming the option.
inline SweepSampling addSweepSamples(SweepPlan& plan, const std::vector<std::string>& samples, const std::string& runs,
                                     const std::string& seed) {
  std::vector<std::string> varied;
  for (const SweepAxis& ax : plan.grid.axes) varied.push_back(ax.path);
  std::vector<io::OverridePath> found;
  SweepSampling out = parseSweepSampling(
      samples, runs, seed, varied, [&](const std::string& flag, const std::string& text, bool need_value) {
        io::OverridePath p = resolveScenarioPath(flag, plan.source, text, /*any_type=*/false);
        const double value = need_value || p.exists ? scenarioValueAt(plan, p, flag) : 0.0;
        found.push_back(p);
        return std::pair<std::string, double>(p.canonical, value);
      });
  if (!out.active()) return out;
  const std::vector<double> first = out.point(0);
  for (std::size_t k = 0; k < found.size(); ++k) requireScenarioTakes(plan, found[k], first[k], "--sample '" + samples[k] + "'");
  plan.paths.insert(plan.paths.end(), found.begin(), found.end());
  if (plan.runs > kSweepMaxRuns / out.perPoint()) throw UsageError("--runs: the sweep has more than 1e9 runs");
  plan.runs *= out.perPoint();
  return out;
}

}  // namespace acuav::cli
