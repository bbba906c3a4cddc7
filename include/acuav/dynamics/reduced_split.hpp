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
