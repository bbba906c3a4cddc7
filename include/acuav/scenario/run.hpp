/// \file run.hpp
/// \brief runScenario(): runs one Scenario (scenario.hpp), open or closed loop, with the
///        integrator its settings ask for, streams the output rows to an observer and returns
///        the metrics, computed from a fixed sampling grid of the integration (not from the
///        rows). The one place that turns IntegratorOptions into CvodeOptions / Rk4Options.
///        With acuav::cvode (which defines ACUAV_HAVE_CVODE) it runs CVODE too; without it,
///        RK4 only. Writes no files.
///
/// \code
///   acuav::Scenario s = acuav::io::loadScenario("examples/scenarios/mission.json");
///   long rows = 0;
///   const acuav::ScenarioResult r = acuav::runScenario(s, [&](const acuav::ScenarioRow& row) {
///     ++rows;  // row.t, row.x (20), row.Q (4), row.control (closed loop: the controller's output)
///   });
///   std::cout << r.metrics.at("point_final") << (r.allPassed() ? " ok\n" : " missed\n");
/// \endcode
#pragma once

#include <cmath>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(ACUAV_HAVE_CVODE)
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/cvode_jacobian.hpp"
#endif
#include "acuav/control/closed_loop.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/control/metrics.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/integration/rk4.hpp"
#include "acuav/scenario/scenario.hpp"

namespace acuav {

/// The outcome of runScenario().
struct ScenarioResult {
  IntegrationResult integration;      ///< t_final, x_final, rows, event, integrator statistics
  MetricsAccumulator samples;         ///< the sampled maxima (e.g. max |phi1'| in rad)
  ClosedLoopMetrics metrics;          ///< control/metrics.hpp names (open loop: angles, torques, counters)
  std::vector<TargetResult> targets;  ///< closed loop: one per ControllerSpec::targets
  double metrics_dt = 0;              ///< the sampling interval of the metrics [s]
  double rk4_step = 0;                ///< RK4: the largest step taken [s] (the requested step,
                                      ///< or dt_out when the output rows are closer; 0 for CVODE)
  bool allPassed() const { return acuav::allPassed(targets); }
};

/// A run that failed part-way (CVODE error, divergence, gimbal lock, an exception of the
/// observer) or whose integrator could not be set up. what() is the cause's message, reason()
/// the cause's reason (reasonOf(): kExternal for an exception that is not an acuav::Error).
class ScenarioRunError : public Error {
 public:
  ScenarioRunError(std::exception_ptr cause, const std::string& what, const IntegratorStats& stats)
      : Error(reasonOf(cause), what), cause_(std::move(cause)), stats_(stats) {}
  /// The original exception (CvodeError, NonFiniteStateError, SingularConfigurationError, ...).
  const std::exception_ptr& cause() const { return cause_; }
  /// The integrator's counters up to the failure (t_reached: how far it got).
  const IntegratorStats& stats() const { return stats_; }

 private:
  std::exception_ptr cause_;
  IntegratorStats stats_;
};

/// The largest RK4 step a run of `s` takes: rk4_step, or dt_out when the rows are closer (a
/// step is cut to land on each output time).
inline double rk4StepUsed(const Scenario& s) {
  return s.dt_out < s.integrator.rk4_step ? s.dt_out : s.integrator.rk4_step;
}

/// The metrics' sampling interval of `s`: Scenario::metrics_dt, for RK4 rounded to a whole number
/// of steps (so that the samples fall on the step grid and do not change the steps).
inline double metricsInterval(const Scenario& s) {
  if (s.integrator.method != IntegratorMethod::kRk4) return s.metrics_dt;
  const double h = s.integrator.rk4_step;
  const double n = std::max(1.0, std::round(s.metrics_dt / h));
  return n * h;
}

/// Checks what runScenario() needs beyond the loader's checks (a Scenario built in code),
/// among them the step count: an RK4 run takes (t_end - t0) / rk4StepUsed(s) steps, a CVODE run
/// with max_step at least (t_end - t0) / max_step, and either is refused when that exceeds
/// integrator.max_total_steps.
/// \throws InvalidInputError naming the setting.
inline void validateScenario(const Scenario& s) {
  (void)outputTimes(s.t0, s.t_end, s.dt_out);  // t0, t_end finite, t_end >= t0, dt_out > 0
  detail::requireOption(s.metrics_dt, "metrics_dt", true);
  const IntegratorOptions& I = s.integrator;
  detail::requireStepBudget(I.max_total_steps, "integrator.max_total_steps");
  if (I.method == IntegratorMethod::kRk4) {
    detail::requireOption(I.rk4_step, "integrator.rk4_step", true);
    const bool rows = s.dt_out < I.rk4_step;  // each step ends on an output time
    detail::requireStepCount(s.t_end - s.t0, rk4StepUsed(s), I.max_total_steps,
                             rows ? "time.dt_out (every RK4 step ends on an output time)" : "integrator.rk4_step");
  } else if (I.max_step > 0) {
    detail::requireStepCount(s.t_end - s.t0, I.max_step, I.max_total_steps, "integrator.max_step");
  }
  if (s.controller) {
    if (!s.torques.empty())
      throw InvalidInputError("scenario '" + s.name + "': torques: a closed-loop scenario takes its torques "
                                  "from the controller; leave the torque schedule empty");
    if (s.integrator.jacobian == JacobianMethod::kExact && s.integrator.method != IntegratorMethod::kRk4)
      throw InvalidInputError("scenario '" + s.name + "': integrator.jacobian \"exact\": not available in "
                                  "closed loop (the controller is not differentiated); use difference quotients");
    detail::requireOption(s.controller->mass_scale, "controller mass_scale", true);
  }
#if !defined(ACUAV_HAVE_CVODE)
  if (s.integrator.method != IntegratorMethod::kRk4)
    throw InvalidInputError(std::string("integrator.method ") + integratorMethodName(s.integrator.method) +
                                ": this program was built without SUNDIALS (CVODE); use rk4");
#endif
}

namespace detail {

/// One time of the run's grid: an output row, a metrics sample, or both.
struct RunTime {
  double t;
  bool row, sample;
};

/// The output times and the metrics samples, merged in order (times within 1e-9 of the smaller
/// interval are one time, the output's).
inline std::vector<RunTime> runTimes(const std::vector<double>& rows, const std::vector<double>& samples, double tol) {
  std::vector<RunTime> out;
  out.reserve(rows.size() + samples.size());
  std::size_t i = 0, j = 0;
  while (i < rows.size() || j < samples.size()) {
    if (j == samples.size() || (i < rows.size() && rows[i] < samples[j] - tol)) {
      out.push_back({rows[i++], true, false});
    } else if (i == rows.size() || samples[j] < rows[i] - tol) {
      out.push_back({samples[j++], false, true});
    } else {
      out.push_back({rows[i++], true, true});
      ++j;
    }
  }
  return out;
}

template <typename Actuation, typename Run>
auto withIntegrator(const Scenario& s, const Actuation& actuation, Run&& run) {
  if (s.integrator.method == IntegratorMethod::kRk4) {
    Rk4Integrator<Actuation> sim(s.model, actuation, rk4Options(s.integrator));
    return run(sim);
  }
#if defined(ACUAV_HAVE_CVODE)
  CvodeIntegrator<Actuation> sim(s.model, actuation, cvodeOptions(s.integrator, s.controller.has_value()));
  // The exact Jacobian is installed on request only (integration/cvode_jacobian.hpp); a closed
  // loop never asks for it (validateScenario refuses "exact" there).
  if constexpr (std::is_same_v<Actuation, std::decay_t<decltype(s.torques)>>) {
    if (s.integrator.jacobian == JacobianMethod::kExact) useExactJacobian(sim);
  }
  return run(sim);
#else
  throw InvalidInputError(std::string("integrator.method ") + integratorMethodName(s.integrator.method) +
                              ": this program was built without SUNDIALS (CVODE); use rk4");
#endif
}

template <typename Actuation, typename Observer>
ScenarioResult runWith(const Scenario& s, const Actuation& actuation, std::vector<double> breakpoints,
                       Observer& observer) {
  ScenarioResult res;
  res.metrics_dt = metricsInterval(s);
  const std::vector<double> rows = outputTimes(s.t0, s.t_end, s.dt_out);
  const std::vector<RunTime> times =
      runTimes(rows, outputTimes(s.t0, s.t_end, res.metrics_dt), 1e-9 * std::min(s.dt_out, res.metrics_dt));
  std::vector<double> t_out(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) t_out[i] = times[i].t;
  if (s.integrator.method == IntegratorMethod::kRk4) res.rk4_step = rk4StepUsed(s);
  try {
    res.integration = withIntegrator(s, actuation, [&](auto& sim) {
      try {
        sim.setEvents(s.events.build());
        sim.setBreakpoints(breakpoints);
        std::size_t k = 0;
        auto step = [&](double t, const VecX& x) {
          // The event's state (the last call) may fall between two grid times: a row and a sample.
          const bool on_grid = k < times.size() && times[k].t == t;
          const bool row = !on_grid || times[k].row, sample = !on_grid || times[k].sample;
          ++k;
          const VecQ<double> q = x.template head<kNq>(), qd = x.template tail<kNq>();
          if constexpr (std::is_same_v<Actuation, ComputedTorqueController>) {
            const ControlOutput u = sim.actuation().evaluate(t, q, qd);
            if (sample) res.samples.add(t, q, qd, u);
            if (row) observer(ScenarioRow{t, x, u.Q, &u});
          } else {
            const VecTau<double> Q = s.torques.at(t);
            if (sample) res.samples.add(t, q, qd, Q);
            if (row) observer(ScenarioRow{t, x, Q, nullptr});
          }
        };
        return sim.integrate(s.t0, s.x0(), t_out, step);
      } catch (const std::exception& e) {
        throw ScenarioRunError(std::current_exception(), e.what(), sim.stats());
      }
    });
  } catch (const ScenarioRunError&) {
    throw;
  } catch (const std::exception& e) {  // the integrator's set-up
    IntegratorStats stats;
    stats.t_reached = s.t0;
    stats.fixed_step = s.integrator.method == IntegratorMethod::kRk4;
    throw ScenarioRunError(std::current_exception(), e.what(), stats);
  }
  // Rows, not samples: the integrator counted every call.
  long n_rows = 0;
  for (const RunTime& rt : times) n_rows += rt.row;
  if (!res.integration.event) res.integration.rows = n_rows;
  else {
    long before = 0;
    for (const RunTime& rt : times)
      if (rt.t < res.integration.t_final) before += rt.row;
    res.integration.rows = before + 1;
  }
  res.metrics = res.samples.finish(res.integration.stats);
  if (s.controller) res.targets = checkTargets(res.metrics, s.controller->targets);
  return res;
}

}  // namespace detail

/// A non-owning reference to an observer: one indirect call per output row (not per right-hand
/// side), so that the run below is one function, compiled once, whatever the observer's type.
class ObserverRef {
 public:
  template <typename Observer, typename = std::enable_if_t<!std::is_same_v<std::decay_t<Observer>, ObserverRef>>>
  ObserverRef(Observer& observer)  // NOLINT(google-explicit-constructor): a view of the callable
      : object_(const_cast<void*>(static_cast<const void*>(&observer))), call_(&callImpl<Observer>) {}
  void operator()(const ScenarioRow& row) const { call_(object_, row); }

 private:
  template <typename Observer>
  static void callImpl(void* object, const ScenarioRow& row) { (*static_cast<Observer*>(object))(row); }
  void* object_;
  void (*call_)(void*, const ScenarioRow&);
};

// The run itself is one non-template function. Header-only use defines it inline here; a
// program that links the internal target acuav_runner (the CLI, the tests and the examples; it
// defines ACUAV_COMPILED_RUNNER; the benchmarks and the Python module do not) sees only its declaration
// and links the copy compiled once in src/compiled/runner.cpp, which defines ACUAV_RUNNER_SOURCE.
// That takes the integrators, the controller and the metrics out of every translation unit that
// runs a scenario (docs/performance.md, compile times).
namespace detail {
#if defined(ACUAV_COMPILED_RUNNER) && !defined(ACUAV_RUNNER_SOURCE)
ScenarioResult runScenarioErased(const Scenario& s, ObserverRef observer);
#else
#if defined(ACUAV_RUNNER_SOURCE)
ScenarioResult runScenarioErased(const Scenario& s, ObserverRef observer);
ScenarioResult runScenarioErased(const Scenario& s, ObserverRef observer) {
#else
inline ScenarioResult runScenarioErased(const Scenario& s, ObserverRef observer) {
#endif
  validateScenario(s);
  if (s.controller) {
    const ComputedTorqueController controller(controllerModel(s), s.controller->reference, s.controller->options);
    return runWith(s, controller, s.controller->reference.breakpoints(), observer);
  }
  return runWith(s, s.torques, s.torques.breakpoints(), observer);
}
#endif
}  // namespace detail

/// Runs `s` and calls `observer(const ScenarioRow&)` at every output row (t0, t0 + dt_out, ...,
/// t_end, or up to an event). Closed loop (s.controller): the computed-torque controller with
/// controllerModel(s) and the spec's reference and options is the actuation; the reference's
/// breakpoints restart the integrator. Open loop: the torque schedule, with its knots as
/// breakpoints. The metrics (control/metrics.hpp) come from samples every metricsInterval(s)
/// of the integration, the same for every dt_out. The observer is called through an
/// ObserverRef, once per row; the right-hand sides inside the integrator are templates, with no
/// std::function or virtual call.
/// \throws InvalidInputError for a scenario validateScenario() rejects (before any work);
///         ScenarioRunError when the run fails part-way (its cause() is the integrator's error).
template <typename Observer>
ScenarioResult runScenario(const Scenario& s, Observer&& observer) {
  return detail::runScenarioErased(s, ObserverRef(observer));
}

/// runScenario() without an observer: the metrics and the final state only.
inline ScenarioResult runScenario(const Scenario& s) {
  return runScenario(s, [](const ScenarioRow&) {});
}

/// An observer that keeps every row (closed loop with the controller's output; open loop with
/// only ControlOutput::Q set).
struct RowRecorder {
  std::vector<ClosedLoopRow>* rows;
  void operator()(const ScenarioRow& r) const {
    ClosedLoopRow row;
    row.t = r.t;
    row.q = r.x.head<kNq>();
    row.qd = r.x.tail<kNq>();
    if (r.control) row.u = *r.control;
    else row.u.Q = r.Q;
    rows->push_back(std::move(row));
  }
};

/// The rows and the result of one run (runScenario() with a RowRecorder).
struct RecordedRun {
  ClosedLoopLog log;  ///< the rows; log.result is result.integration
  ScenarioResult result;
};

/// Runs `s` and keeps every row. \throws what runScenario() throws.
inline RecordedRun recordScenario(const Scenario& s) {
  RecordedRun out;
  out.result = runScenario(s, RowRecorder{&out.log.rows});
  out.log.result = out.result.integration;
  return out;
}

}  // namespace acuav
