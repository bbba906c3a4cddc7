// acuav::compiled (see dynamics_double.cpp): the two solves in the AutoDiff scalar of the exact
// 20x20 Jacobian (kNx directions: JacobianAD, which integration/cvode_jacobian.hpp declares
// `extern`; that header needs SUNDIALS, so the same type is spelled out here).
#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/integration/common.hpp"  // kNx

#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core (direct_dynamics.hpp)

namespace acuav {
namespace compiled_detail {
using JacobianScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;
}  // namespace compiled_detail
ACUAV_SOLVE_INSTANTIATIONS(, compiled_detail::JacobianScalar)
}  // namespace acuav
