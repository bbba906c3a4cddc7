// The CVODE wrapper: hover at the exact trim stays at rest (closed form qdd = 0), exceptions of
// the callbacks come back unchanged, CVODE failures name the flag and the time, non-finite
// states stop the run, the exact Jacobian matches central differences and the difference-
// quotient run, acuav's scaled difference quotients match it (derivative) and give its run, and
// discontinuities are handled by breakpoints.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "dynamics_at.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/cvode_jacobian.hpp"
#include "acuav/integration/rk4.hpp"
#include "sim_helpers.hpp"

using namespace acuav;
using Catch::Matchers::Contains;

namespace {
constexpr double kHoverTol = 1e-6;  ///< m and rad, over 10 s

/// Zero joint torques and the trim rotor torques until t_throw, then throws.
struct ThrowingTorque {
  double T = 0.61, t_throw = 0.5;
  VecTau<double> operator()(double t, const VecQ<double>&, const VecQ<double>&) const {
    if (t > t_throw) throw std::domain_error("actuator fault at t > 0.5 s");
    return VecTau<double>(0, 0, -T, T);
  }
};

/// A state-dependent torque (a PD on the tilt), only callable with double: the exact Jacobian
/// must take its dQ/dx by differences.
struct TiltPd {
  VecTau<double> operator()(double, const VecQ<double>& q, const VecQ<double>& qd) const {
    return VecTau<double>(-0.05 * q[kPhi3] - 0.01 * qd[kPhi3], -0.2 * q[kPhi2] - 0.02 * qd[kPhi2], -0.61, 0.61);
  }
};
}  // namespace

static_assert(!std::is_copy_constructible_v<CvodeIntegrator<ConstantTorque>>, "owns C resources");
static_assert(!std::is_move_constructible_v<CvodeIntegrator<ConstantTorque>>, "CVODE holds `this`");

TEST_CASE("Hover at the exact trim: over 10 s the base stays within 1e-6 m and 1e-6 rad of rest (closed form: qdd = 0)",
          "[sim][cvode][hover]") {
  const Model m;
  const HoverTrim trim = hoverTrim(m);
  VecQ<double> q, qd;
  hoverState(trim, q, qd);
  CvodeIntegrator<ConstantTorque> sim(m, ConstantTorque{VecTau<double>(0, 0, trim.T233, trim.T243)});
  Trajectory tr;
  const IntegrationResult r = sim.integrate(0.0, stackState(q, qd), outputTimes(0, 10, 0.01), tr);
  REQUIRE(r.t_final == 10.0);
  double worst = 0;
  for (const VecX& x : tr.x) {
    worst = std::max(worst, x.head<8>().cwiseAbs().maxCoeff());                 // x..phi3
    worst = std::max(worst, x.segment<8>(kNq).cwiseAbs().maxCoeff());           // their rates
    worst = std::max(worst, std::abs(x[kNq + kTheta3] - trim.omega3));
    worst = std::max(worst, std::abs(x[kNq + kTheta4] - trim.omega4));
  }
  INFO("largest deviation from rest " << worst);
  CHECK(worst <= kHoverTol);
  CHECK(tr.x.back()[kTheta4] == Approx(10.0 * trim.omega4).epsilon(1e-9));
}

TEST_CASE("An exception of the actuation comes out of integrate() unchanged, and the integrator stays usable",
          "[sim][cvode][errors]") {
  const Model m;
  const HoverTrim trim = hoverTrim(m);
  VecQ<double> q, qd;
  hoverState(trim, q, qd);
  ThrowingTorque Q{trim.T243, 0.5};
  for (const auto jac : {CvodeJacobian::kDifferenceQuotient, CvodeJacobian::kExact}) {
    CvodeOptions opt;
    opt.jacobian = jac;
    CvodeIntegrator<ThrowingTorque> sim(m, Q, opt);
    if (jac == CvodeJacobian::kExact) useExactJacobian(sim);
    long rows = 0;
    auto count = [&](double, const VecX&) { ++rows; };
    CHECK_THROWS_MATCHES(sim.integrate(0.0, stackState(q, qd), outputTimes(0, 2, 0.1), count),
                         std::domain_error, Catch::Matchers::Message("actuator fault at t > 0.5 s"));
    CHECK(rows >= 1);  // CVODE steps past the output times: the fault may come before row 0.1
    CHECK(sim.stats().steps > 0);
    // Again, on a span without the fault.
    Trajectory tr;
    CHECK_NOTHROW(sim.integrate(0.0, stackState(q, qd), outputTimes(0, 0.4, 0.1), tr));
    CHECK(tr.size() == 5);
  }
}

TEST_CASE("An exception of an event function or of the dynamics comes out of integrate() unchanged", "[sim][cvode][errors]") {
  const Model m;
  CvodeIntegrator<ConstantTorque> sim(m.withLoads(LoadOptions::none()), ConstantTorque{});
  Events ev;
  ev.add("throws", [](double t, const VecQ<double>&, const VecQ<double>&) -> double {
    if (t > 0.1) throw std::logic_error("event function failed");
    return 1.0;
  });
  sim.setEvents(ev);
  auto none = [](double, const VecX&) {};
  CHECK_THROWS_MATCHES(sim.integrate(0.0, VecX::Zero(), outputTimes(0, 1, 0.1), none), std::logic_error,
                       Catch::Matchers::Message("event function failed"));
  sim.setEvents(Events{});
  // Gimbal lock at the initial state: the first RHS call throws inside CVODE.
  VecX x = VecX::Zero();
  x[kPitch] = 1.5707963267948966;
  CHECK_THROWS_AS(sim.integrate(0.0, x, outputTimes(0, 1, 0.01), none), SingularConfigurationError);
}

TEST_CASE("A forced CVODE failure (max_steps 5) throws CvodeError naming CV_TOO_MUCH_WORK and t", "[sim][cvode][errors]") {
  const Model m;
  CvodeOptions opt;
  opt.max_steps = 5;
  CvodeIntegrator<ConstantTorque> sim(m, ConstantTorque{VecTau<double>(0.01, 0.01, -0.6, 0.6)}, opt);
  auto none = [](double, const VecX&) {};
  try {
    sim.integrate(0.0, test::randomState(11u), {0.0, 1.0}, none);
    FAIL("expected CvodeError");
  } catch (const CvodeError& e) {
    const std::string msg = e.what();
    CHECK_THAT(msg, Contains("CV_TOO_MUCH_WORK"));
    CHECK_THAT(msg, Contains("at t = "));
    CHECK(e.flagName() == "CV_TOO_MUCH_WORK");
    CHECK(e.flag() == CV_TOO_MUCH_WORK);
    CHECK(e.time() > 0.0);
    CHECK(e.time() < 1.0);
  }
  CHECK(sim.stats().steps == 5);
}

TEST_CASE("Step budget: a budget of exactly the steps a run takes gives the same rows bit for bit, one step less "
          "stops it with StepBudgetError (counting identity)",
          "[sim][cvode][errors]") {
  const Model m;
  const ConstantTorque Q{VecTau<double>(0.01, 0.01, -0.6, 0.6)};
  const VecX x0 = test::randomState(11u, 0.1);
  const std::vector<double> times = outputTimes(0, 0.5, 0.01);
  auto run = [&](long budget, Trajectory& rows) {
    CvodeOptions opt;
    opt.max_total_steps = budget;
    CvodeIntegrator<ConstantTorque> sim(m, Q, opt);
    try {
      sim.integrate(0.0, x0, times, rows);
    } catch (const StepBudgetError& e) {
      CHECK_THAT(std::string(e.what()), Contains("step budget of " + std::to_string(budget) + " steps exhausted at t = "));
      CHECK(e.budget() == budget);
      CHECK(e.time() == sim.stats().t_reached);
      CHECK(sim.stats().steps == budget);
      return false;
    }
    return true;
  };
  Trajectory full;
  REQUIRE(run(kDefaultMaxTotalSteps, full));
  CvodeIntegrator<ConstantTorque> probe(m, Q);
  const long n = probe.integrate(0.0, x0, times, [](double, const VecX&) {}).stats.steps;
  REQUIRE(n > 50);  // several output intervals need steps: the remainder is set more than once
  Trajectory exact, short_of_one;
  CHECK(run(n, exact));
  REQUIRE(exact.size() == full.size());
  for (std::size_t i = 0; i < full.size(); ++i) CHECK((exact.x[i].array() == full.x[i].array()).all());
  CHECK_FALSE(run(n - 1, short_of_one));
  CHECK(short_of_one.size() < full.size());
}

TEST_CASE("A non-finite state stops the run with NonFiniteStateError naming t and the component, no NaN row is observed",
          "[sim][cvode][errors]") {
  const Model m;
  CvodeIntegrator<ConstantTorque> sim(m, ConstantTorque{});
  VecX x = VecX::Zero();
  x[kNq + kPhi3] = std::numeric_limits<double>::quiet_NaN();
  auto none = [](double, const VecX&) {};
  CHECK_THROWS_WITH(sim.integrate(0.0, x, {0.0, 1.0}, none),
                    Contains("t = 0 s") && Contains("phi3_dot (x[17])"));

  // Torques that blow the state up to infinity: the run stops before a row is non-finite.
  struct Huge {
    VecTau<double> operator()(double t, const VecQ<double>&, const VecQ<double>&) const {
      return VecTau<double>(0, t > 0.05 ? 1e306 : 0.0, 0, 0);
    }
  };
  CvodeIntegrator<Huge> blow(m.withLoads(LoadOptions::none()), Huge{});
  bool all_finite = true;
  auto check_rows = [&](double, const VecX& xi) { all_finite = all_finite && xi.allFinite(); };
  // The RHS refuses the overflowing accelerations at a finite state (a non-finite rate), or
  // the integrator a non-finite state: either way a NonFiniteStateError.
  CHECK_THROWS_AS(blow.integrate(0.0, VecX::Zero(), outputTimes(0, 1, 0.01), check_rows),
                  NonFiniteStateError);
  CHECK(all_finite);
}

TEST_CASE("Exact Jacobian (AutoDiff) equals central differences of the RHS at a generic state and at hover without downwash (derivative)",
          "[sim][jacobian]") {
  const Model m;
  const ConstantTorque Q{VecTau<double>(0.01, 0.02, -0.6, 0.62)};
  auto fd = [&](const LoadOptions& loads, const VecX& x0) {
    CvodeIntegrator<ConstantTorque> sim(m.withLoads(loads), Q);
    MatX J;
    for (int j = 0; j < kNx; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x0[j]));
      VecX xp = x0, xm = x0, fp, fm;
      xp[j] += h;
      xm[j] -= h;
      sim.rhs(0, xp, fp);
      sim.rhs(0, xm, fm);
      J.col(j) = (fp - fm) / (2 * h);
    }
    return J;
  };
  // Generic state, all loads.
  const VecX x1 = test::randomState(99u);
  StateJacobian<ConstantTorque> jac_all(m);
  ConstantTorque Qc = Q;
  const MatX J1 = jac_all(Qc, 0.0, x1);
  CHECK((J1 - fd(LoadOptions::all(), x1)).cwiseAbs().maxCoeff() <= 1e-6 * J1.cwiseAbs().maxCoeff());
  // Hover: many exact zeros. Downwash off, since its fins switch on at zero tilt (a kink).
  LoadOptions nodw;
  nodw.downwash = false;
  const HoverTrim trim = hoverTrim(m.withLoads(nodw));
  VecQ<double> q, qd;
  hoverState(trim, q, qd);
  const VecX x2 = stackState(q, qd);
  StateJacobian<ConstantTorque> jac_h(m.withLoads(nodw));
  const MatX J2 = jac_h(Qc, 0.0, x2);
  CHECK((J2 - fd(nodw, x2)).cwiseAbs().maxCoeff() <= 1e-6 * J2.cwiseAbs().maxCoeff());
}

TEST_CASE("Exact Jacobian of a state-dependent torque (differences of Q) matches central differences of the RHS (derivative)",
          "[sim][jacobian]") {
  const Model m;
  const VecX x = test::randomState(123u);
  TiltPd Q;
  StateJacobian<TiltPd> jac(m);
  static_assert(!StateJacobian<TiltPd>::kActuationDifferentiable, "double-only callable");
  static_assert(StateJacobian<ConstantTorque>::kActuationDifferentiable, "template callable");
  const MatX J = jac(Q, 0.0, x);
  CvodeIntegrator<TiltPd> sim(m, Q);
  MatX F;
  for (int j = 0; j < kNx; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    VecX xp = x, xm = x, fp, fm;
    xp[j] += h;
    xm[j] -= h;
    sim.rhs(0, xp, fp);
    sim.rhs(0, xm, fm);
    F.col(j) = (fp - fm) / (2 * h);
  }
  CHECK((J - F).cwiseAbs().maxCoeff() <= 1e-6 * J.cwiseAbs().maxCoeff());
}

// The exact CVODE Jacobian runs forwardDynamics (the structured solve) in AutoDiff. The dense
// forwardDynamicsDense() fails this check: Eigen's triangular solves skip right-hand-side
// entries whose value is exactly zero, and at hover many are, so their derivatives are lost.
TEST_CASE("forwardDynamics<AutoDiffScalar> at hover matches central differences, although many values are exactly zero there (derivative)",
          "[sim][jacobian]") {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNq, 1>>;
  const Model m;
  LoadOptions nodw;
  nodw.downwash = false;
  const HoverTrim trim = hoverTrim(m.withLoads(nodw));
  VecQ<double> q, qd;
  hoverState(trim, q, qd);
  const VecTau<double> Q(0, 0, trim.T233, trim.T243);
  const ModelTpl<AD> mad = m.cast<AD>();
  VecQ<AD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    qa[i] = AD(q[i], kNq, i);
    qda[i] = AD(qd[i], VecQ<double>::Zero());
  }
  const auto r = acuav::test::forwardDynamicsAt(mad.withLoads(nodw), qa, qda, VecTau<AD>(Q.cast<AD>()));
  double worst = 0;
  for (int j = 0; j < kNq; ++j) {
    VecQ<double> qp = q, qm = q;
    qp[j] += 1e-6;
    qm[j] -= 1e-6;
    const VecQ<double> col = (acuav::test::forwardDynamicsAt(m.withLoads(nodw), qp, qd, Q).qdd - acuav::test::forwardDynamicsAt(m.withLoads(nodw), qm, qd, Q).qdd) / 2e-6;
    for (int i = 0; i < kNq; ++i) worst = std::max(worst, std::abs(r.qdd[i].derivatives()[j] - col[i]));
  }
  INFO("largest |d qdd / d q| error of the AutoDiff solve: " << worst);
  CHECK(worst < 1e-5);
}

namespace {
/// One run with the difference quotients `jacobian` and one with the exact Jacobian, from the
/// same state at rtol 1e-10; checks that the states agree to 1e-7 and returns both counters.
std::pair<IntegratorStats, IntegratorStats> runAgainstExact(CvodeJacobian jacobian) {
  const Model m;
  const VecX x0 = test::randomState(2024u, 0.01);
  const ConstantTorque Q{VecTau<double>(0, 0, -0.61, 0.61)};
  CvodeOptions dq;
  dq.rtol = 1e-10;
  dq.atol = 1e-12;
  dq.jacobian = jacobian;
  CvodeOptions ex = dq;
  ex.jacobian = CvodeJacobian::kExact;
  CvodeIntegrator<ConstantTorque> a(m, Q, dq), b(m, Q, ex);
  useExactJacobian(b);
  Trajectory ta, tb;
  a.integrate(0, x0, outputTimes(0, 1, 0.5), ta);
  b.integrate(0, x0, outputTimes(0, 1, 0.5), tb);
  for (std::size_t i = 0; i < ta.size(); ++i)
    for (int k = 0; k < kNx; ++k) CHECK(ta.x[i][k] == Approx(tb.x[i][k]).margin(1e-7).epsilon(1e-7));
  return {a.stats(), b.stats()};
}
}  // namespace

TEST_CASE("CVODE with the exact Jacobian gives the run with difference quotients, with no RHS calls for Jacobians",
          "[sim][cvode][jacobian]") {
  const auto [dq, ex] = runAgainstExact(CvodeJacobian::kDifferenceQuotient);
  CHECK(dq.rhs_evals_jacobian > 0);
  CHECK(ex.rhs_evals_jacobian == 0);
  CHECK(ex.jacobian_evals > 0);
}

TEST_CASE("CVODE with scaled difference quotients gives the exact-Jacobian run, at kNx RHS calls per Jacobian",
          "[sim][cvode][jacobian]") {
  const auto [sdq, ex] = runAgainstExact(CvodeJacobian::kScaledDifferenceQuotient);
  CHECK(sdq.jacobian_evals > 0);
  CHECK(sdq.rhs_evals_jacobian == kNx * sdq.jacobian_evals);
  CHECK(ex.rhs_evals_jacobian == 0);
}

TEST_CASE("Scaled difference quotients equal the exact (AutoDiff) Jacobian within the forward-difference error "
          "and leave the state unchanged (derivative, an independent formulation)", "[sim][jacobian]") {
  const Model m;
  const ConstantTorque Q{VecTau<double>(0.01, 0.02, -0.6, 0.62)};
  CvodeIntegrator<ConstantTorque> sim(m, Q);
  StateJacobian<ConstantTorque> exact(m);
  ConstantTorque Qc = Q;
  for (unsigned seed : {99u, 7u}) {
    VecX x = test::randomState(seed);
    const VecX x_before = x;
    VecX f0, work;
    sim.rhs(0, x, f0);
    MatX J;
    detail::scaledDifferenceJacobian([&](const VecX& xs, VecX& xd) { sim.rhs(0, xs, xd); }, x, f0, work, J);
    CHECK(x == x_before);
    const MatX Je = exact(Qc, 0.0, x);
    // Forward differences with inc = 1.5e-8 max(|x_j|, 1): truncation inc |f''| / 2 plus
    // rounding eps |f| / inc, about 1e-7 of the largest entry here; 1e-6 bounds it.
    CHECK((J - Je).cwiseAbs().maxCoeff() <= 1e-6 * Je.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("A torque step at a breakpoint: CVODE restarts there and agrees with RK4 that lands on it (independent integrators)",
          "[sim][cvode][rk4]") {
  const Model m;
  struct Step {
    VecTau<double> operator()(double t, const VecQ<double>&, const VecQ<double>&) const {
      return VecTau<double>(t < 0.3 ? 0.0 : 2e-3, t < 0.3 ? 0.0 : -1e-4, -0.61, 0.61);
    }
  };
  const VecX x0 = test::randomState(77u, 0.01);
  CvodeOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  CvodeIntegrator<Step> cv(m, Step{}, opt);
  cv.setBreakpoints({0.3});
  Rk4Integrator<Step> rk(m, Step{}, Rk4Options{2e-4});
  rk.setBreakpoints({0.3});
  Trajectory a, b;
  const IntegrationResult ra = cv.integrate(0, x0, outputTimes(0, 0.6, 0.1), a);
  rk.integrate(0, x0, outputTimes(0, 0.6, 0.1), b);
  CHECK(ra.stats.restarts == 1);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < kNx; ++k)
      CHECK(std::abs(a.x[i][k] - b.x[i][k]) <= 1e-7 * std::max(1.0, std::abs(a.x[i][k])));
}

TEST_CASE("Bad options and requests are rejected with InvalidInputError naming the value", "[sim][cvode][errors]") {
  const Model m;
  CvodeOptions bad;
  bad.rtol = 0;
  CHECK_THROWS_WITH((CvodeIntegrator<ConstantTorque>(m, ConstantTorque{}, bad)), Contains("rtol"));
  bad = CvodeOptions{};
  bad.max_steps = 0;
  CHECK_THROWS_WITH((CvodeIntegrator<ConstantTorque>(m, ConstantTorque{}, bad)), Contains("max_steps"));
  CvodeIntegrator<ConstantTorque> sim(m, ConstantTorque{});
  auto none = [](double, const VecX&) {};
  CHECK_THROWS_WITH(sim.integrate(0.0, VecX::Zero(), {0.5, 0.2}, none), Contains("t_out[1]"));
  CHECK_THROWS_AS(sim.integrate(1.0, VecX::Zero(), {0.5}, none), acuav::InvalidInputError);
}
