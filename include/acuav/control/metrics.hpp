/// \file metrics.hpp
/// \brief Tracking metrics of a run as numbers and the check against targets. Needs Eigen only;
///        writes no files (io/metrics_json.hpp writes metrics.json and the summary).
///
/// Metric names (SI; "_deg" in degrees). Errors are reference minus actual of the base point B
/// and the base yaw phi3' (wrapped); RMS and max over the samples given to MetricsAccumulator
/// (runScenario() samples a fixed grid of Scenario::metrics_dt, independent of the output rows;
/// a uniform grid, so the RMS approximates the time RMS), "final" at the last sample:
///   x_rms x_max x_final  y_...  z_...  [m]       yaw_rms_deg yaw_max_deg yaw_final_deg
///   point_final          horizontal distance to the final reference point [m]
///   x_overshoot_pct ...  for an axis whose reference moves p0 -> p1: the largest excursion
///                        beyond p1, in % of |p1 - p0| (0 if none; absent if it does not move)
///   x_reached y_reached z_reached [m] yaw_reached_deg   the final values themselves
///   roll_max_deg pitch_max_deg phi2_max_deg phi3_max_deg    max |phi1'|, |phi2'|, |phi2|, |phi3|
///   T1c3_max Tc22_max T233_max T243_max                     max |torque| [N m]
///   omega3_min omega3_max omega4_min omega4_max             rotor speed range (signed) [rad/s]
///   condition_max        the largest condition number of the solved matrix
///   steps rhs_evals      integrator counters (deterministic); rhs_evals counts every
///                        right-hand side, those of difference-quotient Jacobians included
/// An open-loop run (no reference) has only the angle, torque, rotor-speed and counter metrics.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/math/scalar.hpp"
#include "acuav/control/closed_loop.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/integration/common.hpp"

namespace acuav {

/// One target: metric `name` must be <= `max`.
struct ControlTarget {
  std::string metric;
  double max = 0;
};

/// Named metric values, in a fixed order.
struct ClosedLoopMetrics {
  std::vector<std::pair<std::string, double>> values;

  /// \throws InvalidInputError naming the metric if it is absent.
  double at(const std::string& name) const {
    for (const auto& kv : values)
      if (kv.first == name) return kv.second;
    throw InvalidInputError("closed-loop metrics: no metric '" + name + "'");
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

/// Collects the metrics sample by sample (no allocation): add() each sample in time order, then
/// finish(). Closed loop: add(t, q, qd, controller output); open loop: add(t, q, qd, Q).
class MetricsAccumulator {
 public:
  /// A closed-loop sample: the state and the controller's evaluation there.
  void add(double t, const VecQ<double>& q, const VecQ<double>& qd, const ControlOutput& u) {
    const double e[4] = {u.x.pos - q[kX], u.y.pos - q[kY], u.z.pos - q[kZ], wrapToPi(u.yaw.pos - q[kYaw])};
    const double ref[3] = {u.x.pos, u.y.pos, u.z.pos};
    if (!tracked_) {
      for (int k = 0; k < 3; ++k) ref0_[k] = ref[k];
      tracked_ = true;
    }
    for (int k = 0; k < 4; ++k) {
      se_[k] += e[k] * e[k];
      mx_[k] = std::max(mx_[k], std::abs(e[k]));
      ef_[k] = e[k];
    }
    for (int k = 0; k < 3; ++k) ref1_[k] = ref[k];
    cond_max_ = std::max(cond_max_, u.condition);
    add(t, q, qd, u.Q);
  }

  /// A sample of the state and the torques only (open loop).
  void add(double t, const VecQ<double>& q, const VecQ<double>& qd, const VecTau<double>& Q) {
    const int angles[4] = {kRoll, kPitch, kPhi2, kPhi3};
    for (int k = 0; k < 4; ++k) {
      ang_[k] = std::max(ang_[k], std::abs(q[angles[k]]));
      tq_[k] = std::max(tq_[k], std::abs(Q[k]));
    }
    for (int k = 0; k < 3; ++k) {
      pmax_[k] = std::max(pmax_[k], q[k]);
      pmin_[k] = std::min(pmin_[k], q[k]);
    }
    for (int k = 0; k < 2; ++k) {
      wmin_[k] = std::min(wmin_[k], qd[kTheta3 + k]);
      wmax_[k] = std::max(wmax_[k], qd[kTheta3 + k]);
    }
    q_final_ = q;
    t_final_ = t;
    ++n_;
  }

  std::size_t samples() const { return n_; }
  double finalTime() const { return t_final_; }
  /// max |q_i| over the samples, for i in {kRoll, kPitch, kPhi2, kPhi3} [rad].
  double maxAbsAngle(int coord) const {
    switch (coord) {
      case kRoll: return ang_[0];
      case kPitch: return ang_[1];
      case kPhi2: return ang_[2];
      case kPhi3: return ang_[3];
      default: break;
    }
    throw InvalidInputError("MetricsAccumulator::maxAbsAngle: expected kRoll, kPitch, kPhi2 or kPhi3");
  }

  /// The metrics of the file comment, with the counters of `stats`.
  /// \throws InvalidInputError if no sample was added.
  ClosedLoopMetrics finish(const IntegratorStats& stats) const {
    if (n_ == 0) throw InvalidInputError("closed-loop metrics: no samples");
    constexpr double deg = 180.0 / kPi;
    ClosedLoopMetrics m;
    const char* names[4] = {"x", "y", "z", "yaw"};
    if (tracked_) {
      for (int k = 0; k < 4; ++k) {
        const double s = k == 3 ? deg : 1.0;
        const std::string p = std::string(names[k]) + "_", u = k == 3 ? "_deg" : "";
        m.set(p + "rms" + u, std::sqrt(se_[k] / static_cast<double>(n_)) * s);  // NOLINT(performance-inefficient-string-concatenation): error-message / setup path, not the hot loop
        m.set(p + "max" + u, mx_[k] * s);  // NOLINT(performance-inefficient-string-concatenation): error-message / setup path, not the hot loop
        m.set(p + "final" + u, std::abs(ef_[k]) * s);  // NOLINT(performance-inefficient-string-concatenation): error-message / setup path, not the hot loop
      }
      m.set("point_final", std::hypot(ef_[0], ef_[1]));
      // Overshoot of each moving axis beyond its final reference, relative to the net move.
      for (int k = 0; k < 3; ++k) {
        const double move = ref1_[k] - ref0_[k];
        if (std::abs(move) < 1e-12) continue;
        const double worst = move > 0 ? pmax_[k] - ref1_[k] : ref1_[k] - pmin_[k];
        m.set(std::string(names[k]) + "_overshoot_pct", 100.0 * std::max(0.0, worst) / std::abs(move));
      }
      m.set("x_reached", q_final_[kX]);
      m.set("y_reached", q_final_[kY]);
      m.set("z_reached", q_final_[kZ]);
      m.set("yaw_reached_deg", q_final_[kYaw] * deg);
    }
    m.set("roll_max_deg", ang_[0] * deg);
    m.set("pitch_max_deg", ang_[1] * deg);
    m.set("phi2_max_deg", ang_[2] * deg);
    m.set("phi3_max_deg", ang_[3] * deg);
    for (int k = 0; k < 4; ++k) m.set(std::string(kTorqueNames[k]) + "_max", tq_[k]);
    m.set("omega3_min", wmin_[0]);
    m.set("omega3_max", wmax_[0]);
    m.set("omega4_min", wmin_[1]);
    m.set("omega4_max", wmax_[1]);
    if (tracked_) m.set("condition_max", cond_max_);
    m.set("steps", static_cast<double>(stats.steps));
    m.set("rhs_evals", static_cast<double>(stats.totalRhsEvals()));
    return m;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::size_t n_ = 0;
  bool tracked_ = false;
  double se_[4] = {0, 0, 0, 0}, mx_[4] = {0, 0, 0, 0}, ef_[4] = {0, 0, 0, 0};
  double ref0_[3] = {0, 0, 0}, ref1_[3] = {0, 0, 0};
  double pmax_[3] = {-kInf, -kInf, -kInf}, pmin_[3] = {kInf, kInf, kInf};
  double ang_[4] = {0, 0, 0, 0}, tq_[4] = {0, 0, 0, 0};
  double wmin_[2] = {kInf, kInf}, wmax_[2] = {-kInf, -kInf};
  double cond_max_ = 0, t_final_ = 0;
  VecQ<double> q_final_ = VecQ<double>::Zero();
};

/// The metrics of a log's rows. \throws InvalidInputError if the log has no rows.
inline ClosedLoopMetrics computeMetrics(const ClosedLoopLog& log) {
  if (log.rows.empty()) throw InvalidInputError("closed-loop metrics: the log has no rows");
  MetricsAccumulator acc;
  for (const ClosedLoopRow& r : log.rows) acc.add(r.t, r.q, r.qd, r.u);
  return acc.finish(log.result.stats);
}

/// Checks every target.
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

/// True when every target passed (also for no targets).
inline bool allPassed(const std::vector<TargetResult>& targets) {
  return std::all_of(targets.begin(), targets.end(), [](const TargetResult& t) { return t.passed; });
}

}  // namespace acuav
