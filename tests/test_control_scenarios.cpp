// The three closed-loop scenarios of examples/scenarios/ (altitude-yaw: Figs. 6.8-6.11; xy:
// Figs. 6.12-6.13; mission), run with CVODE through the computed-torque controller, against the
// targets written in each file; the files against the built-in definitions of
// scenario/builtin.hpp; the altitude loop with a wrong model (+10 % mass) against the closed
// form of its steady error; and the stiffness of the thesis' literal tilt PD on the torque.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <string>

#include "acuav/acuav.hpp"
#include "acuav/io/metrics_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/builtin.hpp"
#include "acuav/scenario/run.hpp"

namespace {

std::string scenarioPath(const std::string& stem) {
  return std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/" + stem + ".json";
}

struct Run {
  acuav::Scenario file;
  acuav::ClosedLoopLog log;
  acuav::ClosedLoopMetrics metrics;
  std::vector<acuav::TargetResult> targets;
};

Run run(acuav::Scenario f) {
  Run r{std::move(f), {}, {}, {}};
  acuav::RecordedRun rec = acuav::recordScenario(r.file);
  r.log = std::move(rec.log);
  r.metrics = rec.result.metrics;
  r.targets = rec.result.targets;
  return r;
}

void requireTargets(const Run& r) {
  std::cout << acuav::io::formatSummary(r.file.name, r.metrics, r.targets, r.log.result.stats);
  REQUIRE(!r.targets.empty());
  for (const auto& t : r.targets) {
    INFO(r.file.name << ": " << t.target.metric << " = " << t.value << " (target <= " << t.target.max << ")");
    CHECK(t.passed);
  }
  REQUIRE(r.log.result.t_final == Approx(r.file.t_end));
}

/// The file's reference equals the built-in one at a grid of times.
void requireSameReference(const acuav::FlightReference& a, const acuav::FlightReference& b, double t_end) {
  for (double t = -0.5; t <= t_end + 0.5; t += 0.05) {
    CHECK(a.x.evaluate(t).pos == Approx(b.x.evaluate(t).pos).margin(1e-14));
    CHECK(a.y.evaluate(t).pos == Approx(b.y.evaluate(t).pos).margin(1e-14));
    CHECK(a.z.evaluate(t).pos == Approx(b.z.evaluate(t).pos).margin(1e-14));
    CHECK(a.yaw.evaluate(t).pos == Approx(b.yaw.evaluate(t).pos).margin(1e-14));
  }
}

}  // namespace

TEST_CASE("Closed loop altitude-yaw (Sections 6.3.1-6.3.2, Figs. 6.8-6.11): z RMS <= 1 mm, yaw RMS "
          "<= 0.05 deg, |roll|, |pitch| <= 1 deg", "[control][scenario]") {
  const Run r = run(acuav::io::loadClosedLoopScenario(scenarioPath("altitude_yaw")));
  requireSameReference(r.file.controller->reference, acuav::altitudeYawScenario().controller->reference, 10);
  requireTargets(r);
  CHECK(r.metrics.at("z_final") <= 1e-6);
  CHECK(r.metrics.at("yaw_final_deg") <= 1e-4);
}

TEST_CASE("Closed loop xy (Section 6.3.3, Figs. 6.12-6.13): final x error <= 5 mm, overshoot <= 2 %, "
          "|roll|, |pitch| <= 5 deg, altitude within 5 mm", "[control][scenario]") {
  const Run r = run(acuav::io::loadClosedLoopScenario(scenarioPath("xy")));
  requireSameReference(r.file.controller->reference, acuav::xyScenario().controller->reference, 15);
  requireTargets(r);
}

TEST_CASE("Closed loop mission (yaw 45 deg, then x and y 2 m): reaches the point within 1 cm, "
          "heading within 0.5 deg, altitude within 5 mm", "[control][scenario]") {
  const Run r = run(acuav::io::loadClosedLoopScenario(scenarioPath("mission")));
  requireSameReference(r.file.controller->reference, acuav::missionScenario().controller->reference, 15);
  requireTargets(r);
}

TEST_CASE("Altitude loop with a wrong model (+10 % mass) converges - its steady error equals the "
          "closed form Kd g (1 - 1/1.1) / Ki of the dynamic extension", "[control][scenario]") {
  acuav::Scenario f = acuav::io::loadClosedLoopScenario(scenarioPath("altitude_yaw"));
  f.controller->mass_scale = 1.1;
  const Run r = run(std::move(f));
  const auto& rows = r.log.rows;
  REQUIRE(rows.size() > 200);
  const auto& last = rows.back();
  const double e_final = last.u.z.pos - last.q[acuav::kZ];
  // The model over-estimates the weight, so its z'' estimate is -g (1 - 1/1.1) at the true hover;
  // the D term Kd (0 - z''_model) is balanced by Ki e.
  const auto& A = r.file.controller->options.altitude;
  const double predicted = -A.kd * r.file.model.g() * (1 - 1 / 1.1) / A.ki;
  std::cout << "wrong model (+10 % mass): steady z error " << 1e3 * e_final << " mm (closed form "
            << 1e3 * predicted << " mm, relative difference " << std::abs(e_final / predicted - 1)
            << "), z RMS " << 1e3 * r.metrics.at("z_rms") << " mm\n";
  // The error's transient decays with the loop's slowest pole, -24.4 1/s (Eq. 6.3), so after 10 s
  // only rounding and the integrator's error at the fixed point remain: measured 9e-14 relative
  // (g++ 12, -O3). The bound leaves four orders of magnitude for other builds' rounding (FMA).
  constexpr double kSteadyRelTol = 1e-9;
  CHECK(e_final == Approx(predicted).epsilon(kSteadyRelTol));
  CHECK(std::abs(last.qd[acuav::kZ]) <= 1e-6);  // converged: at rest
  // The last two seconds are stationary.
  for (std::size_t i = rows.size() - 200; i < rows.size(); ++i)
    CHECK(std::abs((rows[i].u.z.pos - rows[i].q[acuav::kZ]) - e_final) <= 1e-5);
  CHECK(r.metrics.at("yaw_final_deg") <= 1e-3);
}

TEST_CASE("The thesis' literal tilt PD on the torque (Tc22 = 200 e - 50 e') is stiff: a pole near "
          "-5e4 1/s - CVODE BDF needs more steps, RK4 at 1 ms diverges", "[control][scenario][stiff]") {
  acuav::Scenario f = acuav::io::loadClosedLoopScenario(scenarioPath("xy"));
  const Run accel = run(f);
  acuav::Scenario g = f;
  g.controller->options.tilt_mode = acuav::TiltServoMode::kTorque;
  const Run torque = run(g);
  std::cout << "xy, CVODE BDF: acceleration servo " << accel.log.result.stats.steps << " steps, "
            << accel.log.result.stats.totalRhsEvals() << " rhs; torque servo "
            << torque.log.result.stats.steps << " steps, " << torque.log.result.stats.totalRhsEvals()
            << " rhs\n";
  CHECK(torque.log.result.stats.steps > accel.log.result.stats.steps);
  for (const auto& t : torque.targets) CHECK(t.passed);  // same tracking, more work
  CHECK(torque.metrics.at("x_final") == Approx(accel.metrics.at("x_final")).epsilon(0.05));

  // RK4 at 1 ms: stable with the acceleration servo (poles -4.4, -45.6), unstable with the torque
  // PD (h |lambda| = 1e-3 * 5e4 >> 2.79, the RK4 limit on the real axis). One second suffices.
  acuav::Scenario h = f;
  h.integrator.method = acuav::IntegratorMethod::kRk4;
  h.integrator.rk4_step = 1e-3;
  h.t_end = 1.0;
  const Run rk_accel = run(h);
  const auto& xa = rk_accel.log.rows.back();
  const auto& xc = accel.log.rows[100];  // t = 1 s of the CVODE run
  REQUIRE(xc.t == Approx(1.0));
  CHECK(std::abs(xa.q[acuav::kX] - xc.q[acuav::kX]) <= 1e-6);
  h.controller->options.tilt_mode = acuav::TiltServoMode::kTorque;
  CHECK_THROWS_AS(run(h), acuav::ScenarioRunError);
}
