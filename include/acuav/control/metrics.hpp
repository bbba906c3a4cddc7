/// \file metrics.hpp
/// \brief Tracking metrics of a closed-loop run, the check against a scenario's targets,
///        metrics.json and a one-screen summary. Needs Eigen only.
///
/// Metric names (SI; "_deg" in degrees). Errors are reference minus actual of the base point B
/// and the base yaw phi3' (wrapped); RMS and max over the output rows (a uniform grid, so the
/// RMS approximates the time RMS), "final" at the last row:
///   x_rms x_max x_final  y_...  z_...  [m]       yaw_rms_deg yaw_max_deg yaw_final_deg
///   point_final          horizontal distance to the final reference point [m]
///   x_overshoot_pct ...  for an axis whose reference moves p0 -> p1: the largest excursion
///                        beyond p1, in % of |p1 - p0| (0 if none; absent if it does not move)
///   roll_max_deg pitch_max_deg phi2_max_deg phi3_max_deg    max |phi1'|, |phi2'|, |phi2|, |phi3|
///   T1c3_max Tc22_max T233_max T243_max                     max |torque| [N m]
///   omega3_min omega3_max omega4_min omega4_max             rotor speed range (signed) [rad/s]
///   condition_max        the largest condition number of the solved matrix
///   steps rhs_evals      integrator counters (deterministic)
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/control/closed_loop.hpp"
#include "acuav/control/scenario.hpp"
#include "acuav/io/atomic_file.hpp"

namespace acuav {

/// Named metric values, in a fixed order.
struct ClosedLoopMetrics {
  std::vector<std::pair<std::string, double>> values;

  /// \throws std::out_of_range naming the metric if it is absent.
  double at(const std::string& name) const {
    for (const auto& kv : values)
      if (kv.first == name) return kv.second;
    throw std::out_of_range("closed-loop metrics: no metric '" + name + "'");
  }
  bool has(const std::string& name) const {
    for (const auto& kv : values)
      if (kv.first == name) return true;
    return false;
  }
  void set(const std::string& name, double v) { values.emplace_back(name, v); }
};

/// The outcome of one target.
struct TargetResult {
  ControlTarget target;
  double value = std::numeric_limits<double>::quiet_NaN();
  bool passed = false;  ///< value <= max (false if the metric is absent or NaN)
};

/// Computes the metrics of a log. \throws std::invalid_argument if the log has no rows.
inline ClosedLoopMetrics computeMetrics(const ClosedLoopLog& log) {
  if (log.rows.empty()) throw std::invalid_argument("closed-loop metrics: the log has no rows");
  constexpr double deg = 180.0 / 3.14159265358979323846;
  ClosedLoopMetrics m;
  const std::size_t n = log.rows.size();
  double se[4] = {0, 0, 0, 0}, mx[4] = {0, 0, 0, 0};
  double ang[4] = {0, 0, 0, 0};
  double tq[4] = {0, 0, 0, 0};
  double cond_max = 0;
  double wmin[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double wmax[2] = {-wmin[0], -wmin[1]};
  auto errors = [](const ClosedLoopRow& r, double* e) {
    e[0] = r.u.x.pos - r.q[kX];
    e[1] = r.u.y.pos - r.q[kY];
    e[2] = r.u.z.pos - r.q[kZ];
    e[3] = wrapToPi(r.u.yaw.pos - r.q[kYaw]);
  };
  for (const ClosedLoopRow& r : log.rows) {
    double e[4];
    errors(r, e);
    for (int k = 0; k < 4; ++k) {
      se[k] += e[k] * e[k];
      mx[k] = std::max(mx[k], std::abs(e[k]));
      tq[k] = std::max(tq[k], std::abs(r.u.Q[k]));
    }
    const int angles[4] = {kRoll, kPitch, kPhi2, kPhi3};
    for (int k = 0; k < 4; ++k) ang[k] = std::max(ang[k], std::abs(r.q[angles[k]]));
    for (int k = 0; k < 2; ++k) {
      const double w = r.qd[kTheta3 + k];
      wmin[k] = std::min(wmin[k], w);
      wmax[k] = std::max(wmax[k], w);
    }
    cond_max = std::max(cond_max, r.u.condition);
  }
  double ef[4];
  errors(log.rows.back(), ef);
  const char* names[4] = {"x", "y", "z", "yaw"};
  for (int k = 0; k < 4; ++k) {
    const double s = k == 3 ? deg : 1.0;
    const std::string p = std::string(names[k]) + "_", u = k == 3 ? "_deg" : "";
    auto key = [&](const char* what) { return std::string(p).append(what).append(u); };
    m.set(key("rms"), std::sqrt(se[k] / static_cast<double>(n)) * s);
    m.set(key("max"), mx[k] * s);
    m.set(key("final"), std::abs(ef[k]) * s);
  }
  m.set("point_final", std::hypot(ef[0], ef[1]));
  // Overshoot of each moving axis, relative to the net move of its reference.
  const ClosedLoopRow& first = log.rows.front();
  const ClosedLoopRow& last = log.rows.back();
  auto overshoot = [&](const char* name, int coord, double r0, double r1) {
    const double move = r1 - r0;
    if (std::abs(move) < 1e-12) return;
    double worst = 0;
    for (const ClosedLoopRow& r : log.rows)
      worst = std::max(worst, (r.q[coord] - r1) * (move > 0 ? 1.0 : -1.0));
    m.set(std::string(name) + "_overshoot_pct", 100.0 * worst / std::abs(move));
  };
  overshoot("x", kX, first.u.x.pos, last.u.x.pos);
  overshoot("y", kY, first.u.y.pos, last.u.y.pos);
  overshoot("z", kZ, first.u.z.pos, last.u.z.pos);
  m.set("roll_max_deg", ang[0] * deg);
  m.set("pitch_max_deg", ang[1] * deg);
  m.set("phi2_max_deg", ang[2] * deg);
  m.set("phi3_max_deg", ang[3] * deg);
  for (int k = 0; k < 4; ++k) m.set(std::string(kTorqueNames[k]) + "_max", tq[k]);
  m.set("omega3_min", wmin[0]);
  m.set("omega3_max", wmax[0]);
  m.set("omega4_min", wmin[1]);
  m.set("omega4_max", wmax[1]);
  m.set("condition_max", cond_max);
  m.set("steps", static_cast<double>(log.result.stats.steps));
  m.set("rhs_evals", static_cast<double>(log.result.stats.totalRhsEvals()));
  return m;
}

/// Checks every target of the scenario.
inline std::vector<TargetResult> checkTargets(const ClosedLoopMetrics& m,
                                              const std::vector<ControlTarget>& targets) {
  std::vector<TargetResult> out;
  for (const ControlTarget& t : targets) {
    TargetResult r;
    r.target = t;
    if (m.has(t.metric)) r.value = m.at(t.metric);
    r.passed = std::isfinite(r.value) && r.value <= t.max;
    out.push_back(r);
  }
  return out;
}

namespace detail {
inline std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
inline std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
      continue;
    }
    o += c;
  }
  return o + "\"";
}
}  // namespace detail

/// metrics.json: {"scenario": name, "metrics": {...}, "targets": [{"metric", "max", "value",
/// "passed"}], "all_passed": bool, "integrator": {...counters, wall_seconds}}.
inline std::string metricsJson(const std::string& scenario, const ClosedLoopMetrics& m,
                               const std::vector<TargetResult>& targets,
                               const IntegratorStats& stats) {
  std::ostringstream os;
  os << "{\n  \"scenario\": " << detail::jsonString(scenario) << ",\n  \"metrics\": {";
  for (std::size_t i = 0; i < m.values.size(); ++i)
    os << (i ? "," : "") << "\n    " << detail::jsonString(m.values[i].first) << ": "
       << detail::jsonNumber(m.values[i].second);
  os << "\n  },\n  \"targets\": [";
  bool all = true;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const TargetResult& t = targets[i];
    all = all && t.passed;
    os << (i ? "," : "") << "\n    {\"metric\": " << detail::jsonString(t.target.metric)
       << ", \"max\": " << detail::jsonNumber(t.target.max)
       << ", \"value\": " << detail::jsonNumber(t.value)
       << ", \"passed\": " << (t.passed ? "true" : "false") << "}";
  }
  os << "\n  ],\n  \"all_passed\": " << (all ? "true" : "false") << ",\n  \"integrator\": {"
     << "\"steps\": " << stats.steps << ", \"rhs_evals\": " << stats.rhs_evals
     << ", \"rhs_evals_jacobian\": " << stats.rhs_evals_jacobian
     << ", \"error_test_failures\": " << stats.error_test_failures
     << ", \"jacobian_evals\": " << stats.jacobian_evals
     << ", \"restarts\": " << stats.restarts
     << ", \"wall_seconds\": " << detail::jsonNumber(stats.wall_seconds) << "}\n}\n";
  return os.str();
}

/// Writes metricsJson() to `path` through io::AtomicFile (a temporary file renamed at the end),
/// so a failed write leaves a previous metrics.json intact.
/// \throws std::invalid_argument if `path` cannot be written (empty, a directory, a missing
///         directory, no permission); std::runtime_error when a write fails.
inline void writeMetricsJson(const std::string& path, const std::string& scenario,
                             const ClosedLoopMetrics& m, const std::vector<TargetResult>& targets,
                             const IntegratorStats& stats) {
  io::AtomicFile file(path);
  file.stream() << metricsJson(scenario, m, targets, stats);
  file.commit();
}

/// A one-screen summary (about 20 lines).
inline std::string formatSummary(const std::string& scenario, const ClosedLoopMetrics& m,
                                 const std::vector<TargetResult>& targets,
                                 const IntegratorStats& stats) {
  auto get = [&](const char* k) { return m.has(k) ? m.at(k) : std::numeric_limits<double>::quiet_NaN(); };
  char buf[256];
  std::ostringstream os;
  os << "closed loop: " << scenario << "\n";
  os << "  error        rms          max          final\n";
  for (const char* a : {"x", "y", "z"}) {
    const std::string p(a);
    std::snprintf(buf, sizeof buf, "  %-4s [mm] %12.4g %12.4g %12.4g\n", a, 1e3 * get((p + "_rms").c_str()),
                  1e3 * get((p + "_max").c_str()), 1e3 * get((p + "_final").c_str()));
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "  yaw [deg] %12.4g %12.4g %12.4g\n", get("yaw_rms_deg"),
                get("yaw_max_deg"), get("yaw_final_deg"));
  os << buf;
  std::snprintf(buf, sizeof buf, "  point_final %.4g mm", 1e3 * get("point_final"));
  os << buf;
  for (const char* a : {"x", "y", "z"}) {
    const std::string k = std::string(a) + "_overshoot_pct";
    if (m.has(k)) {
      std::snprintf(buf, sizeof buf, ", %s overshoot %.3g %%", a, m.at(k));
      os << buf;
    }
  }
  os << "\n";
  std::snprintf(buf, sizeof buf, "  max |phi1'| %.3g  |phi2'| %.3g  |phi2| %.3g  |phi3| %.3g deg\n",
                get("roll_max_deg"), get("pitch_max_deg"), get("phi2_max_deg"), get("phi3_max_deg"));
  os << buf;
  std::snprintf(buf, sizeof buf, "  max |T1c3| %.4g  |Tc22| %.4g  |T233| %.4g  |T243| %.4g N m\n",
                get("T1c3_max"), get("Tc22_max"), get("T233_max"), get("T243_max"));
  os << buf;
  std::snprintf(buf, sizeof buf, "  omega3 [%.2f, %.2f]  omega4 [%.2f, %.2f] rad/s; condition <= %.3g\n",
                get("omega3_min"), get("omega3_max"), get("omega4_min"), get("omega4_max"),
                get("condition_max"));
  os << buf;
  std::snprintf(buf, sizeof buf, "  integrator: %ld steps, %ld rhs evals (+%ld Jacobian), %.2f s wall\n",
                stats.steps, stats.rhs_evals, stats.rhs_evals_jacobian, stats.wall_seconds);
  os << buf;
  bool all = true;
  for (const TargetResult& t : targets) {
    all = all && t.passed;
    std::snprintf(buf, sizeof buf, "  target %-18s %12.4g <= %-10.4g %s\n", t.target.metric.c_str(),
                  t.value, t.target.max, t.passed ? "ok" : "MISSED");
    os << buf;
  }
  if (!targets.empty()) os << (all ? "  all targets met\n" : "  SOME TARGETS MISSED\n");
  return os.str();
}

}  // namespace acuav
