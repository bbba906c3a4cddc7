/// \file newton_euler.hpp
/// \brief The 30 scalar Newton-Euler equations of B1, Bc, B2, B3, B4 (Sections 3.1-3.4),
///        assembled as  [N  -D] [qdd; R] = A Q + f   (Eqs. 3.82, 3.85).
///
/// Row blocks (6 per body, force then moment, each resolved as in Section 3.4):
///   0..5   B1 in F1    Eqs. (3.61), (3.73) with erratum 1 (r_C1Q = (l0 - c1) u3^(1))
///   6..11  Bc in Fc    Eqs. (3.62), (3.75): massless cross-link, F1c = Fc2, M1c = Mc2
///   12..17 B2 in F2    Eqs. (3.63), (3.77)
///   18..23 B3 in F2    Eqs. (3.64), (3.80)
///   24..29 B4 in F2    Eqs. (3.65), (3.81) with erratum 2 (gravity -u3^(0) m4 g)
/// Columns: qdd (10), then R (20) in the order of state.hpp / docs/model.md.
#pragma once

#include "acuav/dynamics/aerodynamics.hpp"

namespace acuav {

template <typename S> using Mat30 = Eigen::Matrix<S, kNeq, kNeq>;
template <typename S> using Mat30x4 = Eigen::Matrix<S, kNeq, kNQ>;
template <typename S> using Vec30 = Eigen::Matrix<S, kNeq, 1>;

/// Row offsets of each body's six equations.
enum EquationBlock : int { kRowB1 = 0, kRowBc = 6, kRowB2 = 12, kRowB3 = 18, kRowB4 = 24 };

/// The augmented system of Eq. (3.85). Filled by assembleAugmentedMatrix().
template <typename S>
struct AugmentedSystemTpl {
  Mat30<S> K;    ///< [N  -D] (30x30)
  Mat30x4<S> A;  ///< actuation coefficients (30x4)
  Vec30<S> f;    ///< everything else: gravity, loads, and the velocity (bias) terms
};

/// Assembles [N -D], A and f of Eq. (3.85) from the kinematics and the loads.
template <typename S>
void assembleAugmentedMatrix(const ModelTpl<S>& m, const KinematicsTpl<S>& k,
                             const LoadsTpl<S>& L, AugmentedSystemTpl<S>& sys) {
  using M3 = Mat3<S>;
  using V3 = Vec3<S>;
  auto& K = sys.K;
  auto& A = sys.A;
  auto& f = sys.f;
  K.setZero();
  A.setZero();
  f.setZero();
  const M3 I = M3::Identity();
  const std::array<S, 4> mass = {m.m1(), m.m2(), m.m3(), m.m4()};
  const std::array<M3, 4> J = {m.J1(), m.J2(), m.J3(), m.J4()};
  const std::array<int, 4> row = {kRowB1, kRowB2, kRowB3, kRowB4};
  // Gravity -u3^(0) m g resolved in F1 (B1) or F2 (others): the third row of C01 / C02.
  const V3 g1 = -k.C01.row(2).transpose() * m.g();
  const V3 g2 = -k.C02.row(2).transpose() * m.g();

  // Inertial side and known loads of the four massive bodies:
  //   m V' qdd            = -m a0 + m g + F_load      (force)
  //   J Omega qdd         = -J alpha0 - w x J w + M_load  (moment about C)
  for (int b = 0; b < 4; ++b) {
    const int r = row[b];
    K.template block<3, kNq>(r, 0) = mass[b] * k.V[b];
    K.template block<3, kNq>(r + 3, 0) = J[b] * k.Omega[b];
    const V3& w = k.omega[b];
    f.template segment<3>(r) = -mass[b] * k.a0[b] + mass[b] * (b == kB1 ? g1 : g2) + L.force[b];
    f.template segment<3>(r + 3) = -J[b] * k.alpha0[b] - w.cross(J[b] * w) + L.moment[b];
  }

  // Reaction columns. Moments with an actuated component (T) go into A instead.
  constexpr int q0 = kNq;  // first R column
  // B1: m1 a1 = -F1c + ...; J1 alpha1 + ... = -M1c - r_C1Q x F1c (Eqs. 3.61, 3.73).
  const V3 rC1Q(S(0), S(0), m.l0() - m.c1());
  K.template block<3, 3>(kRowB1, q0 + kF1c1) = I;
  K.template block<3, 3>(kRowB1 + 3, q0 + kF1c1) = ssm(rC1Q);
  K(kRowB1 + 3, q0 + kM1c1) = S(1);
  K(kRowB1 + 4, q0 + kM1c2) = S(1);
  A(kRowB1 + 5, kT1c3) = S(-1);
  // Bc in Fc: C1c^t F1c^(1) - Cc2 Fc2^(2) = 0 and the same for the moments (Eqs. 3.62, 3.75).
  const M3 Cc1 = k.C1c.transpose();
  K.template block<3, 3>(kRowBc, q0 + kF1c1) = Cc1;
  K.template block<3, 3>(kRowBc, q0 + kFc21) = -k.Cc2;
  K.template block<3, 1>(kRowBc + 3, q0 + kM1c1) = Cc1.col(0);
  K.template block<3, 1>(kRowBc + 3, q0 + kM1c2) = Cc1.col(1);
  K.template block<3, 1>(kRowBc + 3, q0 + kMc21) = -k.Cc2.col(0);
  K.template block<3, 1>(kRowBc + 3, q0 + kMc23) = -k.Cc2.col(2);
  A.template block<3, 1>(kRowBc + 3, kT1c3) = -Cc1.col(2);
  A.template block<3, 1>(kRowBc + 3, kTc22) = k.Cc2.col(1);
  // B2: m2 a2 = Fc2 - F23 - F24 + ...;
  //     J2 alpha2 + ... = Mc2 - M23 - M24 + rC2Q x Fc2 - rC2P1 x F23 - rC2P2 x F24 (3.63, 3.77).
  const V3 rC2Q(S(0), S(0), -m.c2()), rC2P1(S(0), S(0), m.h0() - m.c2()),
      rC2P2(S(0), S(0), m.h0() + m.h1() - m.c2());
  K.template block<3, 3>(kRowB2, q0 + kFc21) = -I;
  K.template block<3, 3>(kRowB2, q0 + kF231) = I;
  K.template block<3, 3>(kRowB2, q0 + kF241) = I;
  K.template block<3, 3>(kRowB2 + 3, q0 + kFc21) = -ssm(rC2Q);
  K.template block<3, 3>(kRowB2 + 3, q0 + kF231) = ssm(rC2P1);
  K.template block<3, 3>(kRowB2 + 3, q0 + kF241) = ssm(rC2P2);
  K(kRowB2 + 3, q0 + kMc21) = S(-1);
  K(kRowB2 + 5, q0 + kMc23) = S(-1);
  K(kRowB2 + 3, q0 + kM231) = S(1);
  K(kRowB2 + 4, q0 + kM232) = S(1);
  K(kRowB2 + 3, q0 + kM241) = S(1);
  K(kRowB2 + 4, q0 + kM242) = S(1);
  A(kRowB2 + 4, kTc22) = S(1);
  A(kRowB2 + 5, kT233) = S(-1);
  A(kRowB2 + 5, kT243) = S(-1);
  // B3, B4: m a = F2k + ...; J alpha + ... = M2k + M_D (Eqs. 3.64, 3.80, 3.65, 3.81).
  K.template block<3, 3>(kRowB3, q0 + kF231) = -I;
  K(kRowB3 + 3, q0 + kM231) = S(-1);
  K(kRowB3 + 4, q0 + kM232) = S(-1);
  A(kRowB3 + 5, kT233) = S(1);
  K.template block<3, 3>(kRowB4, q0 + kF241) = -I;
  K(kRowB4 + 3, q0 + kM241) = S(-1);
  K(kRowB4 + 4, q0 + kM242) = S(-1);
  A(kRowB4 + 5, kT243) = S(1);
}

}  // namespace acuav
