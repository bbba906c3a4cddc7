/// \file extended_control_matrices.hpp
/// \brief The extended system of the computed-torque controller (computed_torque.hpp):
///
///   rows [z''', phi3'_dd, phi2_dd, phi3_dd] = L(x) + M(x) Q                       (ext)
///
/// z'' = h_z + G_z Q and z''' come from the core's affine split qdd = G Q + h and its exact
/// derivative along the motion; only the term G_z Q' (G_z = 0 at hover) is neglected.
/// Two formulations:
///  - extendedControlMatrices(): the controller's path. The reduced (Kane) form
///    (dynamics/reduced_split.hpp) in double, then in forward mode (the Dual<5> of math/dual.hpp)
///    along the five directions of the motion, a workspace held by the caller, no 30x30 matrix
///    and no heap allocation;
///  - extendedControlMatricesDense(): the dense 30x30 LU of Eq. (3.86) (the path until a24aa05)
///    in Eigen::AutoDiffScalar, kept as the independent reference of
///    tests/test_control_structured.cpp (another formulation and another AD implementation).
#pragma once

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <memory>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/reduced_split.hpp"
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

/// Directions of the controller's forward-mode scalar: the derivatives along the motion are
/// needed in five directions of (q, qd), which are known once the double pass has given G and h:
/// 0 is (qd, h) (d/dt at Q = 0), 1..4 are (0, G e_j) (the change of qd by a unit torque j).
constexpr int kExtendedDirections = 1 + kNQ;
/// The controller's scalar (math/dual.hpp).
using ExtendedAD = Dual<kExtendedDirections>;
/// The dense reference's scalar: Eigen's AutoDiff, the same five directions.
using ExtendedReferenceAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kExtendedDirections, 1>>;

/// The controller's forward (Dual) pass, compiled once in acuav::compiled (src/compiled/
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

/// The controller's model in the scalars of extendedControlMatrices() and of its dense
/// reference, cast once.
struct ExtendedControlModel {
  Model value;                             ///< the double pass (G, h)
  ModelTpl<ExtendedAD> ad;                 ///< the forward pass (their derivatives along the motion)
  ModelTpl<ExtendedReferenceAD> reference; ///< extendedControlMatricesDense()
  explicit ExtendedControlModel(const Model& m)
      : value(m), ad(m.cast<ExtendedAD>()), reference(m.cast<ExtendedReferenceAD>()) {}
};

/// Scratch of extendedControlMatrices() (fixed size): hold one per controller.
struct ExtendedWorkspace {
  ReducedWorkspaceTpl<double> value;   ///< the double pass: kinematics, loads, Cholesky factor
  ReducedWorkspaceTpl<ExtendedAD> ad;  ///< the forward (Dual) pass
  ReducedSplitTpl<ExtendedAD> split;   ///< G and h with their derivatives
};

/// Computes (ext) at (q, qd) from the reduced form in two passes: reducedAffineSplit() in double
/// gives G and h, then one forward-mode pass of it in Dual<5> with the five directions
///   D0 = (qd, h)  (along the motion at Q = 0),   Dj = (0, G e_j),  j = 0..3,
/// gives L = D0[hz] and M(0, j) = D0[Gz_j] + Dj[hz] (Gz depends on q only: Dk[Gz_j] = 0, which
/// gz_qd_dependence reports). Rows 1..3 are rows kYaw, kPhi2, kPhi3 of G and h. The double
/// kinematics and loads stay in ws.value (kin, loads) for the caller's other uses.
/// Allocation-free. Equals extendedControlMatricesDense() to rounding.
/// \throws what reducedDynamics() throws (non-finite input, gimbal lock, M not positive definite)
inline void extendedControlMatrices(const ExtendedControlModel& model, const VecQ<double>& q,
                                    const VecQ<double>& qd, const LoadOptions& opt,
                                    ExtendedWorkspace& ws, ExtendedControlMatrices& e) {
  using D = Eigen::Matrix<double, kExtendedDirections, 1>;
  reducedAffineSplit(model.value, q, qd, opt, ws.value, e.split);
  const auto& G = e.split.G;
  const auto& h = e.split.h;
  VecQ<ExtendedAD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    D dq = D::Zero(), dqd;
    dq[0] = qd[i];
    dqd[0] = h[i];
    for (int j = 0; j < kNQ; ++j) dqd[1 + j] = G(i, j);
    qa[i] = ExtendedAD(q[i], dq);
    qda[i] = ExtendedAD(qd[i], dqd);
  }
  reducedAffineSplit(model.ad, qa, qda, opt, ws.ad, ws.split);
  detail::fillAccelerationRows(e);
  const D dhz = ws.split.h[kZ].derivatives();
  e.L[0] = dhz[0];
  e.gz_qd_dependence = 0;
  for (int j = 0; j < kNQ; ++j) {
    const D dgz = ws.split.G(kZ, j).derivatives();
    e.M(0, j) = dgz[0] + dhz[1 + j];
    e.gz_qd_dependence = std::max(e.gz_qd_dependence, dgz.tail<kNQ>().cwiseAbs().maxCoeff());
  }
}

/// As above with an internal workspace (on the heap: for tests and one-off analysis).
inline ExtendedControlMatrices extendedControlMatrices(const ExtendedControlModel& model,
                                                       const VecQ<double>& q, const VecQ<double>& qd,
                                                       const LoadOptions& opt = {}) {
  auto ws = std::make_unique<ExtendedWorkspace>();
  ExtendedControlMatrices e;
  extendedControlMatrices(model, q, qd, opt, *ws, e);
  return e;
}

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
/// It runs in Eigen::AutoDiffScalar, in the same five directions as extendedControlMatrices().
inline ExtendedControlMatrices extendedControlMatricesDense(const ExtendedControlModel& model,
                                                            const VecQ<double>& q,
                                                            const VecQ<double>& qd,
                                                            const LoadOptions& opt = {}) {
  using D5 = Eigen::Matrix<double, 5, 1>;
  ExtendedControlMatrices e;
  DenseDynamicsWorkspaceTpl<double> ws;
  prepareDynamics(model.value, q, qd, opt, ws);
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
  computeKinematics(model.reference, qa, qda, kin);
  computeLoads(model.reference, qda, kin, opt, loads);
  assembleAugmentedMatrix(model.reference, kin, loads, *sys);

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
