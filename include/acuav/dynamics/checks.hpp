/// \file checks.hpp
/// \brief Input checks shared by every direct-dynamics path, and the result type.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "acuav/dynamics/aerodynamics.hpp"
#include "acuav/model.hpp"
#include "acuav/state.hpp"

namespace acuav {

/// The result of forwardDynamics().
template <typename S>
struct DynamicsResultTpl {
  VecQ<S> qdd;  ///< generalized accelerations (dim 10)
  VecR<S> R;    ///< structural reactions (dim 20), order of state.hpp
};
using DynamicsResult = DynamicsResultTpl<double>;

/// Smallest |cos(pitch)| accepted; the RFB-321 base angles are singular at pitch = +-90 deg.
constexpr double kGimbalLockTolerance = 1e-6;
/// Smallest reciprocal condition estimate of [N -D] accepted.
constexpr double kMinReciprocalCondition = 1e-14;

namespace detail {
/// An Eigen argument as the fixed-size vector of dimension N: a reference to it when it is one
/// (no copy), else the evaluated expression. Pinocchio's way of taking Eigen::MatrixBase
/// arguments: `q + 0.1 * qd`, `x.head<10>()` and VectorXd bind.
/// \throws InvalidInputError naming the argument if a dynamic size is not N x 1.
template <int N, typename Derived>
decltype(auto) fixedArgument(const Eigen::MatrixBase<Derived>& v, const char* name) {
  using Scalar = typename Derived::Scalar;
  static_assert(Derived::ColsAtCompileTime == 1 || Derived::ColsAtCompileTime == Eigen::Dynamic,
                "acuav: expected a column vector");
  static_assert(Derived::RowsAtCompileTime == N || Derived::RowsAtCompileTime == Eigen::Dynamic,
                "acuav: a vector of the wrong dimension (q, qd: 10; Q: 4)");
  if constexpr (std::is_same_v<Derived, Eigen::Matrix<Scalar, N, 1>>) {
    return v.derived();
  } else {
    if (v.rows() != N || v.cols() != 1) {
      std::ostringstream os;
      os << name << ": expected a vector of dimension " << N << ", got " << v.rows() << " x "
         << v.cols();
      throw InvalidInputError(os.str());
    }
    return Eigen::Matrix<Scalar, N, 1>(v);
  }
}

/// Calls f(q, qd, Q) with the three Eigen arguments as VecQ<S>, VecQ<S>, VecTau<S> (see
/// fixedArgument()): the body of the entry points that take Eigen::MatrixBase arguments.
template <typename S, typename Dq, typename Dqd, typename DQ, typename F>
decltype(auto) withFixedArguments(const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd,
                                  const Eigen::MatrixBase<DQ>& Q, F&& f) {
  static_assert(std::is_same_v<S, typename Dq::Scalar> && std::is_same_v<S, typename Dqd::Scalar> &&
                    std::is_same_v<S, typename DQ::Scalar>,
                "acuav: q, qd and Q need the scalar type of the model");
  return f(fixedArgument<kNq>(q, "q"), fixedArgument<kNq>(qd, "qd"), fixedArgument<kNQ>(Q, "Q"));
}

/// static_assert of the entry points: the arguments have the model's scalar type.
template <typename S, typename... Derived> constexpr bool sameScalar() {
  return (std::is_same_v<S, typename Derived::Scalar> && ...);
}

template <typename S> void requireNoGimbalLock(const VecQ<S>& q) {
  using std::cos;
  const double cp = std::cos(value(q[kPitch]));
  if (std::abs(cp) < kGimbalLockTolerance) {
    std::ostringstream os;
    os.precision(17);
    os << "singular configuration: gimbal lock of the base, pitch phi2' = " << value(q[kPitch])
       << " rad (|cos| = " << std::abs(cp) << " < 1e-6); the RFB-321 angles of Eq. (2.9) "
       << "cannot represent this attitude";
    throw SingularConfigurationError(ErrorReason::kGimbalLock, os.str());
  }
}

}  // namespace detail

}  // namespace acuav
