/// \file simulator.hpp
/// \brief A stepping loop in the manner of MuJoCo's set-ctrl-then-mj_step: the Simulator holds
///        the state (t, q, qd) and the torques Q, which stay constant over each step(dt)
///        (a zero-order hold). For sampled controllers: read the state, compute, setTorques(),
///        step(). Needs `acuav::cvode` (SUNDIALS) like cvode.hpp.
///
/// \code
///   acuav::SimulatorOptions opt;                         // CVODE BDF; opt.integrator.method = kRk4: 1 ms substeps
///   acuav::Simulator sim(model, q0, qd0, opt);
///   while (sim.t() < 10.0) {
///     sim.setTorques(myController(sim.t(), sim.q(), sim.qd()));   // 100 Hz
///     sim.step(0.01);
///   }
/// \endcode
///
/// The jump of a held input. Q is piecewise constant: setTorques() between two steps makes the
/// right-hand side jump at that time, never inside a step (every RK4 substep and every CVODE
/// step of step(dt) sees the same Q; CVODE stops exactly at t + dt by a stop time, so it never
/// evaluates the right-hand side beyond it).
///  - RK4: nothing to do, each substep starts from the state and Q of its own start.
///  - CVODE: when Q differs from the Q of the previous step, CVODE is reinitialised at the
///    step's start (CVodeReInit: order 1, a new first step), as CVODE's guide advises for a
///    discontinuous right-hand side. With an unchanged Q the solver run continues across steps
///    with its order and step size (no restart): CVODE steps past t + dt with that Q and
///    interpolates the state at t + dt, so a constant input costs the steps of one
///    integrate() call (478 for 1 s in tests/test_sim_simulator.cpp, against 3105 for one
///    integrate() per 10 ms). When Q then changes, the steps past t + dt are discarded and the
///    restart is from the interpolated state (within the tolerance).
///    Not reinitialising at a jump does not work: BDF's local error estimate at a jump of the
///    right-hand side is O(h |jump of qdd|), not O(h^2), so CVODE fails its error test until
///    h ~ 1e-10 s and stops with CV_ERR_FAILURE (measured for a 100 Hz PD at rtol 1e-10).
///
/// Errors: bad input throws InvalidInputError naming the value (Q[2] (T233), dt, q[6]
/// (phi2)); an invalid model throws InvalidParameterError naming the parameter; an integrator
/// failure (an IntegrationError: NonFiniteStateError for a divergence, CvodeError,
/// StepBudgetError; or SingularConfigurationError) propagates out of step() and leaves t(), q(), qd() at the last good state (the next step
/// restarts CVODE).
///
/// Budgets and gimbal lock: each step(dt) is a run of duration dt with a step budget of
/// SimulatorOptions::integrator.max_total_steps. RK4 refuses a dt that needs more substeps; CVODE stops
/// with StepBudgetError. A step(dt) whose state crosses pitch = +-90 deg (the root of
/// detail::gimbalLockRoot()) throws SingularConfigurationError at the crossing's time
/// (CVODE: its rootfinding; RK4: a sign change over a substep, located on the substep's
/// cubic Hermite interpolant of the pitch).
#pragma once

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "acuav/integration/common.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/rk4.hpp"
#include "acuav/state.hpp"

namespace acuav {

struct SimulatorOptions {
  /// The integrator and its settings: the type, names and defaults of a scenario's "integrator"
  /// block (integration/options.hpp; default cvode-bdf). For RK4, rk4_step is the largest
  /// substep: step(dt) takes n = ceil(dt / rk4_step) equal substeps of dt / n (one substep when
  /// dt == rk4_step). max_total_steps is the budget of each step(dt) call (RK4 substeps, CVODE
  /// steps). The Jacobian is a difference quotient (kAuto: CVODE's; kExact is refused).
  IntegratorOptions integrator{};
  double t0 = 0;  ///< initial time [s]
};

/// A plant simulation that is stepped by the caller. Movable, not copyable.
class Simulator {
 public:
  /// \param[in] model the plant, with its loads (ModelTpl::loads())
  /// \param[in] q0, qd0 initial coordinates and rates (dim 10 each, finite)
  /// \throws InvalidInputError on bad options or states
  Simulator(const Model& model, const VecQ<double>& q0, const VecQ<double>& qd0,
            const SimulatorOptions& opts = {})
      : opts_(opts) {
    detail::requireOption(opts.t0, "t0", false);
    detail::requireOption(opts.integrator.rk4_step, "rk4_step", true);
    detail::requireStepBudget(opts.integrator.max_total_steps, "max_total_steps");
    detail::requireFinite(q0, "q0");
    detail::requireFinite(qd0, "qd0");
    const bool rk4 = opts.integrator.method == IntegratorMethod::kRk4;
    if (!rk4 && opts.integrator.jacobian == JacobianMethod::kExact)
      throw InvalidInputError(
          "integrator.jacobian: the Simulator uses difference-quotient Jacobians (kExact needs "
          "CvodeIntegrator with acuav::useExactJacobian)");
    t_ = opts.t0;
    x_ = stackState(q0, qd0);
    if (rk4)
      rk4_ = std::make_unique<Rk4Integrator<ConstantTorque>>(model, ConstantTorque{}, rk4Options(opts.integrator));
    else
      cvode_ = std::make_unique<CvodeIntegrator<ConstantTorque>>(model, ConstantTorque{},
                                                                 cvodeOptions(opts.integrator, false));
  }

  /// The torques Q = [T1c3, Tc22, T233, T243] held over the next steps (default 0).
  /// \throws InvalidInputError naming the entry if one is not finite (Q is then unchanged)
  template <typename Derived>
  void setTorques(const Eigen::MatrixBase<Derived>& Q) {
    const VecTau<double> v = detail::fixedArgument<kNQ>(Q, "Q");
    detail::requireFinite(v, "Q");
    Q_ = v;
  }

  /// Advances the state by dt > 0 with the held torques; t() becomes t() + dt.
  /// \throws InvalidInputError unless dt is positive and finite, and (RK4) when dt needs
  ///         more than max_total_steps substeps; what the integrator throws (the state then
  ///         stays at its value before the call), SingularConfigurationError at a crossing of
  ///         pitch = +-90 deg
  void step(double dt) {
    detail::requireOption(dt, "dt", true);
    const double t_end = t_ + dt;
    if (!(t_end > t_)) {
      std::ostringstream os;
      os.precision(17);
      os << "dt: " << dt << " s is below the resolution of t = " << t_ << " s";
      throw InvalidInputError(os.str());
    }
    if (rk4_) {
      detail::requireStepCount(dt, opts_.integrator.rk4_step, opts_.integrator.max_total_steps, "rk4_step");
      rk4_->actuation().Q = Q_;
      const double n = std::ceil(dt / opts_.integrator.rk4_step * (1 - 1e-12));
      const long substeps = n < 1 ? 1 : static_cast<long>(n);
      VecX x = x_;
      double t = t_;
      double g = detail::gimbalLockRoot(x);
      for (long i = 1; i <= substeps; ++i) {
        const double target = i == substeps ? t_end : t_ + static_cast<double>(i) * (dt / static_cast<double>(substeps));
        const VecX x_prev = x;
        rk4_->step(t, x, target - t);
        const double g_new = detail::gimbalLockRoot(x);
        if ((g > 0 && g_new <= 0) || (g < 0 && g_new >= 0)) {  // crossed +-90 deg in this substep
          const auto [t_lock, pitch] = detail::locateGimbalCrossing(t, x_prev, target, x);
          throw detail::gimbalLockError(t_lock, pitch);
        }
        g = g_new;
        t = target;
      }
      x_ = x;
    } else {
      const bool jump = !(Q_ == cvode_->actuation().Q);
      cvode_->actuation().Q = Q_;
      if (!running_) {
        cvode_->start(t_, x_);
        running_ = true;
      } else if (jump) {
        cvode_->restart();
      }
      try {
        // Past t_end and interpolated; a restart follows if Q changes there.
        x_ = cvode_->advance(t_end, false);
      } catch (...) {
        running_ = false;  // CVODE restarts from the last good state at the next step
        throw;
      }
    }
    t_ = t_end;
  }

  /// Sets the state (CVODE restarts from it at the next step); t() stays.
  void setState(const VecQ<double>& q, const VecQ<double>& qd) {
    detail::requireFinite(q, "q");
    detail::requireFinite(qd, "qd");
    x_ = stackState(q, qd);
    running_ = false;
  }

  double t() const { return t_; }                                 ///< time [s]
  VecQ<double> q() const { return x_.head<kNq>(); }               ///< coordinates (dim 10)
  VecQ<double> qd() const { return x_.tail<kNq>(); }              ///< rates (dim 10)
  const VecX& x() const { return x_; }                            ///< [q; qd], see StateIndex
  const VecTau<double>& torques() const { return Q_; }            ///< the held Q (dim 4)
  /// qdd at the current state with the held Q (dim 10).
  VecQ<double> qdd() const {
    Data data;
    return reducedDynamics(model(), data, q(), qd(), Q_);
  }
  /// The structural reactions R at the current state with the held Q (dim 20, order of
  /// state.hpp).
  VecR<double> reactions() const {
    Data data;
    return forwardDynamics(model(), data, q(), qd(), Q_).R;
  }

  /// The integrator's counters since the start (RK4: accumulated steps and RHS evaluations;
  /// CVODE: of the current solver run, with its restarts).
  const IntegratorStats& stats() const { return rk4_ ? rk4_->stats() : cvode_->stats(); }
  const Model& model() const { return rk4_ ? rk4_->model() : cvode_->model(); }
  const SimulatorOptions& options() const { return opts_; }

 private:
  SimulatorOptions opts_;
  double t_ = 0;
  VecX x_ = VecX::Zero();
  VecTau<double> Q_ = VecTau<double>::Zero();
  bool running_ = false;  ///< a CVODE run is active (start() done, no failure since)
  std::unique_ptr<Rk4Integrator<ConstantTorque>> rk4_;
  std::unique_ptr<CvodeIntegrator<ConstantTorque>> cvode_;
};

}  // namespace acuav
