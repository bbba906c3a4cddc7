/// \file sweep_output.hpp
/// \brief The file `acuav sweep` writes and `acuav sweep-merge` reads: a first line
///        '# acuav-sweep/1 runs=N ...', a CSV header, one row per run (by run index, 17
///        significant digits). Closed-loop sweeps add the metrics and a pass/fail per target.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/io/atomic_file.hpp"
#include "acuav/io/number_format.hpp"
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

/// The columns of a sweep row.
struct SweepColumns {
  std::vector<std::string> paths;    ///< one per axis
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
    h += ",status,reason,t_final,x,y,z,phi1p,phi2p,phi3p,max_abs_phi1p,max_abs_phi2p,max_abs_phi2,steps,rhs_evals";
    if (closed_loop) {
      for (const std::string& m : metricColumns()) h += "," + m;
      for (const std::string& t : targets) h += ",pass:" + t;
      h += ",all_passed";
    }
    return h + "\n";
  }

  /// One row: run index, its values, the summary. A metric a run does not have is empty; a
  /// failed run has no metrics and passes no target.
  std::string row(std::size_t index, const std::vector<double>& point, const RunSummary& r) const {
    std::string row = std::to_string(index);
    auto add = [&row](const std::string& field) { row += ',' + field; };
    for (double v : point) add(io::formatNumber(v));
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

}  // namespace acuav::cli
