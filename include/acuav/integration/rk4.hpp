/// \file rk4.hpp
/// \brief Fixed-step classical Runge-Kutta (RK4) for x = [q; qd], with the interface of
///        CvodeIntegrator (Eigen only, no SUNDIALS). For HIL/SIL loops that need one step of
///        known cost: step() makes exactly four RHS evaluations and allocates nothing.
///
/// integrate() steps on the grid t0 + k h; a step is shortened only to land exactly on an
/// output time or a breakpoint that falls between grid points (then the grid resumes).
/// Events are detected by a sign change of g over a step. The event time is then found by
/// regula falsi (Illinois variant) on g along the RK4 solution of that step, each trial
/// re-taking the step from its start with the trial length (at most 30 trials, to
/// |g| <= 1e-12 max(1, |g| at the step ends) or a bracket of 1e-14 s). The gimbal-lock check
/// (detail::gimbalLockRoot) is such a root after the events: a step across pitch = +-90 deg
/// stops the run with SingularConfigurationError where the pitch enters the band, located on
/// the step's cubic Hermite interpolant of the pitch (detail::locateGimbalCrossing, no
/// evaluation of the singular dynamics). The roots are evaluated after the steps and never
/// change them.
///
/// Step budget: integrate() refuses up front a run whose duration / step exceeds
/// Rk4Options::max_total_steps, and stops with StepBudgetError when the steps taken (output
/// times and breakpoints shorten some) reach it.
#pragma once

#include <chrono>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/integration/common.hpp"

namespace acuav {

struct Rk4Options {
  double step = 1e-3;  ///< fixed step h [s] (> 0); 1e-3 for a 1 kHz loop
  long max_total_steps = kDefaultMaxTotalSteps;  ///< steps allowed over one integrate() (> 0)
};

/// The RK4 options of an IntegratorOptions (rk4_step, max_total_steps).
inline Rk4Options rk4Options(const IntegratorOptions& s) {
  Rk4Options o;
  o.step = s.rk4_step;
  o.max_total_steps = s.max_total_steps;
  return o;
}

/// \tparam Actuation callable `VecTau<double>(double t, const VecQ<double>& q, const VecQ<double>& qd)`.
template <typename Actuation>
class Rk4Integrator {
 public:
  /// \param[in] model the plant, with its loads (ModelTpl::loads())
  /// \throws InvalidInputError unless opts.step is positive and finite and
  ///         opts.max_total_steps positive.
  Rk4Integrator(const Model& model, Actuation actuation, const Rk4Options& opts = {})
      : model_(model), actuation_(std::move(actuation)), opts_(opts) {
    detail::requireOption(opts.step, "rk4 step", true);
    detail::requireStepBudget(opts.max_total_steps, "max_total_steps");
    resetStats();
  }

  /// Terminal events (root functions), as for CvodeIntegrator.
  void setEvents(Events events) { events_ = std::move(events); }
  /// Times where Q(t) is discontinuous: integrate() lands a step exactly on each, and a step
  /// that ends there evaluates Q at the last double before it (its left limit).
  void setBreakpoints(std::vector<double> t) {
    breakpoints_ = detail::sortedBreakpoints(std::move(t));
  }

  /// One RK4 step of size h from (t, x), in place: exactly four RHS evaluations, no heap
  /// allocation (unless it throws).
  /// \throws NonFiniteStateError if a stage, its rate or the result is not finite, and what
  ///         the actuation and forwardDynamics throw (SingularConfigurationError at gimbal lock).
  void step(double t, VecX& x, double h) {
    const double h2 = 0.5 * h;
    evaluate(t, x, k1_);
    xs_ = x + h2 * k1_;
    evaluate(t + h2, xs_, k2_);
    xs_ = x + h2 * k2_;
    evaluate(t + h2, xs_, k3_);
    xs_ = x + h * k3_;
    evaluate(t + h, xs_, k4_);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    ++stats_.steps;
    stats_.last_step = h;
    stats_.t_reached = t + h;
    detail::requireFiniteState(t + h, x, "RK4 step result");
  }

  /// Integrates from (t0, x0), calling `observer(t, x)` at every time of `t_out` (sorted,
  /// >= t0). Stops early at the first event (the event state is the last observer call).
  /// \throws InvalidInputError for bad arguments and for (t_out.back() - t0) / step >
  ///         max_total_steps (before any step); StepBudgetError when the steps reach
  ///         max_total_steps; SingularConfigurationError at a crossing of pitch = +-90 deg;
  ///         what step() throws.
  template <typename Observer>
  IntegrationResult integrate(double t0, const VecX& x0, const std::vector<double>& t_out,
                              Observer&& observer) {
    const auto wall0 = std::chrono::steady_clock::now();
    detail::validateRequest(t0, x0, t_out);
    if (!t_out.empty()) detail::requireStepCount(t_out.back() - t0, opts_.step, opts_.max_total_steps, "rk4 step");
    const detail::ResetOnExit reset{segment_end_, kNoBreakpoint};  // also when a step throws
    resetStats();
    stats_.t_reached = t0;
    IntegrationResult res;
    res.t_final = t0;
    res.x_final = x0;
    auto finish = [&] {
      segment_end_ = kNoBreakpoint;
      stats_.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      res.stats = stats_;
    };
    auto emit = [&](double t, const VecX& x) {
      res.t_final = t;
      res.x_final = x;
      ++res.rows;
      observer(t, x);
    };
    if (t_out.empty()) return res;

    const double h = opts_.step, eps = 1e-9 * opts_.step;
    const int nroots = events_.count() + 1;  // the events, then the gimbal-lock check
    std::vector<double> g_prev(static_cast<std::size_t>(nroots)), g_new(g_prev.size());
    evalRoots(t0, x0, g_prev.data());

    VecX x = x0, x_prev;
    double t = t0;
    long k = 0;  // grid index: the next grid point is t0 + (k + 1) h
    auto bp = std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t0);
    std::size_t i = 0;
    for (; i < t_out.size() && t_out[i] == t0; ++i) emit(t0, x0);
    for (; i < t_out.size(); ++i) {
      const double tout = t_out[i];
      while (t < tout) {
        const double t_grid = t0 + static_cast<double>(k + 1) * h;
        double target = std::min(t_grid, tout);
        if (bp != breakpoints_.end() && *bp < target) target = *bp;
        if (t_grid - target <= eps) ++k;  // the grid point is reached (or within round-off)
        if (tout - target <= eps) target = tout;
        if (stats_.steps >= opts_.max_total_steps) {
          stats_.t_reached = t;
          finish();
          throw StepBudgetError(opts_.max_total_steps, t);
        }
        x_prev = x;
        segment_end_ = bp != breakpoints_.end() ? *bp : kNoBreakpoint;
        step(t, x, target - t);
        const double t_prev = t;
        t = target;
        while (bp != breakpoints_.end() && *bp <= t + eps) ++bp;
        evalRoots(t, x, g_new.data());
        int hit = -1;  // the root whose linear interpolant crosses first
        double first = 2.0;
        for (int r = 0; r < nroots; ++r) {
          const double a = g_prev[static_cast<std::size_t>(r)], b = g_new[static_cast<std::size_t>(r)];
          const int dir = r < events_.count() ? events_.roots[static_cast<std::size_t>(r)].direction
                                              : detail::kGimbalLockDirection;
          const bool rising = a < 0 && b >= 0, falling = a > 0 && b <= 0;
          if ((dir >= 0 && rising) || (dir <= 0 && falling)) {
            const double theta = a / (a - b);
            if (theta < first) first = theta, hit = r;
          }
        }
        if (hit == events_.count()) {  // the gimbal-lock check: the coordinates are singular there
          const auto [t_lock, pitch] = detail::locateGimbalCrossing(t_prev, x_prev, t, x);
          stats_.t_reached = t_lock;
          finish();
          throw detail::gimbalLockError(t_lock, pitch);
        }
        if (hit >= 0) {
          const std::size_t h_ = static_cast<std::size_t>(hit);
          const double t_ev = locateRoot(hit, t_prev, g_prev[h_], t, g_new[h_], x_prev, x);
          stats_.t_reached = t_ev;
          res.event = EventHit{t_ev, hit, events_.roots[h_].name};
          emit(t_ev, x);
          finish();
          return res;
        }
        g_prev.swap(g_new);
      }
      emit(tout, x);
    }
    finish();
    return res;
  }

  /// Counters of the last integrate() call, or accumulated by step().
  const IntegratorStats& stats() const { return stats_; }
  void resetStats() {
    stats_ = IntegratorStats{};
    stats_.fixed_step = true;
  }

  const Model& model() const { return model_; }
  const Rk4Options& options() const { return opts_; }
  Actuation& actuation() { return actuation_; }
  const Actuation& actuation() const { return actuation_; }

  /// The RHS xd = [qd; qdd].
  void rhs(double t, const VecX& x, VecX& xd) { evaluate(t, x, xd); }

 private:
  void evaluate(double t, const VecX& x, VecX& xd) {
    detail::requireFiniteState(t, x, "RHS argument (RK4 stage)");
    detail::evaluateRhs(model_, actuation_, detail::actuationTime(t, segment_end_), x, xd, data_);
    ++stats_.rhs_evals;
  }

  /// Regula falsi (Illinois) for root r on [ta, tb] with g(ta) = ga, g(tb) = gb of opposite
  /// signs; x_a is the state at ta. Leaves the state at the root in x and returns its time.
  double locateRoot(int r, double ta, double ga, double tb, double gb, const VecX& x_a, VecX& x) {
    const double g_tol = 1e-12 * std::max({1.0, std::abs(ga), std::abs(gb)});
    std::vector<double>& g = g_scratch_;
    g.resize(static_cast<std::size_t>(events_.count()) + 1);
    const double t_left = ta;
    double t = tb;
    int side = 0;
    for (int it = 0; it < 30 && tb - ta > 1e-14; ++it) {
      t = (ta * gb - tb * ga) / (gb - ga);
      t = std::min(std::max(t, ta), tb);
      x = x_a;
      if (t > t_left) step(t_left, x, t - t_left);
      evalRoots(t, x, g.data());
      const double gt = g[static_cast<std::size_t>(r)];
      if (std::abs(gt) <= g_tol) return t;
      if ((gt < 0) == (ga < 0)) {
        ta = t, ga = gt;
        if (side == -1) gb *= 0.5;
        side = -1;
      } else {
        tb = t, gb = gt;
        if (side == 1) ga *= 0.5;
        side = 1;
      }
    }
    return t;
  }

  /// The events' root functions, then the gimbal-lock check: events_.count() + 1 values.
  void evalRoots(double t, const VecX& x, double* g) {
    if (!events_.empty()) {
      const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
      events_.evaluate(t, q, qd, g);
    }
    g[events_.count()] = detail::gimbalLockRoot(x);
    ++stats_.root_evals;
  }

  Model model_;
  Actuation actuation_;
  Rk4Options opts_;
  Events events_;
  std::vector<double> breakpoints_;
  Data data_;                        ///< RHS scratch
  VecX k1_, k2_, k3_, k4_, xs_;      ///< RK4 stages and the stage state
  std::vector<double> g_scratch_;    ///< root values during event location
  static constexpr double kNoBreakpoint = std::numeric_limits<double>::infinity();
  double segment_end_ = kNoBreakpoint;  ///< the breakpoint that ends the current step's segment
  IntegratorStats stats_;
};

}  // namespace acuav
