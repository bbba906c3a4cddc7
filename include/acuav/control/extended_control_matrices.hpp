/// \file extended_control_matrices.hpp
/// \brief The extended system of the computed-torque controller (computed_torque.hpp):
///
///   rows [z''', phi3'_dd, phi2_dd, phi3_dd] = L(x) + M(x) Q                       (ext)
///
/// z'' = h_z + G_z Q and z''' come from the core's affine split qdd = G Q + h and its exact
/// derivative along the motion; only the term G_z Q' (G_z = 0 at hover) is neglected.
/// Two formulations:
///  - extendedControlMatrices(): the controller's path. One pass of the reduced (Kane) form
///    (dynamics/reduced_split.hpp) in forward mode along the position direction (qd, 0) (Dual<1>
///    of math/dual.hpp: values and that derivative), then the gradient of z'' with respect to qd
///    in one reverse sweep of the velocity terms (dynamics/velocity_gradient.hpp); a workspace
///    held by the caller, no 30x30 matrix and no heap allocation;
///  - extendedControlMatricesDense(): the dense 30x30 LU of Eq. (3.86)
///    in Eigen::AutoDiffScalar, kept as the independent reference of
///    tests/test_control_structured.cpp (another formulation and another AD implementation).
#pragma once

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/reduced_split.hpp"
#include "acuav/dynamics/velocity_gradient.hpp"
#include "acuav/math/dual.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace acuav {

/// Rows of the controlled outputs in the extended system (ext).
enum ControlledRow : int {
  kRowJerkZ = 0,      ///< z''' (dynamic extension of the altitude)
  kRowYawAcc = 1,     ///< phi3'_dd (base yaw)
  kRowTiltAcc = 2,    ///< phi2_dd (platform tilt)
  kRowAzimuthAcc = 3  ///< phi3_dd (platform azimuth)
};

/// Everything the controller needs from the dynamics at one (q, qd).
struct ExtendedControlMatrices {
  ReducedSplit split;               ///< qdd = G Q + h (the core's affine split)
  Eigen::Matrix<double, 1, 4> Gz;   ///< z'' = hz + Gz Q (row kZ of G; zero at hover)
  double hz = 0;
  Eigen::Matrix4d M;                ///< (ext): rows z''', phi3'_dd, phi2_dd, phi3_dd
  Eigen::Vector4d L;                ///< (ext) drift; z''' = L[0] + M.row(0) Q + Gz Q'
  /// d Gz / d qd . (G e_j): exactly zero because M (and so G) depends on q only. Measured by
  /// extendedControlMatricesDense() only; 0 by construction on the structured path, which relies
  /// on it (tests/test_control_structured.cpp checks the dense value).
  double gz_qd_dependence = 0;
};

namespace detail {
/// hz, Gz and rows 1..3 of (ext): rows kYaw, kPhi2, kPhi3 of G and h (e.split filled).
inline void fillAccelerationRows(ExtendedControlMatrices& e) {
  const auto& G = e.split.G;
  const auto& h = e.split.h;
  e.hz = h[kZ];
  e.Gz = G.row(kZ);
  const int rows[3] = {kYaw, kPhi2, kPhi3};
  for (int r = 0; r < 3; ++r) {
    e.M.row(1 + r) = G.row(rows[r]);
    e.L[1 + r] = h[rows[r]];
  }
}
}  // namespace detail

/// The five directions of (q, qd) along which (ext) needs derivatives, known once G and h are:
/// D0 = (qd, h) (d/dt along the motion at Q = 0) and Dj = (0, G e_j), j = 0..3 (the change of qd
/// by a unit torque j).
constexpr int kExtendedDirections = 1 + kNQ;
/// The controller's first forward-mode scalar (math/dual.hpp): one direction, (qd, 0), the
/// position part of D0, through the reduced dynamics and one solve with M (its values are h and
/// M^-1 e_z).
using PositionAD = Dual<1>;
/// The dense reference's scalar: Eigen's AutoDiff, the same five directions.
using ExtendedReferenceAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kExtendedDirections, 1>>;

/// The controller's forward (Dual) pass, compiled once in acuav::compiled (src/compiled/
/// controller.cpp) for the programs that link it (ACUAV_COMPILED).
// NOLINTBEGIN(bugprone-macro-parentheses): EXTERN is `extern` or nothing
#define ACUAV_CONTROLLER_INSTANTIATIONS(EXTERN)                                                    \
  EXTERN template const VecQ<PositionAD>& detail::reducedDynamicsImpl<PositionAD>(                 \
      const ModelTpl<PositionAD>&, DataTpl<PositionAD>&, const VecQ<PositionAD>&,                  \
      const VecQ<PositionAD>&, const VecTau<PositionAD>&);                                         \
  EXTERN template VecQ<PositionAD> reducedMassSolve<PositionAD, 1>(                                \
      const ModelTpl<PositionAD>&, const DataTpl<PositionAD>&, const VecQ<PositionAD>&);
// NOLINTEND(bugprone-macro-parentheses)
#if defined(ACUAV_COMPILED)
ACUAV_CONTROLLER_INSTANTIATIONS(extern)
#endif

/// The controller's model in the scalars of extendedControlMatrices(), cast once (the dense
/// reference casts its own, per call: it is for tests).
struct ExtendedControlModel {
  Model value;              ///< the double parts: G (reducedActuationMap()), the velocity gradient
  ModelTpl<PositionAD> ad;  ///< the position pass
  explicit ExtendedControlModel(const Model& m) : value(m), ad(m.cast<PositionAD>()) {}
};

/// Scratch of extendedControlMatrices() (fixed size): hold one per controller.
struct ExtendedWorkspace {
  DataTpl<PositionAD> ad;  ///< the position pass: kinematics, loads, Cholesky factor
  VecQ<PositionAD> h;                  ///< h (qdd at Q = 0) with its derivative along (qd, 0)
  VecQ<PositionAD> wz;                 ///< M^-1 e_z with its derivative along (qd, 0)
  /// The values of `ad` that the rest reads: the rotations, Omega_k, V_k, the sines, omega_k,
  /// v_1, the loads' forces, the Cholesky factor and V_Ua (the other fields are not copied).
  Data value;
};

namespace detail {
/// The values of the position pass that the velocity pass and the controller read.
inline void copyPositionValues(const DataTpl<PositionAD>& a, Data& d) {
  const auto val = [](const PositionAD& x) { return x.v; };
  const KinematicsTpl<PositionAD>& ka = a.kin;
  KinematicsTpl<double>& kd = d.kin;
  kd.C01 = ka.C01.unaryExpr(val);
  kd.C12 = ka.C12.unaryExpr(val);
  kd.C02 = ka.C02.unaryExpr(val);
  for (int b = 0; b < 4; ++b) {
    kd.Omega[b] = ka.Omega[b].unaryExpr(val);
    kd.V[b] = ka.V[b].unaryExpr(val);
    kd.omega[b] = ka.omega[b].unaryExpr(val);
    d.loads.force[b] = a.loads.force[b].unaryExpr(val);
  }
  kd.v[kB1] = ka.v[kB1].unaryExpr(val);
  kd.sin_roll = ka.sin_roll.v;
  kd.cos_roll = ka.cos_roll.v;
  kd.sin_pitch = ka.sin_pitch.v;
  kd.cos_pitch = ka.cos_pitch.v;
  kd.sin_phi2 = ka.sin_phi2.v;
  kd.cos_phi2 = ka.cos_phi2.v;
  d.schur = a.schur.unaryExpr(val);
  d.Vua = a.Vua.unaryExpr(val);
}
}  // namespace detail

/// Computes (ext) at (q, qd) from the reduced form in one kinematics pass (forward mode, one
/// direction) and one reverse sweep of the velocity terms. Each derivative along the motion splits into a position and a velocity part,
/// D0 = (qd, 0) + (0, h) and Dj = (0, G e_j), and with wz = M^-1 e_z (M symmetric)
///   hz = e_z^T M^-1 (sum_k V_k^T f_k + Omega_k^T n_k),   Gz_j = e_z^T M^-1 S e_j = wz . S e_j:
///  1. reducedDynamics() at Q = 0 and reducedMassSolve() of e_z in PositionAD = Dual<1>, seeded
///     with (qd, 0): their values are h and wz, their derivatives Dq[hz] and Dq[Gz_j] (G, so Gz,
///     depends on q only: it has no velocity part). G itself, in double, from the values
///     (reducedActuationMap());
///  2. at the fixed q, M, V_k and Omega_k do not change, so along a velocity direction
///        d hz = sum_k (V_k wz) . d f_k + (Omega_k wz) . d n_k = grad . d qd,
///     with grad the gradient of that sum with respect to qd, in one reverse sweep through the
///     body loads, the loads and the velocity terms (bodyLoadsVelocityGradient(),
///     dynamics/velocity_gradient.hpp); Dv[hz] = grad . v for v = h and G e_0..3.
/// Then L = D0[hz] = Dq[hz] + Dv_h[hz] and M(0, j) = D0[Gz_j] + Dj[hz] = Dq[Gz_j] + Dv_Gej[hz].
/// Rows 1..3 are rows kYaw, kPhi2, kPhi3 of G and h. ws.value holds the double rotations and
/// loads' forces for the caller's other uses. gz_qd_dependence stays 0: Gz has no velocity part
/// by construction here (extendedControlMatricesDense() measures it).
/// Allocation-free. Equals extendedControlMatricesDense() to rounding.
/// \throws what reducedDynamics() throws (non-finite input, gimbal lock, M not positive definite)
ACUAV_COMPILED_INLINE void extendedControlMatrices(const ExtendedControlModel& model, const VecQ<double>& q,
                                    const VecQ<double>& qd, ExtendedWorkspace& ws,
                                    ExtendedControlMatrices& e);

#if ACUAV_COMPILED_BODY
ACUAV_COMPILED_INLINE void extendedControlMatrices(const ExtendedControlModel& model, const VecQ<double>& q,
                                    const VecQ<double>& qd, ExtendedWorkspace& ws,
                                    ExtendedControlMatrices& e) {
  // 1. The position pass.
  VecQ<PositionAD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    qa[i] = PositionAD(q[i]);
    qa[i].d[0] = qd[i];
    qda[i] = PositionAD(qd[i]);
  }
  ws.h = reducedDynamics(model.ad, ws.ad, qa, qda, VecTau<PositionAD>::Zero());
  ws.wz = reducedMassSolve(model.ad, ws.ad, VecQ<PositionAD>(VecQ<PositionAD>::Unit(kZ)));
  detail::copyPositionValues(ws.ad, ws.value);
  const KinematicsTpl<double>& k = ws.value.kin;
  for (int i = 0; i < kNq; ++i) e.split.h[i] = ws.h[i].v;
  e.split.G = reducedActuationMap(model.value, ws.value);
  const auto& G = e.split.G;
  const auto& h = e.split.h;

  // 2. The velocity parts: the gradient of wz . qdd = sum_k (V_k wz) . f_k + (Omega_k wz) . n_k
  // with respect to qd at the fixed q (reverse mode), then its products with h and G e_j.
  VecQ<double> wz;
  for (int i = 0; i < kNq; ++i) wz[i] = ws.wz[i].v;
  std::array<Vec3<double>, 4> lf, ln;
  for (int b = 0; b < 4; ++b) {
    lf[b].noalias() = k.V[b] * wz;
    ln[b].noalias() = k.Omega[b] * wz;
  }
  const VecQ<double> grad = bodyLoadsVelocityGradient(model.value, k, qd, lf, ln);
  double dhz[kExtendedDirections];
  dhz[0] = grad.dot(h);
  for (int j = 0; j < kNQ; ++j) dhz[1 + j] = grad.dot(G.col(j));

  detail::fillAccelerationRows(e);
  e.L[0] = ws.h[kZ].d[0] + dhz[0];
  const int actuated[kNQ] = {kPhi3, kPhi2, kTheta3, kTheta4};  // S e_j (generalizedActuation())
  for (int j = 0; j < kNQ; ++j) e.M(0, j) = ws.wz[actuated[j]].d[0] + dhz[1 + j];
  e.gz_qd_dependence = 0;
}
#endif

/// As above with an internal workspace (on the heap: for tests and one-off analysis).
inline ExtendedControlMatrices extendedControlMatrices(const ExtendedControlModel& model,
                                                       const VecQ<double>& q, const VecQ<double>& qd) {
  auto ws = std::make_unique<ExtendedWorkspace>();
  ExtendedControlMatrices e;
  extendedControlMatrices(model, q, qd, *ws, e);
  return e;
}

/// The dense reference of extendedControlMatrices() (an independent formulation for
/// tests/test_control_structured.cpp): the 30x30 system of Eq. (3.86) and its LU. Computes (ext)
/// at (q, qd) with the exact derivative of z'' along the
/// motion:
///   z''' = dz''/dq qd + dz''/dqd qdd + Gz Q',  qdd = G Q + h,
/// i.e. L = D0[hz], M(0, j) = D0[Gz_j] + Dj[hz] with D0 the derivative along (qd, h) and Dj
/// along (0, G e_j). Rows 1..3 are rows kYaw, kPhi2, kPhi3 of G and h.
///
/// Method: kinematics -> loads -> assembly run in AutoDiff, the solve does not (the exact
/// Jacobian of integration/jacobian.hpp once worked this way; it now runs the reduced solve in
/// AutoDiff). From K X = b, dX = K^-1 (db - dK X), and only the z row is needed, so
/// D[hz] = w^T (df - dK x_f) and D[Gz] = w^T (dA - dK X_A) with w = K^-T e_z (one transposed
/// solve with the double LU). Running Eigen's triangular solves in AutoDiff instead would drop
/// the derivatives of right-hand-side entries whose value is exactly zero (symmetric states).
/// It runs in Eigen::AutoDiffScalar along the five directions D0 and Dj themselves (the
/// structured path splits each into its position and velocity parts).
ACUAV_COMPILED_INLINE ExtendedControlMatrices extendedControlMatricesDense(const ExtendedControlModel& model,
                                                            const VecQ<double>& q,
                                                            const VecQ<double>& qd);

#if ACUAV_COMPILED_BODY
ACUAV_COMPILED_INLINE ExtendedControlMatrices extendedControlMatricesDense(const ExtendedControlModel& model,
                                                            const VecQ<double>& q,
                                                            const VecQ<double>& qd) {
  using D5 = Eigen::Matrix<double, 5, 1>;
  ExtendedControlMatrices e;
  DenseDynamicsWorkspaceTpl<double> ws;
  prepareDynamics(model.value, q, qd, ws);
  const Mat30x4<double> XA = ws.lu.solve(ws.sys.A);
  const Vec30<double> xf = ws.lu.solve(ws.sys.f);
  e.split.G = XA.topRows<kNq>();
  e.split.h = xf.head<kNq>();
  const auto& G = e.split.G;
  const auto& h = e.split.h;

  VecQ<ExtendedReferenceAD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    D5 dq = D5::Zero(), dqd = D5::Zero();
    dq[0] = qd[i];
    dqd[0] = h[i];
    for (int j = 0; j < kNQ; ++j) dqd[1 + j] = G(i, j);
    qa[i] = ExtendedReferenceAD(q[i], dq);
    qda[i] = ExtendedReferenceAD(qd[i], dqd);
  }
  KinematicsTpl<ExtendedReferenceAD> kin;
  LoadsTpl<ExtendedReferenceAD> loads;
  auto sys = std::make_unique<AugmentedSystemTpl<ExtendedReferenceAD>>();  // 50 kB: keep it off the stack
  const ModelTpl<ExtendedReferenceAD> mref = model.value.cast<ExtendedReferenceAD>();
  computeKinematics(mref, qa, qda, kin);
  computeLoads(mref, qda, kin, loads);
  assembleAugmentedMatrix(mref, kin, loads, *sys);

  Vec30<double> ez = Vec30<double>::Zero();
  ez[kZ] = 1;
  const Vec30<double> w = ws.lu.transpose().solve(ez);  // row z of K^-1
  D5 dhz = D5::Zero();
  Eigen::Matrix<double, 5, kNQ> dgz = Eigen::Matrix<double, 5, kNQ>::Zero();
  for (int i = 0; i < kNeq; ++i) {
    if (w[i] == 0.0) continue;  // exact zeros of K^-T e_z contribute nothing
    D5 rf = sys->f[i].derivatives();
    Eigen::Matrix<double, 5, kNQ> rA;
    for (int j = 0; j < kNQ; ++j) rA.col(j) = sys->A(i, j).derivatives();
    for (int c = 0; c < kNeq; ++c) {
      const D5& dK = sys->K(i, c).derivatives();
      rf -= dK * xf[c];
      rA -= dK * XA.row(c);
    }
    dhz += w[i] * rf;
    dgz += w[i] * rA;
  }
  detail::fillAccelerationRows(e);
  e.L[0] = dhz[0];
  for (int j = 0; j < kNQ; ++j) {
    e.M(0, j) = dgz(0, j) + dhz[1 + j];
    for (int k = 1; k < 5; ++k) e.gz_qd_dependence = std::max(e.gz_qd_dependence, std::abs(dgz(k, j)));
  }
  return e;
}
#endif

}  // namespace acuav
