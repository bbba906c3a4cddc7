/// \file linearize_closed_loop.hpp
/// \brief Linearization of a closed loop x' = f(x, Q(t, x)) about a state: the plant exactly
///        (analysis/linearize.hpp, AutoDiff), the controller's dQ/dx by central differences of
///        its public call Q(t, q, qd) (integration/jacobian.hpp, actuationJacobianCentral()):
///        A_cl = A + B dQ/dx. Any pure actuation callable works (the computed-torque controller
///        of computed_torque.hpp is not differentiable by AutoDiff: it solves with the values of
///        its own model); only its public interface is used. Eigen only.
///
/// The controller's time enters at the fixed t (its reference is frozen there), so for a
/// scenario at its initial hover the result is the loop's local poles, not a time-varying
/// system. B stays the plant's df/du: an extra torque on top of the controller's.
#pragma once

#include "acuav/analysis/linearize.hpp"
#include "acuav/integration/jacobian.hpp"

namespace acuav {

/// The closed loop about (t, x): u0 = Q(t, x), K = dQ/dx (central differences), A + B K,
/// dR/dx + dR/du K, then opt.remove and the modal analysis as in linearize(). opt.tilt_servo
/// must be empty (the controller already closes the loop).
/// \throws InvalidInputError for a non-finite x, an unknown state name, or a tilt servo;
///         what the controller and the dynamics throw (SingularConfigurationError, ...).
template <typename Controller>
LinearModel linearizeClosedLoop(const Model& plant, Controller& controller, double t, const VecX& x,
                                const LinearizeOptions& opt = {}) {
  if (opt.tilt_servo)
    throw InvalidInputError("linearizeClosedLoop: a tilt servo on top of the controller is not supported");
  for (int i = 0; i < kNx; ++i)
    if (!std::isfinite(x[i]))
      throw InvalidInputError("linearizeClosedLoop: state " + stateNames()[static_cast<std::size_t>(i)] +
                                  " is not finite");
  keptStates(opt.remove);
  VecTau<double> u0;
  const MatUX K = actuationJacobianCentral(controller, t, x, &u0);
  if (!K.allFinite())
    throw SingularConfigurationError(ErrorReason::kNonFiniteResult,
                                     "linearizeClosedLoop: the controller's dQ/dx is not finite");
  PlantLinearizer lin(plant);
  PlantJacobians J;
  lin.compute(x, u0, J);
  return makeLinearModel(J, x, u0, &K, opt);
}

}  // namespace acuav
