/// \file closed_loop.hpp
/// \brief The record of a closed-loop run (state, torques, reference and controller diagnostics
///        at every output time), an observer that fills it for any integrator of
///        integration/, and the CSV writer. Needs Eigen only.
///
/// CSV columns (header line, then one row per output time, 17 significant digits):
///   t                                   time [s]
///   x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4          q (Eq. 2.5)
///   x_dot ... theta4_dot                qd (same order; theta3_dot, theta4_dot = rotor speeds)
///   T1c3 Tc22 T233 T243                 the controller's torques at that state [N m]
///   x_ref x_dot_ref x_ddot_ref          reference of the base point B [m, m/s, m/s^2]
///   y_ref y_dot_ref y_ddot_ref
///   z_ref z_dot_ref z_ddot_ref z_dddot_ref
///   yaw_ref yaw_dot_ref yaw_ddot_ref    reference of phi3' [rad, rad/s, rad/s^2] (unwrapped)
///   phi2_ref phi3_ref                   the tilt servo's references [rad]
///   ax_cmd ay_cmd                       commanded horizontal acceleration [m/s^2]
///   azimuth_weight                      phi3* blend weight (0 at zero tilt .. 1)
///   condition                           2-norm condition number of the solved matrix
/// The state columns have the names of integration/common.hpp's stateNames() (the simulation
/// CSV), so one plot script reads both.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/control/computed_torque.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/io/atomic_file.hpp"

namespace acuav {

/// One output row.
struct ClosedLoopRow {
  double t = 0;
  VecQ<double> q = VecQ<double>::Zero();
  VecQ<double> qd = VecQ<double>::Zero();
  ControlOutput u;  ///< the controller evaluated at (t, q, qd): the torques the plant saw
};

/// The rows of a run and the integrator's outcome.
struct ClosedLoopLog {
  std::vector<ClosedLoopRow> rows;
  IntegrationResult result;
};

/// An observer for CvodeIntegrator / Rk4Integrator::integrate(): re-evaluates the (pure)
/// controller at each output state and stores the row.
struct ClosedLoopRecorder {
  const ComputedTorqueController* controller;
  ClosedLoopLog* log;
  void operator()(double t, const VecX& x) {
    ClosedLoopRow r;
    r.t = t;
    r.q = x.head<kNq>();
    r.qd = x.tail<kNq>();
    r.u = controller->evaluate(t, r.q, r.qd);
    log->rows.push_back(std::move(r));
  }
};

/// Runs `integrator` (constructed with a copy of `controller` as its actuation) from x0 over
/// t_out and records every output row.
template <typename Integrator>
ClosedLoopLog runClosedLoop(Integrator& integrator, const ComputedTorqueController& controller,
                            const VecX& x0, const std::vector<double>& t_out) {
  ClosedLoopLog log;
  log.rows.reserve(t_out.size());
  ClosedLoopRecorder rec{&controller, &log};
  integrator.setBreakpoints(controller.reference().breakpoints());
  log.result = integrator.integrate(t_out.empty() ? 0.0 : t_out.front(), x0, t_out, rec);
  return log;
}

/// The columns the controller adds after the 25 of a simulation CSV (t, 20 states, 4 torques;
/// io/trajectory_csv.hpp), in order. For io::TrajectoryCsvWriter::addColumns().
inline std::vector<std::string> controlColumnNames() {
  return {"x_ref", "x_dot_ref", "x_ddot_ref", "y_ref", "y_dot_ref", "y_ddot_ref",
          "z_ref", "z_dot_ref", "z_ddot_ref", "z_dddot_ref", "yaw_ref", "yaw_dot_ref",
          "yaw_ddot_ref", "phi2_ref", "phi3_ref", "ax_cmd", "ay_cmd", "azimuth_weight",
          "condition"};
}

/// Writes the controlColumnNames() values of one evaluation into out[0 .. 18].
inline void controlColumnValues(const ControlOutput& u, double* out) {
  const double v[] = {u.x.pos, u.x.vel, u.x.acc, u.y.pos, u.y.vel, u.y.acc, u.z.pos,
                      u.z.vel, u.z.acc, u.z.jerk, u.yaw.pos, u.yaw.vel, u.yaw.acc, u.phi2_ref,
                      u.phi3_ref, u.a_horizontal[0], u.a_horizontal[1], u.azimuth_weight,
                      u.condition};
  std::copy(std::begin(v), std::end(v), out);
}

/// The CSV column names, in order (see the file comment).
inline std::vector<std::string> closedLoopCsvColumns() {
  std::vector<std::string> c{"t"};
  for (const std::string& n : stateNames()) c.push_back(n);
  for (const char* n : kTorqueNames) c.push_back(n);
  for (const std::string& n : controlColumnNames()) c.push_back(n);
  return c;
}

/// Writes the log as CSV (the columns of closedLoopCsvColumns(), 17 significant digits) through
/// io::AtomicFile: to "<path>.tmp.<pid>", renamed over `path` at the end, so a failed write
/// leaves a previous file intact.
/// \throws std::invalid_argument if `path` cannot be written (empty, a directory, a missing
///         directory, no permission); std::runtime_error naming the column and t for a value that
///         is not finite, or when a write fails (nothing is renamed then).
inline void writeClosedLoopCsv(const ClosedLoopLog& log, const std::string& path) {
  io::AtomicFile file(path);
  std::ostream& os = file.stream();
  const std::vector<std::string> cols = closedLoopCsvColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) os << (i ? "," : "") << cols[i];
  os << '\n';
  std::vector<double> v(cols.size());
  std::string line;
  char buf[40];
  for (const ClosedLoopRow& r : log.rows) {
    const ControlOutput& u = r.u;
    std::size_t n = 0;
    v[n++] = r.t;
    for (int i = 0; i < kNq; ++i) v[n++] = r.q[i];
    for (int i = 0; i < kNq; ++i) v[n++] = r.qd[i];
    for (int i = 0; i < kNQ; ++i) v[n++] = u.Q[i];
    controlColumnValues(u, v.data() + n);
    line.clear();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        std::snprintf(buf, sizeof buf, "%.17g", r.t);
        throw std::runtime_error("closed-loop CSV '" + path + "': non-finite value in column '" +
                                 cols[i] + "' at t = " + buf + " s; nothing written");
      }
      std::snprintf(buf, sizeof buf, "%.17g", v[i]);
      if (i) line += ',';
      line += buf;
    }
    line += '\n';
    os << line;
  }
  file.commit();
}

}  // namespace acuav
