// acuav::compiled: the explicit instantiations of the dynamics for double and for the AutoDiff
// scalar of the exact Jacobian, compiled once here (as Pinocchio ships its instantiations), so
// that a program linking acuav::compiled only parses the headers: the target defines
// ACUAV_COMPILED for its users, and the headers then declare these instantiations `extern`
// (ACUAV_*_INSTANTIATIONS in dynamics/direct_dynamics.hpp, integration/cvode_jacobian.hpp).
// docs/performance.md has the compile times with and without it.
#include "acuav/acuav.hpp"
#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/integration/jacobian.hpp"

namespace acuav {
namespace compiled_detail {
using AD10 = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;  // = JacobianAD (kNx directions), cvode_jacobian.hpp
}  // namespace compiled_detail
ACUAV_DYNAMICS_INSTANTIATIONS(, double)
ACUAV_SOLVE_INSTANTIATIONS(, compiled_detail::AD10)
}  // namespace acuav
