/// \file control_scenario_json.hpp
/// \brief Closed-loop scenarios: a simulation scenario file (io/scenario_json.hpp, schema
///        "acuav-scenario/1") plus one "controller" object that replaces the "torques"
///        schedule. Link `acuav::io`. Schema in docs/control.md, "Scenario files".
///
/// \code
///   "controller": {
///     "type": "computed-torque",
///     "reference": {                       // rest-to-rest quintics; holds in between
///       "z":   [{"t0": 0, "t1": 3, "to": 1.0}],
///       "yaw": [{"t0": 2, "t1": 6, "to_deg": 90}],   // "to" [rad] or "to_deg"
///       "x": [], "y": []                  // each axis starts at the initial state's value
///     },
///     "gains": {                          // each optional; defaults Eqs. (6.3)-(6.5)
///       "altitude": {"kp": 3178.4268, "ki": 33457.1247, "kd": 98.4643},
///       "yaw": {"kp": 34.6021, "kd": 11.7647},
///       "velocity": {"kp": 1.5, "ki": 0.1, "kd": 0.2},
///       "tilt": {"kp": 200, "kd": 50}, "azimuth": {"kp": 200, "kd": 50}
///     },
///     "tilt_servo": "acceleration",       // or "torque" (the thesis' literal, stiff PD)
///     "acceleration_feedforward": true, "compensate_base_tilt": true, "compensate_drag": true,
///     "azimuth_tilt_threshold_deg": 0.005, "azimuth_rest_deg": 0,
///     "model_mass_scale": 1.0,            // the controller's model: masses times this
///     "targets": {"z_rms": 0.001, "yaw_rms_deg": 0.05}   // metric <= value (metrics.hpp)
///   }
/// \endcode
/// Errors throw io::ScenarioError naming the file and the field, like the rest of the file.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "acuav/control/metrics.hpp"
#include "acuav/control/scenario.hpp"
#include "acuav/io/scenario_json.hpp"

namespace acuav::io {

/// A closed-loop scenario file: the plant side (model, loads, time, initial state, integrator)
/// read by scenarioFromJson(), and the controller side.
struct ClosedLoopScenarioFile {
  Scenario plant;           ///< everything but "controller" ("torques" must be absent)
  ControlScenario control;  ///< reference, options, targets, times and integrator copied over
};

namespace detail {

/// The metric names a "targets" key may name (control/metrics.hpp, computeMetrics()).
inline const std::vector<std::string>& targetMetricNames() {
  static const std::vector<std::string> names = {
      "x_rms", "x_max", "x_final", "y_rms", "y_max", "y_final", "z_rms", "z_max", "z_final",
      "yaw_rms_deg", "yaw_max_deg", "yaw_final_deg", "point_final", "x_overshoot_pct",
      "y_overshoot_pct", "z_overshoot_pct", "roll_max_deg", "pitch_max_deg", "phi2_max_deg",
      "phi3_max_deg", "T1c3_max", "Tc22_max", "T233_max", "T243_max", "omega3_min",
      "omega3_max", "omega4_min", "omega4_max", "condition_max", "steps", "rhs_evals"};
  return names;
}

inline void readPd(const ScenarioReader& r, const nlohmann::json& v, const std::string& f, PdGains& g) {
  r.object(v, f);
  r.requireKnownKeys(v, f, {"kp", "kd"});
  if (v.contains("kp")) g.kp = r.number(v["kp"], f + ".kp");
  if (v.contains("kd")) g.kd = r.number(v["kd"], f + ".kd");
}

inline void readPid(const ScenarioReader& r, const nlohmann::json& v, const std::string& f, PidGains& g) {
  r.object(v, f);
  r.requireKnownKeys(v, f, {"kp", "ki", "kd"});
  if (v.contains("kp")) g.kp = r.number(v["kp"], f + ".kp");
  if (v.contains("ki")) g.ki = r.number(v["ki"], f + ".ki");
  if (v.contains("kd")) g.kd = r.number(v["kd"], f + ".kd");
}

/// Reads an array of moves {"t0", "t1", "to" | "to_deg"} into a schedule starting at `initial`.
inline PiecewiseTrajectory readMoves(const ScenarioReader& r, const nlohmann::json& v,
                                     const std::string& f, double initial, bool angle) {
  if (!v.is_array()) r.fail(f, "expected an array of moves {\"t0\", \"t1\", \"to\"}, got " + scenarioDescribe(v));
  PiecewiseTrajectory p(initial);
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string fi = ScenarioReader::index(f, i);
    const auto& m = r.object(v[i], fi);
    if (angle) r.requireKnownKeys(m, fi, {"t0", "t1", "to", "to_deg"});
    else r.requireKnownKeys(m, fi, {"t0", "t1", "to"});
    if (!m.contains("t0")) r.fail(fi + ".t0", "missing; expected the start time [s]");
    if (!m.contains("t1")) r.fail(fi + ".t1", "missing; expected the end time [s]");
    const double t0 = r.number(m["t0"], fi + ".t0"), t1 = r.number(m["t1"], fi + ".t1");
    if (!(t1 > t0)) r.fail(fi + ".t1", "expected t1 > t0 = " + m["t0"].dump() + ", got " + m["t1"].dump());
    if (!p.segments().empty() && t0 < p.segments().back().t1())
      r.fail(fi + ".t0", "expected t0 >= " + std::to_string(p.segments().back().t1()) +
                             " (the end of the previous move), got " + m["t0"].dump());
    double to = 0;
    if (m.contains("to") && m.contains("to_deg")) r.fail(fi, "give \"to\" or \"to_deg\", not both");
    if (m.contains("to")) to = r.number(m["to"], fi + ".to");
    else if (angle && m.contains("to_deg")) to = r.number(m["to_deg"], fi + ".to_deg") * kDeg;
    else r.fail(fi + ".to", angle ? "missing; expected the target angle (\"to\" [rad] or \"to_deg\")"
                                  : "missing; expected the target [m]");
    p.moveTo(t0, t1, to);
  }
  return p;
}

}  // namespace detail

/// Reads the "controller" object into `c` (reference, options, targets). `q0` gives the
/// initial values of the references.
/// \throws ScenarioError naming the field.
inline void controllerFromJson(const nlohmann::json& j, const std::string& source,
                               const VecQ<double>& q0, ControlScenario& c) {
  using detail::ScenarioReader;
  const ScenarioReader r(source);
  const std::string F = "controller";
  r.object(j, F);
  r.requireKnownKeys(j, F, {"type", "reference", "gains", "tilt_servo", "acceleration_feedforward",
                            "compensate_base_tilt", "compensate_drag", "azimuth_tilt_threshold_deg",
                            "azimuth_rest_deg", "model_mass_scale", "targets"});
  if (j.contains("type")) r.choice(j["type"], F + ".type", {"computed-torque"});
  c.reference = FlightReference{};
  c.reference.x = PiecewiseTrajectory(q0[kX]);
  c.reference.y = PiecewiseTrajectory(q0[kY]);
  c.reference.z = PiecewiseTrajectory(q0[kZ]);
  c.reference.yaw = YawTrajectory(q0[kYaw]);
  if (j.contains("reference")) {
    const std::string f = F + ".reference";
    const auto& ref = r.object(j["reference"], f);
    r.requireKnownKeys(ref, f, {"x", "y", "z", "yaw"});
    if (ref.contains("x")) c.reference.x = detail::readMoves(r, ref["x"], f + ".x", q0[kX], false);
    if (ref.contains("y")) c.reference.y = detail::readMoves(r, ref["y"], f + ".y", q0[kY], false);
    if (ref.contains("z")) c.reference.z = detail::readMoves(r, ref["z"], f + ".z", q0[kZ], false);
    if (ref.contains("yaw")) {
      const PiecewiseTrajectory a = detail::readMoves(r, ref["yaw"], f + ".yaw", q0[kYaw], true);
      YawTrajectory y(q0[kYaw]);
      for (const QuinticSegment& s : a.segments()) y.rotateTo(s.t0(), s.t1(), s.evaluate(s.t1()).pos);
      c.reference.yaw = y;
    }
  }
  ComputedTorqueOptions& o = c.options;
  if (j.contains("gains")) {
    const std::string f = F + ".gains";
    const auto& g = r.object(j["gains"], f);
    r.requireKnownKeys(g, f, {"altitude", "yaw", "velocity", "tilt", "azimuth"});
    if (g.contains("altitude")) detail::readPid(r, g["altitude"], f + ".altitude", o.altitude);
    if (g.contains("yaw")) detail::readPd(r, g["yaw"], f + ".yaw", o.yaw);
    if (g.contains("velocity")) detail::readPid(r, g["velocity"], f + ".velocity", o.velocity);
    if (g.contains("tilt")) detail::readPd(r, g["tilt"], f + ".tilt", o.tilt);
    if (g.contains("azimuth")) detail::readPd(r, g["azimuth"], f + ".azimuth", o.azimuth);
  }
  if (j.contains("tilt_servo"))
    o.tilt_mode = r.choice(j["tilt_servo"], F + ".tilt_servo", {"acceleration", "torque"}) == "torque"
                      ? TiltServoMode::kTorque
                      : TiltServoMode::kAcceleration;
  if (j.contains("acceleration_feedforward"))
    o.acceleration_feedforward = r.boolean(j["acceleration_feedforward"], F + ".acceleration_feedforward");
  if (j.contains("compensate_base_tilt"))
    o.compensate_base_tilt = r.boolean(j["compensate_base_tilt"], F + ".compensate_base_tilt");
  if (j.contains("compensate_drag"))
    o.compensate_drag = r.boolean(j["compensate_drag"], F + ".compensate_drag");
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  if (j.contains("azimuth_tilt_threshold_deg"))
    o.azimuth_tilt_threshold =
        r.positive(j["azimuth_tilt_threshold_deg"], F + ".azimuth_tilt_threshold_deg") * kDeg;
  if (j.contains("azimuth_rest_deg"))
    o.azimuth_rest = r.number(j["azimuth_rest_deg"], F + ".azimuth_rest_deg") * kDeg;
  if (j.contains("model_mass_scale"))
    c.controller_mass_scale = r.positive(j["model_mass_scale"], F + ".model_mass_scale");
  c.targets.clear();
  if (j.contains("targets")) {
    const std::string f = F + ".targets";
    const auto& t = r.object(j["targets"], f);
    r.requireKnownKeys(t, f, detail::targetMetricNames());
    for (auto it = t.begin(); it != t.end(); ++it)
      c.targets.push_back({it.key(), r.number(it.value(), f + "." + it.key())});
  }
}

/// Builds a closed-loop scenario from parsed JSON: the plant part with scenarioFromJson()
/// (so every simulation key keeps its meaning), then "controller".
/// \throws ScenarioError naming the field; also when "controller" is missing or "torques" given.
inline ClosedLoopScenarioFile closedLoopScenarioFromJson(nlohmann::json j, const std::string& source,
                                                         const std::string& base_dir = ".",
                                                         const ScenarioOverrides& overrides = {}) {
  const detail::ScenarioReader r(source);
  if (!j.is_object()) r.failFile("expected a JSON object at the top level");
  if (!j.contains("controller")) r.fail("controller", "missing; a closed-loop scenario needs a controller object");
  if (j.contains("torques")) r.fail("torques", "a closed-loop scenario takes its torques from the controller; remove \"torques\"");
  const nlohmann::json ctrl = j["controller"];
  j.erase("controller");
  ClosedLoopScenarioFile out;
  out.plant = scenarioFromJson(j, source, base_dir, overrides);
  ControlScenario& c = out.control;
  c.name = out.plant.name;
  c.description = out.plant.description;
  c.t0 = out.plant.t0;
  c.t_end = out.plant.t_end;
  c.dt_out = out.plant.dt_out;
  c.x0 = out.plant.x0();
  const IntegratorSettings& I = out.plant.integrator;
  c.integrator = I.kind == IntegratorKind::kRk4          ? ClosedLoopIntegrator::kRk4
                 : I.kind == IntegratorKind::kCvodeAdams ? ClosedLoopIntegrator::kCvodeAdams
                                                         : ClosedLoopIntegrator::kCvode;
  c.rtol = I.rtol;
  c.atol = I.atol;
  c.rk4_step = I.rk4_step;
  c.max_steps = I.max_steps;
  controllerFromJson(ctrl, source, out.plant.q0, c);
  return out;
}

/// Reads a closed-loop scenario file (comments allowed). The text is checked like that of
/// loadScenario() (parseScenarioText(): empty, binary, malformed, overflow, duplicate keys).
/// \throws ScenarioError naming the file and the field.
inline ClosedLoopScenarioFile loadClosedLoopScenario(const std::string& path,
                                                     const ScenarioOverrides& overrides = {}) {
  nlohmann::json j = parseScenarioText(detail::readScenarioFile(path), path);
  return closedLoopScenarioFromJson(std::move(j), path, detail::scenarioBaseDir(path), overrides);
}

}  // namespace acuav::io
