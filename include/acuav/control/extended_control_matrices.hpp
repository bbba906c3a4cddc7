/// \file extended_control_matrices.hpp
/// \brief The extended system of the computed-torque controller (computed_torque.hpp):
///
///   rows [z''', phi3'_dd, phi2_dd, phi3_dd] = L(x) + M(x) Q                       (ext)
///
/// z'' = h_z + G_z Q and z''' come from the core's affine split qdd = G Q + h and its exact
/// derivative along the motion; only the term G_z Q' (G_z = 0 at hover) is neglected.
/// Two formulations:
///  - extendedControlMatrices(): the controller's path. The reduced (Kane) form
///    (dynamics/reduced_split.hpp) in forward-mode AutoDiff, one kinematics pass, a workspace
///    held by the caller, no 30x30 matrix and no heap allocation;
///  - extendedControlMatricesDense(): the dense 30x30 LU of Eq. (3.86) (the path until a24aa05),
///    kept as the independent reference of tests/test_control_structured.cpp.
#pragma once

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <memory>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/reduced_split.hpp"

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
  /// d Gz / d qd . (G e_j): exactly zero because M (and so G) depends on q only; kept as a check.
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

/// Directions of the controller's forward-mode scalar: 0 is d/dq along qd (known before the
/// dynamics are solved), 1..10 are d/dqd_i (the directions h and G e_j of the motion are only
/// known after the solve, so the qd gradient is taken whole and contracted with them).
constexpr int kExtendedDirections = 1 + kNq;
using ExtendedAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kExtendedDirections, 1>>;

/// The controller's AutoDiff pass, compiled once in acuav::compiled (src/compiled/
/// instantiations.cpp) for the programs that link it (ACUAV_COMPILED).
// NOLINTBEGIN(bugprone-macro-parentheses): EXTERN is `extern` or nothing
#define ACUAV_CONTROLLER_INSTANTIATIONS(EXTERN)                                                    \
  EXTERN template void reducedAffineSplit<ExtendedAD>(                                             \
      const ModelTpl<ExtendedAD>&, const VecQ<ExtendedAD>&, const VecQ<ExtendedAD>&,               \
      const LoadOptions&, ReducedWorkspaceTpl<ExtendedAD>&, ReducedSplitTpl<ExtendedAD>&);
// NOLINTEND(bugprone-macro-parentheses)
#if defined(ACUAV_COMPILED)
ACUAV_CONTROLLER_INSTANTIATIONS(extern)
#endif

/// Scratch of extendedControlMatrices() (about 40 kB, fixed size): hold one per controller.
struct ExtendedWorkspace {
  ReducedWorkspaceTpl<ExtendedAD> ad;  ///< the AutoDiff pass: kinematics, loads (their values
                                       ///< are the double pass), body loads, Cholesky factor
  ReducedSplitTpl<ExtendedAD> split;   ///< G and h with their derivatives
};

/// Computes (ext) at (q, qd) from the reduced form, exactly differentiated in one AutoDiff pass
/// with the directions (qd, 0) and (0, e_i):
///   D0[y] = dy/dq qd + dy/dqd h (along the motion at Q = 0),  Dj[y] = dy/dqd G e_j,
///   L = D0[hz],  M(0, j) = D0[Gz_j] + Dj[hz]   (Gz depends on q only),
/// rows 1..3 are rows kYaw, kPhi2, kPhi3 of G and h. The values of the pass are the double
/// kinematics and loads (ws.ad.kin, ws.ad.loads), for the caller's other uses.
/// Allocation-free. Equals extendedControlMatricesDense() to rounding.
/// \param[in] model_ad the controller's model cast to ExtendedAD (cast once by the caller)
/// \throws what reducedDynamics() throws (non-finite input, gimbal lock, M not positive definite)
inline void extendedControlMatrices(const ModelTpl<ExtendedAD>& model_ad, const VecQ<double>& q,
                                    const VecQ<double>& qd, const LoadOptions& opt,
                                    ExtendedWorkspace& ws, ExtendedControlMatrices& e) {
  using D = Eigen::Matrix<double, kExtendedDirections, 1>;
  VecQ<ExtendedAD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    D dq = D::Zero();
    dq[0] = qd[i];
    qa[i] = ExtendedAD(q[i], dq);
    qda[i] = ExtendedAD(qd[i], D::Unit(1 + i));
  }
  reducedAffineSplit(model_ad, qa, qda, opt, ws.ad, ws.split);
  auto& G = e.split.G;
  auto& h = e.split.h;
  for (int i = 0; i < kNq; ++i) {
    h[i] = ws.split.h[i].value();
    for (int j = 0; j < kNQ; ++j) G(i, j) = ws.split.G(i, j).value();
  }
  detail::fillAccelerationRows(e);
  const D& dhz = ws.split.h[kZ].derivatives();
  const auto grad_qd = dhz.tail<kNq>();  // d hz / d qd
  e.L[0] = dhz[0] + grad_qd.dot(h);
  e.gz_qd_dependence = 0;
  for (int j = 0; j < kNQ; ++j) {
    const D& dgz = ws.split.G(kZ, j).derivatives();
    e.M(0, j) = dgz[0] + grad_qd.dot(G.col(j));
    for (int k = 0; k < kNQ; ++k)
      e.gz_qd_dependence = std::max(e.gz_qd_dependence, std::abs(dgz.tail<kNq>().dot(G.col(k))));
  }
}

/// As above with an internal workspace (on the heap: for tests and one-off analysis).
inline ExtendedControlMatrices extendedControlMatrices(const ModelTpl<ExtendedAD>& model_ad,
                                                       const VecQ<double>& q, const VecQ<double>& qd,
                                                       const LoadOptions& opt = {}) {
  auto ws = std::make_unique<ExtendedWorkspace>();
  ExtendedControlMatrices e;
  extendedControlMatrices(model_ad, q, qd, opt, *ws, e);
  return e;
}

/// Forward-mode scalar of the dense reference, five directions: d/dt along (qd, h) and along
/// (0, G e_j), j = 0..3.
using ExtendedDenseAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 5, 1>>;

/// The dense reference of extendedControlMatrices() (the controller's path until a24aa05, kept as
/// an independent formulation for tests/test_control_structured.cpp): the 30x30 system of
/// Eq. (3.86) and its LU. Computes (ext) at (q, qd) with the exact derivative of z'' along the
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
/// \param[in] model_ad the same model cast to ExtendedDenseAD (cast once by the caller)
inline ExtendedControlMatrices extendedControlMatricesDense(const Model& model,
                                                            const ModelTpl<ExtendedDenseAD>& model_ad,
                                                            const VecQ<double>& q,
                                                            const VecQ<double>& qd,
                                                            const LoadOptions& opt = {}) {
  using D5 = Eigen::Matrix<double, 5, 1>;
  ExtendedControlMatrices e;
  DenseDynamicsWorkspaceTpl<double> ws;
  prepareDynamics(model, q, qd, opt, ws);
  const Mat30x4<double> XA = ws.lu.solve(ws.sys.A);
  const Vec30<double> xf = ws.lu.solve(ws.sys.f);
  e.split.G = XA.topRows<kNq>();
  e.split.h = xf.head<kNq>();
  const auto& G = e.split.G;
  const auto& h = e.split.h;

  VecQ<ExtendedDenseAD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    D5 dq = D5::Zero(), dqd = D5::Zero();
    dq[0] = qd[i];
    dqd[0] = h[i];
    for (int j = 0; j < kNQ; ++j) dqd[1 + j] = G(i, j);
    qa[i] = ExtendedDenseAD(q[i], dq);
    qda[i] = ExtendedDenseAD(qd[i], dqd);
  }
  KinematicsTpl<ExtendedDenseAD> kin;
  LoadsTpl<ExtendedDenseAD> loads;
  auto sys = std::make_unique<AugmentedSystemTpl<ExtendedDenseAD>>();  // 50 kB: keep it off the stack
  computeKinematics(model_ad, qa, qda, kin);
  computeLoads(model_ad, qda, kin, opt, loads);
  assembleAugmentedMatrix(model_ad, kin, loads, *sys);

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

}  // namespace acuav
