/// \file sweep_plan.hpp
/// \brief The plan of `acuav sweep`: the scenario document read once, and the grid of its
///        `--vary PATH=SPEC` axes (paths of io/json_path.hpp: scenario keys, the plant's
///        "params.NAME", the controller's "controller.params.NAME", both as "model.NAME", gains,
///        targets, ...; the rule of io/scenario_override.hpp). A run index maps to a point
///        (scenario/sweep.hpp GridPlan, evaluated on demand) and the point to a Scenario.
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
#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/scenario_override.hpp"
#include "acuav/scenario/sweep.hpp"
#include "acuav/state.hpp"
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

/// SPEC: "a:b:n" (n values from a to b, both ends included; evaluated on demand, no array) or
/// "v1,v2,...".
inline void parseSweepSpec(const std::string& flag, const std::string& spec, SweepAxis& axis) {
  std::vector<std::string> parts;
  const bool range = spec.find(':') != std::string::npos;
  std::stringstream ss(spec);
  for (std::string p; std::getline(ss, p, range ? ':' : ',');) parts.push_back(p);
  if (spec.empty() || spec.back() == (range ? ':' : ',')) parts.emplace_back();
  if (range) {
    if (parts.size() != 3)
      throw UsageError(flag + ": expected SPEC a:b:n (n values from a to b) or v1,v2,..., got '" + spec + "'");
    axis.a = parseFiniteNumber(flag + ": a of a:b:n", parts[0]);
    axis.b = parseFiniteNumber(flag + ": b of a:b:n", parts[1]);
    axis.n = parseCount(flag + ": n of a:b:n", parts[2], 1, kSweepMaxRuns);
    if (axis.n == 1 && axis.a != axis.b)
      throw UsageError(flag + ": a:b:1 gives one value, so a and b must be equal; got '" + spec + "'");
    axis.spec = io::formatNumber(axis.a) + ":" + io::formatNumber(axis.b) + ":" + std::to_string(axis.n);
  } else {
    if (parts.size() > kSweepMaxRowsInMemory) throw UsageError(flag + ": more than 1e7 values");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      axis.values.push_back(parseFiniteNumber(flag + ": value " + std::to_string(k + 1), parts[k]));
      axis.spec += (k ? "," : "") + io::formatNumber(axis.values.back());
    }
  }
}

/// The scenario document with every parameter and initial coordinate written out (the loaded
/// `base`'s values where the file leaves them out: Table 6.1, a hover start's x), for the values
/// that PATH*= and PATH+= start from.
inline nlohmann::json writtenOutDocument(const nlohmann::json& doc, const Scenario& base) {
  nlohmann::json full = doc;
  if (!full.is_object()) return full;
  auto every = [](const Model& m) {  // toJson() leaves a derived omega_switch out
    nlohmann::json j = io::toJson(m);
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
  ScenarioSource source;                 ///< the document, params materialized for the paths
  nlohmann::json full;                   ///< writtenOutDocument() of the base scenario
  std::vector<io::OverridePath> paths;   ///< one per axis (the grid's, then the sampled ones)
  std::vector<io::OverrideOp> ops;       ///< one per grid axis: =, *= or +=
  std::vector<double> bases;             ///< one per grid axis: the scenario's value (*=, +=)
  GridPlan grid;
  std::optional<double> t_end;           ///< --t-end
  std::size_t runs = 1;

  /// The values of grid point `g` at the paths (the listed values through =, *= or +=).
  std::vector<double> gridPoint(std::size_t g) const {
    std::vector<double> v = grid.point(g);
    for (std::size_t a = 0; a < v.size(); ++a) v[a] = io::applyOverrideOp(ops[a], bases[a], v[a]);
    return v;
  }

  /// The scenario of one point. \throws what the loader throws (the caller names the run).
  Scenario scenarioAt(const std::vector<double>& point) const {
    nlohmann::json j = source.doc;
    for (std::size_t a = 0; a < point.size(); ++a) io::assignOverride(j, paths[a], point[a]);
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

/// The number at `p` that PATH*= and PATH+= start from: the file's, else the loaded scenario's
/// (plan.full). \throws UsageError naming `flag` when there is no number.
inline double scenarioValueAt(const SweepPlan& plan, const io::OverridePath& p, const std::string& flag) {
  if (p.exists) return plan.source.doc[p.pointer].get<double>();
  if (!plan.full.contains(p.pointer) || !plan.full[p.pointer].is_number())
    throw UsageError(flag + ": path '" + p.text + "': " + p.missing + "; *= and += need a number there");
  return plan.full[p.pointer].get<double>();
}

/// A path the file does not have is accepted when the scenario with `value` there loads.
/// \throws UsageError naming `flag`, the missing key and what the loader says.
inline void requireScenarioTakes(const SweepPlan& plan, const io::OverridePath& p, double value, const std::string& flag) {
  if (p.exists) return;
  nlohmann::json j = plan.source.doc;
  io::assignOverride(j, p, value);
  try {
    (void)io::scenarioFromJson(j, plan.source.path, plan.source.base_dir);
  } catch (const std::exception& e) {
    throw UsageError(flag + ": path '" + p.text + "': " + p.missing + ", and the scenario does not take it: " + e.what());
  }
}

/// Adds one `--vary PATH=SPEC` axis to the plan (PATH*=SPEC: the scenario's value times each
/// value, PATH+=SPEC: plus it; the rule of io/scenario_override.hpp, as --sample has it). A
/// path to a key the file does not have is accepted when the scenario with that key (at the
/// first value) loads; otherwise the message says which key is missing and what the loader says.
/// Needs plan.full. \throws UsageError naming the flag.
inline void addSweepAxis(SweepPlan& plan, const std::string& arg) {
  const std::string flag = "--vary '" + arg + "'";
  const std::optional<io::OverrideText> t = io::splitOverride(arg);
  if (!t)
    throw UsageError(flag + ": expected PATH=SPEC, PATH*=SPEC or PATH+=SPEC, e.g. torques.T1c3.points[1][1]=0:1e-4:200 "
                            "or params.m1*=0.9,1,1.1");
  const io::OverridePath p = resolveScenarioPath(flag, plan.source, t->path, /*any_type=*/false);
  SweepAxis axis;
  axis.path = p.canonical;
  parseSweepSpec(flag, t->value, axis);
  axis.spec = io::overrideOpText(t->op) + axis.spec;
  for (const SweepAxis& other : plan.grid.axes)
    if (other.path == axis.path) throw UsageError(flag + ": the path '" + axis.path + "' is varied twice");
  const double base = t->op == io::OverrideOp::kSet ? 0.0 : scenarioValueAt(plan, p, flag);
  requireScenarioTakes(plan, p, io::applyOverrideOp(t->op, base, axis.value(0)), flag);
  const std::size_t n = axis.size();
  if (plan.runs > kSweepMaxRuns / n) throw UsageError("--vary: the grid has more than 1e9 points");
  plan.runs *= n;
  plan.paths.push_back(p);
  plan.ops.push_back(t->op);
  plan.bases.push_back(base);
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
