// forwardDynamics() and reducedDynamics() at one state, each call with a data of its own: for
// the tests that evaluate single states (the library's entry points take the caller's data).
#pragma once

#include "acuav/data.hpp"
#include "acuav/dynamics/structured_solve.hpp"

namespace acuav::test {

template <typename S, typename Dq, typename Dqd, typename DQ>
DynamicsResultTpl<S> forwardDynamicsAt(const ModelTpl<S>& model, const Eigen::MatrixBase<Dq>& q,
                                       const Eigen::MatrixBase<Dqd>& qd, const Eigen::MatrixBase<DQ>& Q) {
  DataTpl<S> data;
  return forwardDynamics(model, data, q, qd, Q);
}

template <typename S, typename Dq, typename Dqd, typename DQ>
VecQ<S> reducedDynamicsAt(const ModelTpl<S>& model, const Eigen::MatrixBase<Dq>& q,
                          const Eigen::MatrixBase<Dqd>& qd, const Eigen::MatrixBase<DQ>& Q) {
  DataTpl<S> data;
  return reducedDynamics(model, data, q, qd, Q);
}

}  // namespace acuav::test
