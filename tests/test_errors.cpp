// The error hierarchy (errors.hpp): every exception type of the library is an acuav::Error with
// the documented base and reason(); the failures of the library's own entry points carry the
// reason of their cause; a divergence of a stepping run is an IntegrationError; and the sweep's
// failure categories come from the type and the reason, not from the message.
//
// Reference: the table of include/acuav/errors.hpp and docs/api.md ("Errors"), the \throws
// clauses of the functions called, and, for the divergence, the direct call of the same
// dynamics at the same state (a non-finite qdd there) against the stepping path.
#include <catch2/catch.hpp>

#include <cmath>
#include <exception>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "acuav/acuav.hpp"
#include "dynamics_at.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/integration/rk4.hpp"
#include "acuav/integration/simulator.hpp"
#include "acuav/io/input_file.hpp"
#include "acuav/io/json_reader.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "acuav/scenario/run.hpp"
#include "acuav/scenario/sweep.hpp"

using namespace acuav;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

/// The exception that `f` throws (a failure of the test if it throws none).
template <typename F> std::exception_ptr thrownBy(F&& f) {
  try {
    f();
  } catch (...) {
    return std::current_exception();
  }
  FAIL("no exception");
  return nullptr;
}

/// The reason of the acuav::Error in `p`; a failure of the test for any other exception.
ErrorReason reasonIn(const std::exception_ptr& p) {
  try {
    std::rethrow_exception(p);
  } catch (const Error& e) {
    return e.reason();
  } catch (const std::exception& e) {
    FAIL("not an acuav::Error: " << e.what());
  }
  return ErrorReason::kExternal;
}

/// True when the exception in `p` is (or derives from) T.
template <typename T> bool holds(const std::exception_ptr& p) {
  try {
    std::rethrow_exception(p);
  } catch (const T&) {
    return true;
  } catch (...) {
  }
  return false;
}

/// The rates of the hover trim (the rotor speeds; everything else at rest).
VecQ<double> hoverRates() { return hoverInitialState(Model()).tail<kNq>(); }

constexpr double kHalfPi = 1.5707963267948966;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// A torque that overflows qdd at any finite state: |Tc22| / J of the platform > DBL_MAX.
constexpr double kOverflowingTorque = 1e306;

}  // namespace

TEST_CASE("Every exception type derives from acuav::Error, a std::runtime_error, with the documented bases "
          "(identity: the table of errors.hpp)",
          "[errors]") {
  STATIC_REQUIRE(std::is_base_of_v<std::runtime_error, Error>);
  STATIC_REQUIRE(std::is_base_of_v<Error, InvalidInputError>);
  STATIC_REQUIRE(std::is_base_of_v<InvalidInputError, InvalidParameterError>);
  STATIC_REQUIRE(std::is_base_of_v<InvalidInputError, io::ScenarioError>);
  STATIC_REQUIRE(std::is_base_of_v<InvalidInputError, io::detail::JsonTextError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, SingularConfigurationError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, IntegrationError>);
  STATIC_REQUIRE(std::is_base_of_v<IntegrationError, NonFiniteStateError>);
  STATIC_REQUIRE(std::is_base_of_v<IntegrationError, StepBudgetError>);
  STATIC_REQUIRE(std::is_base_of_v<IntegrationError, CvodeError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, stewart::ForwardKinematicsError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, IoError>);
  STATIC_REQUIRE(std::is_base_of_v<IoError, io::detail::InputFileError>);
  STATIC_REQUIRE(std::is_base_of_v<Error, ScenarioRunError>);
  // Bad input is an acuav::Error, not a std::invalid_argument: callers catch InvalidInputError.
  STATIC_REQUIRE_FALSE(std::is_base_of_v<std::invalid_argument, InvalidParameterError>);

  // The reason each constructor gives.
  CHECK(InvalidInputError("x").reason() == ErrorReason::kInvalidInput);
  CHECK(InvalidParameterError("x").reason() == ErrorReason::kInvalidParameter);
  CHECK(io::ScenarioError("x").reason() == ErrorReason::kInvalidInput);
  CHECK(SingularConfigurationError("x").reason() == ErrorReason::kSingularConfiguration);
  CHECK(SingularConfigurationError(ErrorReason::kGimbalLock, "x").reason() == ErrorReason::kGimbalLock);
  CHECK(IntegrationError("x", 1.0).reason() == ErrorReason::kSolverFailure);
  CHECK(NonFiniteStateError(1.0, 3, kNaN, "x").reason() == ErrorReason::kNonFiniteState);
  CHECK(StepBudgetError(10, 1.0).reason() == ErrorReason::kStepBudgetExhausted);
  CHECK(IoError("x").reason() == ErrorReason::kFileError);
  CHECK(io::detail::InputFileError(true, "x").reason() == ErrorReason::kFileError);
}

TEST_CASE("The reason names are distinct snake-case words (the strings of Python's Error.reason)", "[errors]") {
  std::set<std::string> names;
  for (int r = 0; r <= static_cast<int>(ErrorReason::kExternal); ++r) {
    const std::string n = errorReasonName(static_cast<ErrorReason>(r));
    CHECK(n != "unknown");
    CHECK(n.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string::npos);
    names.insert(n);
  }
  CHECK(names.size() == static_cast<std::size_t>(ErrorReason::kExternal) + 1);
  CHECK(std::string(errorReasonName(ErrorReason::kGimbalLock)) == "gimbal_lock");
}

TEST_CASE("CvodeError keeps its flag through a catch of acuav::Error (CVODE's CV_TOO_MUCH_WORK for max_steps 5)",
          "[errors][cvode]") {
  CvodeOptions opt;
  opt.max_steps = 5;
  CvodeIntegrator<ConstantTorque> sim(Model(), ConstantTorque{VecTau<double>(0.01, 0.01, -0.6, 0.6)}, opt);
  VecX x = VecX::Zero();
  x.tail<kNq>() = hoverRates();
  try {
    sim.integrate(0.0, x, {0.0, 1.0}, [](double, const VecX&) {});
    FAIL("expected a CvodeError");
  } catch (const Error& e) {
    CHECK(e.reason() == ErrorReason::kSolverFailure);
    const auto* c = dynamic_cast<const CvodeError*>(&e);
    REQUIRE(c != nullptr);
    CHECK(c->flag() == CV_TOO_MUCH_WORK);
    CHECK(c->flagName() == "CV_TOO_MUCH_WORK");
    CHECK(c->time() > 0.0);
  }
}

TEST_CASE("The library's failures carry their reasons (the \\throws clauses of the entry points)", "[errors]") {
  const Model m;
  const VecQ<double> z = VecQ<double>::Zero();
  const VecTau<double> Z = VecTau<double>::Zero();

  SECTION("invalid parameter, invalid input") {
    const auto p = thrownBy([&] { (void)m.with([](ModelParameters& q) { q.m1 = -1; }); });
    CHECK(holds<InvalidParameterError>(p));
    CHECK(reasonIn(p) == ErrorReason::kInvalidParameter);
    VecQ<double> q = z;
    q[kPhi2] = kNaN;
    const auto n = thrownBy([&] { acuav::test::forwardDynamicsAt(m, q, hoverRates(), Z); });
    CHECK(holds<InvalidInputError>(n));
    CHECK(reasonIn(n) == ErrorReason::kInvalidInput);
  }
  SECTION("gimbal lock: cos(phi2') = 0, where the angles of Eq. (2.9) are singular") {
    VecQ<double> q = z;
    q[kPitch] = kHalfPi;
    const auto p = thrownBy([&] { acuav::test::forwardDynamicsAt(m, q, hoverRates(), Z); });
    CHECK(holds<SingularConfigurationError>(p));
    CHECK(reasonIn(p) == ErrorReason::kGimbalLock);
  }
  SECTION("a direct call whose qdd overflows: a SingularConfigurationError (kNonFiniteResult)") {
    const auto p = thrownBy([&] { acuav::test::forwardDynamicsAt(m, z, hoverRates(), VecTau<double>(0, kOverflowingTorque, 0, 0)); });
    CHECK(holds<SingularConfigurationError>(p));
    CHECK_FALSE(holds<IntegrationError>(p));
    CHECK(reasonIn(p) == ErrorReason::kNonFiniteResult);
  }
  SECTION("Stewart forward kinematics: lengths beyond the reachable range are infeasible") {
    const stewart::Geometry g = stewart::Geometry::fromModel(m);
    const auto p = thrownBy([&] { stewart::forwardKinematics(g, Eigen::Vector3d(g.lengthRange()(1) + 0.01, 0.15, 0.15)); });
    CHECK(holds<stewart::ForwardKinematicsError>(p));
    CHECK(reasonIn(p) == ErrorReason::kInfeasible);
  }
  SECTION("a scenario file that is not JSON, a parameter file that does not exist") {
    const auto s = thrownBy([] { io::parseScenarioText("{", "bad.json"); });
    CHECK(holds<io::ScenarioError>(s));
    CHECK(reasonIn(s) == ErrorReason::kInvalidInput);
    const auto f = thrownBy([] { io::loadModel("/nonexistent/params.json"); });
    CHECK(holds<InvalidParameterError>(f));
  }
  SECTION("ScenarioRunError has the reason of its cause; kExternal for a foreign exception") {
    const IntegratorStats st;
    CHECK(ScenarioRunError(std::make_exception_ptr(CvodeError("c", 1, -1, "CV_TOO_MUCH_WORK")), "c", st).reason() ==
          ErrorReason::kSolverFailure);
    CHECK(ScenarioRunError(std::make_exception_ptr(std::logic_error("user")), "user", st).reason() ==
          ErrorReason::kExternal);
  }
}

TEST_CASE("setMessage() adds context and keeps the type and the reason: the RK4 stage at gimbal lock names t",
          "[errors]") {
  Rk4Integrator<ConstantTorque> rk4(Model(), ConstantTorque{});
  VecX x = VecX::Zero();
  x[kXPitch] = kHalfPi;
  x.tail<kNq>() = hoverRates();
  try {
    rk4.step(0.25, x, 1e-3);
    FAIL("expected a SingularConfigurationError");
  } catch (const SingularConfigurationError& e) {
    CHECK(e.reason() == ErrorReason::kGimbalLock);
    CHECK_THAT(std::string(e.what()), Contains("gimbal lock") && Contains(" at t = 0.25 s"));
  }
  InvalidParameterError e("parameter 'm1': bad");
  e.setMessage("prefix: " + std::string(e.what()));
  CHECK(std::string(e.what()) == "prefix: parameter 'm1': bad");
  CHECK(e.reason() == ErrorReason::kInvalidParameter);
}

TEST_CASE("A divergence is an IntegrationError: the qdd that a direct call refuses as non-finite stops RK4, CVODE "
          "and the Simulator with NonFiniteStateError (reference: the direct call at the same state)",
          "[errors][divergence]") {
  const Model m;
  const VecTau<double> huge(0, kOverflowingTorque, 0, 0);
  VecX x0 = VecX::Zero();
  x0.tail<kNq>() = hoverRates();
  // The reference: forwardDynamics at x0 with these torques gives no finite qdd.
  REQUIRE(reasonIn(thrownBy([&] { acuav::test::forwardDynamicsAt(m, x0.head<kNq>().eval(), x0.tail<kNq>().eval(), huge); })) ==
          ErrorReason::kNonFiniteResult);

  SECTION("RK4 step") {
    Rk4Integrator<ConstantTorque> rk4(m, ConstantTorque{huge});
    VecX x = x0;
    try {
      rk4.step(0.0, x, 1e-3);
      FAIL("expected a NonFiniteStateError");
    } catch (const IntegrationError& e) {
      CHECK(e.reason() == ErrorReason::kNonFiniteState);
      const auto* n = dynamic_cast<const NonFiniteStateError*>(&e);
      REQUIRE(n != nullptr);
      CHECK(n->rate());  // the state x0 is finite; the rate the dynamics give there is not
      CHECK(n->component() >= kNq);
      CHECK_THAT(n->componentName(), Contains("_ddot"));
      CHECK_THAT(std::string(e.what()), StartsWith("non-finite state rate at t = 0 s: "));
    }
  }
  SECTION("CVODE integrate") {
    CvodeIntegrator<ConstantTorque> cv(m, ConstantTorque{huge});
    CHECK_THROWS_AS(cv.integrate(0.0, x0, {0.0, 0.1}, [](double, const VecX&) {}), NonFiniteStateError);
  }
  SECTION("Simulator step, RK4 and CVODE; the state stays at the last good one") {
    for (const IntegratorMethod method : {IntegratorMethod::kRk4, IntegratorMethod::kCvodeBdf}) {
      SimulatorOptions o;
      o.integrator.method = method;
      Simulator sim(m, x0.head<kNq>(), x0.tail<kNq>(), o);
      sim.setTorques(huge);
      CHECK_THROWS_AS(sim.step(0.01), IntegrationError);
      CHECK(sim.x() == x0);
    }
  }
  SECTION("a run that grows until the state itself overflows (large torque, large RK4 step)") {
    Rk4Integrator<ConstantTorque> rk4(m, ConstantTorque{VecTau<double>(1e6, 0, 0, 0)}, Rk4Options{0.05});
    const auto p = thrownBy([&] { rk4.integrate(0.0, VecX::Zero(), outputTimes(0, 100, 0.05), [](double, const VecX&) {}); });
    CHECK(holds<NonFiniteStateError>(p));
  }
}

TEST_CASE("The sweep's failure categories come from the type and the reason, not the message", "[errors][sweep]") {
  const auto reason = [](const auto& e, double t_reached) {  // e of its own type: no slicing
    return failureReason(std::make_exception_ptr(e), e.what(), t_reached);
  };
  CHECK(failureReason(std::make_exception_ptr(CvodeError("CVODE failed", 0.5, -1, "CV_TOO_MUCH_WORK")), "w", 0.25) ==
        "CVODE CV_TOO_MUCH_WORK at t = 0.25 s");
  CHECK(failureReason(std::make_exception_ptr(NonFiniteStateError(0.125, kXPitch, kNaN, "x")), "w", 0.25) ==
        "non-finite phi2p at t = 0.125 s");
  CHECK(failureReason(std::make_exception_ptr(NonFiniteStateError::ofRate(0.125, kNq + kPhi2, kNaN, "x")), "w", 0.25) ==
        "non-finite phi2_ddot at t = 0.125 s");
  // The reason decides, whatever the text says.
  CHECK(reason(SingularConfigurationError(ErrorReason::kGimbalLock, "pitch +-90 deg"), 1) == "gimbal lock at t = 1 s");
  CHECK(reason(SingularConfigurationError("no gimbal lock here"), 1) == "singular configuration at t = 1 s");
  CHECK(reason(SingularConfigurationError(ErrorReason::kNonFiniteResult, "x"), 1) == "singular configuration at t = 1 s");
  // Others keep their message.
  CHECK(reason(StepBudgetError(7, 0.5), 0.5) == StepBudgetError(7, 0.5).what());
  CHECK(reason(std::runtime_error("an observer failed"), 0.5) == "an observer failed");
}

TEST_CASE("A sweep run's summary names the failure of a real run: gimbal lock, a divergence, a CVODE flag",
          "[errors][sweep]") {
  Scenario s;
  s.name = "errors";
  s.t0 = 0;
  s.t_end = 0.1;
  s.dt_out = 0.01;
  s.qd0 = hoverRates();
  s.integrator.method = IntegratorMethod::kRk4;

  SECTION("the pitch crosses +90 deg (a root of the gimbal-lock check)") {
    s.q0[kPitch] = 1.5;
    s.qd0[kPitch] = 10;  // at pi/2 after about 7 ms
    const RunSummary r = summarizeRun(s);
    CHECK(r.status == RunSummary::Status::kFailed);
    CHECK_THAT(r.reason, StartsWith("gimbal lock at t = "));
  }
  SECTION("torques that overflow qdd from the first stage") {
    s.torques.channel[1].offset = kOverflowingTorque;
    const RunSummary r = summarizeRun(s);
    CHECK(r.status == RunSummary::Status::kFailed);
    CHECK_THAT(r.reason, StartsWith("non-finite ") && Contains("_ddot at t = 0 s"));
  }
  SECTION("CVODE with max_steps 1") {
    s.integrator.method = IntegratorMethod::kCvodeBdf;
    s.integrator.max_steps = 1;
    s.torques.channel[0].offset = 0.01;
    const RunSummary r = summarizeRun(s);
    CHECK(r.status == RunSummary::Status::kFailed);
    CHECK_THAT(r.reason, StartsWith("CVODE CV_TOO_MUCH_WORK at t = "));
  }
}
