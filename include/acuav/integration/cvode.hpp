/// \file cvode.hpp
/// \brief The CVODE integrator (SUNDIALS 6.4) for x = [q; qd] (20). The ONLY header of acuav
///        that includes SUNDIALS (with integration/sundials_kernels.hpp, which it includes);
///        link `acuav::cvode`.
///
/// \code
///   acuav::CvodeOptions opt;                 // BDF, rtol 1e-8, atol 1e-10
///   acuav::CvodeIntegrator sim(model, [](double t, const auto& q, const auto& qd) { ... }, opt);
///   acuav::Trajectory traj;
///   sim.integrate(0.0, x0, acuav::outputTimes(0, 10, 0.01), traj);
/// \endcode
///
/// Ownership: the SUNContext, the state N_Vector, the dense SUNMatrix, the linear solver, the
/// (optional) fixed-point nonlinear solver and the CVODE memory are owned by unique_ptr
/// members, declared so that they are destroyed in the order CVodeFree, SUNNonlinSolFree,
/// SUNLinSolFree, SUNMatDestroy, N_VDestroy, SUNContext_Free. The integrator is neither
/// copyable nor movable (CVODE keeps a pointer to it as user data).
///
/// Kernels: with CvodeOptions::optimized_kernels (the default) the state vector, the matrix
/// and the linear solver use acuav's fixed-size kernels (integration/sundials_kernels.hpp),
/// which repeat SUNDIALS 6.4's formulas in the same order and give the same results bit for
/// bit in a build without FMA contraction; they only remove the cost of Debian's unoptimised
/// libsundials.
///
/// Errors:
///  - An exception thrown by the actuation, the dynamics (e.g. SingularConfigurationError), the
///    Jacobian or an event function never crosses CVODE's C frames: the trampoline stores it,
///    returns -1, and integrate() rethrows the same exception after CVode() returns.
///  - A non-finite state stops the run with NonFiniteStateError (names t and the component).
///  - Every CVODE failure flag becomes a CvodeError naming the flag (e.g. CV_TOO_MUCH_WORK),
///    the time it happened and CVODE's own message (captured; nothing is printed on stderr).
///  - Step budget: a run (one integrate() call, one advance() call) stops with StepBudgetError
///    when its steps reach CvodeOptions::max_total_steps (CVodeSetMaxNumSteps is set to the
///    budget's remainder before each CVode() call when that is below max_steps; the limit
///    only ends a run, it never changes a step). With max_step > 0, integrate() refuses up
///    front a run of more than max_total_steps * max_step seconds.
///  - Gimbal lock: every run carries the root function detail::gimbalLockRoot() after the
///    events (CVODE's rootfinding, on the steps CVODE takes anyway: it changes no step), and a
///    crossing of pitch = +-90 deg stops it with SingularConfigurationError at the root's time.
/// After any of these, stats() still gives the counters up to the failure.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "acuav/integration/common.hpp"
#include "acuav/integration/sundials_kernels.hpp"

namespace acuav {

/// Linear multistep family.
enum class CvodeMethod {
  kBdf,   ///< backward differentiation formulas, orders 1-5 (CV_BDF): the robust default
  kAdams  ///< Adams-Moulton, orders 1-12 (CV_ADAMS): non-stiff problems
};

/// The Newton iteration matrix I - gamma J.
enum class CvodeJacobian {
  kDifferenceQuotient,  ///< CVODE's internal difference quotients (20 extra RHS calls per J)
  /// acuav's forward differences from CVODE's f(t, y), column j with the increment
  /// sqrt(eps) max(|x_j|, 1) (20 extra RHS calls per J). CVODE's own increment falls to
  /// about 1000 |h| uround N ||f||_wrms / ewt_j where x_j is near zero, 1e-14 at atol 1e-10:
  /// those columns are mostly rounding, and the closed-loop scenarios then take more steps
  /// (docs/performance.md, "The Newton matrix of closed-loop runs"). The default of
  /// closed-loop scenarios.
  kScaledDifferenceQuotient,
  /// automatic differentiation through ModelTpl<AutoDiffScalar>: installed by
  /// acuav::useExactJacobian(integrator) of integration/cvode_jacobian.hpp, so that only the
  /// programs that ask for it compile the AutoDiff dynamics
  kExact
};

/// The nonlinear solver of the implicit step.
enum class CvodeNonlinearSolver {
  kNewton,     ///< modified Newton with a dense direct linear solver (default)
  kFixedPoint  ///< functional iteration; no Jacobian (the classical Adams choice)
};

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kBdf;
  double rtol = 1e-8;       ///< relative tolerance (> 0)
  double atol = 1e-10;      ///< absolute tolerance, every component (> 0)
  long max_steps = 500000;  ///< steps allowed per output interval (CVodeSetMaxNumSteps)
  long max_total_steps = kDefaultMaxTotalSteps;  ///< steps allowed over one run (> 0), see above
  double max_step = 0;      ///< largest step [s]; 0: no limit
  double initial_step = 0;  ///< first step [s]; 0: CVODE's estimate
  int max_order = 0;        ///< 0: the method's maximum (5 BDF, 12 Adams)
  CvodeJacobian jacobian = CvodeJacobian::kDifferenceQuotient;
  CvodeNonlinearSolver nonlinear_solver = CvodeNonlinearSolver::kNewton;
  /// acuav's own fixed-size kernels for SUNDIALS' vector operations, dense matrix and dense LU
  /// (same formulas and operation order as SUNDIALS 6.4; false = SUNDIALS' own). With
  /// kFixedPoint only the vector operations apply.
  bool optimized_kernels = true;
};

/// The CVODE options of an IntegratorOptions (method, tolerances, step limits, Jacobian) in
/// closed or open loop (effectiveJacobian()); the other fields keep their defaults.
inline CvodeOptions cvodeOptions(const IntegratorOptions& s, bool closed_loop) {
  CvodeOptions o;
  o.method = s.method == IntegratorMethod::kCvodeAdams ? CvodeMethod::kAdams : CvodeMethod::kBdf;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_steps = s.max_steps;
  o.max_total_steps = s.max_total_steps;
  o.max_step = s.max_step;
  switch (effectiveJacobian(s, closed_loop)) {
    case JacobianMethod::kExact: o.jacobian = CvodeJacobian::kExact; break;
    case JacobianMethod::kScaledDifferenceQuotient: o.jacobian = CvodeJacobian::kScaledDifferenceQuotient; break;
    default: o.jacobian = CvodeJacobian::kDifferenceQuotient; break;
  }
  return o;
}

namespace detail {
/// CVODE's name of a return flag ("CV_TOO_MUCH_WORK"). CVodeGetReturnFlagName() returns
/// malloc'ed memory (SUNDIALS documentation); it is freed here, or LeakSanitizer reports it.
inline std::string cvodeFlagName(int flag) {
  char* p = CVodeGetReturnFlagName(flag);
  std::string s = p ? p : "CV_UNKNOWN";
  std::free(p);
  return s;
}

struct SunContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct SunMatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SunLinSolDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct SunNonlinSolDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

/// The exact Jacobian of a CvodeIntegrator, behind an interface so that cvode.hpp does not
/// instantiate the AutoDiff dynamics: integration/cvode_jacobian.hpp implements it. Called once
/// per Jacobian evaluation (not in the RHS), so the virtual call costs nothing measurable.
template <typename Actuation>
class CvodeJacobianBase {
 public:
  virtual ~CvodeJacobianBase() = default;
  /// J = d xd / d x at (t, x).
  virtual void compute(Actuation& actuation, double t, const VecX& x, MatX& J) = 0;
};
}  // namespace detail

/// CVODE on xd = [qd; qdd(q, qd, Q(t, q, qd))].
/// \tparam Actuation callable `VecTau<double>(double t, const VecQ<double>& q, const VecQ<double>& qd)`;
///         a pure function of its arguments (see integration/common.hpp).
template <typename Actuation>
class CvodeIntegrator {
 public:
  /// Sets up CVODE once; integrate() may then be called any number of times.
  /// \throws InvalidParameterError naming the parameter for an invalid model;
  ///         InvalidInputError on bad options; CvodeError if SUNDIALS refuses a setting.
  CvodeIntegrator(const Model& model, Actuation actuation, const CvodeOptions& opts = {})
      : model_(model), actuation_(std::move(actuation)), opts_(opts) {
    detail::requireOption(opts.rtol, "rtol", true);
    detail::requireOption(opts.atol, "atol", true);
    detail::requireOption(opts.max_step, "max_step", false);
    detail::requireOption(opts.initial_step, "initial_step", false);
    if (opts.max_steps <= 0)
      throw InvalidInputError("max_steps: expected a positive count, got " +
                                  std::to_string(opts.max_steps));
    detail::requireStepBudget(opts.max_total_steps, "max_total_steps");
    if (opts.max_step < 0 || opts.initial_step < 0)
      throw InvalidInputError("max_step, initial_step: expected >= 0 (0 = default)");
    if (opts.max_order < 0)
      throw InvalidInputError("max_order: expected >= 0, got " + std::to_string(opts.max_order));

    SUNContext ctx = nullptr;
    if (SUNContext_Create(nullptr, &ctx) != 0 || !ctx)
      throw CvodeError("CVODE: SUNContext_Create failed", 0.0, -1, "SUNContext_Create");
    ctx_.reset(ctx);
    y_.reset(N_VNew_Serial(kNx, ctx));
    if (!y_) throw CvodeError("CVODE: N_VNew_Serial failed", 0.0, -1, "N_VNew_Serial");
    // Before CVodeInit and the solvers: their N_VClone()s copy the ops table, kernels included.
    if (opts.optimized_kernels) detail::sundials_kernels::installVectorKernels<kNx>(y_.get());
    N_VConst(0.0, y_.get());
    mem_.reset(CVodeCreate(opts.method == CvodeMethod::kBdf ? CV_BDF : CV_ADAMS, ctx));
    if (!mem_) throw CvodeError("CVODE: CVodeCreate failed", 0.0, -1, "CVodeCreate");
    check(CVodeSetErrHandlerFn(mem_.get(), &CvodeIntegrator::errorHandler, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem_.get(), &CvodeIntegrator::rhsTrampoline, 0.0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(mem_.get(), this), "CVodeSetUserData");
    check(CVodeSStolerances(mem_.get(), opts.rtol, opts.atol), "CVodeSStolerances");
    limitSteps(opts.max_steps);
    if (opts.max_step > 0) check(CVodeSetMaxStep(mem_.get(), opts.max_step), "CVodeSetMaxStep");
    if (opts.initial_step > 0) check(CVodeSetInitStep(mem_.get(), opts.initial_step), "CVodeSetInitStep");
    if (opts.max_order > 0) check(CVodeSetMaxOrd(mem_.get(), opts.max_order), "CVodeSetMaxOrd");
    if (opts.nonlinear_solver == CvodeNonlinearSolver::kNewton) {
      A_.reset(SUNDenseMatrix(kNx, kNx, ctx));
      if (!A_) throw CvodeError("CVODE: SUNDenseMatrix failed", 0.0, -1, "SUNDenseMatrix");
      if (opts.optimized_kernels) {
        // Before CVodeSetLinearSolver: CVODE's saved Jacobian is a SUNMatClone() of A_.
        detail::sundials_kernels::installMatrixKernels<kNx>(A_.get());
        ls_.reset(detail::sundials_kernels::newDenseLu<kNx>(ctx));
        if (!ls_) throw CvodeError("CVODE: creating the dense LU failed", 0.0, -1, "newDenseLu");
      } else {
        ls_.reset(SUNLinSol_Dense(y_.get(), A_.get(), ctx));
        if (!ls_) throw CvodeError("CVODE: SUNLinSol_Dense failed", 0.0, -1, "SUNLinSol_Dense");
      }
      check(CVodeSetLinearSolver(mem_.get(), ls_.get(), A_.get()), "CVodeSetLinearSolver");
      if (opts.jacobian == CvodeJacobian::kScaledDifferenceQuotient)
        check(CVodeSetJacFn(mem_.get(), &CvodeIntegrator::scaledDqTrampoline), "CVodeSetJacFn");
    } else {
      nls_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx));
      if (!nls_) throw CvodeError("CVODE: SUNNonlinSol_FixedPoint failed", 0.0, -1, "SUNNonlinSol_FixedPoint");
      check(CVodeSetNonlinearSolver(mem_.get(), nls_.get()), "CVodeSetNonlinearSolver");
    }
  }

  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  CvodeIntegrator(CvodeIntegrator&&) = delete;
  CvodeIntegrator& operator=(CvodeIntegrator&&) = delete;

  /// Installs an exact Jacobian for the Newton iteration (and sets options().jacobian to
  /// kExact). Use acuav::useExactJacobian(integrator) (integration/cvode_jacobian.hpp), which
  /// passes the AutoDiff one.
  /// \throws InvalidInputError with the fixed-point solver (it uses no Jacobian) or null.
  void setExactJacobian(std::unique_ptr<detail::CvodeJacobianBase<Actuation>> jacobian) {
    if (!jacobian) throw InvalidInputError("setExactJacobian: null Jacobian");
    if (!ls_)
      throw InvalidInputError("jacobian: the fixed-point nonlinear solver uses no Jacobian");
    check(CVodeSetJacFn(mem_.get(), &CvodeIntegrator::jacobianTrampoline), "CVodeSetJacFn");
    jacobian_ = std::move(jacobian);
    opts_.jacobian = CvodeJacobian::kExact;
  }

  /// Terminal events (root functions); an empty set switches them off.
  void setEvents(Events events) { events_ = std::move(events); }
  /// Times where Q(t) is discontinuous (steps) or has kinks. CVODE stops exactly there and
  /// restarts (CVodeReInit), instead of stepping across with failed error tests; a step that
  /// ends on a breakpoint evaluates Q at the last double before it (its left limit).
  void setBreakpoints(std::vector<double> t) {
    breakpoints_ = detail::sortedBreakpoints(std::move(t));
  }

  /// Integrates from (t0, x0) and calls `observer(t, x)` at every time of `t_out` (sorted,
  /// >= t0; t_out[i] == t0 gives x0). Stops early at the first event; the state at the event
  /// is then the last observer call. The RHS is never evaluated beyond t_out.back().
  /// \throws InvalidInputError for bad arguments, NonFiniteStateError, CvodeError, and
  ///         every exception of the actuation, the dynamics, the events and the observer.
  template <typename Observer>
  IntegrationResult integrate(double t0, const VecX& x0, const std::vector<double>& t_out,
                              Observer&& observer) {
    wall0_ = std::chrono::steady_clock::now();
    detail::validateRequest(t0, x0, t_out);
    requireJacobian();
    stepping_ = false;  // integrate() reinitialises CVODE: a stepping run ends here
    const detail::ResetOnExit reset{segment_end_, kNoBreakpoint};  // also when a callback throws
    IntegrationResult res;
    totals_ = IntegratorStats{};
    stats_ = IntegratorStats{};
    stats_.t_reached = t0;
    res.t_final = t0;
    res.x_final = x0;
    pending_ = nullptr;
    last_message_.clear();
    warnings_.clear();
    t_cur_ = t0;
    if (t_out.empty()) return res;

    const double t_final = t_out.back();
    if (opts_.max_step > 0) detail::requireStepCount(t_final - t0, opts_.max_step, opts_.max_total_steps, "max_step");
    Eigen::Map<VecX>(N_VGetArrayPointer(y_.get())) = x0;
    check(CVodeReInit(mem_.get(), t0, y_.get()), "CVodeReInit");
    const int nroots = initRoots(events_.count());

    auto bp = std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t0);
    while (bp != breakpoints_.end() && *bp - t0 <= 1e-12 * std::max(1.0, std::abs(t0))) ++bp;
    double stop_set = std::numeric_limits<double>::quiet_NaN();
    std::size_t i = 0;
    for (; i < t_out.size() && t_out[i] == t0; ++i) emit(res, observer, t0, x0);

    bool fresh = true;  // no step since the last (re)initialisation
    auto tooClose = [](double a, double b) { return b - a <= 1e-12 * std::max(1.0, std::abs(a)); };
    for (; i < t_out.size(); ++i) {
      const double tout = t_out[i];
      if (fresh && tooClose(t_cur_, tout)) {  // CVODE cannot start a step this short (CV_TOO_CLOSE)
        emit(res, observer, tout, Eigen::Map<const VecX>(N_VGetArrayPointer(y_.get())));
        continue;
      }
      for (;;) {
        const bool at_bp = bp != breakpoints_.end() && *bp < t_final && !tooClose(*bp, t_final);
        const double stop = at_bp ? *bp : t_final;
        if (!(stop == stop_set)) {
          check(CVodeSetStopTime(mem_.get(), stop), "CVodeSetStopTime");
          stop_set = stop;
        }
        double t = t_cur_;
        segment_end_ = at_bp ? stop : kNoBreakpoint;
        const long left = remainingBudget(totals_.steps);
        if (left <= 0) {  // only an output CVODE has already stepped past (interpolated) is left
          double tn = t_cur_;
          CVodeGetCurrentTime(mem_.get(), &tn);
          if (std::min(tout, stop) > tn) failBudget();
        }
        limitSteps(std::min(opts_.max_steps, std::max(left, 1L)));
        const int flag = CVode(mem_.get(), std::min(tout, stop), y_.get(), &t, CV_NORMAL);
        t_cur_ = t;
        fresh = false;
        if (pending_) fail();                  // an exception of a callback
        if (flag == CV_TOO_MUCH_WORK && remainingBudget(totals_.steps) <= 0) failBudget();
        if (flag < 0) fail(flag, tout);      // a CVODE failure
        const VecX x = Eigen::Map<const VecX>(N_VGetArrayPointer(y_.get()));
        guard([&] { detail::requireFiniteState(t, x, "CVODE output"); });
        if (flag == CV_ROOT_RETURN) {
          std::vector<int> found(static_cast<std::size_t>(nroots), 0);
          CVodeGetRootInfo(mem_.get(), found.data());
          if (found.back() != 0) failGimbalLock(t, x);
          const int n_events = nroots - 1;  // a root of the events: one of the first nroots - 1
          int which = 0;
          while (which < n_events && found[static_cast<std::size_t>(which)] == 0) ++which;
          if (which == n_events) which = 0;
          res.event = EventHit{t, which, events_.roots[static_cast<std::size_t>(which)].name};
          emit(res, observer, t, x);
          finish(res);
          return res;
        }
        if (at_bp && (flag == CV_TSTOP_RETURN || t >= stop)) {  // a discontinuity of Q: restart there
          addCounters(totals_);
          ++totals_.restarts;
          check(CVodeReInit(mem_.get(), t, y_.get()), "CVodeReInit");
          stop_set = std::numeric_limits<double>::quiet_NaN();
          fresh = true;
          while (bp != breakpoints_.end() && !(*bp > t && !tooClose(t, *bp))) ++bp;
          if (t < tout && !tooClose(t, tout)) continue;
        }
        emit(res, observer, tout, x);
        break;
      }
    }
    finish(res);
    return res;
  }

  // ---- stepping (Simulator): one solver run over many calls ----------------------------------

  /// Starts a stepping run at (t0, x0): CVODE is (re)initialised there and the counters are
  /// reset. Then advance() moves the same solver run forward; integrate() starts its own run.
  /// \throws InvalidInputError if t0 or x0 is not finite.
  void start(double t0, const VecX& x0) {
    detail::requireOption(t0, "t0", false);
    detail::requireFiniteState(t0, x0, "initial state");
    requireJacobian();
    totals_ = IntegratorStats{};
    stats_ = IntegratorStats{};
    stats_.t_reached = t0;
    pending_ = nullptr;
    last_message_.clear();
    warnings_.clear();
    segment_end_ = kNoBreakpoint;
    t_cur_ = t0;
    Eigen::Map<VecX>(N_VGetArrayPointer(y_.get())) = x0;
    check(CVodeReInit(mem_.get(), t0, y_.get()), "CVodeReInit");
    initRoots(0);  // no events in a stepping run; the gimbal-lock check
    stepping_ = true;
  }

  /// Reinitialises CVODE at its current time and state (order 1, a new first step), e.g. after
  /// the actuation jumped; counted in stats().restarts.
  void restart() {
    requireStepping("restart");
    addCounters(totals_);
    ++totals_.restarts;
    check(CVodeReInit(mem_.get(), t_cur_, y_.get()), "CVodeReInit");
    collect();
  }

  /// Advances the stepping run to t_target (> currentTime()) and returns the state there.
  /// CVODE keeps its history (order, step size) between calls.
  ///  - stop_at_target = true: a stop time (CVodeSetStopTime) makes CVODE land on t_target
  ///    without evaluating the RHS beyond it (for an actuation that may jump there and
  ///    continue without restart()); the shorter last steps cost steps.
  ///  - false: CVODE steps past t_target and interpolates the state there (CV_NORMAL), so the
  ///    RHS may be evaluated beyond t_target; call restart() before the next advance() if the
  ///    actuation changes at t_target (the restart is then from the interpolated state).
  /// stats() accumulates over the run since start(). The step budget (max_total_steps) is per
  /// call.
  /// \throws Error (kInvalidCall) before start(); InvalidInputError unless t_target is finite
  ///         and later than currentTime(); what integrate() throws. After a throw, call start()
  ///         again.
  const Eigen::Map<const VecX> advance(double t_target, bool stop_at_target) {
    requireStepping("advance");
    wall0_ = std::chrono::steady_clock::now();
    if (!std::isfinite(t_target) || !(t_target > t_cur_)) {
      std::ostringstream os;
      os.precision(17);
      os << "advance: expected a finite time after t = " << t_cur_ << " s, got " << t_target;
      throw InvalidInputError(os.str());
    }
    pending_ = nullptr;
    last_message_.clear();
    stepping_ = false;  // until the step succeeded
    // SUNDIALS 6.4 has no CVodeClearStopTime: "no stop time" is the largest double.
    check(CVodeSetStopTime(mem_.get(), stop_at_target ? t_target : std::numeric_limits<double>::max()),
          "CVodeSetStopTime");
    double t = t_cur_;
    limitSteps(std::min(opts_.max_steps, opts_.max_total_steps));
    const int flag = CVode(mem_.get(), t_target, y_.get(), &t, CV_NORMAL);
    t_cur_ = t;
    if (pending_) fail();
    if (flag == CV_TOO_MUCH_WORK && opts_.max_total_steps <= opts_.max_steps) failBudget();
    if (flag < 0) fail(flag, t_target);
    const Eigen::Map<const VecX> x(N_VGetArrayPointer(y_.get()));
    guard([&] { detail::requireFiniteState(t, x, "CVODE output"); });
    if (flag == CV_ROOT_RETURN) failGimbalLock(t, x);  // the only root of a stepping run
    collect();
    stepping_ = true;
    return x;
  }

  /// Counters of the last integrate() call (also after it threw).
  const IntegratorStats& stats() const { return stats_; }
  /// CVODE's time when integrate() last returned or threw [s].
  double currentTime() const { return t_cur_; }
  /// CVODE's warnings of the last run (e.g. "t + h = t"), captured instead of printed.
  const std::vector<std::string>& warnings() const { return warnings_; }

  const Model& model() const { return model_; }
  const CvodeOptions& options() const { return opts_; }
  Actuation& actuation() { return actuation_; }
  const Actuation& actuation() const { return actuation_; }

  /// The RHS as CVODE sees it (for tests and for comparisons with other integrators).
  void rhs(double t, const VecX& x, VecX& xd) { evaluate(t, x, xd); }

 private:
  // ---- C callbacks: nothing may propagate out of them ---------------------------------------
  static int rhsTrampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      self->x_ = Eigen::Map<const VecX>(N_VGetArrayPointer(y));
      self->evaluate(t, self->x_, self->xd_);
      Eigen::Map<VecX>(N_VGetArrayPointer(ydot)) = self->xd_;
      return 0;
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }

  /// CvodeJacobian::kScaledDifferenceQuotient (detail::scaledDifferenceJacobian); fy is CVODE's
  /// f(t, y).
  static int scaledDqTrampoline(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                                N_Vector, N_Vector, N_Vector) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      self->x_ = Eigen::Map<const VecX>(N_VGetArrayPointer(y));
      Eigen::Map<MatX> jac(SUNDenseMatrix_Data(J));  // column-major, ld = rows
      detail::scaledDifferenceJacobian([self, t](const VecX& x, VecX& xd) { self->evaluate(t, x, xd); },
                                       self->x_, Eigen::Map<const VecX>(N_VGetArrayPointer(fy)), self->xd_, jac);
      return 0;
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }

  static int jacobianTrampoline(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user,
                                N_Vector, N_Vector, N_Vector) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      self->x_ = Eigen::Map<const VecX>(N_VGetArrayPointer(y));
      detail::requireFiniteState(t, self->x_, "Jacobian argument");
      self->jacobian_->compute(self->actuation_, detail::actuationTime(t, self->segment_end_), self->x_,
                               self->jac_);
      Eigen::Map<MatX>(SUNDenseMatrix_Data(J)) = self->jac_;  // column-major, ld = rows
      return 0;
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }

  static int rootTrampoline(sunrealtype t, N_Vector y, sunrealtype* g, void* user) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      self->x_ = Eigen::Map<const VecX>(N_VGetArrayPointer(y));
      detail::requireFiniteState(t, self->x_, "event argument");
      if (self->active_events_) {
        const VecQ<double> q = self->x_.template head<kNq>(), qd = self->x_.template tail<kNq>();
        self->events_.evaluate(t, q, qd, g);
      }
      g[self->active_events_] = detail::gimbalLockRoot(self->x_);
      return 0;
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }

  static void errorHandler(int code, const char* module, const char* function, char* msg,
                           void* user) noexcept {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      std::string text = std::string(module ? module : "CVODE") + "::" + (function ? function : "") +
                         ": " + (msg ? msg : "");
      if (code == CV_WARNING) {
        if (self->warnings_.size() < 20) self->warnings_.push_back(std::move(text));
      } else {
        self->last_message_ = std::move(text);
      }
    } catch (...) {
      // Out of memory while formatting a message: drop the message, never throw into C.
    }
  }

  // ---- helpers ------------------------------------------------------------------------------
  void requireJacobian() const {
    if (opts_.jacobian == CvodeJacobian::kExact && !jacobian_ && ls_)
      throw Error(ErrorReason::kInvalidCall,
          "jacobian: CvodeJacobian::kExact needs the AutoDiff Jacobian: include "
          "acuav/integration/cvode_jacobian.hpp and call acuav::useExactJacobian(integrator) "
          "before integrating");
  }

  void requireStepping(const char* who) const {
    if (!stepping_)
      throw Error(ErrorReason::kInvalidCall, std::string(who) +
                             ": no stepping run (call start() first, and again after a failure)");
  }

  void evaluate(double t, const VecX& x, VecX& xd) {
    detail::requireFiniteState(t, x, "RHS argument");
    detail::evaluateRhs(model_, actuation_, detail::actuationTime(t, segment_end_), x, xd, data_);
  }

  /// CVodeRootInit with `n_events` of the events, then the gimbal-lock check; returns the count.
  int initRoots(int n_events) {
    active_events_ = n_events;
    const int n = n_events + 1;
    check(CVodeRootInit(mem_.get(), n, &CvodeIntegrator::rootTrampoline), "CVodeRootInit");
    std::vector<int> dir(static_cast<std::size_t>(n), detail::kGimbalLockDirection);
    for (int i = 0; i < n_events; ++i) dir[static_cast<std::size_t>(i)] = events_.roots[static_cast<std::size_t>(i)].direction;
    check(CVodeSetRootDirection(mem_.get(), dir.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(mem_.get()), "CVodeSetNoInactiveRootWarn");
    return n;
  }

  /// CVodeSetMaxNumSteps(n), when n differs from the value set.
  void limitSteps(long n) {
    if (n == max_steps_set_) return;
    check(CVodeSetMaxNumSteps(mem_.get(), n), "CVodeSetMaxNumSteps");
    max_steps_set_ = n;
  }

  /// The steps left in the budget of an integrate() run, with `done` steps before the last
  /// CVodeReInit.
  long remainingBudget(long done) const {
    long v = 0;
    CVodeGetNumSteps(mem_.get(), &v);
    return opts_.max_total_steps - done - v;
  }

  [[noreturn]] void failBudget() {
    collect();
    throw StepBudgetError(opts_.max_total_steps, t_cur_);
  }

  [[noreturn]] void failGimbalLock(double t, const VecX& x) {
    collect();
    throw detail::gimbalLockError(t, x[kXPitch]);
  }

  template <typename Observer>
  void emit(IntegrationResult& res, Observer& observer, double t, const VecX& x) {
    res.t_final = t;
    res.x_final = x;
    ++res.rows;
    guard([&] { observer(t, x); });  // an observer's exception propagates (C++ frames only)
  }

  void check(int flag, const char* function) {
    if (flag < 0) {
      std::ostringstream os;
      os.precision(17);
      os << "CVODE: " << function << " failed with " << detail::cvodeFlagName(flag) << " (" << flag
         << ") at t = " << t_cur_ << " s";
      if (!last_message_.empty()) os << ": " << last_message_;
      throw CvodeError(os.str(), t_cur_, flag, detail::cvodeFlagName(flag));
    }
  }

  /// Runs f; on an exception, records the statistics first and rethrows.
  template <typename F>
  void guard(F&& f) {
    try {
      f();
    } catch (...) {
      collect();
      throw;
    }
  }

  [[noreturn]] void fail() {
    collect();
    std::exception_ptr e = pending_;
    pending_ = nullptr;
    std::rethrow_exception(e);
  }

  [[noreturn]] void fail(int flag, double tout) {
    collect();
    const std::string name = detail::cvodeFlagName(flag);
    std::ostringstream os;
    os.precision(17);
    os << "CVODE failed with " << name << " (" << flag << ") at t = " << t_cur_
       << " s while integrating towards t = " << tout << " s";
    if (flag == CV_TOO_MUCH_WORK)
      os << " (more than max_steps = " << opts_.max_steps << " steps in one output interval)";
    if (!last_message_.empty()) os << ": " << last_message_;
    throw CvodeError(os.str(), t_cur_, flag, name);
  }

  /// Adds CVODE's counters (reset by every CVodeReInit) to `s`.
  void addCounters(IntegratorStats& s) const {
    long v = 0;
    void* m = mem_.get();
    if (CVodeGetNumSteps(m, &v) == CV_SUCCESS) s.steps += v;
    if (CVodeGetNumRhsEvals(m, &v) == CV_SUCCESS) s.rhs_evals += v;
    if (CVodeGetNumErrTestFails(m, &v) == CV_SUCCESS) s.error_test_failures += v;
    if (CVodeGetNumNonlinSolvIters(m, &v) == CV_SUCCESS) s.nonlinear_iterations += v;
    if (CVodeGetNumNonlinSolvConvFails(m, &v) == CV_SUCCESS) s.nonlinear_conv_failures += v;
    if (ls_) {
      if (CVodeGetNumJacEvals(m, &v) == CV_SUCCESS) s.jacobian_evals += v;
      if (CVodeGetNumLinRhsEvals(m, &v) == CV_SUCCESS) s.rhs_evals_jacobian += v;  // CVODE's DQ
      if (opts_.jacobian == CvodeJacobian::kScaledDifferenceQuotient && CVodeGetNumJacEvals(m, &v) == CV_SUCCESS)
        s.rhs_evals_jacobian += kNx * v;  // scaledDqTrampoline()
    }
    if (CVodeGetNumGEvals(m, &v) == CV_SUCCESS) s.root_evals += v;
  }

  void collect() {
    segment_end_ = kNoBreakpoint;
    stats_ = totals_;
    addCounters(stats_);
    double h = 0;
    if (CVodeGetLastStep(mem_.get(), &h) == CV_SUCCESS) stats_.last_step = h;
    stats_.t_reached = t_cur_;
    stats_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }

  void finish(IntegrationResult& res) {
    collect();
    res.stats = stats_;
  }

  // ---- data ---------------------------------------------------------------------------------
  Model model_;
  Actuation actuation_;
  CvodeOptions opts_;
  Events events_;
  std::vector<double> breakpoints_;
  Data data_;                                            ///< RHS scratch (allocation-free RHS)
  std::unique_ptr<detail::CvodeJacobianBase<Actuation>> jacobian_;  ///< setExactJacobian()
  VecX x_ = VecX::Zero(), xd_ = VecX::Zero();           ///< RHS argument and result copies
  MatX jac_ = MatX::Zero();
  std::exception_ptr pending_;          ///< an exception caught in a C callback
  std::string last_message_;            ///< CVODE's last error message
  std::vector<std::string> warnings_;   ///< CVODE's warnings (at most 20)
  double t_cur_ = 0;
  bool stepping_ = false;  ///< a stepping run (start()/advance()) is active
  int active_events_ = 0;  ///< events_ roots in the current run (0 in a stepping run)
  long max_steps_set_ = 0; ///< the value of CVodeSetMaxNumSteps (limitSteps())
  static constexpr double kNoBreakpoint = std::numeric_limits<double>::infinity();
  double segment_end_ = kNoBreakpoint;  ///< breakpoint ending the current segment (left limits of Q)
  std::chrono::steady_clock::time_point wall0_;  ///< start of the current integrate()
  IntegratorStats totals_, stats_;
  // SUNDIALS objects, destroyed in reverse order: mem_, nls_, ls_, A_, y_, ctx_. CVODE's
  // clones of y_ and A_ (destroyed by CVodeFree) and ls_ keep pointers to the kernel functions
  // only (static code, no state), so the order does not depend on optimized_kernels; ls_'s
  // free operation (DenseLu<kNx>::free or SUNDIALS') releases its own content.
  std::unique_ptr<std::remove_pointer_t<SUNContext>, detail::SunContextDeleter> ctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, detail::NVectorDeleter> y_;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, detail::SunMatrixDeleter> A_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, detail::SunLinSolDeleter> ls_;
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, detail::SunNonlinSolDeleter> nls_;
  std::unique_ptr<void, detail::CvodeMemDeleter> mem_;
};

}  // namespace acuav
