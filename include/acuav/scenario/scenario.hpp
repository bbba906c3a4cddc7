/// \file scenario.hpp
/// \brief One scenario, open or closed loop: the model, the loads, the initial state, the time
///        grid, the integrator settings, the events and the actuation, which is either a torque
///        schedule (open loop) or a controller with its reference (closed loop). Plain structs;
///        io/scenario_json.hpp reads them from a file, scenario/run.hpp runs them. Needs Eigen only.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/control/computed_torque.hpp"
#include "acuav/control/metrics.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/integration/options.hpp"
#include "acuav/model.hpp"
#include "acuav/state.hpp"

namespace acuav {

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
  /// True when no channel has knots or an offset (the default of a closed-loop scenario).
  bool empty() const {
    return std::all_of(channel.begin(), channel.end(), [](const TorqueProfile& p) { return p.t.empty() && p.offset == 0; });
  }
};

// ---- integrator and events -------------------------------------------------------------------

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

// ---- the controller of a closed loop ---------------------------------------------------------

/// The computed-torque controller of a closed-loop scenario (control/computed_torque.hpp): its
/// reference, gains and options, its own model, and the targets the run is judged by.
struct ControllerSpec {
  FlightReference reference;
  ComputedTorqueOptions options;
  /// The controller's internal model; empty: the plant's (Scenario::model), which the loader
  /// only leaves so when the plant is the scenario's nominal one (docs/scenarios.md, "Plant and
  /// controller"). The file key "controller.params" and `acuav simulate --controller-params`
  /// set it.
  std::optional<Model> model;
  /// The controller's model has every mass (m1..m4) times this factor (1: exact model; 1.1: the
  /// +10 % robustness check). Applied on top of `model`.
  double mass_scale = 1;
  /// The loads of the controller's model (the file key "controller.loads"; default all),
  /// whatever the plant's loads are. Applied on top of `model`.
  LoadOptions loads{};
  std::vector<ControlTarget> targets;  ///< metric <= max (control/metrics.hpp)
};

// ---- a row of a run --------------------------------------------------------------------------

/// One output row, handed to the observer of runScenario() (scenario/run.hpp) at t0,
/// t0 + dt_out, ..., t_end (and at an event's time, the last row then). The references are
/// valid during the call only.
struct ScenarioRow {
  double t;                      ///< [s]
  const VecX& x;                 ///< [q; qd] (20)
  const VecTau<double>& Q;       ///< the torques the plant sees at (t, x) [N m]
  const ControlOutput* control;  ///< closed loop: the controller's evaluation at (t, x); else null
};

// ---- the scenario ----------------------------------------------------------------------------

/// A scenario with every reference resolved (the hover trim computed, parameter files loaded).
struct Scenario {
  std::string name;         ///< "name", or the file stem
  std::string description;  ///< free text
  std::string source;       ///< the file it came from
  Model model;              ///< the plant ("params", with "loads": Model::loads())
  std::vector<std::string> warnings;  ///< the warnings of the plant's parameters (Model::warnings())
  std::optional<HoverTrim> trim;  ///< set when the file refers to "hover"
  double t0 = 0, t_end = 0, dt_out = 0;  ///< output rows at t0, t0 + dt_out, ..., t_end [s]
  /// Metrics come from samples at t0, t0 + metrics_dt, ..., t_end, whatever dt_out is (RK4:
  /// rounded to a whole number of steps). 0.01 s resolves the peaks of the thesis' manoeuvres
  /// to about 0.05 %.
  double metrics_dt = 0.01;
  VecQ<double> q0 = VecQ<double>::Zero(), qd0 = VecQ<double>::Zero();
  TorqueSchedule torques;                 ///< open loop: the actuation
  std::optional<ControllerSpec> controller;  ///< closed loop: the actuation (torques unused, empty)
  IntegratorOptions integrator;  ///< the file's "integrator" block
  EventSettings events;

  VecX x0() const { return stackState(q0, qd0); }
  bool closedLoop() const { return controller.has_value(); }
};

/// The controller's model of a closed-loop scenario: ControllerSpec::model (or the plant's)
/// with ControllerSpec::loads and every mass times ControllerSpec::mass_scale.
/// \throws InvalidInputError if `s` has no controller.
inline Model controllerModel(const Scenario& s) {
  if (!s.controller) throw InvalidInputError("scenario '" + s.name + "': no controller (open loop)");
  const Model& m = s.controller->model ? *s.controller->model : s.model;
  const double k = s.controller->mass_scale;
  const LoadOptions& loads = s.controller->loads;
  if (k == 1 && loads == m.loads()) return m;
  return m.with([k, &loads](ModelParameters& p) {
    p.loads = loads;
    if (k == 1) return;
    p.m1 *= k;
    p.m2 *= k;
    p.m3 *= k;
    p.m4 *= k;
  });
}

/// One parameter in which two models differ.
struct ParameterDifference {
  std::string name;  ///< the parameter's key (ACUAV_MODEL_PARAMETERS)
  double plant = 0, controller = 0;
};

/// The parameter `name` of `m`. \throws InvalidInputError for an unknown name.
inline double parameterValue(const Model& m, const std::string& name) {
#define ACUAV_VALUE_FIELD(field, def, kind) \
  if (name == #field) return m.field();
  ACUAV_MODEL_PARAMETERS(ACUAV_VALUE_FIELD)
#undef ACUAV_VALUE_FIELD
  throw InvalidInputError("unknown parameter '" + name + "'");
}

/// Every parameter in which `plant` and `controller` differ (as doubles compare), in the order
/// of ACUAV_MODEL_PARAMETERS.
inline std::vector<ParameterDifference> modelDifferences(const Model& plant, const Model& controller) {
  std::vector<ParameterDifference> d;
#define ACUAV_DIFFER_FIELD(name, def, kind) \
  if (plant.name() != controller.name()) d.push_back({#name, plant.name(), controller.name()});
  ACUAV_MODEL_PARAMETERS(ACUAV_DIFFER_FIELD)
#undef ACUAV_DIFFER_FIELD
  return d;
}

/// The parameters in which the plant and the controller's model (controllerModel()) of a
/// closed-loop scenario differ; none in open loop.
inline std::vector<ParameterDifference> modelDifferences(const Scenario& s) {
  return s.controller ? modelDifferences(s.model, controllerModel(s)) : std::vector<ParameterDifference>{};
}

/// The initial state of the built-in closed-loop scenarios: at rest in the plant's hover trim
/// at the origin, yaw 0.
inline VecX hoverInitialState(const Model& plant) {
  const HoverTrim trim = hoverTrim(plant);
  VecQ<double> q, qd;
  hoverState(trim, q, qd);
  return stackState(q, qd);
}

}  // namespace acuav
