/// \file structured_solve.hpp
/// \brief A structured solve of the 30x30 augmented system [N -D] [qdd; R] = A Q + f (Eq. 3.86)
///        for qdd AND R, without factorising the 30x30 matrix.
///
/// [N -D] is block triangular once the unknowns are taken in the right order:
///  1. qdd from the reduced (Kane) form M qdd = h + S Q (reduced_dynamics.hpp): projecting the
///     30 equations onto the influence coefficients eliminates all 20 reactions at once;
///  2. with qdd known, each body's Newton-Euler equations give its reactions explicitly, from the
///     rotors inwards (equation rows of newton_euler.hpp):
///       B3, B4 (rows 18..29, in F2): F2k = m_k V_k qdd - f_k,   (M2k1, M2k2) = (J_k Omega_k qdd - n_k)_{1,2}
///       B2     (rows 12..17, in F2): Fc2 = m2 V2 qdd + F23 + F24 - f2,
///              (Mc21, Mc23) from the moment rows 1 and 3 of Eq. (3.77);
///       Bc     (rows 6..11,  in Fc): F1c^(1) = C12 Fc2^(2) and (M1c1, M1c2, T1c3) = C12 (Mc21, Tc22, Mc23),
///              the equilibrium of the massless cross-link (Eqs. 3.62, 3.75).
///     The remaining rows (the third moment row of B3, B4, the second of B2, the third of Bc,
///     and all six of B1) hold by construction of qdd; tests/test_structured_solve.cpp checks
///     the full residual K x - (A Q + f) of the 30x30 system.
/// Cost: one kinematics + loads pass, a 5x5 LLT and a few dozen 3-vector operations, against
/// the 30x30 assembly and PartialPivLU of forwardDynamicsDense() (see docs/performance.md).
/// forwardDynamics() below is this solve.
#pragma once

#include "acuav/dynamics/reduced_dynamics.hpp"

namespace acuav {

/// The reactions R (dim 20, order of state.hpp) for a known qdd, from the body-by-body
/// Newton-Euler equations. Uses ws.kin, ws.f_known, ws.n_known of the same (q, qd), as left by
/// prepareReducedDynamics() or reducedDynamics().
template <typename S>
VecR<S> recoverReactions(const ModelTpl<S>& m, const DataTpl<S>& ws, const VecQ<S>& qdd,
                         const VecTau<S>& Q) {
  constexpr int nv = kPhi3 + 1;  // V_k of B2..B4 is zero in the rotor columns
  const KinematicsTpl<S>& k = ws.kin;
  const auto& f = ws.f_known;
  const auto& n = ws.n_known;
  const auto qv = qdd.template head<nv>();
  // Omega_2 qdd = alpha_2 - alpha0_2 (the rotors add u3 theta_dd, which no reaction row needs).
  const Vec3<S> wd = k.Omega[kB2].template middleCols<kNa>(kRoll) * qdd.template segment<kNa>(kRoll);
  // r x F for r = d u3^(2): (-d F2, d F1, 0).
  auto crossZ = [](const S& d, const Vec3<S>& F) { return Vec3<S>(-d * F[1], d * F[0], S(0)); };

  VecR<S> R;
  // B3, B4: Eqs. (3.64), (3.80) and (3.65), (3.81).
  Vec3<S> F23, F24;
  F23.noalias() = k.V[kB3].template leftCols<nv>() * (m.m3() * qv);
  F23 -= f[kB3];
  F24.noalias() = k.V[kB4].template leftCols<nv>() * (m.m4() * qv);
  F24 -= f[kB4];
  const S M231 = m.J31() * wd[0] - n[kB3][0], M232 = m.J32() * wd[1] - n[kB3][1];
  const S M241 = m.J41() * wd[0] - n[kB4][0], M242 = m.J42() * wd[1] - n[kB4][1];
  // B2: Eqs. (3.63), (3.77).
  Vec3<S> Fc2;
  Fc2.noalias() = k.V[kB2].template leftCols<nv>() * (m.m2() * qv);
  Fc2 += F23 + F24 - f[kB2];
  Vec3<S> Mc2 = Vec3<S>(m.J21(), m.J22(), m.J23()).cwiseProduct(wd) - n[kB2];
  Mc2 += crossZ(m.c2(), Fc2) + crossZ(m.h0() - m.c2(), F23) + crossZ(m.h0() + m.h1() - m.c2(), F24);
  Mc2[0] += M231 + M241;
  Mc2[1] = Q[kTc22];  // row 2 is the identity Tc22 = Tc22 once qdd solves the reduced form
  Mc2[2] += Q[kT233] + Q[kT243];
  // Bc: F1c = C1c Cc2 Fc2 and M1c = C12 Mc2 with the actuated components in place.
  const Vec3<S> F1c = k.C12 * Fc2;
  const Vec3<S> M1c = k.C12 * Mc2;

  R.template segment<3>(kF1c1) = F1c;
  R.template segment<3>(kFc21) = Fc2;
  R.template segment<3>(kF231) = F23;
  R.template segment<3>(kF241) = F24;
  R[kM1c1] = M1c[0];
  R[kM1c2] = M1c[1];
  R[kMc21] = Mc2[0];
  R[kMc23] = Mc2[2];
  R[kM231] = M231;
  R[kM232] = M232;
  R[kM241] = M241;
  R[kM242] = M242;
  return R;
}

namespace detail {
/// forwardDynamics() on fixed-size arguments (one out-of-line definition, instantiated in
/// acuav::compiled).
template <typename S>
DynamicsResultTpl<S> forwardDynamicsImpl(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ<S>& q,
                                         const VecQ<S>& qd, const VecTau<S>& Q) {
  const VecQ<S>& qdd = reducedDynamicsImpl(model, data, q, qd, Q);
  data.R = recoverReactions(model, data, qdd, Q);
  for (int i = 0; i < kNR; ++i)
    if (!std::isfinite(detail::value(data.R[i])))
      throw SingularConfigurationError(ErrorReason::kNonFiniteResult, std::string("forwardDynamics: non-finite result (R[") +
                                       std::to_string(i) + "])");
  return DynamicsResultTpl<S>{qdd, data.R};
}
}  // namespace detail

/// Direct dynamics, Eq. (3.86), by the structured solve: qdd and R of the 30 Newton-Euler
/// equations, with the loads the model switches on; the same qdd and R as
/// forwardDynamicsDense() (dense LU of the 30x30 system) to rounding, at a fraction of the cost.
/// Allocation-free. Any Eigen arguments bind (expressions, blocks, VectorXd of the right size):
/// they are evaluated once; a VecQ / VecTau is taken by reference, without a copy.
/// \param[in] q, qd generalized coordinates and velocities (dim 10 each)
/// \param[in] Q actuation [T1c3, Tc22, T233, T243] (dim 4)
/// \param[in,out] data on return as after reducedDynamics(), and data.qdd, data.R hold the result
/// \return qdd (dim 10) and R (dim 20)
/// \throws InvalidInputError on NaN/Inf input; SingularConfigurationError at gimbal lock,
///         when the mass matrix is not positive definite, or on a non-finite qdd or R.
template <typename S, typename Dq, typename Dqd, typename DQ>
DynamicsResultTpl<S> forwardDynamics(const ModelTpl<S>& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                                     const Eigen::MatrixBase<Dqd>& qd, const Eigen::MatrixBase<DQ>& Q) {
  return detail::withFixedArguments<S>(q, qd, Q, [&](const auto& qv, const auto& qdv, const auto& Qv) {
    return detail::forwardDynamicsImpl(model, data, qv, qdv, Qv);
  });
}

}  // namespace acuav
