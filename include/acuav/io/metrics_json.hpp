/// \file metrics_json.hpp
/// \brief metrics.json of a closed-loop run (nlohmann-json) and its one-screen summary. Link
///        `acuav::io`.
///
/// metrics.json: {"scenario": name, "metrics": {name: value, ...}, "targets": [{"metric", "max",
/// "value", "passed"}], "all_passed": bool, "integrator": {"steps", "rhs_evals",
/// "rhs_evals_jacobian", "error_test_failures", "jacobian_evals", "restarts", "wall_seconds"}}.
/// "rhs_evals" is every right-hand side in both places; "rhs_evals_jacobian" is the part of it
/// spent on difference-quotient Jacobians. A value that is not finite is null. "model_differences"
/// (after "all_passed") names every parameter in which the plant and the controller's model
/// differ: {NAME: {"plant": v, "controller": v}, ...}, {} when they agree.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "acuav/control/metrics.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/scenario/scenario.hpp"

namespace acuav::io {

namespace detail {
inline nlohmann::ordered_json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

/// Length metrics (in m; the summary shows them in mm).
inline bool isLengthMetric(const std::string& name) {
  if (name == "point_final") return true;
  if (name.size() < 3 || (name[0] != 'x' && name[0] != 'y' && name[0] != 'z') || name[1] != '_') return false;
  const std::string rest = name.substr(2);
  return rest == "rms" || rest == "max" || rest == "final" || rest == "reached";
}
}  // namespace detail

/// The metrics.json document (see the file comment).
inline nlohmann::ordered_json metricsDocument(const std::string& scenario, const ClosedLoopMetrics& m,
                                      const std::vector<TargetResult>& targets, const IntegratorStats& stats,
                                      const std::vector<ParameterDifference>& differences = {}) {
  nlohmann::ordered_json j;
  j["scenario"] = scenario;
  nlohmann::ordered_json& values = j["metrics"] = nlohmann::ordered_json::object();
  for (const auto& kv : m.values) values[kv.first] = detail::finiteOrNull(kv.second);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const TargetResult& t : targets)
    list.push_back({{"metric", t.target.metric}, {"max", detail::finiteOrNull(t.target.max)},
                    {"value", detail::finiteOrNull(t.value)}, {"passed", t.passed}});
  j["targets"] = list;
  j["all_passed"] = allPassed(targets);
  nlohmann::ordered_json& diff = j["model_differences"] = nlohmann::ordered_json::object();
  for (const ParameterDifference& d : differences)
    diff[d.name] = {{"plant", detail::finiteOrNull(d.plant)}, {"controller", detail::finiteOrNull(d.controller)}};
  j["integrator"] = {{"steps", stats.steps},
                     {"rhs_evals", stats.totalRhsEvals()},
                     {"rhs_evals_jacobian", stats.rhs_evals_jacobian},
                     {"error_test_failures", stats.error_test_failures},
                     {"jacobian_evals", stats.jacobian_evals},
                     {"restarts", stats.restarts},
                     {"wall_seconds", detail::finiteOrNull(stats.wall_seconds)}};
  return j;
}

/// metricsDocument() as text, indented by 2, the keys in the order above.
inline std::string metricsJson(const std::string& scenario, const ClosedLoopMetrics& m,
                               const std::vector<TargetResult>& targets, const IntegratorStats& stats,
                               const std::vector<ParameterDifference>& differences = {}) {
  return metricsDocument(scenario, m, targets, stats, differences).dump(2) + "\n";
}

/// Writes metricsJson() to `path` through AtomicFile (a temporary file renamed at the end), so a
/// failed write leaves a previous metrics.json intact.
/// \throws InvalidInputError if `path` cannot be written (empty, a directory, a missing
///         directory, no permission); IoError when a write fails.
inline void writeMetricsJson(const std::string& path, const std::string& scenario, const ClosedLoopMetrics& m,
                             const std::vector<TargetResult>& targets, const IntegratorStats& stats,
                             const std::vector<ParameterDifference>& differences = {}) {
  AtomicFile file(path);
  file.stream() << metricsJson(scenario, m, targets, stats, differences);
  file.commit();
}

/// A one-screen summary (about 20 lines): lengths in mm, angles in degrees, torques in N m.
/// `differences` (modelDifferences() of the scenario; null: not reported): one line per parameter
/// in which the plant and the controller's model differ, with both values, or one line saying
/// that they agree.
inline std::string formatSummary(const std::string& scenario, const ClosedLoopMetrics& m,
                                 const std::vector<TargetResult>& targets, const IntegratorStats& stats,
                                 const std::vector<ParameterDifference>* differences = nullptr) {
  auto get = [&](const std::string& k) { return m.has(k) ? m.at(k) : std::numeric_limits<double>::quiet_NaN(); };
  auto num = [](double v, int digits = 4) { return formatShort(v, digits); };
  auto pad = [](std::string s, std::size_t w) { return s.size() < w ? std::string(w - s.size(), ' ') + s : s; };  // NOLINT(performance-unnecessary-value-param): error-message / setup path, not the hot loop
  std::string o = "closed loop: " + scenario + "\n";
  o += "  error        rms          max          final        reached\n";
  for (const char* a : {"x", "y", "z"}) {
    const std::string p(a);
    o += "  " + p + "    [mm] " + pad(num(1e3 * get(p + "_rms")), 12) + " " + pad(num(1e3 * get(p + "_max")), 12) + " " +
         pad(num(1e3 * get(p + "_final")), 12) + " " + pad(num(1e3 * get(p + "_reached"), 6), 12) + "\n";
  }
  o += "  yaw [deg] " + pad(num(get("yaw_rms_deg")), 12) + " " + pad(num(get("yaw_max_deg")), 12) + " " +
       pad(num(get("yaw_final_deg")), 12) + " " + pad(num(get("yaw_reached_deg"), 6), 12) + "\n";
  o += "  point_final " + num(1e3 * get("point_final")) + " mm";
  for (const char* a : {"x", "y", "z"}) {
    const std::string k = std::string(a) + "_overshoot_pct";
    if (m.has(k)) o += ", " + std::string(a) + " overshoot " + num(m.at(k), 3) + " %";
  }
  o += "\n";
  o += "  max |phi1'| " + num(get("roll_max_deg"), 3) + "  |phi2'| " + num(get("pitch_max_deg"), 3) + "  |phi2| " +
       num(get("phi2_max_deg"), 3) + "  |phi3| " + num(get("phi3_max_deg"), 3) + " deg\n";
  o += "  max |T1c3| " + num(get("T1c3_max")) + "  |Tc22| " + num(get("Tc22_max")) + "  |T233| " + num(get("T233_max")) +
       "  |T243| " + num(get("T243_max")) + " N m\n";
  o += "  omega3 [" + num(get("omega3_min"), 5) + ", " + num(get("omega3_max"), 5) + "]  omega4 [" +
       num(get("omega4_min"), 5) + ", " + num(get("omega4_max"), 5) + "] rad/s; condition <= " +
       num(get("condition_max"), 3) + "\n";
  o += "  integrator: " + std::to_string(stats.steps) + " steps, " + std::to_string(stats.totalRhsEvals()) +
       " rhs evals (" + std::to_string(stats.rhs_evals_jacobian) + " of them for Jacobians), " +
       num(stats.wall_seconds, 3) + " s wall\n";
  if (differences && differences->empty()) o += "  model: the controller's model is the plant's\n";
  for (const ParameterDifference& d : differences ? *differences : std::vector<ParameterDifference>{})
    o += "  model: " + d.name + " differs: plant " + formatNumber(d.plant) + ", controller " + formatNumber(d.controller) + "\n";
  for (const TargetResult& t : targets) {
    const bool mm = detail::isLengthMetric(t.target.metric);
    const double k = mm ? 1e3 : 1.0;
    std::string name = t.target.metric;
    name.resize(std::max<std::size_t>(name.size(), 18), ' ');
    o += "  target " + name + " " + pad(num(k * t.value), 12) + " <= " + num(k * t.target.max) + (mm ? " mm" : "") +
         (t.passed ? "  ok" : "  MISSED") + "\n";
  }
  if (!targets.empty()) o += allPassed(targets) ? "  all targets met\n" : "  SOME TARGETS MISSED\n";
  return o;
}

}  // namespace acuav::io
