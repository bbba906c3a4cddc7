// The bad-input battery at the C++ API, part 3: the integrators. Forced CVODE
// failures (one step allowed, a small largest step, an impossible tolerance), NaN in the initial
// state or from the actuation, gimbal lock, step counts beyond the step budget (refused up
// front) and runs that exhaust it, and bad options and output times. Each case must end
// in the documented exception type with a message naming the value, the state component or the
// CVODE flag. See test_bad_input_api.cpp for the conventions.
//
// Reference: the \throws clauses of integration/common.hpp, cvode.hpp, rk4.hpp, simulator.hpp
// and validateScenario() (scenario/run.hpp); the step counts are duration / step.
#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <vector>

#include "acuav/acuav.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/rk4.hpp"
#include "acuav/integration/simulator.hpp"
#include "acuav/scenario/run.hpp"
#include "bad_input_helpers.hpp"

namespace {

using namespace acuav;
using test::BatteryCase;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const test::ExpectedType kArgument = test::expectType<InvalidInputError>("InvalidInputError");
const test::ExpectedType kSingular = test::expectType<SingularConfigurationError>("SingularConfigurationError");
const test::ExpectedType kNonFinite = test::expectType<NonFiniteStateError>("NonFiniteStateError");
const test::ExpectedType kCvode = test::expectType<CvodeError>("CvodeError");
const test::ExpectedType kBudget = test::expectType<StepBudgetError>("StepBudgetError");

VecX hoverX() {
  VecQ<double> qd = VecQ<double>::Zero();
  qd[kTheta3] = -627.79;
  qd[kTheta4] = 627.79;
  return stackState(VecQ<double>::Zero(), qd);
}

ConstantTorque hoverTorque() {
  const HoverTrim t = hoverTrim(Model());
  return ConstantTorque{VecTau<double>(0, 0, t.T233, t.T243)};
}

/// 0.1 s with CVODE from x0 with the given options and torques.
void cvodeRun(const CvodeOptions& o, const ConstantTorque& a, const VecX& x0 = hoverX()) {
  CvodeIntegrator<ConstantTorque> sim(Model(), a, o);
  sim.integrate(0.0, x0, outputTimes(0.0, 0.1, 0.05), [](double, const VecX& x) {
    if (!x.allFinite()) throw std::logic_error("a NaN state reached the observer");
  });
}

CvodeOptions withSteps(long max_steps, double max_step = 0, long max_total_steps = kDefaultMaxTotalSteps) {
  CvodeOptions o;
  o.max_steps = max_steps;
  o.max_step = max_step;
  o.max_total_steps = max_total_steps;
  return o;
}

CvodeOptions withTolerances(double rtol, double atol) {
  CvodeOptions o;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

void rk4Run(double step, const VecX& x0, const std::vector<double>& t_out, long max_total_steps = kDefaultMaxTotalSteps) {
  Rk4Integrator<ConstantTorque> sim(Model(), hoverTorque(), Rk4Options{step, max_total_steps});
  sim.integrate(0.0, x0, t_out, [](double, const VecX&) {});
}

/// One Simulator::step(dt) from hover with RK4 substeps of at most rk4_step.
void simulatorStep(double rk4_step, double dt) {
  SimulatorOptions o;
  o.integrator.method = IntegratorMethod::kRk4;
  o.integrator.rk4_step = rk4_step;
  Simulator sim(Model(), hoverX().head<kNq>(), hoverX().tail<kNq>(), o);
  sim.setTorques(hoverTorque().Q);
  sim.step(dt);
}

/// validateScenario() of 1 s from hover (rows every 10 ms) with `kind` and its step setting
/// (RK4: rk4_step; CVODE: max_step).
void validateWith(IntegratorMethod kind, double step) {
  Scenario s;
  s.name = "budget";
  s.t_end = 1.0;
  s.dt_out = 0.01;
  s.q0 = hoverX().head<kNq>();
  s.qd0 = hoverX().tail<kNq>();
  s.integrator.method = kind;
  (kind == IntegratorMethod::kRk4 ? s.integrator.rk4_step : s.integrator.max_step) = step;
  validateScenario(s);
}

VecX hoverWith(int component, double v) {
  VecX x = hoverX();
  x[component] = v;
  return x;
}

}  // namespace

TEST_CASE("Bad-input battery, API: integrators (forced CVODE failures, NaN, bad options)",
          "[errors][battery][sim]") {
  const ConstantTorque trim = hoverTorque();
  std::vector<BatteryCase> c = {
      {"CVODE: max_steps 1", [=] { cvodeRun(withSteps(1), trim); }, kCvode, {"CV_TOO_MUCH_WORK", "t = "}},
      {"CVODE: small max_step", [=] { cvodeRun(withSteps(200, 1e-5), trim); }, kCvode, {"CV_TOO_MUCH_WORK"}},
      // 0.1 s / 1e-9 s = 1e8 steps, beyond the default budget of kDefaultMaxTotalSteps: refused up front.
      {"CVODE: max_step 1e-9 (1e8 steps)", [=] { cvodeRun(withSteps(200, 1e-9), trim); }, kArgument,
       {"max_step", "makes 1e+08 steps", "step budget of " + std::to_string(kDefaultMaxTotalSteps) + " steps"}},
      {"CVODE: zero max_total_steps", [=] { cvodeRun(withSteps(500000, 0, 0), trim); }, kArgument, {"max_total_steps"}},
      // CVODE's first step is far below the first output time (0.05 s) and each next is at most
      // 10 times longer: 2 steps do not reach it.
      {"CVODE: a step budget of 2 steps", [=] { cvodeRun(withSteps(500000, 0, 2), trim); }, kBudget,
       {"step budget of 2 steps exhausted at t = "}},
      {"CVODE: impossible tolerance", [=] { cvodeRun(withTolerances(1e-300, 1e-300), trim); }, kCvode, {"CV_"}},
      {"CVODE: NaN in the initial state", [=] { cvodeRun(CvodeOptions(), trim, hoverWith(kNq + kZ, kNaN)); },
       kNonFinite, {"z_dot", "initial state"}},
      {"CVODE: Inf in the initial state", [=] { cvodeRun(CvodeOptions(), trim, hoverWith(kPhi2, -kInf)); },
       kNonFinite, {"phi2", "initial state"}},
      {"CVODE: a NaN torque from the actuation",
       [] { cvodeRun(CvodeOptions(), ConstantTorque{VecTau<double>(0, kNaN, 0, 0)}); }, kArgument, {"Q[1]"}},
      {"CVODE: an Inf torque from the actuation",
       [] { cvodeRun(CvodeOptions(), ConstantTorque{VecTau<double>(0, 0, 0, kInf)}); }, kArgument, {"Q[3]"}},
      {"CVODE: gimbal lock in the initial state", [=] { cvodeRun(CvodeOptions(), trim, hoverWith(kPitch, 1.5707963267948966)); },
       kSingular, {"gimbal lock"}},
      {"CVODE: negative rtol", [=] { cvodeRun(withTolerances(-1, 1e-10), trim); }, kArgument, {"rtol"}},
      {"CVODE: NaN atol", [=] { cvodeRun(withTolerances(1e-8, kNaN), trim); }, kArgument, {"atol"}},
      {"CVODE: zero max_steps", [=] { cvodeRun(withSteps(0), trim); }, kArgument, {"max_steps"}},
      {"CVODE: negative max_step", [=] { cvodeRun(withSteps(500, -1), trim); }, kArgument, {"max_step"}},
      {"RK4: zero step", [] { rk4Run(0.0, hoverX(), {0.0}); }, kArgument, {"rk4 step"}},
      {"RK4: NaN step", [] { rk4Run(kNaN, hoverX(), {0.0}); }, kArgument, {"rk4 step"}},
      // 0.02 s / 1e-300 s = 2e298 steps: refused before the first step (it would never end).
      {"RK4: step 1e-300", [] { rk4Run(1e-300, hoverX(), {0.0, 0.02}); }, kArgument,
       {"rk4 step", "makes 2e+298 steps", "step budget"}},
      {"RK4: zero max_total_steps", [] { rk4Run(1e-3, hoverX(), {0.0}, 0); }, kArgument, {"max_total_steps"}},
      // 100 grid steps fit a budget of 120; the 66 rows off the grid (every 1.5 ms) add steps.
      {"RK4: a step budget of 120 steps", [] { rk4Run(1e-3, hoverX(), outputTimes(0, 0.1, 0.0015), 120); }, kBudget,
       {"step budget of 120 steps exhausted at t = "}},
      {"Simulator: RK4 step(0.01) with rk4_step 1e-300", [] { simulatorStep(1e-300, 0.01); }, kArgument,
       {"rk4_step", "makes 1e+298 steps"}},
      {"validateScenario: rk4_step 1e-300 over 1 s", [] { validateWith(IntegratorMethod::kRk4, 1e-300); }, kArgument,
       {"integrator.rk4_step", "makes 1e+300 steps", "integrator.max_total_steps"}},
      {"validateScenario: CVODE max_step 1e-300 over 1 s", [] { validateWith(IntegratorMethod::kCvodeBdf, 1e-300); }, kArgument,
       {"integrator.max_step", "makes 1e+300 steps"}},
      {"RK4: Inf in the initial state", [] { rk4Run(1e-3, hoverWith(kTheta4, kInf), {0.0, 0.01}); }, kNonFinite,
       {"theta4", "initial state"}},
      {"RK4: unsorted output times", [] { rk4Run(1e-3, hoverX(), {0.0, 0.02, 0.01}); }, kArgument, {"t_out[2]"}},
      {"RK4: NaN output time", [] { rk4Run(1e-3, hoverX(), {0.0, kNaN}); }, kArgument, {"t_out[1]"}},
      {"outputTimes: negative t_end", [] { outputTimes(0, -1, 0.1); }, kArgument, {"t_end"}},
      {"outputTimes: NaN t_end", [] { outputTimes(0, kNaN, 0.1); }, kArgument, {"t_end"}},
      {"outputTimes: zero dt_out", [] { outputTimes(0, 1, 0); }, kArgument, {"dt_out"}},
      {"outputTimes: negative dt_out", [] { outputTimes(0, 1, -0.1); }, kArgument, {"dt_out"}},
      {"outputTimes: Inf dt_out", [] { outputTimes(0, 1, kInf); }, kArgument, {"dt_out"}},
      {"outputTimes: NaN t0", [] { outputTimes(kNaN, 1, 0.1); }, kArgument, {"t0"}},
  };
  const std::size_t passed = test::checkBattery(c, "bad-input battery (API: integrators)");
  CHECK(passed == c.size());
}
