/// \file reduced_split.hpp
/// \brief The affine split qdd = G(q) Q + h(q, qd) from the reduced (Kane) form, without the
///        30x30 system: h is reducedDynamics() at Q = 0 and G = M^-1 S uses the same Cholesky
///        factor of the attitude Schur complement (three 5x5 solves: T233 and T243 share one).
///
/// With S Q = T1c3 e_phi3 + Tc22 e_phi2 + T233 e_theta3 + T243 e_theta4 (reduced_dynamics.hpp)
/// the block elimination of reducedDynamics() gives, for a unit torque j (no other force),
///   S_aa x_a = b_a,   b_a = e_phi3 (T1c3), e_phi2 (Tc22), -w^T (T233 and T243),
///   x_t = -(m1 C01 V_1a x_a + m_U C02 V_Ua x_a) / m,
///   x_th3 = [j == T233] / J33 - w . x_a,   x_th4 = [j == T243] / J43 - w . x_a,
/// with w = Omega_2(u3 row, attitude columns): the rotor rows J (w . x_a + x_th) = T.
/// Templated on the scalar: in Eigen::AutoDiffScalar it gives the exact derivatives of G and h
/// (the Cholesky solves are plain substitutions, see detail::choleskyInPlace()).
/// tests/test_control_structured.cpp compares it with affineSplit() (the dense 30x30 LU).
#pragma once

#include "acuav/dynamics/reduced_dynamics.hpp"

namespace acuav {

/// qdd = G Q + h (the qdd part of AffineSplitTpl, without the reactions).
template <typename S>
struct ReducedSplitTpl {
  Eigen::Matrix<S, kNq, kNQ> G;  ///< d qdd / d Q (depends on q only)
  VecQ<S> h;                     ///< qdd at Q = 0
};
using ReducedSplit = ReducedSplitTpl<double>;

/// Fills `out` with G and h at (q, qd). Allocation-free; one kinematics pass.
/// \param[in,out] ws workspace; on return as after reducedDynamics() with Q = 0
/// \throws what reducedDynamics() throws (non-finite input, gimbal lock, M not positive definite)
template <typename S>
void reducedAffineSplit(const ModelTpl<S>& model, const VecQ<S>& q, const VecQ<S>& qd,
                        const LoadOptions& opt, ReducedWorkspaceTpl<S>& ws, ReducedSplitTpl<S>& out) {
  using Vec5 = Eigen::Matrix<S, kNa, 1>;
  const VecTau<S> Q0 = VecTau<S>::Zero();
  out.h = reducedDynamics(model, q, qd, Q0, opt, ws);
  const KinematicsTpl<S>& k = ws.kin;
  const UpperAssemblyTpl<S> U = upperAssembly(model);
  const S mt = model.m1 + U.mass;
  const Eigen::Matrix<S, 1, kNa> w = k.Omega[kB2].template block<1, kNa>(2, kRoll);
  // Column j from the condensed right-hand side b_a (in place: x_a on return).
  auto column = [&](Vec5& xa, int j) {
    detail::choleskySolveInPlace(ws.schur, xa);
    Vec3<S> v1, vu;
    v1.noalias() = k.V[kB1].template middleCols<3>(kRoll) * xa.template head<3>();
    vu.noalias() = ws.Vua * xa;
    auto col = out.G.col(j);
    col.template head<3>().noalias() = -(model.m1 / mt) * (k.C01 * v1);
    col.template head<3>().noalias() -= (U.mass / mt) * (k.C02 * vu);
    col.template segment<kNa>(kRoll) = xa;
    const S wx = w.transpose().dot(xa);
    col[kTheta3] = -wx;
    col[kTheta4] = -wx;
  };
  Vec5 xa = Vec5::Zero();
  xa[kPhi3 - kRoll] = S(1);
  column(xa, kT1c3);
  xa.setZero();
  xa[kPhi2 - kRoll] = S(1);
  column(xa, kTc22);
  xa = -w.transpose();
  column(xa, kT233);
  out.G.col(kT243) = out.G.col(kT233);
  out.G(kTheta3, kT233) += S(1) / model.J33;
  out.G(kTheta4, kT243) += S(1) / model.J43;
}

/// x = M^-1 r for a generalized force r (10), with the Cholesky factor and V_Ua that
/// reducedDynamics() left in `ws` (no new kinematics): the block elimination of reducedDynamics()
/// on a generalized right-hand side,
///   S_aa x_a = r_a - M_ta^T r_t / m - w (r_th3 + r_th4),   M_ta = m1 C01 V_1a + m_U C02 V_Ua,
///   x_t = (r_t - M_ta x_a) / m,   x_th = r_th / J_th - w . x_a,   w = Omega_2(u3 row, a).
/// tests/test_control_structured.cpp checks M x = r with computeMassMatrix().
/// \pre reducedDynamics(model, q, qd, Q, opt, ws) has run (any Q).
template <typename S>
VecQ<S> reducedMassSolve(const ModelTpl<S>& model, const ReducedWorkspaceTpl<S>& ws, const VecQ<S>& r) {
  using Vec5 = Eigen::Matrix<S, kNa, 1>;
  const KinematicsTpl<S>& k = ws.kin;
  const UpperAssemblyTpl<S> U = upperAssembly(model);
  const S mt = model.m1 + U.mass;
  Eigen::Matrix<S, 3, kNa> Mta;
  Mta.template leftCols<3>().noalias() = k.C01 * (model.m1 * k.V[kB1].template middleCols<3>(kRoll));
  Mta.template rightCols<2>().setZero();
  Mta.noalias() += k.C02 * (U.mass * ws.Vua);
  const Vec5 w = k.Omega[kB2].template block<1, kNa>(2, kRoll).transpose();
  const Vec3<S> rt = r.template head<3>();
  Vec5 xa = r.template segment<kNa>(kRoll);
  xa.noalias() -= Mta.transpose() * (rt / mt);
  xa -= (r[kTheta3] + r[kTheta4]) * w;
  detail::choleskySolveInPlace(ws.schur, xa);
  VecQ<S> x;
  x.template head<3>() = rt;
  x.template head<3>().noalias() -= Mta * xa;
  x.template head<3>() /= mt;
  x.template segment<kNa>(kRoll) = xa;
  const S wx = w.dot(xa);
  x[kTheta3] = r[kTheta3] / model.J33 - wx;
  x[kTheta4] = r[kTheta4] / model.J43 - wx;
  return x;
}

}  // namespace acuav
