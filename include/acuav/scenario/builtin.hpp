/// \file builtin.hpp
/// \brief The three closed-loop scenarios of Section 6.3 (altitude-yaw, xy, mission) built in
///        code; examples/scenarios/*.json describe the same ones. Each starts at rest in the
///        plant's hover trim at the origin with yaw 0, CVODE BDF at rtol 1e-8, atol 1e-10, rows
///        every 10 ms. Needs Eigen only.
#pragma once

#include <string>

#include "acuav/math/scalar.hpp"
#include "acuav/scenario/scenario.hpp"

namespace acuav {

constexpr double kDegree = kPi / 180.0;

/// A closed-loop scenario of `plant` (with its loads): hover trim at rest, the default controller.
inline Scenario closedLoopScenario(std::string name, std::string description, double t_end, const Model& plant = {}) {
  Scenario s;
  s.name = std::move(name);
  s.description = std::move(description);
  s.model = plant;
  s.trim = hoverTrim(plant);
  hoverState(*s.trim, s.q0, s.qd0);
  s.t_end = t_end;
  s.dt_out = 0.01;
  s.controller = ControllerSpec{};
  return s;
}

/// z 0 -> 1 m over [0, 3] s; yaw 0 -> 90 deg over [2, 6] s; 10 s (Figs. 6.8-6.11).
inline Scenario altitudeYawScenario(const Model& plant = {}) {
  Scenario s = closedLoopScenario(
      "altitude-yaw", "z 0 -> 1 m over [0, 3] s and yaw 0 -> 90 deg over [2, 6] s (Figs. 6.8-6.11)", 10, plant);
  s.controller->reference.z.moveTo(0, 3, 1.0);
  s.controller->reference.yaw.rotateTo(2, 6, 90 * kDegree);
  s.controller->targets = {{"z_rms", 1e-3}, {"yaw_rms_deg", 0.05}, {"roll_max_deg", 1}, {"pitch_max_deg", 1}};
  return s;
}

/// x 0 -> 2 m over [0, 6] s at constant altitude; 15 s (Figs. 6.12-6.13).
inline Scenario xyScenario(const Model& plant = {}) {
  Scenario s = closedLoopScenario("xy", "x 0 -> 2 m over [0, 6] s at constant altitude (Figs. 6.12-6.13)", 15, plant);
  s.controller->reference.x.moveTo(0, 6, 2.0);
  s.controller->targets = {{"x_final", 5e-3}, {"x_overshoot_pct", 2}, {"roll_max_deg", 5},
                           {"pitch_max_deg", 5}, {"z_max", 5e-3}};
  return s;
}

/// yaw 0 -> 45 deg over [0, 3] s, then x and y 0 -> 2 m over [3, 9] s; 15 s.
inline Scenario missionScenario(const Model& plant = {}) {
  Scenario s = closedLoopScenario("mission", "yaw 0 -> 45 deg over [0, 3] s, then x and y 0 -> 2 m over [3, 9] s",
                                  15, plant);
  s.controller->reference.yaw.rotateTo(0, 3, 45 * kDegree);
  s.controller->reference.x.moveTo(3, 9, 2.0);
  s.controller->reference.y.moveTo(3, 9, 2.0);
  s.controller->targets = {{"point_final", 1e-2}, {"yaw_final_deg", 0.5}, {"z_max", 5e-3}};
  return s;
}

}  // namespace acuav
