/// \file scenario_json.hpp
/// \brief Simulation scenarios as JSON files (examples/scenarios/*.json; schema in
///        docs/scenarios.md): parameters, loads, times, initial state, torque schedule,
///        integrator settings and events. Link `acuav::io` (nlohmann-json).
///
/// Every error throws ScenarioError (a std::invalid_argument) with one line that names the
/// file and the field, e.g.
///   scenario 'open_loop.json': field 'torques.Tc22.points[2][0]': expected a number, got "1s"
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/model.hpp"
#include "acuav/state.hpp"

namespace acuav::io {

/// A bad scenario file; the message names the file and the field.
class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// ---- torque schedule -------------------------------------------------------------------------

/// One torque channel: value(t) = offset + p(t), with p interpolating the knots (t_i, v_i) and
/// held constant before the first and after the last knot. No knots: p = 0.
struct TorqueProfile {
  enum class Interpolation {
    kLinear,     ///< piecewise linear (ramps): continuous, kinks at the knots
    kPrevious,   ///< zero-order hold (steps): jumps at the knots
    kSmoothstep  ///< v_i + (v_{i+1} - v_i)(3 s^2 - 2 s^3) per segment: C1 ramps
  };
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<double> t, v;  ///< knots, t strictly increasing
  double offset = 0;         ///< added everywhere [N m]

  double operator()(double time) const {
    if (t.empty()) return offset;
    if (time <= t.front()) return offset + v.front();
    if (time >= t.back()) return offset + v.back();
    const auto it = std::upper_bound(t.begin(), t.end(), time);
    const std::size_t i = static_cast<std::size_t>(it - t.begin()) - 1;  // t[i] <= time < t[i+1]
    const double s = (time - t[i]) / (t[i + 1] - t[i]);
    switch (interpolation) {
      case Interpolation::kPrevious: return offset + v[i];
      case Interpolation::kSmoothstep: return offset + v[i] + (v[i + 1] - v[i]) * s * s * (3 - 2 * s);
      case Interpolation::kLinear: break;
    }
    return offset + v[i] + (v[i + 1] - v[i]) * s;
  }
};

/// Q(t) = [T1c3, Tc22, T233, T243](t), independent of the state. Its template operator()
/// accepts every scalar, so the exact CVODE Jacobian sees dQ/dx = 0 exactly.
struct TorqueSchedule {
  static constexpr bool kDifferentiable = true;  ///< see integration/jacobian.hpp
  std::array<TorqueProfile, kNQ> channel;

  VecTau<double> at(double t) const {
    VecTau<double> Q;
    for (int i = 0; i < kNQ; ++i) Q[i] = channel[static_cast<std::size_t>(i)](t);
    return Q;
  }
  template <typename S>
  VecTau<S> operator()(double t, const VecQ<S>&, const VecQ<S>&) const {
    return at(t).template cast<S>();
  }
  /// Every knot time (jumps of steps, kinks of ramps): the integrators restart there.
  std::vector<double> breakpoints() const {
    std::vector<double> b;
    for (const auto& c : channel) b.insert(b.end(), c.t.begin(), c.t.end());
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    return b;
  }
};

// ---- scenario --------------------------------------------------------------------------------

enum class IntegratorKind { kCvodeBdf, kCvodeAdams, kRk4 };

/// "cvode-bdf", "cvode-adams", "rk4".
inline const char* integratorName(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kCvodeAdams: return "cvode-adams";
    case IntegratorKind::kRk4: return "rk4";
    case IntegratorKind::kCvodeBdf: break;
  }
  return "cvode-bdf";
}

/// The integrator block of a scenario (the CLI flags override it).
struct IntegratorSettings {
  IntegratorKind kind = IntegratorKind::kCvodeBdf;
  double rtol = 1e-8;
  double atol = 1e-10;
  long max_steps = 500000;     ///< CVODE: steps per output interval
  double max_step = 0;         ///< CVODE: largest step [s], 0 = no limit
  double rk4_step = 1e-3;      ///< RK4: fixed step [s]
  bool exact_jacobian = false; ///< CVODE Newton: AutoDiff Jacobian instead of difference quotients
};

/// Optional terminal events (integration/common.hpp helpers).
struct EventSettings {
  std::optional<double> z_min;              ///< stop when z < z_min [m]
  std::optional<double> base_tilt_max;      ///< stop when the base tilts more [rad]
  std::optional<double> platform_tilt_max;  ///< stop when |phi2| exceeds it [rad]

  Events build() const {
    Events ev;
    if (z_min) addGroundEvent(ev, *z_min);
    if (base_tilt_max) addBaseTiltEvent(ev, *base_tilt_max);
    if (platform_tilt_max) addPlatformTiltEvent(ev, *platform_tilt_max);
    return ev;
  }
};

/// A scenario with every reference resolved (the hover trim computed, paths loaded).
struct Scenario {
  std::string name;         ///< "name", or the file stem
  std::string description;  ///< free text
  std::string source;       ///< the file it came from
  Model model;              ///< "params" (or the override)
  std::vector<std::string> warnings;  ///< Model::validate() warnings of the parameters
  LoadOptions loads;
  std::optional<HoverTrim> trim;  ///< set when the file refers to "hover"
  double t0 = 0, t_end = 0, dt_out = 0;
  VecQ<double> q0 = VecQ<double>::Zero(), qd0 = VecQ<double>::Zero();
  TorqueSchedule torques;
  IntegratorSettings integrator;
  EventSettings events;

  VecX x0() const { return stackState(q0, qd0); }
};

/// What the caller (the CLI's --params, --no-aero) puts in place of the file's settings,
/// before "hover" references are resolved.
struct ScenarioOverrides {
  std::optional<Model> model;
  std::optional<LoadOptions> loads;
};

namespace detail {

inline std::string scenarioDescribe(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s.replace(57, std::string::npos, "...");
  switch (v.type()) {
    case nlohmann::json::value_t::string: return "the string " + s;
    case nlohmann::json::value_t::boolean: return "the boolean " + s;
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::array: return "an array " + s;
    case nlohmann::json::value_t::object: return "an object " + s;
    default: return s;
  }
}

inline std::size_t scenarioEditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// Reads one scenario file; each accessor names the field it reads in its errors.
class ScenarioReader {
 public:
  explicit ScenarioReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw ScenarioError("scenario '" + source_ + "': field '" + field + "': " + msg);
  }
  [[noreturn]] void failFile(const std::string& msg) const {
    throw ScenarioError("scenario '" + source_ + "': " + msg);
  }

  /// Rejects keys of `obj` not in `known`, suggesting the closest one.
  void requireKnownKeys(const nlohmann::json& obj, const std::string& field,
                        const std::vector<std::string>& known) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
      std::string best;
      std::size_t best_d = std::string::npos;
      for (const auto& k : known) {
        const std::size_t d = scenarioEditDistance(it.key(), k);
        if (d < best_d) best_d = d, best = k;
      }
      std::string msg = "unknown key";
      if (best_d <= std::max<std::size_t>(2, it.key().size() / 3)) msg += "; did you mean '" + best + "'?";
      else {
        msg += "; expected one of:";
        for (const auto& k : known) msg += " " + k;
      }
      fail(join(field, it.key()), msg);
    }
  }

  const nlohmann::json& object(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "expected an object, got " + scenarioDescribe(v));
    return v;
  }
  double number(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "expected a number, got " + scenarioDescribe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "expected a finite number, got " + v.dump());
    return d;
  }
  double positive(const nlohmann::json& v, const std::string& field) const {
    const double d = number(v, field);
    if (!(d > 0)) fail(field, "expected a positive number, got " + v.dump());
    return d;
  }
  bool boolean(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_boolean()) fail(field, "expected true or false, got " + scenarioDescribe(v));
    return v.get<bool>();
  }
  std::string string(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "expected a string, got " + scenarioDescribe(v));
    return v.get<std::string>();
  }
  std::string choice(const nlohmann::json& v, const std::string& field,
                     const std::vector<std::string>& options) const {
    std::string s = string(v, field);
    if (std::find(options.begin(), options.end(), s) == options.end()) {
      std::string msg = "expected one of";
      for (const auto& o : options) msg += " \"" + o + "\"";
      fail(field, msg + ", got \"" + s + "\"");
    }
    return s;
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }
  static std::string index(const std::string& a, std::size_t i) {
    return a + "[" + std::to_string(i) + "]";
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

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
                      scenarioDescribe(v));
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

}  // namespace detail

/// Builds a scenario from parsed JSON. `source` names it in messages; relative "params" paths
/// are resolved against `base_dir`.
/// \throws ScenarioError naming the field.
inline Scenario scenarioFromJson(const nlohmann::json& j, const std::string& source,
                                 const std::string& base_dir = ".",
                                 const ScenarioOverrides& overrides = {}) {
  using detail::ScenarioReader;
  const ScenarioReader r(source);
  if (!j.is_object()) r.failFile("expected a JSON object at the top level, got " + detail::scenarioDescribe(j));
  r.requireKnownKeys(j, "", {"schema", "name", "description", "params", "loads", "time", "initial",
                             "torques", "integrator", "events"});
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
  if (overrides.model) {
    s.model = *overrides.model;
  } else if (j.contains("params")) {
    const auto& p = j["params"];
    try {
      if (p.is_string()) {
        const std::string v = p.get<std::string>();
        if (v != "thesis") {
          std::filesystem::path path(v);
          if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
          s.model = loadModel(path.string(), &s.warnings);
        }
      } else if (p.is_object()) {
        s.model = modelFromJson(p, &s.warnings);
      } else {
        r.fail("params", "expected \"thesis\", a parameter file name or an object of parameters, got " +
                             detail::scenarioDescribe(p));
      }
    } catch (const InvalidParameterError& e) {
      r.fail("params", e.what());
    }
  }

  // loads: { lift, drag_moment, downwash, damping, translational_drag } | "all" | "none"
  if (overrides.loads) {
    s.loads = *overrides.loads;
  } else if (j.contains("loads")) {
    const auto& l = j["loads"];
    if (l.is_string()) {
      s.loads = r.choice(l, "loads", {"all", "none"}) == "all" ? LoadOptions::all() : LoadOptions::none();
    } else {
      r.object(l, "loads");
      r.requireKnownKeys(l, "loads", {"lift", "drag_moment", "downwash", "damping", "translational_drag"});
      if (l.contains("lift")) s.loads.lift = r.boolean(l["lift"], "loads.lift");
      if (l.contains("drag_moment")) s.loads.drag_moment = r.boolean(l["drag_moment"], "loads.drag_moment");
      if (l.contains("downwash")) s.loads.downwash = r.boolean(l["downwash"], "loads.downwash");
      if (l.contains("damping")) s.loads.damping = r.boolean(l["damping"], "loads.damping");
      if (l.contains("translational_drag"))
        s.loads.translational_drag = r.boolean(l["translational_drag"], "loads.translational_drag");
    }
  }

  // The hover trim, computed once, on first use.
  auto trim = [&](const std::string& field) -> const HoverTrim& {
    if (!s.trim) {
      try {
        s.trim = hoverTrim(s.model, s.loads);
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
        if (!v.is_number()) r.fail(f, "expected a number [N m] or \"hover\", got " + detail::scenarioDescribe(v));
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
          r.fail(pf, "expected a non-empty array of [t, value] pairs, got " + detail::scenarioDescribe(pts));
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const std::string f = ScenarioReader::index(pf, i);
          if (!pts[i].is_array() || pts[i].size() != 2)
            r.fail(f, "expected a pair [t, value], got " + detail::scenarioDescribe(pts[i]));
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

  // integrator: { method, rtol, atol, max_steps, max_step, rk4_step, jacobian }
  if (j.contains("integrator")) {
    const auto& in = r.object(j["integrator"], "integrator");
    r.requireKnownKeys(in, "integrator", {"method", "rtol", "atol", "max_steps", "max_step", "rk4_step", "jacobian"});
    auto& I = s.integrator;
    if (in.contains("method")) {
      const std::string m = r.choice(in["method"], "integrator.method", {"cvode-bdf", "cvode-adams", "rk4"});
      I.kind = m == "cvode-bdf" ? IntegratorKind::kCvodeBdf
               : m == "cvode-adams" ? IntegratorKind::kCvodeAdams : IntegratorKind::kRk4;
    }
    if (in.contains("rtol")) I.rtol = r.positive(in["rtol"], "integrator.rtol");
    if (in.contains("atol")) I.atol = r.positive(in["atol"], "integrator.atol");
    if (in.contains("max_steps")) {
      const auto& v = in["max_steps"];
      if (!v.is_number_integer() || v.get<long>() <= 0)
        r.fail("integrator.max_steps", "expected a positive integer, got " + detail::scenarioDescribe(v));
      I.max_steps = v.get<long>();
    }
    if (in.contains("max_step")) {
      I.max_step = r.number(in["max_step"], "integrator.max_step");
      if (I.max_step < 0) r.fail("integrator.max_step", "expected >= 0 (0 = no limit), got " + in["max_step"].dump());
    }
    if (in.contains("rk4_step")) I.rk4_step = r.positive(in["rk4_step"], "integrator.rk4_step");
    if (in.contains("jacobian"))
      I.exact_jacobian = r.choice(in["jacobian"], "integrator.jacobian", {"difference-quotient", "exact"}) == "exact";
  }

  // events: { z_min, base_tilt_max, platform_tilt_max }
  if (j.contains("events")) {
    const auto& ev = r.object(j["events"], "events");
    r.requireKnownKeys(ev, "events", {"z_min", "base_tilt_max", "platform_tilt_max"});
    if (ev.contains("z_min")) s.events.z_min = r.number(ev["z_min"], "events.z_min");
    auto angle = [&](const char* key) {
      const std::string f = std::string("events.") + key;
      const double a = r.positive(ev[key], f);
      if (!(a < 3.141592653589793)) r.fail(f, "expected an angle in (0, pi) rad, got " + ev[key].dump());
      return a;
    };
    if (ev.contains("base_tilt_max")) s.events.base_tilt_max = angle("base_tilt_max");
    if (ev.contains("platform_tilt_max")) s.events.platform_tilt_max = angle("platform_tilt_max");
  }
  return s;
}

/// Parses the text of a scenario file (comments allowed) strictly, with detail::parseJsonStrict():
/// an empty, blank or binary text, malformed or truncated JSON, a number that overflows a double
/// and a duplicate key (at any depth) are errors. `source` names the file in the messages.
/// \throws ScenarioError naming the file, and the field for an overflow or a duplicate key.
inline nlohmann::json parseScenarioText(const std::string& text, const std::string& source) {
  const detail::ScenarioReader r(source);
  try {
    return detail::parseJsonStrict(text);
  } catch (const detail::JsonTextError& e) {
    using K = detail::JsonTextError::Kind;
    if (e.kind() == K::kEmpty) r.failFile("the file is empty; expected a JSON object");
    if ((e.kind() == K::kDuplicateKey || e.kind() == K::kOverflow) && !e.field().empty())
      r.fail(e.field(), e.what());
    r.failFile(e.what());
  }
}

namespace detail {
/// The text of a scenario file. \throws ScenarioError for a directory or an unreadable file.
inline std::string readScenarioFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError("scenario '" + path + "': expected a file, got a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ScenarioError("scenario '" + path + "': cannot open the file" +
                        (err ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ScenarioError("scenario '" + path + "': cannot read the file");
  return text;
}

/// The directory relative "params" paths of the file at `path` are resolved against.
inline std::string scenarioBaseDir(const std::string& path) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return base.empty() ? "." : base;
}
}  // namespace detail

/// Reads a scenario file (comments allowed; see parseScenarioText() for the text checks).
/// \throws ScenarioError naming the file and the field (missing file, malformed JSON, ...).
inline Scenario loadScenario(const std::string& path, const ScenarioOverrides& overrides = {}) {
  const nlohmann::json j = parseScenarioText(detail::readScenarioFile(path), path);
  return scenarioFromJson(j, path, detail::scenarioBaseDir(path), overrides);
}

}  // namespace acuav::io
