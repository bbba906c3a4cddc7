/// \file closed_loop.hpp
/// \brief The record of a closed-loop run (state, torques, reference and controller diagnostics
///        at every output time) and the names and values of the controller's CSV columns
///        (io/trajectory_csv.hpp writes them). Needs Eigen only; writes no files.
///
/// The controller's columns, after the 25 of a simulation CSV (t, 20 states, 4 torques):
///   x_ref x_dot_ref x_ddot_ref          reference of the base point B [m, m/s, m/s^2]
///   y_ref y_dot_ref y_ddot_ref
///   z_ref z_dot_ref z_ddot_ref z_dddot_ref
///   yaw_ref yaw_dot_ref yaw_ddot_ref    reference of phi3' [rad, rad/s, rad/s^2] (unwrapped)
///   phi2_ref phi3_ref                   the tilt servo's references [rad]
///   ax_cmd ay_cmd                       commanded horizontal acceleration [m/s^2]
///   azimuth_weight                      phi3* blend weight (0 at zero tilt .. 1)
///   condition                           2-norm condition number of the solved matrix
#pragma once

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/control/computed_torque.hpp"
#include "acuav/integration/common.hpp"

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

}  // namespace acuav
