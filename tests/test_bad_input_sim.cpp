// The bad-input battery at the C++ API, part 3: the integrators. Forced CVODE
// failures (one step allowed, a tiny largest step, an impossible tolerance), NaN in the initial
// state or from the actuation, gimbal lock, and bad options and output times. Each case must end
// in the documented exception type with a message naming the value, the state component or the
// CVODE flag. See test_bad_input_api.cpp for the conventions.
//
// Reference: the \throws clauses of integration/common.hpp, cvode.hpp and rk4.hpp.
#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <vector>

#include "acuav/acuav.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/rk4.hpp"
#include "bad_input_helpers.hpp"

namespace {

using namespace acuav;
using test::BatteryCase;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const test::ExpectedType kArgument = test::expectType<std::invalid_argument>("std::invalid_argument");
const test::ExpectedType kSingular = test::expectType<SingularConfigurationError>("SingularConfigurationError");
const test::ExpectedType kNonFinite = test::expectType<NonFiniteStateError>("NonFiniteStateError");
const test::ExpectedType kCvode = test::expectType<CvodeError>("CvodeError");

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
  CvodeIntegrator<ConstantTorque> sim(Model(), a, LoadOptions(), o);
  sim.integrate(0.0, x0, outputTimes(0.0, 0.1, 0.05), [](double, const VecX& x) {
    if (!x.allFinite()) throw std::logic_error("a NaN state reached the observer");
  });
}

CvodeOptions withSteps(long max_steps, double max_step = 0) {
  CvodeOptions o;
  o.max_steps = max_steps;
  o.max_step = max_step;
  return o;
}

CvodeOptions withTolerances(double rtol, double atol) {
  CvodeOptions o;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

void rk4Run(double step, const VecX& x0, const std::vector<double>& t_out) {
  Rk4Integrator<ConstantTorque> sim(Model(), hoverTorque(), LoadOptions(), Rk4Options{step});
  sim.integrate(0.0, x0, t_out, [](double, const VecX&) {});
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
      {"CVODE: tiny max_step", [=] { cvodeRun(withSteps(200, 1e-9), trim); }, kCvode, {"CV_TOO_MUCH_WORK"}},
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
