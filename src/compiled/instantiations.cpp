// acuav::compiled: the explicit instantiations of the dynamics for double and for the AutoDiff
// scalars of the exact Jacobian, the computed-torque controller and linearize(), compiled once here (as Pinocchio ships its instantiations), so
// that a program linking acuav::compiled only parses the headers: the target defines
// ACUAV_COMPILED for its users, and the headers then declare these instantiations `extern`
// (ACUAV_*_INSTANTIATIONS in dynamics/direct_dynamics.hpp, integration/cvode_jacobian.hpp).
// docs/performance.md has the compile times with and without it.
// ACUAV_COMPILED_SOURCE (fwd.hpp): this file also holds the one out-of-line definition of the
// controller's evaluation (extendedControlMatrices(), extendedControlMatricesDense(),
// bodyLoadsVelocityGradient() and the evaluating members of ComputedTorqueController), which the
// programs linking acuav::compiled only declare.
#define ACUAV_COMPILED_SOURCE
#include "acuav/acuav.hpp"
#include "acuav/analysis/linearize.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/control/extended_control_matrices.hpp"
#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/integration/jacobian.hpp"

namespace acuav {
namespace compiled_detail {
using AD10 = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;  // = JacobianAD (kNx directions), cvode_jacobian.hpp
}  // namespace compiled_detail
ACUAV_DYNAMICS_INSTANTIATIONS(, double)
ACUAV_SOLVE_INSTANTIATIONS(, compiled_detail::AD10)
ACUAV_CONTROLLER_INSTANTIATIONS()          // the computed-torque controller's AutoDiff pass
ACUAV_LINEARIZE_INSTANTIATIONS()           // linearize(): the 14-direction pass
}  // namespace acuav
