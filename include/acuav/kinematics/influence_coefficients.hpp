/// \file influence_coefficients.hpp
/// \brief Kinematics of Chapter 2: rotation matrices, angular and linear velocity influence
///        coefficients (Omega_k, V'_k) and the bias terms alpha0_k, a0_k of the accelerations.
///
/// Resolution frames (Section 3.4): B1 in F1; B2, B3, B4 in F2 (the propellers' non-spinning
/// frames, Eq. 2.3). With them, for every body k (index 0..3 for B1..B4):
///
///   omega_k = Omega_k qd                         Eqs. (2.20), (2.25), (2.30), (2.37)
///   v_k     = V'_k qd                            Eqs. (2.75), (2.79), (2.83), (2.87)
///   alpha_k = Omega_k qdd + alpha0_k             Eq. (2.56)
///   a_k     = V'_k qdd + a0_k                    Eq. (2.106)
///
/// where v_k and a_k are the velocity and acceleration of the mass centre C_k relative to F0,
/// resolved in the body's resolution frame. The thesis obtains the same quantities by
/// differentiating the resolved position vectors (2.64)-(2.72); here they are built by the
/// equivalent rigid-body composition B -> C1, B -> Q -> C2 / P1 / P2, which costs a handful of
/// cross products. Equivalence is tested against finite differences (tests/test_kinematics.cpp).
#pragma once

#include <array>

#include "acuav/fwd.hpp"
#include "acuav/math/rotation.hpp"
#include "acuav/model.hpp"
#include "acuav/state.hpp"

namespace acuav {

/// Body indices into the arrays of KinematicsTpl.
enum Body : int { kB1 = 0, kB2 = 1, kB3 = 2, kB4 = 3 };

/// Everything the kinematics stage computes for one (q, qd). Filled by computeKinematics().
template <typename S>
struct KinematicsTpl {
  Mat3<S> C01;  ///< F1 -> F0, Eq. (2.9): Rz(phi3') Ry(phi2') Rx(phi1')
  Mat3<S> C12;  ///< F2 -> F1, Eq. (2.10): Rz(phi3) Ry(phi2)
  Mat3<S> C02;  ///< F2 -> F0, Eq. (2.13)
  Mat3<S> C1c;  ///< Fc -> F1, Eq. (3.17): Rz(phi3)
  Mat3<S> Cc2;  ///< F2 -> Fc, Eq. (3.17): Ry(phi2)
  std::array<Vec3<S>, 4> omega;    ///< angular velocity of B_k / F0 in its resolution frame
  std::array<Mat3x10<S>, 4> Omega; ///< angular velocity influence coefficients (3x10)
  std::array<Mat3x10<S>, 4> V;     ///< linear velocity influence coefficients V'_k of C_k (3x10)
  std::array<Vec3<S>, 4> alpha0;   ///< angular acceleration bias, Eq. (2.56)
  std::array<Vec3<S>, 4> a0;       ///< mass-centre acceleration bias, Eq. (2.106)
  std::array<Vec3<S>, 4> v;        ///< mass-centre velocity V'_k qd, resolution frame
  std::array<Vec3<S>, 4> rC;       ///< mass-centre positions C1..C4 in F0, Eqs. (2.63)-(2.71)
  Vec3<S> rQ;                      ///< universal-joint centre Q in F0, Eq. (2.61)
  /// sin and cos of roll phi1', pitch phi2' and tilt phi2, as the bias terms use them
  /// (computeVelocityTerms()).
  S sin_roll = S(0), cos_roll = S(0), sin_pitch = S(0), cos_pitch = S(0), sin_phi2 = S(0),
    cos_phi2 = S(0);
};

/// The velocity-dependent part of the kinematics (omega, alpha0, a0; not v) from its position part
/// `k` (rotations, Omega_k, V_k, the sines) and qd, in the scalar SV of qd: computeKinematics()
/// runs it with SV = SP, and the controller, which differentiates along velocities at a fixed q,
/// with SV a dual number over the double position part (control/extended_control_matrices.hpp).
/// \param[out] omega, alpha0, a0 as the fields of KinematicsTpl of the same names
template <typename SP, typename SV>
void computeVelocityTerms(const ModelTpl<SP>& model, const KinematicsTpl<SP>& k, const VecQ<SV>& qd,
                          std::array<Vec3<SV>, 4>& omega, std::array<Vec3<SV>, 4>& alpha0,
                          std::array<Vec3<SV>, 4>& a0) {
  const SP zp(0);
  const SV zero(0);
  const SP &s1 = k.sin_roll, &c1 = k.cos_roll, &s2 = k.sin_pitch, &c2 = k.cos_pitch;
  const SP &sp2 = k.sin_phi2, &cp2 = k.cos_phi2;
  const Mat3x10<SP>& W1 = k.Omega[kB1];
  const Mat3x10<SP>& W2 = k.Omega[kB2];
  const Mat3<SP> C21 = k.C12.transpose();
  // Only the columns phi1'..phi3 (and the spin) are nonzero.
  omega[kB1].noalias() = W1.template middleCols<3>(kRoll) * qd.template segment<3>(kRoll);
  omega[kB2].noalias() = W2.template middleCols<5>(kRoll) * qd.template segment<5>(kRoll);
  omega[kB3] = omega[kB2];
  omega[kB3][2] += qd[kTheta3];
  omega[kB4] = omega[kB2];
  omega[kB4][2] += qd[kTheta4];

  // --- Angular acceleration bias terms, Eq. (2.56) -----------------------------------------
  const SV &r1d = qd[kRoll], &r2d = qd[kPitch], &r3d = qd[kYaw];
  const SV &p2d = qd[kPhi2], &p3d = qd[kPhi3];
  // d/dt of W1 times qd (the Gamma_1kj qd_k qd_j of Eq. 2.42).
  alpha0[kB1] << -r3d * r2d * c2,
      -r2d * r1d * s1 - r3d * r2d * s2 * s1 + r3d * r1d * c2 * c1,
      -r2d * r1d * c1 - r3d * r2d * s2 * c1 - r3d * r1d * c2 * s1;
  // B2: alpha2 = C21 alpha1 + (C21 omega1) x omega21 + d/dt(Ry^T u3) phi3d, Eq. (2.46).
  const Vec3<SV> omega1_in2 = C21 * omega[kB1];
  const Vec3<SV> omega21(-sp2 * p3d, p2d, cp2 * p3d);
  alpha0[kB2].noalias() = C21 * alpha0[kB1];
  alpha0[kB2] += omega1_in2.cross(omega21) + Vec3<SP>(-cp2, zp, -sp2) * (p2d * p3d);
  // B3, B4 in the non-spinning frame F2: + omega2 x (theta_dot u3), Eqs. (2.50), (2.54).
  const Vec3<SV>& w2 = omega[kB2];
  alpha0[kB3] = alpha0[kB2] + Vec3<SV>(w2[1], -w2[0], zero) * qd[kTheta3];
  alpha0[kB4] = alpha0[kB2] + Vec3<SV>(w2[1], -w2[0], zero) * qd[kTheta4];

  // --- Linear acceleration bias terms, Eq. (2.106) -----------------------------------------
  // a_P = a_O + alpha x r + omega x (omega x r); the qdd part of alpha is in V'.
  const Vec3<SP> rBC1(zp, zp, model.c1());
  const Vec3<SP> rBQ(zp, zp, model.l0());
  const std::array<SP, 3> shaft = {model.c2(), model.h0(), model.h0() + model.h1()};  // Q -> C2, P1, P2
  const Vec3<SV>& w1 = omega[kB1];
  a0[kB1] = alpha0[kB1].cross(rBC1) + w1.cross(w1.cross(rBC1));
  const Vec3<SV> aQ1 = alpha0[kB1].cross(rBQ) + w1.cross(w1.cross(rBQ));
  const Vec3<SV> aQ2 = C21 * aQ1;
  for (int b = 1; b < 4; ++b) {
    const Vec3<SP> r(zp, zp, shaft[b - 1]);
    a0[b] = aQ2 + alpha0[kB2].cross(r) + w2.cross(w2.cross(r));
  }
}

/// Computes rotations, influence coefficients and bias terms.
/// \param[in] model parameters (uses l0, c1, c2, h0, h1)
/// \param[in] q  generalized coordinates (dim 10), Eq. (2.5)
/// \param[in] qd generalized velocities (dim 10)
/// \param[out] k filled completely
template <typename S>
void computeKinematics(const ModelTpl<S>& model, const VecQ<S>& q, const VecQ<S>& qd,
                       KinematicsTpl<S>& k) {
  using std::cos;
  using std::sin;
  const S s1 = sin(q[kRoll]), c1 = cos(q[kRoll]);
  const S s2 = sin(q[kPitch]), c2 = cos(q[kPitch]);
  const S s3 = sin(q[kYaw]), c3 = cos(q[kYaw]);
  const S sp2 = sin(q[kPhi2]), cp2 = cos(q[kPhi2]);
  const S sp3 = sin(q[kPhi3]), cp3 = cos(q[kPhi3]);
  const S zero(0), one(1);

  // Rotation matrices, Eqs. (2.9), (2.10), (3.17), built from the sines computed once.
  Mat3<S> Rx1, Ry2, Rz3;
  Rx1 << one, zero, zero, zero, c1, -s1, zero, s1, c1;
  Ry2 << c2, zero, s2, zero, one, zero, -s2, zero, c2;
  Rz3 << c3, -s3, zero, s3, c3, zero, zero, zero, one;
  k.C01.noalias() = Rz3 * Ry2 * Rx1;
  k.C1c << cp3, -sp3, zero, sp3, cp3, zero, zero, zero, one;
  k.Cc2 << cp2, zero, sp2, zero, one, zero, -sp2, zero, cp2;
  k.C12.noalias() = k.C1c * k.Cc2;
  k.C02.noalias() = k.C01 * k.C12;
  const Mat3<S> C21 = k.C12.transpose();
  const Mat3<S> C10 = k.C01.transpose();
  const Mat3<S> C20 = k.C02.transpose();

  // --- Angular velocity influence coefficients -------------------------------------------
  // B1 in F1, Eq. (2.20) / rows of (2.57): omega1 = E(phi1', phi2') [phi1'd, phi2'd, phi3'd].
  Mat3x10<S>& W1 = k.Omega[kB1];
  W1.setZero();
  W1.col(kRoll) << one, zero, zero;
  W1.col(kPitch) << zero, c1, -s1;
  W1.col(kYaw) << -s2, c2 * s1, c1 * c2;
  // B2 in F2, Eq. (2.25) / (2.58): omega2 = C21 omega1 + Ry(phi2)^T u3 phi3d + u2 phi2d.
  Mat3x10<S>& W2 = k.Omega[kB2];
  W2.setZero();
  W2.template middleCols<3>(kRoll).noalias() = C21 * W1.template middleCols<3>(kRoll);
  W2.col(kPhi2) << zero, one, zero;
  W2.col(kPhi3) << -sp2, zero, cp2;
  // B3, B4 in F2, Eqs. (2.31), (2.38): add the spin about u3^(2).
  k.Omega[kB3] = W2;
  k.Omega[kB3](2, kTheta3) = one;
  k.Omega[kB4] = W2;
  k.Omega[kB4](2, kTheta4) = one;

  // --- Linear velocity influence coefficients ----------------------------------------------
  // v_P = C^(res,0) vB + omega x r, composed along B -> C1 and B -> Q -> C2 / P1 / P2.
  const std::array<S, 3> shaft = {model.c2(), model.h0(), model.h0() + model.h1()};  // Q -> C2, P1, P2

  // omega x (d u3) = -(d u3)~ omega = d (omega_2, -omega_1, 0): rows of W scaled and swapped.
  auto crossUp = [&](const S& d, const auto& W) {
    Mat3<S> out;
    out.row(0) = d * W.row(1);
    out.row(1) = -d * W.row(0);
    out.row(2).setZero();
    return out;
  };
  const auto W1a = W1.template middleCols<3>(kRoll);  // the nonzero columns of Omega_1
  Mat3x10<S>& V1 = k.V[kB1];
  V1.setZero();
  V1.template leftCols<3>() = C10;
  V1.template middleCols<3>(kRoll) = crossUp(model.c1(), W1a);  // omega1 x rBC1
  // Velocity of Q resolved in F2 (shared by B2, B3, B4).
  Mat3x10<S> VQ2 = Mat3x10<S>::Zero();
  VQ2.template leftCols<3>() = C20;
  VQ2.template middleCols<3>(kRoll).noalias() = C21 * crossUp(model.l0(), W1a);
  for (int b = 1; b < 4; ++b) {
    k.V[b] = VQ2;
    // omega2 x (d u3) = d (-u3~) omega2: only rows 0, 1 are nonzero.
    const S& d = shaft[b - 1];
    k.V[b].row(0) += d * W2.row(1);
    k.V[b].row(1) -= d * W2.row(0);
  }
  k.sin_roll = s1;
  k.cos_roll = c1;
  k.sin_pitch = s2;
  k.cos_pitch = c2;
  k.sin_phi2 = sp2;
  k.cos_phi2 = cp2;
  // --- Velocities and bias accelerations ----------------------------------------------------
  // V' has no rotor columns (c3 = c4 = 0, Eq. 2.69), and B1's none beyond phi3'.
  k.v[kB1].noalias() = V1.template leftCols<6>() * qd.template head<6>();
  for (int b = 1; b < 4; ++b) k.v[b].noalias() = k.V[b].template leftCols<8>() * qd.template head<8>();
  computeVelocityTerms(model, k, qd, k.omega, k.alpha0, k.a0);

  // --- Positions in F0, Eqs. (2.61)-(2.71) ---------------------------------------------------
  const Vec3<S> rB = q.template head<3>();
  k.rC[kB1] = rB + k.C01.col(2) * model.c1();
  k.rQ = rB + k.C01.col(2) * model.l0();
  for (int b = 1; b < 4; ++b) k.rC[b] = k.rQ + k.C02.col(2) * shaft[b - 1];
}

/// Convenience overload returning the kinematics by value.
template <typename S>
KinematicsTpl<S> computeKinematics(const ModelTpl<S>& model, const VecQ<S>& q, const VecQ<S>& qd) {
  KinematicsTpl<S> k;
  computeKinematics(model, q, qd, k);
  return k;
}

}  // namespace acuav
