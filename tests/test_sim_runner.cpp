// The library's runner (scenario/run.hpp) and the one scenario loader (io/scenario_json.hpp).
// Each test names its reference:
//  - metrics from a sampling grid of the integration: the same maxima for any output interval
//    (CVODE in normal mode takes the same steps whatever the output times: bit-identical; RK4
//    cuts a step at each output time: to 0.1 %);
//  - integrator.max_step of a closed-loop file reaches CVODE (CVodeSetMaxStep: no step longer);
//  - one row per output time, at exactly the times of outputTimes();
//  - a setting the chosen integrator does not read is rejected with its name;
//  - integrator.jacobian reaches CVODE: the counters (20 RHS per difference-quotient Jacobian)
//    and the same maxima within the tolerances with either Newton matrix;
//  - the controller's own model: "controller.params" equal to the plant's gives the same run as
//    no "controller.params" (identity), and controllerModel() is that model.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/run.hpp"

using Catch::Matchers::Contains;

namespace {

std::string scenarioPath(const std::string& stem) {
  return std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/" + stem + ".json";
}

nlohmann::json scenarioJson(const std::string& stem) {
  return acuav::io::parseScenarioText(acuav::io::detail::readScenarioFile(scenarioPath(stem)), stem);
}

acuav::Scenario fromJson(const nlohmann::json& j) { return acuav::io::scenarioFromJson(j, "test.json", "."); }

void requireSameMaxima(const acuav::ClosedLoopMetrics& a, const acuav::ClosedLoopMetrics& b, double rel) {
  for (const char* k : {"x_max", "y_max", "z_max", "yaw_max_deg", "pitch_max_deg", "roll_max_deg", "phi2_max_deg",
                        "T1c3_max", "Tc22_max", "T233_max", "T243_max", "x_rms", "z_rms", "point_final"}) {
    INFO(k << ": " << a.at(k) << " vs " << b.at(k));
    CHECK(std::abs(a.at(k) - b.at(k)) <= rel * std::abs(b.at(k)) + 1e-300);
  }
}

}  // namespace

TEST_CASE("runScenario: the metrics come from the integration, not the rows: dt_out 0.01 and 1 give the "
          "same maxima (CVODE bit-identical, RK4 within 0.1 %)", "[sim][runner][control]") {
  acuav::Scenario fine = acuav::io::loadScenario(scenarioPath("mission"));
  acuav::Scenario coarse = fine;
  coarse.dt_out = 1.0;
  const acuav::ScenarioResult a = acuav::runScenario(fine), b = acuav::runScenario(coarse);
  CHECK(a.integration.rows == 1501);
  CHECK(b.integration.rows == 16);
  requireSameMaxima(a.metrics, b.metrics, 0.0);
  CHECK(a.metrics.at("pitch_max_deg") > 8);  // the manoeuvre itself, not a row near hover
  CHECK(a.integration.stats.steps == b.integration.stats.steps);

  acuav::Scenario rk = acuav::io::loadScenario(scenarioPath("altitude_yaw"));
  rk.integrator.method = acuav::IntegratorMethod::kRk4;
  rk.integrator.rk4_step = 2e-3;
  rk.t_end = 3.0;
  acuav::Scenario rk_coarse = rk;
  rk_coarse.dt_out = 0.7;  // not a multiple of the step: each output time cuts a step
  const acuav::ScenarioResult c = acuav::runScenario(rk), d = acuav::runScenario(rk_coarse);
  CHECK(c.metrics_dt == Approx(0.01).epsilon(1e-12));
  requireSameMaxima(c.metrics, d.metrics, 1e-3);
}

TEST_CASE("runScenario: a closed-loop file's integrator.max_step reaches CVODE (no step longer, "
          "CVodeSetMaxStep)", "[sim][runner][control]") {
  nlohmann::json j = scenarioJson("altitude_yaw");
  j["time"]["t_end"] = 1.0;
  const acuav::ScenarioResult free_steps = acuav::runScenario(fromJson(j));
  j["integrator"]["max_step"] = 2e-3;
  const acuav::Scenario limited = fromJson(j);
  REQUIRE(limited.integrator.max_step == 2e-3);
  const acuav::ScenarioResult r = acuav::runScenario(limited);
  CHECK(r.integration.stats.steps >= 500);  // 1 s / 2 ms
  CHECK(r.integration.stats.last_step <= 2e-3);
  CHECK(free_steps.integration.stats.steps < r.integration.stats.steps);
}

TEST_CASE("runScenario: one row per output time, at the times of outputTimes(), with the controller's "
          "output in closed loop and the schedule's torques in open loop", "[sim][runner]") {
  for (const char* stem : {"open_loop", "xy"}) {
    INFO(stem);
    acuav::Scenario s = acuav::io::loadScenario(scenarioPath(stem));
    s.t_end = 0.5;
    s.dt_out = 0.03;
    std::vector<double> t;
    bool torques_match = true;
    const acuav::ScenarioResult r = acuav::runScenario(s, [&](const acuav::ScenarioRow& row) {
      t.push_back(row.t);
      if (row.control) torques_match = torques_match && row.Q == row.control->Q;
      else torques_match = torques_match && row.Q == s.torques.at(row.t);
    });
    CHECK(t == acuav::outputTimes(0, 0.5, 0.03));
    CHECK(r.integration.rows == static_cast<long>(t.size()));
    CHECK(torques_match);
    CHECK(r.integration.t_final == 0.5);
  }
}

TEST_CASE("Scenario loader: a setting the chosen integrator does not read is rejected with its name",
          "[io][runner]") {
  nlohmann::json rk = scenarioJson("open_loop");
  rk["integrator"] = {{"method", "rk4"}, {"rtol", 1e-6}};
  CHECK_THROWS_WITH(fromJson(rk), Contains("field 'integrator.rtol'") && Contains("only for the CVODE"));
  nlohmann::json cv = scenarioJson("open_loop");
  cv["integrator"]["rk4_step"] = 1e-3;
  CHECK_THROWS_WITH(fromJson(cv), Contains("field 'integrator.rk4_step'") && Contains("only for \"rk4\""));
  nlohmann::json cl = scenarioJson("xy");
  cl["integrator"]["jacobian"] = "exact";
  CHECK_THROWS_WITH(fromJson(cl), Contains("field 'integrator.jacobian'") && Contains("closed loop"));
  CHECK_THROWS_AS(fromJson(cl), acuav::io::ScenarioError);
}

TEST_CASE("integrator.jacobian: the file's choice reaches CVODE, and unset, closed loop takes the scaled "
          "difference quotients (20 RHS per Jacobian) and open loop CVODE's (identity of the counters)",
          "[io][runner][jacobian]") {
  using acuav::JacobianMethod;
  nlohmann::json cl = scenarioJson("altitude_yaw");
  cl["time"]["t_end"] = 1.0;
  const acuav::Scenario closed = fromJson(cl);
  CHECK(closed.integrator.jacobian == JacobianMethod::kAuto);
  CHECK(acuav::effectiveJacobian(closed.integrator, true) == JacobianMethod::kScaledDifferenceQuotient);
  CHECK(acuav::effectiveJacobian(closed.integrator, false) == JacobianMethod::kDifferenceQuotient);
  const acuav::ScenarioResult a = acuav::runScenario(closed);
  // Every Jacobian of acuav's difference quotients costs exactly kNx right-hand sides.
  CHECK(a.integration.stats.jacobian_evals > 0);
  CHECK(a.integration.stats.rhs_evals_jacobian == acuav::kNx * a.integration.stats.jacobian_evals);
  cl["integrator"]["jacobian"] = "difference-quotient";
  const acuav::Scenario cvode_dq = fromJson(cl);
  CHECK(cvode_dq.integrator.jacobian == JacobianMethod::kDifferenceQuotient);
  const acuav::ScenarioResult b = acuav::runScenario(cvode_dq);
  CHECK(b.integration.stats.jacobian_evals > 0);
  CHECK(b.integration.stats.rhs_evals_jacobian == acuav::kNx * b.integration.stats.jacobian_evals);
  // Another Newton matrix, the same solution within the tolerances (rtol 1e-8, atol 1e-10): the
  // rotor torques and speeds to 1e-6 relative; the tracking errors and the joint torques (at
  // that level or at rounding level in this manoeuvre) to 1e-7 absolute.
  for (const char* k : {"T233_max", "T243_max", "omega3_min", "omega3_max"}) {
    INFO(k << ": " << a.metrics.at(k) << " vs " << b.metrics.at(k));
    CHECK(std::abs(a.metrics.at(k) - b.metrics.at(k)) <= 1e-6 * std::abs(b.metrics.at(k)));
  }
  for (const char* k : {"x_max", "y_max", "z_max", "z_rms", "yaw_max_deg", "roll_max_deg", "pitch_max_deg",
                        "T1c3_max", "Tc22_max"}) {
    INFO(k << ": " << a.metrics.at(k) << " vs " << b.metrics.at(k));
    CHECK(std::abs(a.metrics.at(k) - b.metrics.at(k)) <= 1e-7);
  }
  cl["integrator"]["jacobian"] = "scaled-difference-quotient";
  CHECK(fromJson(cl).integrator.jacobian == JacobianMethod::kScaledDifferenceQuotient);
  cl["integrator"]["jacobian"] = "scaled";
  CHECK_THROWS_WITH(fromJson(cl), Contains("field 'integrator.jacobian'") && Contains("scaled-difference-quotient"));
}

TEST_CASE("The controller's own model: controller.params equal to the plant's gives the same run as none "
          "(identity), a different one changes only the controller", "[sim][runner][control]") {
  nlohmann::json j = scenarioJson("altitude_yaw");
  j["time"]["t_end"] = 1.0;
  j["params"] = {{"m1", 0.6}};
  const acuav::Scenario same_model = fromJson(j);
  j["controller"]["params"] = {{"m1", 0.6}};
  const acuav::Scenario explicit_model = fromJson(j);
  REQUIRE(explicit_model.controller->model.has_value());
  CHECK(acuav::controllerModel(explicit_model).m1() == 0.6);
  const acuav::ScenarioResult a = acuav::runScenario(same_model), b = acuav::runScenario(explicit_model);
  CHECK(a.integration.x_final == b.integration.x_final);

  j["controller"]["params"] = "thesis";  // plant m1 = 0.6, controller nominal
  const acuav::Scenario nominal = fromJson(j);
  CHECK(nominal.model.m1() == 0.6);
  CHECK(acuav::controllerModel(nominal).m1() == acuav::Model().m1());
  const acuav::ScenarioResult c = acuav::runScenario(nominal);
  CHECK(c.integration.x_final != a.integration.x_final);
  CHECK(c.metrics.at("z_rms") > a.metrics.at("z_rms"));  // a wrong model tracks worse
}
