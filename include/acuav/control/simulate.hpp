/// \file simulate.hpp
/// \brief Runs a ControlScenario: hover trim of the plant -> initial state at rest at the origin
///        -> the computed-torque controller (with its own, possibly wrong, model) as the
///        actuation of CVODE or RK4 -> the log. Includes integration/cvode.hpp: link
///        acuav::cvode.
#pragma once

#include "acuav/control/closed_loop.hpp"
#include "acuav/control/metrics.hpp"
#include "acuav/control/scenario.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/rk4.hpp"

namespace acuav {

/// The initial state of every scenario: at rest in the plant's hover trim at the origin, yaw 0.
inline VecX scenarioInitialState(const Model& plant, const LoadOptions& loads = {}) {
  const HoverTrim trim = hoverTrim(plant, loads);
  VecQ<double> q, qd;
  hoverState(trim, q, qd);
  return stackState(q, qd);
}

/// The controller a scenario describes, for the given plant.
inline ComputedTorqueController scenarioController(const Model& plant, const ControlScenario& s) {
  return ComputedTorqueController(controllerModel(plant, s), s.reference, s.options);
}

/// Runs the scenario on `plant` (with `plant_loads`) and returns the log.
/// \throws what the integrators throw (CvodeError, NonFiniteStateError, ...).
inline ClosedLoopLog runControlScenario(const Model& plant, const ControlScenario& s,
                                        const LoadOptions& plant_loads = {}) {
  const VecX x0 = s.x0 ? *s.x0 : scenarioInitialState(plant, plant_loads);
  const ComputedTorqueController controller = scenarioController(plant, s);
  const std::vector<double> t_out = outputTimes(s.t0, s.t_end, s.dt_out);
  if (s.integrator != ClosedLoopIntegrator::kRk4) {
    CvodeOptions o;
    o.method = s.integrator == ClosedLoopIntegrator::kCvodeAdams ? CvodeMethod::kAdams : CvodeMethod::kBdf;
    o.rtol = s.rtol;
    o.atol = s.atol;
    o.max_steps = s.max_steps;
    CvodeIntegrator<ComputedTorqueController> sim(plant, controller, plant_loads, o);
    return runClosedLoop(sim, controller, x0, t_out);
  }
  Rk4Options o;
  o.step = s.rk4_step;
  Rk4Integrator<ComputedTorqueController> sim(plant, controller, plant_loads, o);
  return runClosedLoop(sim, controller, x0, t_out);
}

}  // namespace acuav
