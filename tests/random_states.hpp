/// \file random_states.hpp
/// \brief Test helper: the generic random states (q, qd, Q) on which the structured solve and
///        the reduced path are compared with the dense 30x30 solution.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <random>

#include "acuav/state.hpp"

namespace acuav::test {

struct RandomState {
  VecQ<double> q, qd;
  VecTau<double> Q;
};

/// Generic states: any yaw and spin angle, roll/pitch away from gimbal lock, platform tilt up
/// to 1 rad, rotor speeds up to 1200 rad/s (both drag fits), base rates up to 5 rad/s, torques
/// in [-1, 1] N m.
inline RandomState randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomState s;
  for (int i = 0; i < kNq; ++i) {
    s.q[i] = 3.0 * u(rng);
    s.qd[i] = 5.0 * u(rng);
  }
  s.q[kRoll] = 1.4 * u(rng);
  s.q[kPitch] = 1.4 * u(rng);
  s.q[kPhi2] = u(rng);
  s.q[kPhi3] = u(rng);
  s.qd[kTheta3] = 1200.0 * u(rng);
  s.qd[kTheta4] = 1200.0 * u(rng);
  for (int i = 0; i < kNQ; ++i) s.Q[i] = u(rng);
  return s;
}

/// |a - ref| / |ref| (2-norms).
inline double relErr(const Eigen::VectorXd& a, const Eigen::VectorXd& ref) {
  return (a - ref).norm() / std::max(ref.norm(), 1e-300);
}

}  // namespace acuav::test
