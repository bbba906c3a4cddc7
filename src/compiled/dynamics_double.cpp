// acuav::compiled, one of its translation units (the others: solve_jacobian.cpp, controller.cpp,
// linearize.cpp; one per group, so that a build compiles them side by side): the dynamics for
// double, that is the structured and reduced solves, the dense path and the affine split
// (ACUAV_DYNAMICS_INSTANTIATIONS, dynamics/direct_dynamics.hpp).
#include "acuav/dynamics/direct_dynamics.hpp"

namespace acuav {
ACUAV_DYNAMICS_INSTANTIATIONS(, double)
}  // namespace acuav
