/// \file jacobian.hpp
/// \brief The exact 20x20 Jacobian d xd / d x of the first-order system xd = [qd; qdd], by
///        forward-mode automatic differentiation through ModelTpl<AutoDiffScalar> (Eigen only).
///
/// Method: reducedDynamics() (the structured solve of the core, the very function of the
/// integrators' RHS, integration/common.hpp) runs once in Eigen::AutoDiffScalar with 20
/// derivative directions, d/dq and d/dqd together. Its data (DataTpl) holds no
/// 30x30 matrix, so the 20 directions stay within Eigen's 128 kB fixed-size limit. This is the
/// Jacobian of exactly the RHS the integrators evaluate. forwardDynamicsDense() is NOT usable this way: Eigen's
/// triangular solves (inside PartialPivLU::solve) skip right-hand-side entries whose value is
/// exactly zero and so drop their derivatives, which makes its AutoDiff derivatives wrong at
/// symmetric states such as hover. tests/test_sim_cvode.cpp checks this Jacobian against
/// central differences at hover and at a generic state.
///
/// The actuation's own dependence on the state, dQ/dx, is taken
///  - exactly, when the callable declares `static constexpr bool kDifferentiable = true` and
///    accepts AutoDiff arguments (`Q(double t, const VecQ<AD>& q, const VecQ<AD>& qd) ->
///    VecTau<AD>`, a template operator() as in ConstantTorque or io::TorqueSchedule). The
///    declaration is needed because std::is_invocable cannot tell: Eigen's converting
///    constructors make every `const VecQ<double>&` parameter look invocable with AutoDiff;
///  - otherwise by central differences of the double callable (2 x 20 calls of Q, not of the
///    dynamics); for a schedule that ignores the state these are exactly zero.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core (it does not include it itself)

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "acuav/integration/common.hpp"

namespace acuav {

namespace detail {
template <typename A, typename = void>
struct DeclaresDifferentiable : std::false_type {};
template <typename A>
struct DeclaresDifferentiable<A, std::void_t<decltype(A::kDifferentiable)>>
    : std::bool_constant<A::kDifferentiable> {};
}  // namespace detail

/// dQ/dx (4x20) of a double actuation Q(t, q, qd) at (t, x) by central differences, step
/// h_j = 6e-6 max(1, |x_j|) (2 x 20 calls of Q). For a schedule that ignores the state these are
/// exactly zero. Used by StateJacobian for actuations that are not differentiable by AutoDiff
/// and by the closed-loop linearization (control/linearize_closed_loop.hpp).
/// \param[out] Q0 if given: Q(t, x) itself
template <typename Actuation>
Eigen::Matrix<double, kNQ, kNx> actuationJacobianCentral(Actuation& actuation, double t, const VecX& x,
                                                         VecTau<double>* Q0 = nullptr) {
  Eigen::Matrix<double, kNQ, kNx> dQ;
  if (Q0) {
    const VecQ<double> q0 = x.head<kNq>(), qd0 = x.tail<kNq>();
    *Q0 = actuation(t, q0, qd0);
  }
  for (int j = 0; j < kNx; ++j) {
    const double h = 6e-6 * std::max(1.0, std::abs(x[j]));
    VecX xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const VecQ<double> qp = xp.head<kNq>(), qdp = xp.tail<kNq>();
    const VecQ<double> qm = xm.head<kNq>(), qdm = xm.tail<kNq>();
    dQ.col(j) = (actuation(t, qp, qdp) - actuation(t, qm, qdm)) / (2 * h);
  }
  return dQ;
}

template <typename Actuation>
class StateJacobian {
 public:
  /// Twenty directions, one pass: d/dq (0..9) and d/dqd (10..19).
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;
  /// True when Q is evaluated with AutoDiff arguments (exact dQ/dx).
  static constexpr bool kActuationDifferentiable =
      detail::DeclaresDifferentiable<Actuation>::value &&
      std::is_invocable_r_v<VecTau<AD>, Actuation&, double, const VecQ<AD>&, const VecQ<AD>&>;

  explicit StateJacobian(const Model& model)
      : model_ad_(model.cast<AD>()), ws_ad_(std::make_unique<DataTpl<AD>>()) {}

  /// J = d xd / d x at (t, x). Allocation-free. Throws what reducedDynamics throws
  /// (non-finite input, gimbal lock, a singular system).
  template <typename Derived>
  void compute(Actuation& actuation, double t, const VecX& x, Eigen::MatrixBase<Derived>& J) {
    Eigen::Matrix<double, kNQ, kNx> dQ = Eigen::Matrix<double, kNQ, kNx>::Zero();
    VecTau<double> Q0 = VecTau<double>::Zero();
    if constexpr (!kActuationDifferentiable) dQ = actuationJacobianCentral(actuation, t, x, &Q0);
    J.template topLeftCorner<kNq, kNq>().setZero();
    J.template topRightCorner<kNq, kNq>().setIdentity();
    VecQ<AD> q, qd;
    for (int i = 0; i < kNq; ++i) {
      q[i] = AD(x[i], kNx, i);
      qd[i] = AD(x[kNq + i], kNx, kNq + i);
    }
    VecTau<AD> Q;
    if constexpr (kActuationDifferentiable) {
      Q = actuation(t, q, qd);
    } else {
      for (int i = 0; i < kNQ; ++i) Q[i] = AD(Q0[i], dQ.row(i).transpose());
    }
    const VecQ<AD> qdd = reducedDynamics(model_ad_, *ws_ad_, q, qd, Q);
    for (int i = 0; i < kNq; ++i) J.row(kNq + i) = qdd[i].derivatives().transpose();
  }

  /// By value, for linearization and tests.
  MatX operator()(Actuation& actuation, double t, const VecX& x) {
    MatX J;
    compute(actuation, t, x, J);
    return J;
  }

 private:
  ModelTpl<AD> model_ad_;
  std::unique_ptr<DataTpl<AD>> ws_ad_;  ///< AutoDiff scratch (~75 kB), allocated once
};

}  // namespace acuav
