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
/// Throws InvalidInputError if any entry is NaN or Inf, naming the vector, the index and,
/// for the vectors of state.hpp (dim 10: q, qd; dim 4: Q), the component:
/// "q[6] (phi2): expected a finite number, got nan".
template <typename Vec> void requireFinite(const Vec& v, const char* name) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(value(v[i]))) {
      std::ostringstream os;
      os << name << "[" << i << "]";
      if (v.size() == kNq) os << " (" << kCoordNames[static_cast<std::size_t>(i)] << ")";
      else if (v.size() == kNQ) os << " (" << kTorqueNames[static_cast<std::size_t>(i)] << ")";
      os << ": expected a finite number, got " << value(v[i]);
      throw InvalidInputError(os.str());
    }
}

/// The fast part of requireValidModel(): true only if every parameter is finite, those of kind
/// mass, inertia, length and speed in ACUAV_MODEL_PARAMETERS are > 0, those of kind nonneg
/// >= 0, the weight (m1 + m2 + m3 + m4) g is finite, and the rotors are axisymmetric. Two
/// instructions per parameter: a sum (NaN or Inf unless all are finite) and a minimum per kind. It may refuse a valid model (a massless
/// platform, m2 = 0 and J2* = 0; a sum that overflows), never accept an invalid one: a refusal
/// only sends the model to the slow, exact check.
template <typename S> bool modelParametersPlausible(const ModelTpl<S>& m) noexcept {
  double sum = 0.0;
  // std::min(v, acc) (not (acc, v)) compiles to one minsd into the accumulator.
  double positive = std::numeric_limits<double>::infinity();  // the smallest of those > 0
  double nonneg = std::numeric_limits<double>::infinity();    // the smallest of those >= 0
#define ACUAV_KIND_mass(v) positive = std::min(v, positive);
#define ACUAV_KIND_inertia(v) positive = std::min(v, positive);
#define ACUAV_KIND_length(v) positive = std::min(v, positive);
#define ACUAV_KIND_speed(v) positive = std::min(v, positive);
#define ACUAV_KIND_nonneg(v) nonneg = std::min(v, nonneg);
#define ACUAV_KIND_offset(v)
#define ACUAV_KIND_coeff(v)
#define ACUAV_SCAN_FIELD(name, def, kind) \
  sum += value(m.name);                   \
  ACUAV_KIND_##kind(value(m.name))
  ACUAV_MODEL_PARAMETERS(ACUAV_SCAN_FIELD)
#undef ACUAV_SCAN_FIELD
#undef ACUAV_KIND_mass
#undef ACUAV_KIND_inertia
#undef ACUAV_KIND_length
#undef ACUAV_KIND_speed
#undef ACUAV_KIND_nonneg
#undef ACUAV_KIND_offset
#undef ACUAV_KIND_coeff
  // |J31 - J32| <= 1e-12 max(|J31|, |J32|): both are positive once `positive > 0` holds.
  const double d3 = value(m.J31) - value(m.J32), d4 = value(m.J41) - value(m.J42);
  const double tol3 = 1e-12 * std::max(value(m.J31), value(m.J32));
  const double tol4 = 1e-12 * std::max(value(m.J41), value(m.J42));
  // The weight (m1 + m2 + m3 + m4) g, which validate() requires to be finite.
  const double weight = (value(m.m1) + value(m.m2) + value(m.m3) + value(m.m4)) * value(m.g);
  return (sum - sum) == 0.0 && (weight - weight) == 0.0 && positive > 0.0 && nonneg >= 0.0 &&
         std::abs(d3) <= tol3 && std::abs(d4) <= tol4;
}

/// The slow path: validate() with the massless platform allowed; throws InvalidParameterError
/// naming the parameter, or returns for a massless platform.
template <typename S> [[gnu::cold, gnu::noinline]] void validateModelSlow(const ModelTpl<S>& m) {
  typename ModelTpl<S>::ValidateOptions o;
  o.allow_massless_platform = true;
  (void)m.validate(o);
}

/// The model check of every entry point (forwardDynamics, reducedDynamics, the dense path,
/// affineSplit, hoverTrim, the integrators, the Simulator): accepts what
/// `validate({allow_massless_platform = true})` accepts, and otherwise throws
/// InvalidParameterError naming the parameter ("parameter 'J22': expected a non-negative value
/// (massless platform allowed), got -0.10000000000000001"). Costs about 150 instructions, 2.5 % of
/// forwardDynamics, so the solves run it once per workspace (ModelCheckMemo below;
/// docs/performance.md, "The model check at the entry points").
template <typename S> void requireValidModel(const ModelTpl<S>& m) {
  if (modelParametersPlausible(m)) return;
  validateModelSlow(m);
}

/// The model that requireValidModel(m, memo) accepted last, kept in a solve's workspace (S =
/// double; other scalars keep nothing): a model is checked once per workspace, then compared
/// byte for byte, about 40 instructions against about 150 for the check (docs/performance.md).
/// Any change of any parameter, or another model, is a mismatch and is checked again.
template <typename S> struct ModelCheckMemo {};
template <> struct ModelCheckMemo<double> {
  static_assert(std::is_trivially_copyable_v<ModelTpl<double>>, "the memo copies the model's bytes");
  alignas(ModelTpl<double>) unsigned char bytes[sizeof(ModelTpl<double>)] = {};
  bool valid = false;
};

/// requireValidModel(m), skipped when `m` is byte for byte the model this memo accepted last.
template <typename S> void requireValidModel(const ModelTpl<S>& m, ModelCheckMemo<S>& memo) {
  if constexpr (std::is_same_v<S, double>) {
    if (memo.valid && std::memcmp(memo.bytes, &m, sizeof(m)) == 0) return;
    memo.valid = false;
    requireValidModel(m);
    std::memcpy(memo.bytes, &m, sizeof(m));
    memo.valid = true;
  } else {
    (void)memo;
    requireValidModel(m);
  }
}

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
