/// \file sweep_plan.hpp
/// \brief A sweep bound to a scenario document (`acuav sweep`, `acuav.sweep()`): the document
///        read once, the axes of `--vary PATH=SPEC` and the parameters of `--sample PATH=DIST`
///        resolved against it (paths of json_path.hpp by the rule of scenario_override.hpp:
///        scenario keys, the plant's "params.NAME", the controller's "controller.params.NAME",
///        both as "model.NAME", gains, targets, ...), and a run index turned into its point
///        (scenario/sweep_design.hpp) and the point into a Scenario. Writes no files; the rows
///        are sweep_csv.hpp's. Link `acuav::io`.
///
/// Errors are InvalidInputError with one line that names the option (`flag`, e.g.
/// "--vary 'params.m1=0:1:3'"), what was expected and what came.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/json_path.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/scenario_override.hpp"
#include "acuav/io/scenario_source.hpp"
#include "acuav/scenario/sweep.hpp"
#include "acuav/scenario/sweep_design.hpp"
#include "acuav/state.hpp"

namespace acuav::io {

/// The names of a sweep's options in its messages: the CLI's flags, or Python's arguments.
struct SweepOptionNames {
  std::string vary = "--vary", sample = "--sample", runs = "--runs", seed = "--seed", t_end = "--t-end";
};

/// A whole number in [lo, hi] given as text; `what` names it in the message.
/// \throws InvalidInputError "<what>: expected a whole number from lo to hi, got 'x'".
inline std::size_t parseSweepCount(const std::string& what, const std::string& text, std::size_t lo, std::size_t hi) {
  const bool digits = !text.empty() && text.size() <= 10 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const unsigned long long v = digits ? std::stoull(text) : 0;
  if (!digits || v < lo || v > hi)
    throw InvalidInputError(what + ": expected a whole number from " + std::to_string(lo) + " to " +
                                std::to_string(hi) + ", got '" + text + "'");
  return static_cast<std::size_t>(v);
}

/// SPEC of one grid axis: "a:b:n" (n values from a to b, both ends included; evaluated on
/// demand, no array) or "v1,v2,...". Sets axis.values or axis.a, b, n, and axis.spec (the
/// canonical text, 17 significant digits); `flag` names the option in the messages.
/// \throws InvalidInputError.
inline void parseSweepSpec(const std::string& flag, const std::string& spec, SweepAxis& axis) {
  std::vector<std::string> parts;
  const bool range = spec.find(':') != std::string::npos;
  std::stringstream ss(spec);
  for (std::string p; std::getline(ss, p, range ? ':' : ',');) parts.push_back(p);
  if (spec.empty() || spec.back() == (range ? ':' : ',')) parts.emplace_back();
  if (range) {
    if (parts.size() != 3)
      throw InvalidInputError(flag + ": expected SPEC a:b:n (n values from a to b) or v1,v2,..., got '" + spec + "'");
    axis.a = parseFiniteNumber(flag + ": a of a:b:n", parts[0]);
    axis.b = parseFiniteNumber(flag + ": b of a:b:n", parts[1]);
    axis.n = parseSweepCount(flag + ": n of a:b:n", parts[2], 1, kSweepMaxRuns);
    if (axis.n == 1 && axis.a != axis.b)
      throw InvalidInputError(flag + ": a:b:1 gives one value, so a and b must be equal; got '" + spec + "'");
    axis.spec = formatNumber(axis.a) + ":" + formatNumber(axis.b) + ":" + std::to_string(axis.n);
  } else {
    if (parts.size() > kSweepMaxRowsInMemory) throw InvalidInputError(flag + ": more than 1e7 values");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      axis.values.push_back(parseFiniteNumber(flag + ": value " + std::to_string(k + 1), parts[k]));
      axis.spec += (k ? "," : "") + formatNumber(axis.values.back());
    }
  }
}

/// A whole number 0 ... 2^64 - 1 given as text (the sampler's seed); `what` names it.
/// \throws InvalidInputError.
inline std::uint64_t parseSweepSeed(const std::string& what, const std::string& text) {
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
    throw InvalidInputError(what + ": expected a whole number from 0 to 18446744073709551615, got '" + text + "'");
  return v;
}

/// The scenario document with every parameter and initial coordinate written out (the loaded
/// `base`'s values where the file leaves them out: Table 6.1, a hover start's x), for the values
/// that PATH*= and PATH+= start from.
inline nlohmann::json writtenOutDocument(const nlohmann::json& doc, const Scenario& base) {
  nlohmann::json full = doc;
  if (!full.is_object()) return full;
  auto every = [](const Model& m) {  // toJson() leaves a derived omega_switch out
    nlohmann::json j = toJson(m);
    j["omega_switch"] = m.omega_switch();
    return j;
  };
  full["params"] = every(base.model);
  if (base.controller && full.contains("controller") && full["controller"].is_object())
    full["controller"]["params"] = every(controllerModel(base));
  nlohmann::json& ini = full["initial"];
  if (ini.is_null()) ini = nlohmann::json::object();
  if (!ini.is_object()) return full;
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
  return full;
}

/// Everything a run needs; shared read-only by the threads.
struct SweepPlan {
  ScenarioSource source;                ///< the document, params materialized for the paths
  nlohmann::json full;                  ///< writtenOutDocument() of the base scenario
  std::vector<OverridePath> paths;      ///< one per value of a point (the grid's, then the sampled ones)
  SweepDesign design;                   ///< the values of each run
  std::optional<double> t_end;          ///< the end time of every run (--t-end), else the scenario's
  SweepOptionNames names;               ///< the options in the messages

  /// The scenario of one point. \throws what the loader throws (runSweepPoint() names the run).
  Scenario scenarioAt(const std::vector<double>& point) const {
    nlohmann::json j = source.doc;
    for (std::size_t a = 0; a < point.size(); ++a) assignOverride(j, paths[a], point[a]);
    Scenario s = scenarioFromJson(j, source.path, source.base_dir);
    if (t_end) {
      if (*t_end < s.t0)
        throw InvalidInputError(names.t_end + ": expected a time >= t0 = " + formatNumber(s.t0) + " s, got " +
                                    formatNumber(*t_end));
      s.t_end = *t_end;
    }
    validateScenario(s);
    return s;
  }
};

/// The plan of `source`, whose loaded (and validated) scenario is `base`, with no axes yet; every
/// run ends at `t_end` when given. \throws InvalidInputError for a t_end before t0, naming
/// `names.t_end` and `t_end_text` (how it was given).
inline SweepPlan makeSweepPlan(ScenarioSource source, const Scenario& base, std::optional<double> t_end = std::nullopt,
                               SweepOptionNames names = {}, const std::string& t_end_text = {}) {
  SweepPlan plan;
  plan.full = writtenOutDocument(source.doc, base);
  plan.source = std::move(source);
  plan.names = std::move(names);
  if (t_end && *t_end < base.t0)
    throw InvalidInputError(plan.names.t_end + ": expected a time >= t0 = " + formatNumber(base.t0) + " s, got " +
                                (t_end_text.empty() ? formatNumber(*t_end) : t_end_text));
  plan.t_end = t_end;
  return plan;
}

/// resolveScenarioPath() of scenario_source.hpp with `flag` in front of its message.
/// \throws InvalidInputError.
inline OverridePath resolveSweepPath(const std::string& flag, SweepPlan& plan, const std::string& path) {
  try {
    return resolveScenarioPath(plan.source, path, /*any_type=*/false);
  } catch (const std::exception& e) {
    throw InvalidInputError(flag + ": " + e.what());
  }
}

/// The number at `p` that PATH*= and PATH+= start from: the file's, else the loaded scenario's
/// (plan.full). \throws InvalidInputError naming `flag` when there is no number.
inline double scenarioValueAt(const SweepPlan& plan, const OverridePath& p, const std::string& flag) {
  if (p.exists) return plan.source.doc[p.pointer].get<double>();
  if (!plan.full.contains(p.pointer) || !plan.full[p.pointer].is_number())
    throw InvalidInputError(flag + ": path '" + p.text + "': " + p.missing + "; *= and += need a number there");
  return plan.full[p.pointer].get<double>();
}

/// A path the file does not have is accepted when the scenario with `value` there loads.
/// \throws InvalidInputError naming `flag`, the missing key and what the loader says.
inline void requireScenarioTakes(const SweepPlan& plan, const OverridePath& p, double value, const std::string& flag) {
  if (p.exists) return;
  nlohmann::json j = plan.source.doc;
  assignOverride(j, p, value);
  try {
    (void)scenarioFromJson(j, plan.source.path, plan.source.base_dir);
  } catch (const std::exception& e) {
    throw InvalidInputError(flag + ": path '" + p.text + "': " + p.missing +
                                ", and the scenario does not take it: " + e.what());
  }
}

/// Adds one grid axis `arg` = PATH=SPEC (PATH*=SPEC: the scenario's value times each value,
/// PATH+=SPEC: plus it; SPEC of parseSweepSpec()) to the plan, the k-th added varying slower than
/// the (k+1)-th. A path to a key the file does not have is accepted when the scenario with that
/// key (at the first value) loads; otherwise the message says which key is missing and what the
/// loader says. Every axis comes before the first addSweepSamples().
/// \throws InvalidInputError naming "<names.vary> '<arg>'".
inline void addSweepAxis(SweepPlan& plan, const std::string& arg) {
  const std::string flag = plan.names.vary + " '" + arg + "'";
  const std::optional<OverrideText> t = splitOverride(arg);
  if (!t)
    throw InvalidInputError(flag +
                                ": expected PATH=SPEC, PATH*=SPEC or PATH+=SPEC, e.g. torques.T1c3.points[1][1]=0:1e-4:200 "
                                "or params.m1*=0.9,1,1.1");
  const OverridePath p = resolveSweepPath(flag, plan, t->path);
  SweepAxis axis;
  axis.path = p.canonical;
  parseSweepSpec(flag, t->value, axis);
  axis.spec = overrideOpText(t->op) + axis.spec;
  SweepDesign& d = plan.design;
  for (const SweepAxis& other : d.grid.axes)
    if (other.path == axis.path) throw InvalidInputError(flag + ": the path '" + axis.path + "' is varied twice");
  const double base = t->op == OverrideOp::kSet ? 0.0 : scenarioValueAt(plan, p, flag);
  requireScenarioTakes(plan, p, applyOverrideOp(t->op, base, axis.value(0)), flag);
  const std::size_t n = axis.size();
  if (d.runs > kSweepMaxRuns / n) throw InvalidInputError(plan.names.vary + ": the grid has more than 1e9 points");
  d.runs *= n;
  plan.paths.push_back(p);
  d.ops.push_back(t->op);
  d.bases.push_back(base);
  d.grid.axes.push_back(std::move(axis));
}

/// The Monte-Carlo part: each of `samples` is PATH=DIST, PATH*=DIST or PATH+=DIST
/// (sampling::parseDistribution()), drawn in each of `runs` samples (text; required with a
/// sample) under `seed` (text; default 0); with a grid every grid point gets the same samples,
/// run r = g N + s. Resolves every PATH like addSweepAxis() (a sampled params.NAME changes the
/// plant only, controller.params.NAME the controller's model, model.NAME both), appends the
/// paths after the grid's and multiplies the runs by N. The value at PATH that *= and += start
/// from is scenarioValueAt(). A key the file lacks is accepted when the scenario takes it (at the
/// first draw). No samples: `runs` and `seed` must be empty.
/// \throws InvalidInputError naming the option (plan.names) and the spec.
inline void addSweepSamples(SweepPlan& plan, const std::vector<std::string>& samples, const std::string& runs,
                            const std::string& seed) {
  const SweepOptionNames& nm = plan.names;
  SweepSampling& out = plan.design.sampling;
  if (samples.empty()) {
    if (!runs.empty()) throw InvalidInputError(nm.runs + " " + runs + ": no " + nm.sample + " PATH=SPEC to draw");
    if (!seed.empty()) throw InvalidInputError(nm.seed + " " + seed + ": no " + nm.sample + " PATH=SPEC to draw");
    return;
  }
  if (runs.empty()) throw InvalidInputError(nm.sample + ": give the number of samples with " + nm.runs + " N");
  {
    const bool digits = runs.size() <= 9 && std::all_of(runs.begin(), runs.end(), [](char c) { return c >= '0' && c <= '9'; });
    const unsigned long long n = digits && !runs.empty() ? std::stoull(runs) : 0;
    if (n < 1 || n > kSweepMaxSamples)
      throw InvalidInputError(nm.runs + ": expected a whole number from 1 to " + std::to_string(kSweepMaxSamples) +
                                  ", got '" + runs + "'");
    out.plan.samples = static_cast<std::size_t>(n);
  }
  out.plan.seed = seed.empty() ? 0 : parseSweepSeed(nm.seed, seed);
  std::vector<OverridePath> found;
  for (const std::string& arg : samples) {
    const std::string flag = nm.sample + " '" + arg + "'";
    const std::optional<OverrideText> t = splitOverride(arg);
    if (!t)
      throw InvalidInputError(flag + ": expected PATH=SPEC, PATH*=SPEC or PATH+=SPEC, e.g. params.m1*=uniform(0.9,1.1)");
    const OverridePath p = resolveSweepPath(flag, plan, t->path);
    const double value = t->op != OverrideOp::kSet || p.exists ? scenarioValueAt(plan, p, flag) : 0.0;
    sampling::SampledParameter sp;
    sp.path = p.canonical;
    try {
      sp.dist = sampling::parseDistribution(t->value);
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(flag + ": " + e.what());
    }
    for (const SweepAxis& ax : plan.design.grid.axes)
      if (ax.path == sp.path)
        throw InvalidInputError(flag + ": the path '" + sp.path + "' is also a " + nm.vary + " axis");
    for (const sampling::SampledParameter& other : out.plan.params)
      if (other.path == sp.path) throw InvalidInputError(flag + ": the path '" + sp.path + "' is sampled twice");
    out.plan.params.push_back(std::move(sp));
    out.ops.push_back(t->op);
    out.base.push_back(value);
    found.push_back(p);
  }
  const std::vector<double> first = out.point(0);
  for (std::size_t k = 0; k < found.size(); ++k)
    requireScenarioTakes(plan, found[k], first[k], nm.sample + " '" + samples[k] + "'");
  plan.paths.insert(plan.paths.end(), found.begin(), found.end());
  if (plan.design.runs > kSweepMaxRuns / out.perPoint())
    throw InvalidInputError(nm.runs + ": the sweep has more than 1e9 runs");
  plan.design.runs *= out.perPoint();
}

/// A run whose point makes a bad scenario: bad input of the whole sweep.
struct SweepPointError : InvalidInputError {
  using InvalidInputError::InvalidInputError;
};

/// Run `index` of the plan: its point (SweepDesign::point()), its scenario, its summary
/// (summarizeRun()); returns row(index, point, scenario, summary).
/// \throws SweepPointError naming the run and its values when the point makes a bad scenario.
template <typename MakeRow>
auto runSweepPoint(const SweepPlan& plan, std::size_t index, MakeRow&& row) {
  const std::vector<double> point = plan.design.point(index);
  Scenario s;
  try {
    s = plan.scenarioAt(point);
  } catch (const std::exception& e) {
    std::string values;
    for (std::size_t a = 0; a < point.size(); ++a)
      values += (a ? ", " : "") + plan.paths[a].canonical + " = " + formatNumber(point[a]);
    throw SweepPointError("sweep run " + std::to_string(index) + (values.empty() ? "" : " (" + values + ")") + ": " +
                          e.what());
  }
  const RunSummary r = summarizeRun(s);
  return row(index, point, s, r);
}

}  // namespace acuav::io
