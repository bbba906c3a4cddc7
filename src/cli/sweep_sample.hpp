/// \file sweep_sample.hpp
/// \brief The Monte-Carlo part of `acuav sweep`: `--sample PATH=SPEC` (repeatable), `--runs N`
///        and `--seed S` make a sampling::SamplePlan; with a grid (`--vary`) every grid point
///        gets the same N samples, run r = g N + s (docs/cli.md, "Sampling").
///        `PATH=SPEC` sets the value to the draw, `PATH*=SPEC` to the scenario's value times the
///        draw (relative uncertainty), `PATH+=SPEC` to the scenario's value plus the draw.
#pragma once

#include <algorithm>
#include <cstdint>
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

/// How a draw becomes the value at PATH.
enum class SampleOp { kSet, kScale, kAdd };

/// What `--sample`, `--runs` and `--seed` give; no --sample: one "sample" with no parameters.
struct SweepSampling {
  sampling::SamplePlan plan;
  std::vector<SampleOp> ops;  ///< one per parameter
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
      d += " sample=" + plan.params[k].path + (ops[k] == SampleOp::kScale ? "*=" : ops[k] == SampleOp::kAdd ? "+=" : "=") +
           plan.params[k].dist.text;
    return d + " samples=" + std::to_string(plan.samples) + " seed=" + std::to_string(plan.seed);
  }
  /// The values of sample `s` at the paths (the draws through *= and +=).
  std::vector<double> point(std::size_t s) const {
    std::vector<double> v = plan.point(s);
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = ops[k] == SampleOp::kScale ? base[k] * v[k] : ops[k] == SampleOp::kAdd ? base[k] + v[k] : v[k];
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
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError(flag + ": expected PATH=SPEC, PATH*=SPEC or PATH+=SPEC, e.g. params.m1*=uniform(0.9,1.1)");
    const char mark = arg[eq - 1];
    const SampleOp op = mark == '*' ? SampleOp::kScale : mark == '+' ? SampleOp::kAdd : SampleOp::kSet;
    sampling::SampledParameter p;
    const auto [path, value] = resolve(flag, arg.substr(0, op == SampleOp::kSet ? eq : eq - 1), op != SampleOp::kSet);
    p.path = path;
    try {
      p.dist = sampling::parseDistribution(arg.substr(eq + 1));
    } catch (const std::invalid_argument& e) {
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

/// The --sample parameters of `plan`'s scenario (`base` is its loaded form): resolves every
/// PATH like --vary does (paths into "params" and "controller.params" reach every parameter),
/// appends the paths to plan.paths after the grid's, and multiplies plan.runs by --runs. The
/// value at PATH that *= and += start from is the file's, else the loaded model's (a parameter
/// the file leaves at Table 6.1). A key the file lacks is accepted when the scenario takes it.
/// \throws UsageError naming the option.
inline SweepSampling addSweepSamples(SweepPlan& plan, const Scenario& base, const std::vector<std::string>& samples,
                                     const std::string& runs, const std::string& seed) {
  std::vector<std::string> varied;
  for (const SweepAxis& ax : plan.grid.axes) varied.push_back(ax.path);
  // A sampled plant parameter changes the plant only: a controller without a model of its own
  // (which would follow the plant's "params") first gets a copy of the file's, nominal, one.
  nlohmann::json& doc = plan.source.doc;
  const bool plant = std::any_of(samples.begin(), samples.end(), [](const std::string& s) {
    return s.rfind("params.", 0) == 0 || s.rfind("params[", 0) == 0;
  });
  if (plant && base.controller && doc.is_object() && doc.contains("controller") && doc["controller"].is_object() &&
      !doc["controller"].contains("params")) {
    try {
      io::materializeParams(doc, "controller.params.", plan.source.base_dir);
    } catch (const std::exception& e) {
      throw UsageError(std::string("--sample: ") + e.what());
    }
  }
  // The document with every parameter and initial coordinate written out, for the values that
  // *= and += start from (a parameter the file leaves at Table 6.1, a hover start's x).
  nlohmann::json full = doc;
  if (full.is_object()) {
    full["params"] = io::toJson(base.model);
    if (base.controller && full.contains("controller") && full["controller"].is_object())
      full["controller"]["params"] = io::toJson(base.controller->model ? *base.controller->model : base.model);
    nlohmann::json& ini = full["initial"];
    if (ini.is_null()) ini = nlohmann::json::object();
    if (ini.is_object()) {
      for (const char* key : {"q", "qd"}) {
        if (ini.contains(key) && !ini[key].is_object()) continue;  // an array: its own values
        const bool rates = key[1] == 'd';
        const VecQ<double>& v = rates ? base.qd0 : base.q0;
        for (int i = 0; i < kNq; ++i) {
          const std::string name = kCoordNames[static_cast<std::size_t>(i)];
          for (const std::string& k : rates ? std::vector<std::string>{name, name + "_dot"} : std::vector<std::string>{name})
            if (!ini[key].contains(k)) ini[key][k] = v[i];
        }
      }
    }
  }
  std::vector<io::JsonPath> found;
  SweepSampling out = parseSweepSampling(
      samples, runs, seed, varied, [&](const std::string& flag, const std::string& text, bool need_value) {
        io::JsonPath p = resolveScenarioPath(flag, plan.source, text, /*any_type=*/false);
        double value = 0;
        if (p.exists) {
          value = plan.source.doc[p.pointer].get<double>();
        } else if (need_value) {
          if (!full.contains(p.pointer) || !full[p.pointer].is_number())
            throw UsageError(flag + ": path '" + text + "': " + p.missing + "; *= and += need a number there");
          value = full[p.pointer].get<double>();
        }
        found.push_back(p);
        return std::pair<std::string, double>(p.canonical, value);
      });
  if (!out.active()) return out;
  const std::vector<double> first = out.point(0);
  for (std::size_t k = 0; k < found.size(); ++k) {
    if (found[k].exists) continue;
    nlohmann::json j = plan.source.doc;
    io::assignNumber(j, found[k], first[k]);
    try {
      (void)io::scenarioFromJson(j, plan.source.path, plan.source.base_dir);
    } catch (const std::exception& e) {
      throw UsageError("--sample '" + samples[k] + "': path '" + found[k].text + "': " + found[k].missing +
                       ", and the scenario does not take it: " + e.what());
    }
  }
  plan.paths.insert(plan.paths.end(), found.begin(), found.end());
  if (plan.runs > kSweepMaxRuns / out.perPoint()) throw UsageError("--runs: the sweep has more than 1e9 runs");
  plan.runs *= out.perPoint();
  return out;
}

}  // namespace acuav::cli
