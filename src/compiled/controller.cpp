// acuav::compiled (see dynamics_double.cpp): the computed-torque controller. ACUAV_COMPILED_SOURCE
// (fwd.hpp) makes this file hold the one out-of-line definition of the controller's evaluation
// (bodyLoadsVelocityGradient(), extendedControlMatrices() and its dense reference, and the
// evaluating members of ComputedTorqueController), which the programs linking acuav::compiled
// only declare; and the instantiations of its forward (Dual) pass. ACUAV_COMPILED makes the
// double dynamics, compiled in dynamics_double.cpp, `extern` here.
#define ACUAV_COMPILED_SOURCE
#define ACUAV_COMPILED
#include "acuav/control/computed_torque.hpp"

namespace acuav {
ACUAV_CONTROLLER_INSTANTIATIONS()
}  // namespace acuav
