/// \file data.hpp
/// \brief DataTpl<Scalar>: every workspace of the dynamics and its last results, preallocated
///        (fixed size, no heap), as Pinocchio's Data beside its Model.
///
/// Every algorithm reads `algo(model, data, q, qd, Q)`: the model is constant, and the stages
/// write their outputs into `data`, so that a later stage (recoverReactions(),
/// reducedMassSolve(), reducedActuationMap()) reads them without a second kinematics pass.
///
/// Thread safety: a model may be shared by any number of threads; each thread has its own data.
#pragma once

#include <array>

#include "acuav/dynamics/aerodynamics.hpp"

namespace acuav {

/// Number of "attitude" coordinates kept by the condensed solve: roll, pitch, yaw, phi2, phi3.
constexpr int kNa = 5;

/// The workspace and the last results of the dynamics, one per thread.
template <typename S>
struct DataTpl {
  KinematicsTpl<S> kin;            ///< computeKinematics() (prepareReducedDynamics())
  LoadsTpl<S> loads;               ///< computeLoads() (prepareReducedDynamics())
  std::array<Vec3<S>, 4> f_known;  ///< f_k = m_k (g_k - a0_k) + F_k, resolution frame; computeBodyLoads()
  std::array<Vec3<S>, 4> n_known;  ///< n_k = M_k - J_k alpha0_k - w_k x J_k w_k; computeBodyLoads()
  Eigen::Matrix<S, kNa, kNa> schur;  ///< Cholesky factor L (lower) of the 5x5 attitude Schur
                                     ///< complement of M; reducedDynamics()
  Eigen::Matrix<S, 3, kNa> Vua;      ///< V_Ua: velocity coefficients of the upper assembly's mass
                                     ///< centre (F2, attitude columns); reducedDynamics()
  VecQ<S> qdd;                     ///< the last generalized accelerations (10); reducedDynamics()
  VecR<S> R;                       ///< the last reactions (20); forwardDynamics()
};
using Data = DataTpl<double>;

}  // namespace acuav
