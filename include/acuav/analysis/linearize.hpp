/// \file linearize.hpp
/// \brief Exact linearization of the plant x' = f(x, u), x = [q (10); qd (10)],
///        u = Q = [T1c3 Tc22 T233 T243]: A = df/dx (20x20), B = df/du (20x4) and the Jacobians
///        of the reactions dR/dx (20x20), dR/du (20x4), by forward-mode AutoDiff through the
///        structured (Kane) solve of the core, not by finite differences (Eigen only).
///
/// Structure used (docs/linearization.md):
///  - the upper half of f is qd: A = [0 I; A_qq A_qqd], B = [0; G];
///  - q enters f only through the angles roll, pitch, yaw, phi2, phi3 (computeKinematics() reads
///    no other coordinate; the position of B and the rotor angles do not appear in any load), so
///    the columns x, y, z, theta3, theta4 of A and of dR/dx are exact zeros;
///  - the heading (yaw) column follows from the others by symmetry: every load is invariant
///    under a rotation of the whole vehicle about the vertical (gravity is vertical, the drag
///    (4.24) is isotropic, the other loads live in the body frames), so f(g x) = g f(x) for the
///    rotation g that adds to the yaw and turns (x, y), (x', y') and (x'', y''). Differentiating
///    at g = id: df/dyaw = J f + y' df/dx' - x' df/dy', with J (x'', y'') = (-y'', x''), and
///    dR/dyaw = y' dR/dx' - x' dR/dy' (R is resolved in body frames). So one AutoDiff pass
///    carries 4 + 10 = 14 derivative directions (roll, pitch, phi2, phi3 and the ten rates;
///    fixed size, on the stack); the tests compare the yaw column with central differences;
///  - qdd is affine in Q: B's lower block is G = d qdd / d Q, from the 5x5 Cholesky factor of
///    the double solve (reducedActuationMap(), four solves), and dR/du from the reactions'
///    linear part (recoverReactions() with the known loads set to zero), without AutoDiff.
/// tests/test_linearize.cpp checks A, B, dR/dx, dR/du against central differences of
/// forwardDynamics() and G against affineSplit() (the dense LU of Eq. 3.86).
///
/// A linear state feedback u = u0 + K (x - x0) closes a loop: A + B K, dR/dx + dR/du K
/// (tiltServoGain() gives the K of the tilt-servo PD of `acuav linearize --tilt-servo`;
/// control/linearize_closed_loop.hpp the K of a computed-torque controller).
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core (it does not include it itself)

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/analysis/modal.hpp"
#include "acuav/dynamics/structured_solve.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/integration/jacobian.hpp"  // MatX

namespace acuav {

using MatXU = Eigen::Matrix<double, kNx, kNQ>;  ///< df/du
using MatRX = Eigen::Matrix<double, kNR, kNx>;  ///< dR/dx
using MatRU = Eigen::Matrix<double, kNR, kNQ>;  ///< dR/du
using MatUX = Eigen::Matrix<double, kNQ, kNx>;  ///< a state feedback u = K x

/// The coordinates of q differentiated by AutoDiff: those that enter f (and R) but the yaw,
/// whose column follows by symmetry (file comment); the other five columns of A are zero.
inline constexpr std::array<int, 4> kCoordsEnteringDynamics = {kRoll, kPitch, kPhi2, kPhi3};

/// The full-size Jacobians at one (x, u).
struct PlantJacobians {
  VecX xdot = VecX::Zero();           ///< f(x, u) = [qd; qdd]
  VecR<double> R = VecR<double>::Zero();  ///< the reactions at (x, u)
  MatX A = MatX::Zero();              ///< df/dx
  MatXU B = MatXU::Zero();            ///< df/du
  MatRX dRdx = MatRX::Zero();         ///< dR/dx
  MatRU dRdu = MatRU::Zero();         ///< dR/du
};

/// The scalar of PlantLinearizer: 4 + 10 = 14 derivative directions (the angles that enter f
/// and the ten rates).
using LinearizeAD =
    Eigen::AutoDiffScalar<Eigen::Matrix<double, static_cast<int>(kCoordsEnteringDynamics.size()) + kNq, 1>>;
/// The linearizer's AutoDiff solves, compiled once in acuav::compiled (src/compiled/
/// linearize.cpp) for the programs that link it (ACUAV_COMPILED).
// NOLINTBEGIN(bugprone-macro-parentheses): EXTERN is `extern` or nothing
#define ACUAV_LINEARIZE_INSTANTIATIONS(EXTERN)                                                     \
  ACUAV_SOLVE_INSTANTIATIONS(EXTERN, LinearizeAD)                                                 \
  EXTERN template VecR<LinearizeAD> recoverReactions<LinearizeAD>(                                 \
      const ModelTpl<LinearizeAD>&, const DataTpl<LinearizeAD>&, const VecQ<LinearizeAD>&, \
      const VecTau<LinearizeAD>&);
// NOLINTEND(bugprone-macro-parentheses)
#if defined(ACUAV_COMPILED)
ACUAV_LINEARIZE_INSTANTIATIONS(extern)
#endif

/// Computes PlantJacobians; holds the AutoDiff model and workspaces (built once, so that a
/// call allocates nothing).
class PlantLinearizer {
 public:
  static constexpr int kDirections = static_cast<int>(kCoordsEnteringDynamics.size()) + kNq;  ///< 14
  using AD = LinearizeAD;

  /// \param[in] model the plant, with its loads (ModelTpl::loads())
  explicit PlantLinearizer(const Model& model)
      : model_(model), model_ad_(model.cast<AD>()), ws_ad_(std::make_unique<DataTpl<AD>>()) {}

  /// The Jacobians at (x, u). Allocation-free.
  /// \param[in] reactions false: only xdot, A and B (R, dR/dx, dR/du are left untouched)
  /// \throws InvalidInputError on non-finite x or u; SingularConfigurationError at gimbal
  ///         lock, a mass matrix that is not positive definite, or a non-finite result.
  void compute(const VecX& x, const VecTau<double>& u, PlantJacobians& out, bool reactions = true) {
    const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
    // Values, G and dR/du from the double solve.
    out.xdot.head<kNq>() = qd;
    if (reactions) {
      const DynamicsResultTpl<double> r = forwardDynamics(model_, ws_, q, qd, u);
      out.xdot.tail<kNq>() = r.qdd;
      out.R = r.R;
    } else {
      out.xdot.tail<kNq>() = reducedDynamics(model_, ws_, q, qd, u);
    }
    const Eigen::Matrix<double, kNq, kNQ> G = reducedActuationMap(model_, ws_);
    out.B.topRows<kNq>().setZero();
    out.B.bottomRows<kNq>() = G;
    if (reactions) reactionInputJacobian(G, out);
    computeStateJacobians(x, u, out, reactions);
  }

  const Model& model() const { return model_; }

 private:
  using DerVec = Eigen::Matrix<double, kDirections, 1>;

  /// dR/du = dR/dqdd G + dR/dQ: the reactions' linear part (known loads zero) at G's columns.
  void reactionInputJacobian(const Eigen::Matrix<double, kNq, kNQ>& G, PlantJacobians& out) {
    ws_lin_.kin = ws_.kin;  // the reactions' linear part: R(qdd, Q) with f_k = n_k = 0
    for (int b = 0; b < 4; ++b) {
      ws_lin_.f_known[static_cast<std::size_t>(b)].setZero();
      ws_lin_.n_known[static_cast<std::size_t>(b)].setZero();
    }
    for (int j = 0; j < kNQ; ++j) {
      const VecQ<double> g = G.col(j);
      out.dRdu.col(j) = recoverReactions(model_, ws_lin_, g, VecTau<double>(VecTau<double>::Unit(j)));
    }
  }

  /// A and dR/dx: one AutoDiff pass along the 14 directions, the yaw column by symmetry.
  void computeStateJacobians(const VecX& x, const VecTau<double>& u, PlantJacobians& out, bool reactions) {
    const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
    VecQ<AD> qa, qda;
    for (int i = 0; i < kNq; ++i) {
      qa[i] = AD(q[i], DerVec::Zero());
      qda[i] = AD(qd[i], kDirections, static_cast<int>(kCoordsEnteringDynamics.size()) + i);
    }
    for (std::size_t d = 0; d < kCoordsEnteringDynamics.size(); ++d)
      qa[kCoordsEnteringDynamics[d]].derivatives()[static_cast<Eigen::Index>(d)] = 1.0;
    VecTau<AD> Qa;
    for (int i = 0; i < kNQ; ++i) Qa[i] = AD(u[i], DerVec::Zero());
    const VecQ<AD> qdd = reducedDynamics(model_ad_, *ws_ad_, qa, qda, Qa);
    out.A.topLeftCorner<kNq, kNq>().setZero();
    out.A.topRightCorner<kNq, kNq>().setIdentity();
    out.A.bottomLeftCorner<kNq, kNq>().setZero();
    for (int i = 0; i < kNq; ++i) {
      const DerVec& dq = qdd[i].derivatives();
      for (std::size_t d = 0; d < kCoordsEnteringDynamics.size(); ++d)
        out.A(kNq + i, kCoordsEnteringDynamics[d]) = dq[static_cast<Eigen::Index>(d)];
      out.A.block<1, kNq>(kNq + i, kNq) = dq.tail<kNq>().transpose();
    }
    // Yaw by symmetry: df/dyaw = J f + y' df/dx' - x' df/dy'.
    const double xd = qd[kX], yd = qd[kY];
    out.A.col(kYaw) = yd * out.A.col(kNq + kX) - xd * out.A.col(kNq + kY);
    out.A(kNq + kX, kYaw) -= out.xdot[kNq + kY];
    out.A(kNq + kY, kYaw) += out.xdot[kNq + kX];
    out.A.topRows<kNq>().col(kYaw).setZero();  // the J qd term cancels y' e_x - x' e_y exactly
    if (!reactions) return;
    const VecR<AD> R = recoverReactions(model_ad_, *ws_ad_, qdd, Qa);
    out.dRdx.leftCols<kNq>().setZero();
    for (int i = 0; i < kNR; ++i) {
      const DerVec& dr = R[i].derivatives();
      if (!std::isfinite(dr.sum()) || !std::isfinite(R[i].value()))
        throw SingularConfigurationError(ErrorReason::kNonFiniteResult,
                                         "PlantLinearizer: non-finite reaction derivative (R[" + std::to_string(i) + "])");
      for (std::size_t d = 0; d < kCoordsEnteringDynamics.size(); ++d)
        out.dRdx(i, kCoordsEnteringDynamics[d]) = dr[static_cast<Eigen::Index>(d)];
      out.dRdx.block<1, kNq>(i, kNq) = dr.tail<kNq>().transpose();
    }
    out.dRdx.col(kYaw) = yd * out.dRdx.col(kNq + kX) - xd * out.dRdx.col(kNq + kY);
  }
  Model model_;
  ModelTpl<AD> model_ad_;
  std::unique_ptr<DataTpl<AD>> ws_ad_;  ///< AutoDiff scratch, allocated once
  Data ws_;      ///< the double solve at (x, u): kinematics and the Cholesky factor
  Data ws_lin_;  ///< ws_'s kinematics with zero known loads (the linear part of R)
};

/// The tilt-servo PD on top of the trim torques: T1c3 = u0 - KP phi3 - KD phi3',
/// Tc22 = u0 - KP phi2 - KD phi2' (`acuav linearize --tilt-servo KP,KD`).
struct TiltServoGains {
  double kp = 0;  ///< [N m / rad]
  double kd = 0;  ///< [N m s / rad]
};

/// The K (4x20) of TiltServoGains: u = u0 + K x.
inline MatUX tiltServoGain(const TiltServoGains& g) {
  MatUX K = MatUX::Zero();
  K(kT1c3, kPhi3) = -g.kp;
  K(kT1c3, kNq + kPhi3) = -g.kd;
  K(kTc22, kPhi2) = -g.kp;
  K(kTc22, kNq + kPhi2) = -g.kd;
  return K;
}

/// Options of linearize(). Plain data.
struct LinearizeOptions {
  /// State names (stateNames(): "x", "phi3p", "theta3_dot", ...) removed from A, B and dR/dx:
  /// their rows and columns are dropped (typical: x, y, phi3p, theta3, theta4, which do not
  /// enter f; removing a state that does enter f drops its coupling).
  std::vector<std::string> remove;
  /// Close the loop with the tilt-servo PD (A + B K) before the modal analysis.
  std::optional<TiltServoGains> tilt_servo;
  bool modal = true;  ///< run modalAnalysis() on (A, B)
  ModalOptions modal_options{};
};

/// The linear model at one point. Plain data (Eigen matrices, vectors, names).
struct LinearModel {
  std::vector<std::string> x_names;  ///< the kept states, in order (CSV header names)
  std::vector<std::string> u_names;  ///< T1c3 Tc22 T233 T243
  std::vector<std::string> r_names;  ///< F1c1 ... M242
  std::vector<int> kept;             ///< indices of the kept states into the full 20
  VecX x0 = VecX::Zero();            ///< the point (full state)
  VecTau<double> u0 = VecTau<double>::Zero();  ///< the torques at the point (with any feedback)
  VecX xdot = VecX::Zero();          ///< f(x0, u0) (full)
  Eigen::MatrixXd A, B;              ///< n x n, n x 4 (closed loop: A + B K)
  Eigen::MatrixXd dRdx, dRdu;        ///< 20 x n, 20 x 4 (closed loop: dR/dx + dR/du K)
  Eigen::MatrixXd K;                 ///< the feedback (4 x n); empty for the open plant
  ModalAnalysis modal;               ///< empty unless LinearizeOptions::modal
};

/// Indices of the states kept after removing `remove` (names of stateNames()).
/// \throws InvalidInputError naming an unknown or repeated name.
inline std::vector<int> keptStates(const std::vector<std::string>& remove) {
  const auto& names = stateNames();
  std::array<bool, kNx> drop{};
  for (const std::string& r : remove) {
    const auto it = std::find(names.begin(), names.end(), r);
    if (it == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : " ") + n;
      throw InvalidInputError("unknown state name '" + r + "' (expected one of: " + all + ")");  // NOLINT(performance-inefficient-string-concatenation): error-message / setup path, not the hot loop
    }
    const auto i = static_cast<std::size_t>(it - names.begin());
    if (drop[i]) throw InvalidInputError("state name '" + r + "' removed twice");
    drop[i] = true;
  }
  std::vector<int> kept;
  for (int i = 0; i < kNx; ++i)
    if (!drop[static_cast<std::size_t>(i)]) kept.push_back(i);
  return kept;
}

/// The LinearModel of full Jacobians: the loop closed with `K` (if given, u = u0 + K x), the
/// states of `opt.remove` dropped, the modal analysis run.
ACUAV_COMPILED_INLINE LinearModel makeLinearModel(const PlantJacobians& J, const VecX& x0,
                                                  const VecTau<double>& u0, const MatUX* K,
                                                  const LinearizeOptions& opt);

/// Linearizes the plant at (x, u) (with the tilt servo of opt.tilt_servo: u0 = u + K x, the
/// loop A + B K). See the file comment.
/// \throws InvalidInputError for a non-finite x or u, an unknown state name in opt.remove;
///         SingularConfigurationError at a singular state (gimbal lock, ...).
ACUAV_COMPILED_INLINE LinearModel linearize(const Model& model, const VecX& x, const VecTau<double>& u,
                                            const LinearizeOptions& opt = {});

// The definitions: compiled once in acuav::compiled for the programs that link it
// (ACUAV_COMPILED_BODY, fwd.hpp).
#if ACUAV_COMPILED_BODY
ACUAV_COMPILED_INLINE LinearModel makeLinearModel(const PlantJacobians& J, const VecX& x0,
                                                  const VecTau<double>& u0, const MatUX* K,
                                                  const LinearizeOptions& opt) {
  LinearModel m;
  m.kept = keptStates(opt.remove);
  const auto& names = stateNames();
  for (const int i : m.kept) m.x_names.push_back(names[static_cast<std::size_t>(i)]);
  m.u_names.assign(kTorqueNames.begin(), kTorqueNames.end());
  m.r_names.assign(kReactionNames.begin(), kReactionNames.end());
  m.x0 = x0;
  m.u0 = u0;
  m.xdot = J.xdot;
  MatX A = J.A;
  MatRX dRdx = J.dRdx;
  if (K) {
    A.noalias() += J.B * *K;
    dRdx.noalias() += J.dRdu * *K;
  }
  const auto n = static_cast<Eigen::Index>(m.kept.size());
  m.A.resize(n, n);
  m.B.resize(n, kNQ);
  m.dRdx.resize(kNR, n);
  if (K) m.K.resize(kNQ, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    const int i = m.kept[static_cast<std::size_t>(a)];
    for (Eigen::Index b = 0; b < n; ++b) m.A(a, b) = A(i, m.kept[static_cast<std::size_t>(b)]);
    m.B.row(a) = J.B.row(i);
    m.dRdx.col(a) = dRdx.col(i);
    if (K) m.K.col(a) = K->col(i);
  }
  m.dRdu = J.dRdu;
  if (opt.modal) m.modal = modalAnalysis(m.A, m.B, m.x_names, opt.modal_options);
  return m;
}
ACUAV_COMPILED_INLINE LinearModel linearize(const Model& model, const VecX& x, const VecTau<double>& u,
                                            const LinearizeOptions& opt) {
  for (int i = 0; i < kNx; ++i)
    if (!std::isfinite(x[i]))
      throw InvalidInputError("linearize: state " + stateNames()[static_cast<std::size_t>(i)] +
                                  " is not finite");
  for (int i = 0; i < kNQ; ++i)
    if (!std::isfinite(u[i]))
      throw InvalidInputError(std::string("linearize: torque ") + kTorqueNames[static_cast<std::size_t>(i)] +
                                  " is not finite");
  keptStates(opt.remove);  // names first: bad input before any work
  std::optional<MatUX> K;
  VecTau<double> u0 = u;
  if (opt.tilt_servo) {
    K = tiltServoGain(*opt.tilt_servo);
    u0 += *K * x;
  }
  PlantLinearizer lin(model);
  PlantJacobians J;
  lin.compute(x, u0, J);
  return makeLinearModel(J, x, u0, K ? &*K : nullptr, opt);
}
#endif  // ACUAV_COMPILED_BODY

}  // namespace acuav
