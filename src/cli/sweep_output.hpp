/// \file sweep_output.hpp
/// \brief The file `acuav sweep` writes and `acuav sweep-merge` reads: a first line
///        '# acuav-sweep/1 runs=N ...', a CSV header, one row per run (by run index, 17
///        significant digits). Closed-loop sweeps add the plant's and the controller's value of
///        the parameters that differ or are varied, the metrics and a pass/fail per target.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "acuav/io/atomic_file.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/sweep.hpp"
#include "command.hpp"

namespace acuav::cli {

/// First line of every sweep output (and of every shard): the format, the number of runs of the
/// whole grid, and what defines the sweep. sweep-merge requires it to be identical in all shards.
constexpr const char* kSweepMagic = "# acuav-sweep/1 runs=";

/// A CSV-safe text: no commas, quotes or line breaks; at most 160 characters.
inline std::string csvSafe(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    else if (c == '"') c = '\'';
    else if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > 160) text.replace(157, std::string::npos, "...");
  return text;
}

/// Whether a run passes: every target met (a run without metrics meets none) when the scenario
/// has targets, else status ok.
inline bool sweepPassed(const RunSummary& r, bool no_targets) {
  if (r.status == RunSummary::Status::kFailed) return false;
  if (no_targets) return r.status == RunSummary::Status::kOk;
  return std::all_of(r.targets.begin(), r.targets.end(), [](const TargetResult& t) { return t.passed; });
}

/// The Wilson score interval of a binomial proportion k / n at 95 % (z = 1.959963984540054, the
/// 97.5 % normal quantile): (p + z^2/2n -+ z sqrt(p (1 - p)/n + z^2/4n^2)) / (1 + z^2/n).
inline std::pair<double, double> wilsonInterval(std::size_t k, std::size_t n) {
  if (n == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double denom = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

/// "pass rate P % (Wilson 95 % interval [lo, hi] %) of the runs with every target met" (or
/// "... ok" without targets), 4 significant digits.
inline std::string passRateText(std::size_t passed, std::size_t runs, bool targets) {
  if (runs == 0) return "no runs";
  const auto [lo, hi] = wilsonInterval(passed, runs);
  auto pct = [](double v) { return io::formatShort(100 * v, 4); };
  return "pass rate " + pct(static_cast<double>(passed) / static_cast<double>(runs)) + " % (Wilson 95 % interval [" +
         pct(lo) + ", " + pct(hi) + "] %; " + std::to_string(passed) + " of " + std::to_string(runs) +
         (targets ? " runs met every target)" : " runs ok)");
}

/// The parameters a closed-loop sweep writes the plant's and the controller's value of: those
/// in which the base scenario's models differ and those a path changes (params.NAME,
/// controller.params.NAME, model.NAME; controller.model_mass_scale: m1 ... m4), in the order of
/// ACUAV_MODEL_PARAMETERS. The same for every run, so the rows keep one header.
inline std::vector<std::string> sweepModelColumns(const Scenario& base, const std::vector<std::string>& paths) {
  std::vector<std::string> touched;
  for (const ParameterDifference& d : modelDifferences(base)) touched.push_back(d.name);
  for (const std::string& p : paths) {
    for (const char* prefix : {"params.", "controller.params.", "model."}) {
      const std::string pre(prefix);
      if (p.rfind(pre, 0) == 0) touched.push_back(p.substr(pre.size()));
    }
    if (p == "controller.model_mass_scale") touched.insert(touched.end(), {"m1", "m2", "m3", "m4"});
  }
  std::vector<std::string> names;
  for (const std::string& n : io::detail::parameterNames())
    if (std::find(touched.begin(), touched.end(), n) != touched.end()) names.push_back(n);
  return names;
}

/// The columns of a sweep row.
struct SweepColumns {
  std::vector<std::string> paths;    ///< one per axis
  /// Closed loop: the parameters with the columns plant:NAME and controller:NAME (the values of
  /// the run's plant and controller's model), before status.
  std::vector<std::string> model_names;
  bool closed_loop = false;
  std::vector<std::string> targets;  ///< the base scenario's target metrics (closed loop)

  /// Closed loop: the metrics columns (every metric name but the counters, which have their own).
  static std::vector<std::string> metricColumns() {
    std::vector<std::string> m;
    for (const std::string& n : io::detail::targetMetricNames())
      if (n != "steps" && n != "rhs_evals") m.push_back(n);
    return m;
  }

  std::string header() const {
    std::string h = "run";
    for (const std::string& p : paths) h += "," + p;
    for (const std::string& n : model_names) {
      h += ",plant:";
      h += n;
      h += ",controller:";
      h += n;
    }
    h += ",status,reason,t_final,x,y,z,phi1p,phi2p,phi3p,max_abs_phi1p,max_abs_phi2p,max_abs_phi2,steps,rhs_evals";
    if (closed_loop) {
      for (const std::string& m : metricColumns()) h += "," + m;
      for (const std::string& t : targets) h += ",pass:" + t;
      h += ",all_passed";
    }
    return h + "\n";
  }

  /// One row: run index, its values, its models (of scenario `s`), the summary. A metric a run
  /// does not have is empty; a failed run has no metrics and passes no target.
  std::string row(std::size_t index, const std::vector<double>& point, const Scenario& s, const RunSummary& r) const {
    std::string row = std::to_string(index);
    auto add = [&row](const std::string& field) { row += ',' + field; };
    for (double v : point) add(io::formatNumber(v));
    if (!model_names.empty()) {
      const Model controller = controllerModel(s);
      for (const std::string& n : model_names) {
        add(io::formatNumber(parameterValue(s.model, n)));
        add(io::formatNumber(parameterValue(controller, n)));
      }
    }
    add(r.statusName());
    add(csvSafe(r.reason));
    add(io::formatNumber(r.t));
    for (int c : {kX, kY, kZ, kRoll, kPitch, kYaw}) add(io::formatNumber(r.x[c]));
    add(io::formatNumber(r.max_abs_roll));
    add(io::formatNumber(r.max_abs_pitch));
    add(io::formatNumber(r.max_abs_phi2));
    add(std::to_string(r.steps));
    add(std::to_string(r.rhs_evals));
    if (closed_loop) {
      const bool failed = r.status == RunSummary::Status::kFailed;
      for (const std::string& m : metricColumns())
        add(!failed && r.metrics.has(m) ? io::formatNumber(r.metrics.at(m)) : std::string());
      bool all = !failed;
      for (const std::string& t : targets) {
        bool pass = false;
        for (const TargetResult& tr : r.targets)
          if (tr.target.metric == t) pass = tr.passed;
        pass = pass && !failed;
        all = all && pass;
        add(pass ? "1" : "0");
      }
      add(all ? "1" : "0");
    }
    return row + '\n';
  }
};

/// What a field of a sweep row in column `name` may hold (the format SweepColumns writes);
/// empty when `field` is that, else what is expected. `runs` bounds the run index.
inline std::string sweepFieldError(const std::string& name, std::string_view field, std::size_t runs) {
  auto whole = [&](std::string_view f) {
    return !f.empty() && f.size() <= 19 && std::all_of(f.begin(), f.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  auto number = [&](std::string_view f) {
    double v = 0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    return !f.empty() && r.ec == std::errc() && r.ptr == f.data() + f.size();
  };
  if (name == "run") {
    if (!whole(field) || std::stoull(std::string(field)) >= runs)
      return "expected a run number from 0 to " + std::to_string(runs == 0 ? 0 : runs - 1);
  } else if (name == "status") {
    if (field != "ok" && field != "event" && field != "failed") return "expected ok, event or failed";
  } else if (name == "reason") {
    if (field.size() > 160 || std::any_of(field.begin(), field.end(), [](char c) {
          return c == '"' || static_cast<unsigned char>(c) < 0x20;
        }))
      return "expected a reason of at most 160 characters without quotes or control characters";
  } else if (name == "steps" || name == "rhs_evals") {
    if (!whole(field)) return "expected a whole number";
  } else if (name == "all_passed" || name.rfind("pass:", 0) == 0) {
    if (field != "0" && field != "1") return "expected 0 or 1";
  } else {
    const std::vector<std::string> metrics = SweepColumns::metricColumns();
    const bool metric = std::find(metrics.begin(), metrics.end(), name) != metrics.end();
    if (!(number(field) || (metric && field.empty())))
      return metric ? "expected a number or an empty field" : "expected a number";
  }
  return {};
}

}  // namespace acuav::cli
