/// \file fwd.hpp
/// \brief Forward declarations, fixed-size aliases and the errors (errors.hpp) of acuav.
#pragma once

#include <Eigen/Core>

#include "acuav/errors.hpp"

// The controller's evaluation (control/extended_control_matrices.hpp, control/computed_torque.hpp,
// dynamics/velocity_gradient.hpp) is compiled once in acuav::compiled for the programs that link
// it (ACUAV_COMPILED): they see declarations only. src/compiled/controller.cpp and linearize.cpp define
// ACUAV_COMPILED_SOURCE and so the one out-of-line definition; header-only use defines the
// functions inline.
#if defined(ACUAV_COMPILED_SOURCE)
#define ACUAV_COMPILED_BODY 1
#define ACUAV_COMPILED_INLINE
#elif defined(ACUAV_COMPILED)
#define ACUAV_COMPILED_BODY 0
#define ACUAV_COMPILED_INLINE
#else
#define ACUAV_COMPILED_BODY 1
#define ACUAV_COMPILED_INLINE inline
#endif

namespace acuav {

constexpr int kNq = 10;  ///< generalized coordinates, Eq. (2.5)
constexpr int kNQ = 4;   ///< actuation torques, Eq. (3.84)
constexpr int kNR = 20;  ///< structural reactions, list after Eq. (3.85)
constexpr int kNeq = 30; ///< scalar Newton-Euler equations, Eq. (3.86)

template <typename S> using VecQ = Eigen::Matrix<S, kNq, 1>;      ///< q, qd or qdd
template <typename S> using VecTau = Eigen::Matrix<S, kNQ, 1>;    ///< Q = [T1c3, Tc22, T233, T243]
template <typename S> using VecR = Eigen::Matrix<S, kNR, 1>;      ///< R, order of Eq. (3.85) (docs/model.md)
template <typename S> using Mat3x10 = Eigen::Matrix<S, 3, kNq>;   ///< one body's influence coefficients

template <typename S> class ModelTpl;
template <typename S> struct ModelParametersTpl;
using Model = ModelTpl<double>;

}  // namespace acuav
