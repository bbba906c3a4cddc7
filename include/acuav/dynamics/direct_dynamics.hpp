/// \file direct_dynamics.hpp
/// \brief Direct dynamics, Section 3.5: solve Eq. (3.86) for qdd (10) and R (20), and the affine
///        split qdd = G(q) Q + h(q, qd) that gives the B-hat and f-bar of Eq. (4.11).
///
/// Two solves of the same 30 equations:
///  - forwardDynamics(model, data, q, qd, Q): the structured solve of structured_solve.hpp (qdd
///    from the Kane projection, then R body by body), several times faster (docs/performance.md
///    has the measured ratio); the default everywhere;
///  - forwardDynamicsDense(): the literal Eq. (3.86), a dense LU of [N -D] with a condition
///    estimate; the baseline and a cross-check (tests/test_structured_solve.cpp).
#pragma once

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include "acuav/dynamics/checks.hpp"
#include "acuav/dynamics/newton_euler.hpp"
#include "acuav/dynamics/structured_solve.hpp"

namespace acuav {

/// Data of the dense path (forwardDynamicsDense(), prepareDynamics(), affineSplit()): every
/// stage's output of the literal Eq. (3.86), preallocated (fixed size).
template <typename S>
struct DenseDynamicsWorkspaceTpl {
  KinematicsTpl<S> kin;              ///< filled by computeKinematics()
  LoadsTpl<S> loads;                 ///< filled by computeLoads()
  AugmentedSystemTpl<S> sys;         ///< filled by assembleAugmentedMatrix()
  Eigen::PartialPivLU<Mat30<S>> lu;  ///< factorisation of [N -D]; detail::factorise()
};

namespace detail {
template <typename S> void factorise(DenseDynamicsWorkspaceTpl<S>& ws, const VecQ<S>& q) {
  ws.lu.compute(ws.sys.K);
  const double rc = value(ws.lu.rcond());
  if (!(rc >= kMinReciprocalCondition)) {
    std::ostringstream os;
    os.precision(6);
    os << "singular configuration: the 30x30 Newton-Euler matrix is ill-conditioned (rcond = " << rc
       << ") at q = [";
    for (int i = 0; i < kNq; ++i) os << (i ? ", " : "") << value(q[i]);
    os << "]";
    throw SingularConfigurationError(os.str());
  }
}

/// X = K^-1 B with the LU factors of ws.lu. For double, Eigen's solve. For any other scalar
/// (Eigen::AutoDiffScalar) a plain substitution: Eigen's blocked triangular solves skip a
/// right-hand-side entry whose *value* is exactly zero (TriangularSolverVector.h,
/// `if (rhs[i] != 0)`), which drops that entry's derivatives and gives wrong Jacobians at
/// symmetric states such as hover (tests/test_autodiff_hover.cpp).
template <typename S, int C>
Eigen::Matrix<S, 30, C> luSolve(const Eigen::PartialPivLU<Mat30<S>>& lu,
                                const Eigen::Matrix<S, 30, C>& B) {
  if constexpr (std::is_same_v<S, double>) {
    return lu.solve(B);
  } else {
    Eigen::Matrix<S, 30, C> X = lu.permutationP() * B;
    const Mat30<S>& LU = lu.matrixLU();
    for (int c = 0; c < C; ++c) {
      for (int i = 1; i < 30; ++i)  // unit lower triangle
        for (int k = 0; k < i; ++k) X(i, c) -= LU(i, k) * X(k, c);
      for (int i = 29; i >= 0; --i) {  // upper triangle
        for (int k = i + 1; k < 30; ++k) X(i, c) -= LU(i, k) * X(k, c);
        X(i, c) /= LU(i, i);
      }
    }
    return X;
  }
}
}  // namespace detail

/// Runs kinematics -> loads -> assembly -> factorisation for (q, qd). Throws
/// InvalidInputError on non-finite input, SingularConfigurationError at gimbal lock or when [N -D] is
/// ill-conditioned.
template <typename S>
void prepareDynamics(const ModelTpl<S>& model, const VecQ<S>& q, const VecQ<S>& qd,
                     DenseDynamicsWorkspaceTpl<S>& ws) {
  detail::requireFinite(q, "q");
  detail::requireFinite(qd, "qd");
  detail::requireNoGimbalLock(q);
  computeKinematics(model, q, qd, ws.kin);
  computeLoads(model, qd, ws.kin, ws.loads);
  assembleAugmentedMatrix(model, ws.kin, ws.loads, ws.sys);
  detail::factorise(ws, q);
}

/// Direct dynamics by the literal Eq. (3.86): [qdd; R] = [N -D]^-1 (A Q + f), dense LU of the
/// 30x30 matrix with a reciprocal-condition check. Allocation-free.
/// With Eigen::AutoDiffScalar the 30x30 workspace lives on the stack: Eigen's default
/// EIGEN_STACK_ALLOCATION_LIMIT (128 kB) admits at most 16 derivative directions here; for more,
/// use forwardDynamics() (the structured solve has no 30x30 matrix) or raise the limit.
/// \throws as prepareDynamics(), and SingularConfigurationError on a non-finite result.
template <typename S>
DynamicsResultTpl<S> forwardDynamicsDense(const ModelTpl<S>& model, const VecQ<S>& q,
                                          const VecQ<S>& qd, const VecTau<S>& Q,
                                          DenseDynamicsWorkspaceTpl<S>& ws) {
  detail::requireFinite(Q, "Q");
  prepareDynamics(model, q, qd, ws);
  Vec30<S> rhs = ws.sys.f;
  rhs.noalias() += ws.sys.A * Q;
  const Vec30<S> x = detail::luSolve(ws.lu, rhs);
  DynamicsResultTpl<S> out{x.template head<kNq>(), x.template tail<kNR>()};
  if (!out.qdd.allFinite() || !out.R.allFinite())
    throw SingularConfigurationError(ErrorReason::kNonFiniteResult,
                                     "forwardDynamicsDense: non-finite result (qdd or R)");
  return out;
}

/// As above with an internal workspace.
template <typename S>
DynamicsResultTpl<S> forwardDynamicsDense(const ModelTpl<S>& model, const VecQ<S>& q,
                                          const VecQ<S>& qd, const VecTau<S>& Q) {
  DenseDynamicsWorkspaceTpl<S> ws;
  return forwardDynamicsDense(model, q, qd, Q, ws);
}

// ---- the same entry points for any Eigen arguments ----------------------------------------
// Expressions (`q + 0.1 * qd`, `VecTau<double>::Zero()`), blocks (`x.head<10>()`) and VectorXd
// of the right size bind here, as in Pinocchio; they are evaluated once and passed on. A plain
// VecQ / VecTau argument takes the overloads above (an exact match, no copy).

/// forwardDynamicsDense() for any Eigen arguments.
template <typename S, typename Dq, typename Dqd, typename DQ>
DynamicsResultTpl<S> forwardDynamicsDense(const ModelTpl<S>& model, const Eigen::MatrixBase<Dq>& q,
                                          const Eigen::MatrixBase<Dqd>& qd,
                                          const Eigen::MatrixBase<DQ>& Q,
                                          DenseDynamicsWorkspaceTpl<S>& ws) {
  return detail::withFixedArguments<S>(q, qd, Q, [&](const auto& qv, const auto& qdv, const auto& Qv) {
    return forwardDynamicsDense(model, qv, qdv, Qv, ws);
  });
}

/// As above with an internal workspace.
template <typename S, typename Dq, typename Dqd, typename DQ>
DynamicsResultTpl<S> forwardDynamicsDense(const ModelTpl<S>& model, const Eigen::MatrixBase<Dq>& q,
                                          const Eigen::MatrixBase<Dqd>& qd,
                                          const Eigen::MatrixBase<DQ>& Q) {
  DenseDynamicsWorkspaceTpl<S> ws;
  return forwardDynamicsDense(model, q, qd, Q, ws);
}

/// qdd = G(q) Q + h(q, qd) and R = GR Q + hR: the affine dependence on the torques.
template <typename S>
struct AffineSplitTpl {
  Eigen::Matrix<S, kNq, kNQ> G;   ///< d qdd / d Q
  VecQ<S> h;                      ///< qdd at Q = 0
  Eigen::Matrix<S, kNR, kNQ> GR;  ///< d R / d Q
  VecR<S> hR;                     ///< R at Q = 0
};

/// The affine split of the direct dynamics (one factorisation, five solves).
/// Takes any Eigen arguments (dim 10 each).
template <typename S, typename Dq, typename Dqd>
AffineSplitTpl<S> affineSplit(const ModelTpl<S>& model, const Eigen::MatrixBase<Dq>& q,
                              const Eigen::MatrixBase<Dqd>& qd) {
  static_assert(detail::sameScalar<S, Dq, Dqd>(), "affineSplit: q, qd need the model's scalar");
  DenseDynamicsWorkspaceTpl<S> ws;
  prepareDynamics(model, detail::fixedArgument<kNq>(q, "q"), detail::fixedArgument<kNq>(qd, "qd"), ws);
  const Mat30x4<S> X = detail::luSolve(ws.lu, ws.sys.A);
  const Vec30<S> x = detail::luSolve(ws.lu, ws.sys.f);
  AffineSplitTpl<S> out;
  out.G = X.template topRows<kNq>();
  out.GR = X.template bottomRows<kNR>();
  out.h = x.template head<kNq>();
  out.hR = x.template tail<kNR>();
  return out;
}

/// B-hat and f-bar of Eq. (4.11): the rows (x, y, z, phi3') of the affine split,
/// xi_dd = B-hat Q + f-bar. B-hat is singular at every state (erratum 13).
template <typename S>
struct ControlMatricesTpl {
  Eigen::Matrix<S, 4, 4> Bhat;
  Eigen::Matrix<S, 4, 1> fbar;
};

/// Takes any Eigen arguments (dim 10 each).
template <typename S, typename Dq, typename Dqd>
ControlMatricesTpl<S> controlMatrices(const ModelTpl<S>& model, const Eigen::MatrixBase<Dq>& q,
                                      const Eigen::MatrixBase<Dqd>& qd) {
  const AffineSplitTpl<S> a = affineSplit(model, q, qd);
  ControlMatricesTpl<S> out;
  const int rows[4] = {kX, kY, kZ, kYaw};
  for (int i = 0; i < 4; ++i) {
    out.Bhat.row(i) = a.G.row(rows[i]);
    out.fbar[i] = a.h[rows[i]];
  }
  return out;
}

/// The explicit instantiations that the compiled target acuav::compiled ships
/// (src/compiled/dynamics_double.cpp, solve_jacobian.cpp): for S = double the structured and reduced solves
/// (ACUAV_SOLVE_INSTANTIATIONS), the dense path and its preparation, and the affine split; for
/// the AutoDiff scalar of the exact Jacobian the two solves (integration/cvode_jacobian.hpp). With ACUAV_COMPILED defined (the
/// target acuav::compiled defines it for its users) they are declared `extern` below, so that a
/// program compiles none of them itself; without it nothing changes (header-only).
// S is a template argument here, which cannot be parenthesised.
// NOLINTBEGIN(bugprone-macro-parentheses)
#define ACUAV_SOLVE_INSTANTIATIONS(EXTERN, S)                                                      \
  EXTERN template const VecQ<S>& detail::reducedDynamicsImpl<S>(const ModelTpl<S>&, DataTpl<S>&,   \
                                                                const VecQ<S>&, const VecQ<S>&,    \
                                                                const VecTau<S>&);                 \
  EXTERN template DynamicsResultTpl<S> detail::forwardDynamicsImpl<S>(                             \
      const ModelTpl<S>&, DataTpl<S>&, const VecQ<S>&, const VecQ<S>&, const VecTau<S>&);
#define ACUAV_DYNAMICS_INSTANTIATIONS(EXTERN, S)                                                   \
  ACUAV_SOLVE_INSTANTIATIONS(EXTERN, S)                                                           \
  EXTERN template void prepareDynamics<S>(const ModelTpl<S>&, const VecQ<S>&, const VecQ<S>&,     \
                                          DenseDynamicsWorkspaceTpl<S>&);                         \
  EXTERN template DynamicsResultTpl<S> forwardDynamicsDense<S>(                                    \
      const ModelTpl<S>&, const VecQ<S>&, const VecQ<S>&, const VecTau<S>&,                       \
      DenseDynamicsWorkspaceTpl<S>&);                                                             \
  EXTERN template AffineSplitTpl<S> affineSplit<S, VecQ<S>, VecQ<S>>(                              \
      const ModelTpl<S>&, const Eigen::MatrixBase<VecQ<S>>&, const Eigen::MatrixBase<VecQ<S>>&);
// NOLINTEND(bugprone-macro-parentheses)

#if defined(ACUAV_COMPILED)
ACUAV_DYNAMICS_INSTANTIATIONS(extern, double)
#endif

}  // namespace acuav
