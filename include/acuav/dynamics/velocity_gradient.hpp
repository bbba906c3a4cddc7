/// \file velocity_gradient.hpp
/// \brief The gradient with respect to qd, at a fixed q, of the work-like sum
///
///   phi(qd) = sum_k lf_k . f_k(q, qd) + ln_k . n_k(q, qd)
///
/// of the known body loads f_k, n_k (computeBodyLoads(): gravity, the bias accelerations a0_k,
/// alpha0_k, the gyroscopic moments and the aerodynamic loads of computeLoads()) for fixed weights
/// lf_k, ln_k. In reverse mode, written out by hand: one sweep back through computeBodyLoads(),
/// computeLoads() and computeVelocityTerms(), whatever the number of directions it is then
/// contracted with. The controller uses it with lf_k = V_k w, ln_k = Omega_k w, w = M^-1 e_z:
/// then grad . v = d(z'')/d(qd) . v for any velocity direction v
/// (control/extended_control_matrices.hpp).
///
/// The forward formulas it differentiates are those of computeVelocityTerms()
/// (kinematics/influence_coefficients.hpp), computeLoadsFrom() (aerodynamics.hpp) and
/// computeBodyLoadsFrom() (reduced_dynamics.hpp); a change there must be made here too.
/// tests/test_velocity_gradient.cpp checks it against those templates run in forward mode
/// (Dual<10> over the double positions) for every combination of the loads, and the controller's
/// test against the dense 30x30 path.
#pragma once

#include <array>
#include <cmath>

#include "acuav/math/scalar.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"

namespace acuav {

namespace detail {
/// d/d omega of a . (omega x (omega x r)) = (a . omega)(omega . r) - (a . r)(omega . omega).
inline Vec3<double> doubleCrossGradient(const Vec3<double>& a, const Vec3<double>& omega,
                                        const Vec3<double>& r) {
  return a * omega.dot(r) + r * a.dot(omega) - 2.0 * a.dot(r) * omega;
}
/// d|w|/dw as the forward scalars take it (Dual and Eigen::AutoDiffScalar: -1 below 0, else 1).
inline double absSlope(double w) { return w < 0 ? -1.0 : 1.0; }
}  // namespace detail

/// grad_qd phi at (q, qd) for the weights lf, ln (resolution frames of the bodies, as f_k, n_k).
/// \param[in] k the kinematics of (q, qd) (computeKinematics(): positions, omega and v are read)
ACUAV_COMPILED_INLINE VecQ<double> bodyLoadsVelocityGradient(const Model& m, const KinematicsTpl<double>& k,
                                              const VecQ<double>& qd,
                                              const std::array<Vec3<double>, 4>& lf,
                                              const std::array<Vec3<double>, 4>& ln);

#if ACUAV_COMPILED_BODY
ACUAV_COMPILED_INLINE VecQ<double> bodyLoadsVelocityGradient(const Model& m, const KinematicsTpl<double>& k,
                                              const VecQ<double>& qd,
                                              const std::array<Vec3<double>, 4>& lf,
                                              const std::array<Vec3<double>, 4>& ln) {
  const LoadOptions& opt = m.loads();
  VecQ<double> g = VecQ<double>::Zero();
  const std::array<double, 4> mass = bodyMasses(m);
  const std::array<Vec3<double>, 4> J = bodyInertias(m);
  // computeBodyLoadsFrom(): f = m (g - a0) + F, n = M - J alpha0 - omega x J omega.
  std::array<Vec3<double>, 4> a0b, al0b, omb;
  for (int b = 0; b < 4; ++b) {
    const Vec3<double>& w = k.omega[b];
    a0b[b] = -mass[b] * lf[b];
    al0b[b] = -J[b].cwiseProduct(ln[b]);
    // d/dw of ln . (w x Jw) = Jw x ln + J (ln x w).
    omb[b] = -(J[b].cwiseProduct(w).cross(ln[b]) + J[b].cwiseProduct(ln[b].cross(w)));
  }
  // The loads (computeLoadsFrom()), weighted by F-bar = lf, M-bar = ln.
  const double w3 = qd[kTheta3], w4 = qd[kTheta4];
  auto liftSlope = [&](double w) { return 2.0 * m.pF2() * w + m.pF1() * detail::absSlope(w); };
  if (opt.lift) {
    g[kTheta3] += lf[kB3][2] * liftSlope(w3);
    g[kTheta4] += lf[kB4][2] * liftSlope(w4);
  }
  if (opt.drag_moment) {
    // moment = -sgn(w) D(|w|) with sgn a constant: d/dw = -sgn(w) D'(|w|) d|w|/dw.
    auto dragSlope = [&](double w) {
      const double a = std::abs(w);
      const double d = a <= m.omega_switch() ? 2.0 * m.pM2() * a + m.pM1() : 2.0 * m.pM2h() * a + m.pM1h();
      return -signOf(w) * d * detail::absSlope(w);
    };
    g[kTheta3] += ln[kB3][2] * dragSlope(w3);
    g[kTheta4] += ln[kB4][2] * dragSlope(w4);
  }
  if (opt.downwash) {
    // F = f_dw n_dw[axis] e_axis and M = (depth e3) x F on B1 for axis 0, 1; f_dw = c (lift3 + lift4).
    const double hz = downwashDistance(m);
    const double c = 50.0 * m.CD() * m.lf() * m.hf() / (kPi * hz * hz);
    const Vec3<double> n_dw = -k.C12.col(2);
    const double depth = -(m.c1() + (m.tp() + m.hf()) / 2.0);
    const double kappa = n_dw[0] * (lf[kB1][0] + depth * ln[kB1][1]) + n_dw[1] * (lf[kB1][1] - depth * ln[kB1][0]);
    g[kTheta3] += c * kappa * liftSlope(w3);
    g[kTheta4] += c * kappa * liftSlope(w4);
  }
  if (opt.damping) {
    g[kRoll] -= m.Kd() * ln[kB1][0];
    g[kPitch] -= m.Kd() * ln[kB1][1];
  }
  if (opt.translational_drag) {
    // F -= cDrag |v| v on B1, v = V1 qd: d/dv of -cDrag |v| (lf . v).
    const Vec3<double>& v = k.v[kB1];
    const double n2 = v.squaredNorm();
    if (n2 > 0.0) {
      const double nv = std::sqrt(n2);
      const Vec3<double> vb = -m.cDrag() * (nv * lf[kB1] + (lf[kB1].dot(v) / nv) * v);
      g.head<6>().noalias() += k.V[kB1].leftCols<6>().transpose() * vb;
    }
  }

  // computeVelocityTerms(), backwards.
  const Mat3<double> C21 = k.C12.transpose();
  const Vec3<double>& w1 = k.omega[kB1];
  const Vec3<double>& w2 = k.omega[kB2];
  const Vec3<double> rBC1(0, 0, m.c1()), rBQ(0, 0, m.l0());
  const std::array<double, 3> shaft = {m.c2(), m.h0(), m.h0() + m.h1()};
  Vec3<double> w1b = omb[kB1], w2b = omb[kB2];
  Vec3<double> al1b = al0b[kB1], al2b = al0b[kB2];
  // a0_b = aQ2 + alpha0_2 x r_b + omega2 x (omega2 x r_b), b = B2..B4.
  Vec3<double> aQ2b = Vec3<double>::Zero();
  for (int b = 1; b < 4; ++b) {
    const Vec3<double> r(0, 0, shaft[b - 1]);
    aQ2b += a0b[b];
    al2b += r.cross(a0b[b]);
    w2b += detail::doubleCrossGradient(a0b[b], w2, r);
  }
  // aQ2 = C21 aQ1, aQ1 = alpha0_1 x rBQ + omega1 x (omega1 x rBQ); a0_1 likewise with rBC1.
  const Vec3<double> aQ1b = k.C12 * aQ2b;
  al1b += rBQ.cross(aQ1b) + rBC1.cross(a0b[kB1]);
  w1b += detail::doubleCrossGradient(aQ1b, w1, rBQ) + detail::doubleCrossGradient(a0b[kB1], w1, rBC1);
  // alpha0_3,4 = alpha0_2 + (omega2_y, -omega2_x, 0) theta_dot.
  for (int b = 2; b < 4; ++b) {
    const int th = b == kB3 ? kTheta3 : kTheta4;
    al2b += al0b[b];
    w2b[1] += al0b[b][0] * qd[th];
    w2b[0] -= al0b[b][1] * qd[th];
    g[th] += al0b[b][0] * w2[1] - al0b[b][1] * w2[0];
  }
  // alpha0_2 = C21 alpha0_1 + (C21 omega1) x omega21 + u p2d p3d, omega21 = (-sp2 p3d, p2d, cp2 p3d).
  const double sp2 = k.sin_phi2, cp2 = k.cos_phi2;
  const double p2d = qd[kPhi2], p3d = qd[kPhi3];
  const Vec3<double> w1in2 = C21 * w1;
  const Vec3<double> w21(-sp2 * p3d, p2d, cp2 * p3d);
  al1b += k.C12 * al2b;
  const Vec3<double> w1in2b = w21.cross(al2b);
  const Vec3<double> w21b = al2b.cross(w1in2);
  const double ub = -cp2 * al2b[0] - sp2 * al2b[2];
  g[kPhi2] += ub * p3d + w21b[1];
  g[kPhi3] += ub * p2d - sp2 * w21b[0] + cp2 * w21b[2];
  w1b += k.C12 * w1in2b;
  // alpha0_1 (the Gamma_1 qd qd of Eq. 2.42).
  const double s1 = k.sin_roll, c1 = k.cos_roll, s2 = k.sin_pitch, c2 = k.cos_pitch;
  const double r1d = qd[kRoll], r2d = qd[kPitch], r3d = qd[kYaw];
  g[kRoll] += al1b[1] * (-r2d * s1 + r3d * c2 * c1) + al1b[2] * (-r2d * c1 - r3d * c2 * s1);
  g[kPitch] += al1b[0] * (-r3d * c2) + al1b[1] * (-r1d * s1 - r3d * s2 * s1) + al1b[2] * (-r1d * c1 - r3d * s2 * c1);
  g[kYaw] += al1b[0] * (-r2d * c2) + al1b[1] * (-r2d * s2 * s1 + r1d * c2 * c1) +
             al1b[2] * (-r2d * s2 * c1 - r1d * c2 * s1);
  // omega3,4 = omega2 + e3 theta_dot; omega2 = Omega_2 qd; omega1 = Omega_1 qd.
  for (int b = 2; b < 4; ++b) {
    w2b += omb[b];
    g[b == kB3 ? kTheta3 : kTheta4] += omb[b][2];
  }
  g.segment<5>(kRoll).noalias() += k.Omega[kB2].middleCols<5>(kRoll).transpose() * w2b;
  g.segment<3>(kRoll).noalias() += k.Omega[kB1].middleCols<3>(kRoll).transpose() * w1b;
  return g;
}
#endif

}  // namespace acuav
