/// \file pid_poles.hpp
/// \brief The roots of the third-order error polynomial of the PID loops (pid.hpp), from an
///        eigenvalue solve. A header of its own so that the programs that only run the
///        controllers (every includer of computed_torque.hpp) do not compile Eigen's general
///        eigenvalue solver.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "acuav/control/pid.hpp"

namespace acuav {

/// Roots of s^3 + Kd s^2 + Kp s + Ki (the third-order error equation of erratum 6), from the
/// eigenvalues of the companion matrix.
inline Eigen::Vector3cd pidPoles(const PidGains& g) {
  Eigen::Matrix3d C;
  C << -g.kd, -g.kp, -g.ki, 1, 0, 0, 0, 1, 0;
  return Eigen::EigenSolver<Eigen::Matrix3d>(C, false).eigenvalues();
}

}  // namespace acuav
