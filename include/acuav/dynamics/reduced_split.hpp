/// \file reduced_split.hpp
/// \brief The affine split qdd = G(q) Q + h(q, qd) from the reduced (Kane) form, without the
///        30x30 system: h is reducedDynamics() at Q = 0 and G = M^-1 S (reducedActuationMap())
///        uses the same Cholesky factor of the attitude Schur complement.
///
/// Templated on the scalar: in a forward-mode scalar it gives the exact derivatives of G and h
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

/// What an actuation that solved a model's dynamics for its torques returns from `step(t, q, qd)`
/// (the computed-torque controller): the torques, and that model's split qdd = G Q + h at the
/// same (q, qd). The integrators' right-hand side (detail::evaluateRhs()) then takes the plant's
/// qdd as G Q + h when `*model` is the plant, without a second pass of the same dynamics.
/// `split` points into the actuation's scratch and is valid until its next evaluation.
struct ActuationStep {
  VecTau<double> Q = VecTau<double>::Zero();
  const ModelTpl<double>* model = nullptr;  ///< the model whose split `split` is (or null)
  const ReducedSplit* split = nullptr;      ///< G and h of `*model` at the evaluated (q, qd)
};

/// Fills `out` with G and h at (q, qd). Allocation-free; one kinematics pass.
/// \param[in,out] data on return as after reducedDynamics() with Q = 0
/// \throws what reducedDynamics() throws (non-finite input, gimbal lock, M not positive definite)
template <typename S>
void reducedAffineSplit(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ<S>& q, const VecQ<S>& qd,
                        ReducedSplitTpl<S>& out) {
  out.h = detail::reducedDynamicsImpl(model, data, q, qd, VecTau<S>(VecTau<S>::Zero()));
  out.G = reducedActuationMap(model, data);
}

}  // namespace acuav
