/// \file sim_helpers.hpp
/// \brief Shared pieces of the tests/test_sim_*.cpp files: a reproducible random state and the
///        mechanical energy from the core kinematics.
#pragma once

#include <random>

#include "acuav/acuav.hpp"
#include "acuav/integration/common.hpp"

namespace acuav::test {

/// A reproducible, excited state: positions within 1 m, angles within 0.3 a rad, rates
/// within 0.5 a (m/s, rad/s), rotor speeds within 50 rad/s of the hover speed (lower negative).
inline VecX randomState(unsigned seed, double a = 1.0) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VecX x;
  for (int i = 0; i < 3; ++i) x[i] = u(gen);
  for (int i = 3; i < 8; ++i) x[i] = 0.3 * a * u(gen);
  x[kTheta3] = 3.0 * u(gen);
  x[kTheta4] = 3.0 * u(gen);
  for (int i = kNq; i < kNq + 8; ++i) x[i] = 0.5 * a * u(gen);
  x[kNq + kTheta3] = -628.0 + 50.0 * u(gen);
  x[kNq + kTheta4] = 628.0 + 50.0 * u(gen);
  return x;
}

/// The parts of the mechanical energy: kinetic sum_k 1/2 m_k |v_k|^2 + 1/2 w_k^T J_k w_k and
/// potential sum_k m_k g z_k, from computeKinematics (v_k and w_k resolved in the body's
/// resolution frame; the norms do not depend on the frame; J3, J4 are axisymmetric in F2).
struct Energy {
  double kinetic = 0, potential = 0;
  double total() const { return kinetic + potential; }
};

inline Energy mechanicalEnergy(const Model& m, const VecX& x) {
  const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
  const KinematicsTpl<double> k = computeKinematics(m, q, qd);
  const double mass[4] = {m.m1(), m.m2(), m.m3(), m.m4()};
  const Mat3<double> J[4] = {m.J1(), m.J2(), m.J3(), m.J4()};
  Energy e;
  for (int b = 0; b < 4; ++b) {
    e.kinetic += 0.5 * mass[b] * k.v[b].squaredNorm() + 0.5 * k.omega[b].dot(J[b] * k.omega[b]);
    e.potential += mass[b] * m.g() * k.rC[b][2];
  }
  return e;
}

}  // namespace acuav::test
