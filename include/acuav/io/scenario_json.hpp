/// \file scenario_json.hpp
/// \brief Scenario files (examples/scenarios/*.json; schema in docs/scenarios.md and, for the
///        "controller" object, docs/control.md): one strict loader for open-loop files (a
///        "torques" schedule) and closed-loop files (a "controller"), into acuav::Scenario
///        (scenario/scenario.hpp). Link `acuav::io` (nlohmann-json).
///
/// Every error throws ScenarioError (an InvalidInputError) with one line that names the file
/// and the field, e.g.
///   scenario 'open_loop.json': field 'torques.Tc22.points[2][0]': expected a number, got string "1s"
/// Every key of a file is either read or rejected (unknown keys get a "did you mean").
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "acuav/math/scalar.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/control/metrics.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/io/json_reader.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/model.hpp"
#include "acuav/scenario/scenario.hpp"
#include "acuav/state.hpp"

namespace acuav::io {

/// A bad scenario file; the message names the file and the field.
class ScenarioError : public InvalidInputError {
 public:
  using InvalidInputError::InvalidInputError;
};

/// Reads one scenario file: JsonReader with the prefix "scenario '<file>'".
using ScenarioReader = JsonReader<ScenarioError>;

// The scenario types live in scenario/scenario.hpp; these names keep io:: spellings working.
using acuav::EventSettings;
using acuav::IntegratorMethod;
using acuav::IntegratorOptions;
using acuav::integratorMethodName;
using acuav::Scenario;
using acuav::TorqueProfile;
using acuav::TorqueSchedule;

/// What the caller (the CLI's --params, --no-aero) puts in place of the file's settings,
/// before "hover" references are resolved.
struct ScenarioOverrides {
  /// The plant, in place of "params". The plant only: a controller without "controller.params"
  /// (and without controller_model) keeps the file's nominal "params".
  std::optional<Model> model;
  std::optional<LoadOptions> loads;       ///< the plant's loads, in place of "loads"
  std::optional<Model> controller_model;  ///< the controller's model, in place of "controller.params"
};

namespace detail {

/// The index of a coordinate name ("x" ... "theta4"), also accepting "<name>_dot" when
/// `rates` is set; -1 if unknown.
inline int coordIndex(const std::string& key, bool rates) {
  for (int i = 0; i < kNq; ++i) {
    const std::string n = kCoordNames[static_cast<std::size_t>(i)];
    if (key == n || (rates && key == n + "_dot")) return i;
  }
  return -1;
}

/// Reads "q"/"qd": an array of 10 numbers, or an object of coordinate names (each optional)
/// that overrides `base`.
inline VecQ<double> readStateVector(const ScenarioReader& r, const nlohmann::json& v,
                                    const std::string& field, VecQ<double> base, bool rates) {
  if (v.is_array()) {
    if (v.size() != static_cast<std::size_t>(kNq))
      r.fail(field, "expected an array of 10 numbers (x y z phi1p phi2p phi3p phi2 phi3 theta3 "
                    "theta4), got " + std::to_string(v.size()) + " elements");
    for (std::size_t i = 0; i < v.size(); ++i) base[static_cast<int>(i)] = r.number(v[i], ScenarioReader::index(field, i));
    return base;
  }
  if (!v.is_object())
    r.fail(field, "expected an array of 10 numbers or an object of coordinate names, got " +
                      describe(v));
  for (auto it = v.begin(); it != v.end(); ++it) {
    const int i = coordIndex(it.key(), rates);
    if (i < 0) {
      std::string msg = "unknown coordinate; expected one of:";
      for (const char* n : kCoordNames) msg += std::string(" ") + n + (rates ? "[_dot]" : "");
      r.fail(ScenarioReader::join(field, it.key()), msg);
    }
    base[i] = r.number(it.value(), ScenarioReader::join(field, it.key()));
  }
  return base;
}


/// "params" (or "controller.params"): "thesis" | a parameter file (relative to `base_dir`) | an
/// object of parameters over Table 6.1. The model's validation warnings (Model::warnings()) about the keys it sets go to
/// `warnings`, prefixed with the field.
inline Model readParams(const ScenarioReader& r, const nlohmann::json& p, const std::string& field,
                        const std::string& base_dir, std::vector<std::string>& warnings) {
  std::vector<std::string> w;
  Model m;
  try {
    if (p.is_string()) {
      const std::string v = p.get<std::string>();
      if (v != "thesis") {
        std::filesystem::path path(v);
        if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
        m = loadModel(path.string(), &w, {}, ModelWarnings::kSetKeysOnly);
      }
    } else if (p.is_object()) {
      m = modelFromJson(p, &w, {}, ModelWarnings::kSetKeysOnly);
    } else {
      r.fail(field, "expected \"thesis\", a parameter file name or an object of parameters, got " + describe(p));
    }
  } catch (const InvalidParameterError& e) {
    r.fail(field, e.what());
  }
  for (const std::string& msg : w) warnings.push_back(field == "params" ? msg : field + ": " + msg);  // NOLINT(performance-inefficient-string-concatenation): error-message / setup path, not the hot loop
  return m;
}

/// "loads": { lift, drag_moment, downwash, damping, translational_drag } | "all" | "none".
inline LoadOptions readLoads(const ScenarioReader& r, const nlohmann::json& l, const std::string& f) {
  LoadOptions o;
  if (l.is_string()) return r.choice(l, f, {"all", "none"}) == "all" ? LoadOptions::all() : LoadOptions::none();
  r.object(l, f);
  r.requireKnownKeys(l, f, {"lift", "drag_moment", "downwash", "damping", "translational_drag"});
  if (l.contains("lift")) o.lift = r.boolean(l["lift"], f + ".lift");
  if (l.contains("drag_moment")) o.drag_moment = r.boolean(l["drag_moment"], f + ".drag_moment");
  if (l.contains("downwash")) o.downwash = r.boolean(l["downwash"], f + ".downwash");
  if (l.contains("damping")) o.damping = r.boolean(l["damping"], f + ".damping");
  if (l.contains("translational_drag")) o.translational_drag = r.boolean(l["translational_drag"], f + ".translational_drag");
  return o;
}

/// The metric names a "targets" key may name (control/metrics.hpp).
inline const std::vector<std::string>& targetMetricNames() {
  static const std::vector<std::string> names = {
      "x_rms", "x_max", "x_final", "y_rms", "y_max", "y_final", "z_rms", "z_max", "z_final",
      "yaw_rms_deg", "yaw_max_deg", "yaw_final_deg", "point_final", "x_overshoot_pct",
      "y_overshoot_pct", "z_overshoot_pct", "roll_max_deg", "pitch_max_deg", "phi2_max_deg",
      "phi3_max_deg", "T1c3_max", "Tc22_max", "T233_max", "T243_max", "omega3_min",
      "omega3_max", "omega4_min", "omega4_max", "condition_max", "steps", "rhs_evals",
      "x_reached", "y_reached", "z_reached", "yaw_reached_deg"};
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
  if (!v.is_array()) r.fail(f, "expected an array of moves {\"t0\", \"t1\", \"to\"}, got " + describe(v));
  PiecewiseTrajectory p(initial);
  constexpr double kDeg = kPi / 180.0;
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
      r.fail(fi + ".t0", "expected t0 >= " + formatShort(p.segments().back().t1(), 17) +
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

/// Reads the "controller" object (reference, gains, options, its own model, targets). `q0` gives
/// the initial values of the references; "controller.params" paths are resolved against `base_dir`.
/// `nominal`: the file's plant when overrides.model replaces it (the controller's model then,
/// unless the controller has one of its own).
inline ControllerSpec readController(const ScenarioReader& r, const nlohmann::json& j, const VecQ<double>& q0,
                                     const std::string& base_dir, const ScenarioOverrides& overrides,
                                     const std::optional<Model>& nominal, std::vector<std::string>& warnings) {
  const std::string F = "controller";
  r.object(j, F);
  r.requireKnownKeys(j, F, {"type", "reference", "gains", "tilt_servo", "acceleration_feedforward",
                            "compensate_base_tilt", "compensate_drag", "azimuth_tilt_threshold_deg",
                            "azimuth_rest_deg", "azimuth_ramp_deg", "params", "loads", "model_mass_scale", "targets"});
  ControllerSpec c;
  if (j.contains("type")) r.choice(j["type"], F + ".type", {"computed-torque"});
  c.reference.x = PiecewiseTrajectory(q0[kX]);
  c.reference.y = PiecewiseTrajectory(q0[kY]);
  c.reference.z = PiecewiseTrajectory(q0[kZ]);
  c.reference.yaw = YawTrajectory(q0[kYaw]);
  if (j.contains("reference")) {
    const std::string f = F + ".reference";
    const auto& ref = r.object(j["reference"], f);
    r.requireKnownKeys(ref, f, {"x", "y", "z", "yaw"});
    if (ref.contains("x")) c.reference.x = readMoves(r, ref["x"], f + ".x", q0[kX], false);
    if (ref.contains("y")) c.reference.y = readMoves(r, ref["y"], f + ".y", q0[kY], false);
    if (ref.contains("z")) c.reference.z = readMoves(r, ref["z"], f + ".z", q0[kZ], false);
    if (ref.contains("yaw")) {
      const PiecewiseTrajectory a = readMoves(r, ref["yaw"], f + ".yaw", q0[kYaw], true);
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
    if (g.contains("altitude")) readPid(r, g["altitude"], f + ".altitude", o.altitude);
    if (g.contains("yaw")) readPd(r, g["yaw"], f + ".yaw", o.yaw);
    if (g.contains("velocity")) readPid(r, g["velocity"], f + ".velocity", o.velocity);
    if (g.contains("tilt")) readPd(r, g["tilt"], f + ".tilt", o.tilt);
    if (g.contains("azimuth")) readPd(r, g["azimuth"], f + ".azimuth", o.azimuth);
  }
  if (j.contains("tilt_servo"))
    o.tilt_mode = r.choice(j["tilt_servo"], F + ".tilt_servo", {"acceleration", "torque"}) == "torque"
                      ? TiltServoMode::kTorque
                      : TiltServoMode::kAcceleration;
  if (j.contains("acceleration_feedforward"))
    o.acceleration_feedforward = r.boolean(j["acceleration_feedforward"], F + ".acceleration_feedforward");
  if (j.contains("compensate_base_tilt"))
    o.compensate_base_tilt = r.boolean(j["compensate_base_tilt"], F + ".compensate_base_tilt");
  if (j.contains("compensate_drag")) o.compensate_drag = r.boolean(j["compensate_drag"], F + ".compensate_drag");
  constexpr double kDeg = kPi / 180.0;
  if (j.contains("azimuth_tilt_threshold_deg"))
    o.azimuth_tilt_threshold = r.positive(j["azimuth_tilt_threshold_deg"], F + ".azimuth_tilt_threshold_deg") * kDeg;
  if (j.contains("azimuth_rest_deg")) o.azimuth_rest = r.number(j["azimuth_rest_deg"], F + ".azimuth_rest_deg") * kDeg;
  if (j.contains("azimuth_ramp_deg")) {
    const double ramp = r.positive(j["azimuth_ramp_deg"], F + ".azimuth_ramp_deg");
    if (!(ramp * kDeg < kAzimuthRampMax)) r.fail(F + ".azimuth_ramp_deg", "expected a width in (0, 45) deg, got " + describe(j["azimuth_ramp_deg"]));
    o.azimuth_ramp = ramp * kDeg;
  }
  if (overrides.controller_model) c.model = *overrides.controller_model;
  else if (j.contains("params")) c.model = readParams(r, j["params"], F + ".params", base_dir, warnings);
  else if (nominal) c.model = *nominal;
  if (j.contains("loads")) c.loads = readLoads(r, j["loads"], F + ".loads");
  if (j.contains("model_mass_scale")) c.mass_scale = r.positive(j["model_mass_scale"], F + ".model_mass_scale");
  if (j.contains("targets")) {
    const std::string f = F + ".targets";
    const auto& t = r.object(j["targets"], f);
    r.requireKnownKeys(t, f, targetMetricNames());
    for (auto it = t.begin(); it != t.end(); ++it) c.targets.push_back({it.key(), r.number(it.value(), f + "." + it.key())});
  }
  return c;
}

}  // namespace detail

/// Builds a scenario from parsed JSON: an open-loop file ("torques", or none) or a closed-loop
/// file ("controller"; "torques" must be absent). `source` names it in messages; relative
/// "params" paths are resolved against `base_dir`. `overrides` replace the file's settings
/// before "hover" references are resolved.
/// \throws ScenarioError naming the field.
inline Scenario scenarioFromJson(const nlohmann::json& j, const std::string& source,
                                 const std::string& base_dir = ".",
                                 const ScenarioOverrides& overrides = {}) {
  const ScenarioReader r("scenario '" + source + "'");
  if (!j.is_object()) r.failFile("expected a JSON object at the top level, got " + detail::describe(j));
  r.requireKnownKeys(j, "", {"schema", "name", "description", "params", "loads", "time", "initial",
                             "torques", "controller", "integrator", "events"});
  if (j.contains("controller") && j.contains("torques"))
    r.fail("torques", "a closed-loop scenario takes its torques from the controller; remove \"torques\"");
  Scenario s;
  s.source = source;
  if (j.contains("schema")) {
    const std::string v = r.string(j["schema"], "schema");
    if (v != "acuav-scenario/1") r.fail("schema", "expected \"acuav-scenario/1\", got \"" + v + "\"");
  }
  s.name = j.contains("name") ? r.string(j["name"], "name")
                              : std::filesystem::path(source).stem().string();
  if (j.contains("description")) s.description = r.string(j["description"], "description");

  // params: "thesis" | "file.json" | { overrides }
  // A plant given in place of the file's changes the plant only; the controller keeps the
  // file's nominal model (the rule of io/scenario_override.hpp).
  std::optional<Model> nominal;
  if (overrides.model) {
    s.model = *overrides.model;
    if (j.contains("controller")) {
      std::vector<std::string> unused;
      nominal = j.contains("params") ? detail::readParams(r, j["params"], "params", base_dir, unused) : Model();
    }
  } else if (j.contains("params")) {
    s.model = detail::readParams(r, j["params"], "params", base_dir, s.warnings);
  }

  // loads: { lift, drag_moment, downwash, damping, translational_drag } | "all" | "none"
  if (overrides.loads) s.model = s.model.withLoads(*overrides.loads);
  else if (j.contains("loads")) s.model = s.model.withLoads(detail::readLoads(r, j["loads"], "loads"));

  // The hover trim, computed once, on first use.
  auto trim = [&](const std::string& field) -> const HoverTrim& {
    if (!s.trim) {
      try {
        s.trim = hoverTrim(s.model);
      } catch (const std::exception& e) {
        r.fail(field, std::string("\"hover\" needs the hover trim, which failed: ") + e.what());
      }
    }
    return *s.trim;
  };

  // time: { t0, t_end, dt_out }
  if (!j.contains("time")) r.fail("time", "missing; expected {\"t_end\": T, \"dt_out\": DT}");
  {
    const auto& t = r.object(j["time"], "time");
    r.requireKnownKeys(t, "time", {"t0", "t_end", "dt_out"});
    s.t0 = t.contains("t0") ? r.number(t["t0"], "time.t0") : 0.0;
    if (!t.contains("t_end")) r.fail("time.t_end", "missing; expected the end time [s]");
    s.t_end = r.number(t["t_end"], "time.t_end");
    if (s.t_end < s.t0)
      r.fail("time.t_end", "expected a time >= t0 = " + nlohmann::json(s.t0).dump() + ", got " + t["t_end"].dump());
    if (!t.contains("dt_out")) r.fail("time.dt_out", "missing; expected the output interval [s]");
    s.dt_out = r.positive(t["dt_out"], "time.dt_out");
  }

  // initial: { from: "rest" | "hover", q, qd }
  if (j.contains("initial")) {
    const auto& ini = r.object(j["initial"], "initial");
    r.requireKnownKeys(ini, "initial", {"from", "q", "qd"});
    const std::string from = ini.contains("from") ? r.choice(ini["from"], "initial.from", {"rest", "hover"}) : "rest";
    if (from == "hover") hoverState(trim("initial.from"), s.q0, s.qd0);
    if (ini.contains("q")) s.q0 = detail::readStateVector(r, ini["q"], "initial.q", s.q0, false);
    if (ini.contains("qd")) s.qd0 = detail::readStateVector(r, ini["qd"], "initial.qd", s.qd0, true);
    // A base pitch of +-90 deg cannot start a run (the RFB-321 angles are singular there): bad
    // input of the file, not a failure of the integration.
    try {
      acuav::detail::requireNoGimbalLock(s.q0);
    } catch (const SingularConfigurationError& e) {
      r.fail("initial.q", e.what());
    }
  }

  // torques: { T1c3, Tc22, T233, T243 }: number | "hover" | { offset, interpolation, points }
  if (j.contains("torques")) {
    const auto& tq = r.object(j["torques"], "torques");
    r.requireKnownKeys(tq, "torques", {"T1c3", "Tc22", "T233", "T243"});
    for (int c = 0; c < kNQ; ++c) {
      const std::string name = kTorqueNames[static_cast<std::size_t>(c)];
      if (!tq.contains(name)) continue;
      const std::string field = "torques." + name;
      TorqueProfile& p = s.torques.channel[static_cast<std::size_t>(c)];
      auto hoverValue = [&](const std::string& f) {
        const HoverTrim& h = trim(f);
        return c == kT233 ? h.T233 : (c == kT243 ? h.T243 : 0.0);
      };
      auto offsetOf = [&](const nlohmann::json& v, const std::string& f) {
        if (v.is_string()) {
          r.choice(v, f, {"hover"});
          return hoverValue(f);
        }
        if (!v.is_number()) r.fail(f, "expected a number [N m] or \"hover\", got " + detail::describe(v));
        return r.number(v, f);
      };
      const auto& v = tq[name];
      if (!v.is_object()) {
        p.offset = offsetOf(v, field);
        continue;
      }
      r.requireKnownKeys(v, field, {"offset", "interpolation", "points"});
      if (v.contains("offset")) p.offset = offsetOf(v["offset"], field + ".offset");
      if (v.contains("interpolation")) {
        const std::string k = r.choice(v["interpolation"], field + ".interpolation", {"linear", "previous", "smoothstep"});
        p.interpolation = k == "linear" ? TorqueProfile::Interpolation::kLinear
                          : k == "previous" ? TorqueProfile::Interpolation::kPrevious
                                            : TorqueProfile::Interpolation::kSmoothstep;
      }
      if (v.contains("points")) {
        const auto& pts = v["points"];
        const std::string pf = field + ".points";
        if (!pts.is_array() || pts.empty())
          r.fail(pf, "expected a non-empty array of [t, value] pairs, got " + detail::describe(pts));
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const std::string f = ScenarioReader::index(pf, i);
          if (!pts[i].is_array() || pts[i].size() != 2)
            r.fail(f, "expected a pair [t, value], got " + detail::describe(pts[i]));
          const double ti = r.number(pts[i][0], ScenarioReader::index(f, 0));
          const double vi = r.number(pts[i][1], ScenarioReader::index(f, 1));
          if (!p.t.empty() && !(ti > p.t.back()))
            r.fail(ScenarioReader::index(f, 0), "expected times in strictly increasing order; " +
                                                    pts[i][0].dump() + " does not follow " +
                                                    pts[i - 1][0].dump());
          p.t.push_back(ti);
          p.v.push_back(vi);
        }
      }
    }
  }

  // integrator: { method, rtol, atol, max_steps, max_total_steps, max_step, rk4_step, jacobian }
  if (j.contains("integrator")) {
    const auto& in = r.object(j["integrator"], "integrator");
    r.requireKnownKeys(in, "integrator",
                       {"method", "rtol", "atol", "max_steps", "max_total_steps", "max_step", "rk4_step", "jacobian"});
    auto& I = s.integrator;
    if (in.contains("method")) {
      const std::optional<IntegratorMethod> m = parseIntegratorMethod(r.string(in["method"], "integrator.method"));
      if (!m) r.choice(in["method"], "integrator.method", acuav::detail::optionNames(kIntegratorMethodNames));
      I.method = *m;
    }
    if (in.contains("rtol")) I.rtol = r.positive(in["rtol"], "integrator.rtol");
    if (in.contains("atol")) I.atol = r.positive(in["atol"], "integrator.atol");
    if (in.contains("max_steps")) I.max_steps = r.positiveInteger(in["max_steps"], "integrator.max_steps");
    if (in.contains("max_total_steps"))
      I.max_total_steps = r.positiveInteger(in["max_total_steps"], "integrator.max_total_steps");
    if (in.contains("max_step")) {
      I.max_step = r.number(in["max_step"], "integrator.max_step");
      if (I.max_step < 0) r.fail("integrator.max_step", "expected >= 0 (0 = no limit), got " + in["max_step"].dump());
    }
    if (in.contains("rk4_step")) I.rk4_step = r.positive(in["rk4_step"], "integrator.rk4_step");
    if (in.contains("jacobian")) {
      const std::optional<JacobianMethod> jk = parseJacobianMethod(r.string(in["jacobian"], "integrator.jacobian"));
      if (!jk) r.choice(in["jacobian"], "integrator.jacobian", acuav::detail::optionNames(kJacobianMethodNames));
      I.jacobian = *jk;
    }
  }

  // events: { z_min, base_tilt_max, platform_tilt_max }
  if (j.contains("events")) {
    const auto& ev = r.object(j["events"], "events");
    r.requireKnownKeys(ev, "events", {"z_min", "base_tilt_max", "platform_tilt_max"});
    if (ev.contains("z_min")) s.events.z_min = r.number(ev["z_min"], "events.z_min");
    auto angle = [&](const char* key) {
      const std::string f = std::string("events.") + key;
      const double a = r.positive(ev[key], f);
      if (!(a < kPi)) r.fail(f, "expected an angle in (0, pi) rad, got " + ev[key].dump());
      return a;
    };
    if (ev.contains("base_tilt_max")) s.events.base_tilt_max = angle("base_tilt_max");
    if (ev.contains("platform_tilt_max")) s.events.platform_tilt_max = angle("platform_tilt_max");
  }

  // controller: the closed loop (its references start at the initial state).
  if (j.contains("controller"))
    s.controller = detail::readController(r, j["controller"], s.q0, base_dir, overrides, nominal, s.warnings);
  else if (overrides.controller_model)
    r.fail("controller", "missing: a controller model was given, but the scenario is open loop");
  // A setting that only one kind of integrator reads, given for the other, is rejected.
  if (j.contains("integrator")) {
    const auto& in = j["integrator"];
    const bool rk4 = s.integrator.method == IntegratorMethod::kRk4;
    for (const char* k : {"rtol", "atol", "max_steps", "max_step", "jacobian"})
      if (rk4 && in.contains(k))
        r.fail(std::string("integrator.") + k, "only for the CVODE methods; the method is \"rk4\" (remove it)");
    if (!rk4 && in.contains("rk4_step"))
      r.fail("integrator.rk4_step", std::string("only for \"rk4\"; the method is \"") + integratorMethodName(s.integrator.method) +
                                        "\" (remove it)");
    if (s.controller && s.integrator.jacobian == JacobianMethod::kExact)
      r.fail("integrator.jacobian", "\"exact\" is not available in closed loop (the controller is not "
                                    "differentiated); use \"scaled-difference-quotient\" (the default) or "
                                    "\"difference-quotient\"");
  }
  return s;
}

/// Parses the text of a scenario file (comments allowed) strictly, with detail::parseJsonStrict():
/// an empty, blank or binary text, malformed or truncated JSON, a number that overflows a double
/// and a duplicate key (at any depth) are errors. `source` names the file in the messages.
/// \throws ScenarioError naming the file, and the field for an overflow or a duplicate key.
inline nlohmann::json parseScenarioText(const std::string& text, const std::string& source) {
  return ScenarioReader("scenario '" + source + "'").parse(text);
}

namespace detail {
/// The text of a scenario file. \throws ScenarioError for a directory or an unreadable file.
inline std::string readScenarioFile(const std::string& path) {
  return readTextFile<ScenarioError>(path, "scenario '" + path + "'");
}

/// The directory relative "params" paths of the file at `path` are resolved against.
inline std::string scenarioBaseDir(const std::string& path) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return base.empty() ? "." : base;
}
}  // namespace detail

/// Reads a closed-loop scenario file: loadScenario(), and a "controller" is required.
/// \throws ScenarioError naming the file and the field.
inline Scenario loadClosedLoopScenario(const std::string& path, const ScenarioOverrides& overrides = {});

/// Reads a scenario file, open or closed loop (comments allowed; see parseScenarioText() for
/// the text checks).
/// \throws ScenarioError naming the file and the field (missing file, malformed JSON, ...).
inline Scenario loadScenario(const std::string& path, const ScenarioOverrides& overrides = {}) {
  const nlohmann::json j = parseScenarioText(detail::readScenarioFile(path), path);
  return scenarioFromJson(j, path, detail::scenarioBaseDir(path), overrides);
}

inline Scenario loadClosedLoopScenario(const std::string& path, const ScenarioOverrides& overrides) {
  Scenario s = loadScenario(path, overrides);
  if (!s.controller)
    throw ScenarioError("scenario '" + path + "': field 'controller': missing; a closed-loop scenario needs a controller object");
  return s;
}

}  // namespace acuav::io
