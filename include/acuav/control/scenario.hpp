/// \file scenario.hpp
/// \brief A closed-loop scenario of Section 6.3: the reference, the controller's options and
///        model, the integrator settings and the targets; and the three built-in scenarios
///        (altitude-yaw, xy, mission) that examples/scenarios/*.json also describe.
///        Needs Eigen only.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "acuav/control/computed_torque.hpp"
#include "acuav/integration/common.hpp"

namespace acuav {

/// Which integrator runs the closed loop.
enum class ClosedLoopIntegrator {
  kCvode,       ///< CVODE BDF (integration/cvode.hpp), tolerances rtol/atol
  kCvodeAdams,  ///< CVODE Adams-Moulton with Newton iteration
  kRk4          ///< fixed-step RK4 (integration/rk4.hpp), step rk4_step
};

/// One target: metric `name` (see metrics.hpp) must be <= `max`.
struct ControlTarget {
  std::string metric;
  double max = 0;
};

/// Everything needed to run and judge one closed-loop simulation. Every scenario starts at rest
/// in hover trim at the origin with yaw 0 (hoverState() of the plant's trim).
struct ControlScenario {
  std::string name;
  std::string description;
  double t0 = 0;        ///< [s]; the reference times are absolute
  double t_end = 10;    ///< [s]
  double dt_out = 0.01; ///< output (CSV row) interval [s]
  FlightReference reference;
  ComputedTorqueOptions options;
  /// The controller's internal model: the plant's with every mass (m1..m4) times this factor
  /// (1: exact model; 1.1: the +10 % robustness check).
  double controller_mass_scale = 1;
  ClosedLoopIntegrator integrator = ClosedLoopIntegrator::kCvode;
  double rtol = 1e-8, atol = 1e-10;  ///< CVODE tolerances
  double rk4_step = 1e-3;            ///< RK4 step [s]
  long max_steps = 500000;           ///< CVODE steps per output interval
  /// Initial state; empty: at rest in the plant's hover trim at the origin (hoverState()).
  std::optional<VecX> x0;
  std::vector<ControlTarget> targets;
};

/// The controller's model for a scenario: the plant with scaled masses.
inline Model controllerModel(const Model& plant, const ControlScenario& s) {
  Model m = plant;
  m.m1 *= s.controller_mass_scale;
  m.m2 *= s.controller_mass_scale;
  m.m3 *= s.controller_mass_scale;
  m.m4 *= s.controller_mass_scale;
  return m;
}

constexpr double kDegree = 3.14159265358979323846 / 180.0;

/// z 0 -> 1 m over [0, 3] s; yaw 0 -> 90 deg over [2, 6] s; 10 s (Figs. 6.8-6.11).
inline ControlScenario altitudeYawScenario() {
  ControlScenario s;
  s.name = "altitude-yaw";
  s.description = "z 0 -> 1 m over [0, 3] s and yaw 0 -> 90 deg over [2, 6] s (Figs. 6.8-6.11)";
  s.t_end = 10;
  s.reference.z.moveTo(0, 3, 1.0);
  s.reference.yaw.rotateTo(2, 6, 90 * kDegree);
  s.targets = {{"z_rms", 1e-3}, {"yaw_rms_deg", 0.05}, {"roll_max_deg", 1}, {"pitch_max_deg", 1}};
  return s;
}

/// x 0 -> 2 m over [0, 6] s at constant altitude; 15 s (Figs. 6.12-6.13).
inline ControlScenario xyScenario() {
  ControlScenario s;
  s.name = "xy";
  s.description = "x 0 -> 2 m over [0, 6] s at constant altitude (Figs. 6.12-6.13)";
  s.t_end = 15;
  s.reference.x.moveTo(0, 6, 2.0);
  s.targets = {{"x_final", 5e-3}, {"x_overshoot_pct", 2}, {"roll_max_deg", 5},
               {"pitch_max_deg", 5}, {"z_max", 5e-3}};
  return s;
}

/// yaw 0 -> 45 deg over [0, 3] s, then x and y 0 -> 2 m over [3, 9] s; 15 s.
inline ControlScenario missionScenario() {
  ControlScenario s;
  s.name = "mission";
  s.description = "yaw 0 -> 45 deg over [0, 3] s, then x and y 0 -> 2 m over [3, 9] s";
  s.t_end = 15;
  s.reference.yaw.rotateTo(0, 3, 45 * kDegree);
  s.reference.x.moveTo(3, 9, 2.0);
  s.reference.y.moveTo(3, 9, 2.0);
  s.targets = {{"point_final", 1e-2}, {"yaw_final_deg", 0.5}, {"z_max", 5e-3}};
  return s;
}

}  // namespace acuav
