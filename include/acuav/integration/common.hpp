/// \file common.hpp
/// \brief What the integrators share (needs Eigen only): the state x = [q; qd] (20), the
///        right-hand side xd = [qd; qdd(q, qd, Q(t, q, qd))], output times, events (roots),
///        statistics, the results and the errors. cvode.hpp and rk4.hpp build on it.
///
/// The actuation is a callable `Q(t, q, qd) -> VecTau<double>` (a torque schedule, or later a
/// controller). The integrators take it as a template parameter, so that the inner loop has no
/// std::function. It must be a pure function of its arguments: CVODE calls it at trial times
/// and states that are later rejected, and not in time order.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/reduced_split.hpp"
#include "acuav/integration/options.hpp"
#include "acuav/state.hpp"

namespace acuav {

constexpr int kNx = 2 * kNq;  ///< state x = [q; qd]
using VecX = Eigen::Matrix<double, kNx, 1>;
using MatX = Eigen::Matrix<double, kNx, kNx>;  ///< d xd / d x

/// Names of the 20 state components: the coordinates of Eq. (2.5), then their rates "x_dot", ...
inline const std::array<std::string, kNx>& stateNames() {
  static const std::array<std::string, kNx> names = [] {
    std::array<std::string, kNx> n;
    for (int i = 0; i < kNq; ++i) {
      n[i] = kCoordNames[i];
      n[kNq + i] = std::string(kCoordNames[i]) + "_dot";
    }
    return n;
  }();
  return names;
}

/// x = [q; qd].
inline VecX stackState(const VecQ<double>& q, const VecQ<double>& qd) {
  VecX x;
  x << q, qd;
  return x;
}

// ---- errors ----------------------------------------------------------------------------------

/// A state component became NaN or infinite, or the rate that the dynamics give at a finite
/// state (ofRate()). The message names t and the component; the integrators throw it before
/// such a state reaches an observer (no NaN rows are written).
class NonFiniteStateError : public IntegrationError {
 public:
  NonFiniteStateError(double t, int component, double value, const std::string& where)
      : NonFiniteStateError(t, component, value, where, false) {}
  /// The rate xd[component] of xd = [qd; qdd] at a finite state is not finite (kNq + i: qdd[i]).
  static NonFiniteStateError ofRate(double t, int component, double value, const std::string& where) {
    return NonFiniteStateError(t, component, value, where, true);
  }
  int component() const { return component_; }  ///< index into x = [q; qd], or xd for rate() (0..19)
  bool rate() const { return rate_; }            ///< the rate xd, not the state x, is not finite
  /// The component's name: stateNames() ("phi2_dot"); for a rate, that of xd ("phi2_ddot").
  std::string componentName() const { return name(component_, rate_); }

 private:
  NonFiniteStateError(double t, int component, double value, const std::string& where, bool rate)
      : IntegrationError(ErrorReason::kNonFiniteState, message(t, component, value, where, rate), t),
        component_(component),
        rate_(rate) {}
  static std::string name(int c, bool rate) {
    if (rate && c >= kNq) return std::string(kCoordNames[static_cast<std::size_t>(c - kNq)]) + "_ddot";
    return stateNames()[static_cast<std::size_t>(rate ? c + kNq : c)];
  }
  static std::string message(double t, int c, double v, const std::string& where, bool rate) {
    std::ostringstream os;
    os.precision(17);
    os << "non-finite state" << (rate ? " rate" : "") << " at t = " << t << " s: " << name(c, rate)
       << (rate ? " (xd[" : " (x[") << c << "]) = " << v << " (" << where
       << "); the run is stopped. The motion has diverged or the step is too large";
    return os.str();
  }
  int component_;
  bool rate_;
};


/// A run used up its step budget (max_total_steps): it stops there with this error.
class StepBudgetError : public IntegrationError {
 public:
  StepBudgetError(long budget, double t)
      : IntegrationError(ErrorReason::kStepBudgetExhausted, message(budget, t), t), budget_(budget) {}
  long budget() const { return budget_; }  ///< the budget [steps]

 private:
  static std::string message(long budget, double t) {
    std::ostringstream os;
    os.precision(17);
    os << "step budget of " << budget << " steps exhausted at t = " << t
       << " s (integrator.max_total_steps); the motion has likely diverged";
    return os.str();
  }
  long budget_;
};

namespace detail {
/// Shortest round-trip-free formatting for messages ("0", "1.2", "1e-08").
inline std::string shortNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
/// Throws NonFiniteStateError for the first non-finite entry of x.
inline void requireFiniteState(double t, const VecX& x, const char* where) {
  for (int i = 0; i < kNx; ++i)
    if (!std::isfinite(x[i])) throw NonFiniteStateError(t, i, x[i], where);
}
/// Throws InvalidInputError unless v is finite (and > 0 when `positive`).
inline void requireOption(double v, const char* name, bool positive) {
  if (!std::isfinite(v) || (positive && !(v > 0))) {
    std::ostringstream os;
    os.precision(17);
    os << name << ": expected a " << (positive ? "positive " : "") << "finite number, got " << v;
    throw InvalidInputError(os.str());
  }
}

/// Throws InvalidInputError unless `budget` (a max_total_steps) is positive.
inline void requireStepBudget(long budget, const char* name) {
  if (budget <= 0)
    throw InvalidInputError(std::string(name) + ": expected a positive count of steps, got " + std::to_string(budget));
}

/// Refuses, before any work, a run of `duration` [s] whose steps are at least `step` [s] long
/// only at the end (RK4's fixed step, CVODE's max_step) and that therefore needs
/// duration / step steps, when that is more than `budget`. The message names `step_name`, the
/// count and the budget.
inline void requireStepCount(double duration, double step, long budget, const std::string& step_name) {
  const double steps = duration / step;
  if (steps <= static_cast<double>(budget)) return;
  std::ostringstream os;
  os.precision(6);
  os << step_name << ": a step of " << step << " s over the run of " << duration << " s makes " << steps
     << " steps, more than the step budget of " << budget
     << " steps (integrator.max_total_steps); choose a larger step or raise the budget";
  throw InvalidInputError(os.str());
}

/// Checks the arguments of integrate(): t0 finite, x0 finite, t_out finite, sorted, >= t0.
inline void validateRequest(double t0, const VecX& x0, const std::vector<double>& t_out) {
  requireOption(t0, "t0", false);
  requireFiniteState(t0, x0, "initial state");
  double prev = t0;
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    if (!std::isfinite(t_out[i]) || t_out[i] < prev) {
      std::ostringstream os;
      os.precision(17);
      os << "t_out[" << i << "]: expected a finite time >= " << prev
         << " (sorted, not before t0), got " << t_out[i];
      throw InvalidInputError(os.str());
    }
    prev = t_out[i];
  }
}
}  // namespace detail

// ---- output times ----------------------------------------------------------------------------

/// t0, t0 + dt, ..., with the last time exactly t_end (the last interval may be shorter).
/// Times are computed as t0 + k dt (no accumulated round-off); a time within 1e-9 dt of t_end
/// is replaced by t_end.
/// \throws InvalidInputError unless t0, t_end are finite, t_end >= t0 and dt > 0.
inline std::vector<double> outputTimes(double t0, double t_end, double dt) {
  detail::requireOption(t0, "t0", false);
  detail::requireOption(t_end, "t_end", false);
  detail::requireOption(dt, "dt_out", true);
  if (t_end < t0) {
    std::ostringstream os;
    os.precision(17);
    os << "t_end: expected a time >= t0 = " << t0 << ", got " << t_end;
    throw InvalidInputError(os.str());
  }
  const double n = std::floor((t_end - t0) / dt + 1e-9);
  if (n > 1e8) throw InvalidInputError("dt_out: more than 1e8 output rows; choose a larger interval");
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(n) + 2);
  for (long k = 0; k <= static_cast<long>(n); ++k) t.push_back(t0 + static_cast<double>(k) * dt);
  if (t_end - t.back() > 1e-9 * dt) t.push_back(t_end);
  else t.back() = t_end;
  return t;
}

// ---- events ----------------------------------------------------------------------------------

/// Root functions g_i(t, q, qd); the run stops at the first zero crossing of any of them
/// (terminal events), and the state at that time is the last output. They are evaluated once
/// or a few times per step, not in the RHS, so a std::function is fine here.
struct Events {
  using Function = std::function<double(double t, const VecQ<double>& q, const VecQ<double>& qd)>;
  struct Root {
    std::string name;   ///< for the messages and the report ("ground", ...)
    Function g;         ///< the root function; the event is g = 0
    int direction = 0;  ///< +1 only rising crossings, -1 only falling, 0 both
  };
  std::vector<Root> roots;

  /// Appends one root function.
  void add(std::string name, Function g, int direction = 0) {
    roots.push_back({std::move(name), std::move(g), direction});
  }
  int count() const { return static_cast<int>(roots.size()); }
  bool empty() const { return roots.empty(); }
  /// Writes count() values into out.
  void evaluate(double t, const VecQ<double>& q, const VecQ<double>& qd, double* out) const {
    for (std::size_t i = 0; i < roots.size(); ++i) out[i] = roots[i].g(t, q, qd);
  }
};

/// Ground: stops when z falls below z_min (g = z - z_min, falling crossings).
inline void addGroundEvent(Events& ev, double z_min) {
  ev.add("ground (z < " + detail::shortNumber(z_min) + " m)",
         [z_min](double, const VecQ<double>& q, const VecQ<double>&) { return q[kZ] - z_min; }, -1);
}

/// Base tilt limit: stops when the angle between u3^(1) and the vertical exceeds max_rad.
/// cos(tilt) = (C01)_33 = cos(phi1') cos(phi2'), Eq. (2.9).
inline void addBaseTiltEvent(Events& ev, double max_rad) {
  const double c = std::cos(max_rad);
  ev.add("base tilt limit (" + detail::shortNumber(max_rad) + " rad)",
         [c](double, const VecQ<double>& q, const VecQ<double>&) {
           return std::cos(q[kRoll]) * std::cos(q[kPitch]) - c;
         }, -1);
}

/// Platform tilt limit: stops when |phi2| (the tilt of B2 relative to B1) exceeds max_rad.
inline void addPlatformTiltEvent(Events& ev, double max_rad) {
  ev.add("platform tilt limit |phi2| (" + detail::shortNumber(max_rad) + " rad)",
         [max_rad](double, const VecQ<double>& q, const VecQ<double>&) {
           return max_rad - std::abs(q[kPhi2]);
         }, -1);
}

namespace detail {
/// The root function of the gimbal-lock check that every integrate() carries after the
/// scenario's events. phi2' (the pitch, x[kXPitch]) is the middle angle of the RFB-321
/// sequence of Eq. (2.9); at cos(phi2') = 0 (+-90 deg) the base angles are singular.
/// reducedDynamics() refuses a state with |cos(phi2')| < kGimbalLockTolerance, but only where
/// it is evaluated, and a step can cross the band between two evaluations. The root function
/// g = sign(c) max(|c| - kGimbalLockTolerance, 0) of c = cos(phi2') is continuous and monotone
/// in c, zero on the band and of the sign of c outside it, so every crossing of +-90 deg is a
/// sign change over the step that crosses it (|c| alone would not change sign), and its root
/// is the band's edge, where the integrator stops.
inline double gimbalLockRootOfPitch(double pitch) {
  using std::cos;
  const double c = cos(pitch);
  if (c > kGimbalLockTolerance) return c - kGimbalLockTolerance;
  if (c < -kGimbalLockTolerance) return c + kGimbalLockTolerance;
  return 0.0;
}
inline double gimbalLockRoot(const VecX& x) { return gimbalLockRootOfPitch(x[kXPitch]); }
constexpr int kGimbalLockDirection = 0;  ///< gimbalLockRoot(): crossings of both signs

/// Where a fixed step from (t0, x0) to (t1, x1), over which gimbalLockRoot() changes sign,
/// enters the gimbal-lock band: phi2' along the cubic Hermite interpolant of its values and
/// rates at both ends, bisected (60 halvings) to the band's edge. The dynamics are not
/// evaluated: they are singular in the band. Returns the time [s] and the pitch there [rad].
inline std::pair<double, double> locateGimbalCrossing(double t0, const VecX& x0, double t1, const VecX& x1) {
  const double dt = t1 - t0;
  const double p0 = x0[kXPitch], p1 = x1[kXPitch], v0 = dt * x0[kXPitchDot], v1 = dt * x1[kXPitchDot];
  auto pitch = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * v0 + (3 * s2 - 2 * s3) * p1 + (s3 - s2) * v1;
  };
  const bool positive = gimbalLockRootOfPitch(p0) > 0;
  double lo = 0, hi = 1;  // g(lo) has the sign of g(0); g(hi) has not (the interpolant ends at p1)
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double g = gimbalLockRootOfPitch(pitch(mid));
    ((positive ? g > 0 : g < 0) ? lo : hi) = mid;
  }
  return {t0 + hi * dt, pitch(hi)};
}

/// The failure at a root of gimbalLockRoot() at time t with pitch `pitch` [rad].
inline SingularConfigurationError gimbalLockError(double t, double pitch) {
  std::ostringstream os;
  os.precision(17);
  os << "singular configuration: gimbal lock of the base at t = " << t << " s: the pitch phi2' = " << pitch
     << " rad reached |cos(phi2')| <= " << shortNumber(kGimbalLockTolerance)
     << " (+-90 deg); the RFB-321 angles of Eq. (2.9) cannot represent this attitude, the run is stopped";
  return SingularConfigurationError(ErrorReason::kGimbalLock, os.str());
}
}  // namespace detail

/// A zero crossing that stopped the run.
struct EventHit {
  double t;          ///< time of the root [s]
  int index;         ///< which root function (index into Events::roots)
  std::string name;  ///< Events::roots[index].name
};

// ---- statistics and result -------------------------------------------------------------------

/// Counters of one integrate() call (CVODE's own counters for CVODE; RK4 counts its own, and
/// leaves the counters of an implicit method at 0).
struct IntegratorStats {
  bool fixed_step = false;           ///< set by RK4: only steps, rhs_evals, root_evals apply
  long steps = 0;                    ///< internal steps taken
  long rhs_evals = 0;                ///< RHS evaluations by the integrator proper
  long rhs_evals_jacobian = 0;       ///< RHS evaluations for difference-quotient Jacobians
  long error_test_failures = 0;      ///< local error test failures
  long jacobian_evals = 0;           ///< Jacobian evaluations (exact or difference quotient)
  long nonlinear_iterations = 0;     ///< Newton (or fixed-point) iterations
  long nonlinear_conv_failures = 0;  ///< nonlinear convergence failures
  long root_evals = 0;               ///< root-function evaluations (the events and the gimbal-lock check)
  long restarts = 0;                 ///< restarts at breakpoints (discontinuities of Q)
  double last_step = 0;              ///< size of the last step [s]
  double t_reached = 0;              ///< time reached [s]
  double wall_seconds = 0;           ///< wall time of integrate() [s]
  long totalRhsEvals() const { return rhs_evals + rhs_evals_jacobian; }
};

/// The outcome of integrate().
struct IntegrationResult {
  double t_final = 0;                ///< the last output time (t_end, or the event time)
  VecX x_final = VecX::Zero();       ///< the state at t_final
  long rows = 0;                     ///< observer calls
  std::optional<EventHit> event;     ///< set when an event stopped the run
  IntegratorStats stats;
};

/// Human-readable statistics on one line: the counters of the integrator that ran (RK4:
/// steps and RHS evaluations; CVODE: also Jacobians, error tests and nonlinear iterations).
inline std::string formatStats(const IntegratorStats& s) {
  std::ostringstream os;
  os << "steps " << s.steps << ", rhs evals " << s.rhs_evals;
  if (!s.fixed_step)
    os << " (+" << s.rhs_evals_jacobian << " for difference-quotient Jacobians), error-test failures "
       << s.error_test_failures << ", Jacobian evals " << s.jacobian_evals << ", nonlinear iterations "
       << s.nonlinear_iterations << " (" << s.nonlinear_conv_failures << " convergence failures)";
  if (s.root_evals) os << ", root evals " << s.root_evals;
  if (s.restarts) os << ", restarts " << s.restarts;
  os.precision(6);
  os << ", last step " << s.last_step << " s, t reached " << s.t_reached << " s";
  return os.str();
}

// ---- trajectories ----------------------------------------------------------------------------

/// An observer that keeps every output row in memory.
struct Trajectory {
  std::vector<double> t;
  std::vector<VecX> x;
  void operator()(double ti, const VecX& xi) {
    t.push_back(ti);
    x.push_back(xi);
  }
  std::size_t size() const { return t.size(); }
};

// ---- the right-hand side ---------------------------------------------------------------------

/// Actuation that ignores time and state: a constant torque vector. Usable with every scalar,
/// so the exact Jacobian sees dQ/dx = 0.
struct ConstantTorque {
  static constexpr bool kDifferentiable = true;  ///< see integration/jacobian.hpp
  VecTau<double> Q = VecTau<double>::Zero();
  template <typename S>
  VecTau<S> operator()(double, const VecQ<S>&, const VecQ<S>&) const { return Q.template cast<S>(); }
};

namespace detail {
/// The time at which the actuation is evaluated inside a segment that ends at a breakpoint
/// `segment_end`: t itself, or the last double before the breakpoint, so that a step that ends
/// exactly on a discontinuity of Q sees its left limit (the value of the segment it belongs to).
inline double actuationTime(double t, double segment_end) {
  return t < segment_end ? t : std::nextafter(segment_end, -std::numeric_limits<double>::infinity());
}

/// Sets `var = value` when it goes out of scope (the integrators' per-run state).
struct ResetOnExit {
  double& var;
  double value;
  ~ResetOnExit() { var = value; }
};

/// The breakpoints of an integrator: sorted, without duplicates.
/// \throws InvalidInputError if a time is not finite.
inline std::vector<double> sortedBreakpoints(std::vector<double> t) {
  for (double b : t)
    if (!std::isfinite(b)) throw InvalidInputError("breakpoints: expected finite times");
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

/// t with 17 significant digits, for messages.
inline std::string formatTime(double t) {
  std::ostringstream os;
  os.precision(17);
  os << t;
  return os.str();
}

/// Forward differences of a right-hand side, J e_j = (f(x + inc_j e_j) - f0) / inc_j with
/// inc_j = sqrt(eps) max(|x_j|, 1) (the increment actually represented by x_j + inc_j): the
/// classical choice with a typical size of 1 for every state (Dennis and Schnabel, Numerical
/// Methods for Unconstrained Optimization, Sec. 5.4), so that no column is left to rounding
/// where x_j is near zero. CvodeJacobian::kScaledDifferenceQuotient; kNx calls of `rhs`.
/// \param rhs  callable (const VecX& x, VecX& xd)
/// \param x    the state; changed during the call, restored on return (also on a throw)
/// \param f0   rhs at x
/// \param work scratch for one right-hand side
template <typename Rhs, typename F0, typename Jac>
void scaledDifferenceJacobian(Rhs&& rhs, VecX& x, const F0& f0, VecX& work, Jac& J) {
  const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
  for (int j = 0; j < kNx; ++j) {
    const double xj = x[j];
    struct Restore {
      double& slot;
      double value;
      ~Restore() { slot = value; }
    } restore{x[j], xj};
    x[j] = xj + srur * std::max(std::abs(xj), 1.0);
    const double inc = x[j] - xj;
    rhs(static_cast<const VecX&>(x), work);
    J.col(j) = (work - f0) / inc;
  }
}

/// An actuation that solves a model's dynamics for its torques (the computed-torque controller)
/// has `ActuationStep step(t, q, qd)`, which returns the torques with that model's split at the
/// same (q, qd) (dynamics/reduced_split.hpp). Others are called as `Q = actuation(t, q, qd)`.
template <typename A, typename = void> struct HasActuationStep : std::false_type {};
template <typename A>
struct HasActuationStep<A, std::void_t<decltype(std::declval<A&>().step(
                               0.0, std::declval<const VecQ<double>&>(), std::declval<const VecQ<double>&>()))>>
    : std::true_type {};

/// The RHS of the first-order system: xd = [qd; qdd]. qdd comes from the reduced path (with
/// the plant's own pass, the same qdd as forwardDynamics(), bit for bit, without the reactions,
/// which the integrators do not use: fewer instructions per call, docs/performance.md). Throws what
/// reducedDynamics() throws (non-finite input, gimbal lock, a mass matrix that is not positive
/// definite), with " at t = ... s" added, except that a non-finite qdd at this finite state is a
/// divergence of the run: NonFiniteStateError::ofRate() naming qdd's component. With an actuation
/// of HasActuationStep whose step's model (with its loads) is the plant, qdd = G Q + h from the
/// actuation's own pass (the same qdd to rounding).
template <typename Actuation>
void evaluateRhs(const Model& model, Actuation& actuation, double t, const VecX& x, VecX& xd,
                 Data& data) {
  const VecQ<double> q = x.head<kNq>();
  const VecQ<double> qd = x.tail<kNq>();
  VecTau<double> Q;
  const ReducedSplit* split = nullptr;
  if constexpr (HasActuationStep<Actuation>::value) {
    const ActuationStep step = actuation.step(t, q, qd);
    Q = step.Q;
    if (step.split && step.model && *step.model == model) split = step.split;
  } else {
    Q = actuation(t, q, qd);
  }
  xd.head<kNq>() = qd;
  try {
    if constexpr (HasActuationStep<Actuation>::value) {
      // The actuation's pass checked q and qd as reducedDynamics() does (gimbal lock, positive
      // definiteness); G Q + h is that qdd to rounding (tests/test_control_structured.cpp).
      if (const ReducedSplit* s = split) {
        requireFinite(Q, "Q");
        VecQ<double> qdd = s->h;
        qdd.noalias() += s->G * Q;
        requireFiniteResult(qdd, "reducedDynamics");
        xd.tail<kNq>() = qdd;
        return;
      }
    }
    xd.tail<kNq>() = reducedDynamicsImpl(model, data, q, qd, Q);
  } catch (const NonFiniteAccelerationError& e) {  // finite x and Q: the motion has diverged
    throw NonFiniteStateError::ofRate(t, kNq + e.index(), e.value(), "the dynamics at a finite state");
  } catch (SingularConfigurationError& e) {  // name the time (the cold path only)
    e.setMessage(std::string(e.what()) + " at t = " + formatTime(t) + " s");
    throw;
  } catch (InvalidInputError& e) {
    e.setMessage(std::string(e.what()) + " at t = " + formatTime(t) + " s");
    throw;
  }
}
}  // namespace detail

}  // namespace acuav
