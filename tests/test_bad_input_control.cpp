// The bad-input battery at the C++ API, part 2: closed-loop scenario files
// (io::loadClosedLoopScenario) and the closed-loop writers (writeClosedLoopCsv,
// writeMetricsJson). Each case must end in the documented exception type with a one-line message
// naming the file and the field. See test_bad_input_api.cpp for the conventions.
//
// Reference: the \throws clauses of io/scenario_json.hpp, io/trajectory_csv.hpp and
// io/metrics_json.hpp; docs/control.md, "Scenario files".
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "acuav/control/closed_loop.hpp"
#include "acuav/control/metrics.hpp"
#include "acuav/io/metrics_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "bad_input_helpers.hpp"

namespace {

using namespace acuav;
using test::BatteryCase;
using test::scratchDir;

const test::ExpectedType kScenario = test::expectType<io::ScenarioError>("io::ScenarioError");
const test::ExpectedType kArgument = test::expectType<InvalidInputError>("InvalidInputError");
const test::ExpectedType kRuntime = test::expectType<std::runtime_error>("std::runtime_error");

const std::string kTime = R"("time": {"t_end": 0.1, "dt_out": 0.05})";

/// A valid closed-loop scenario whose "controller" object has the members `ctrl`; `extra`
/// (", ..." members) is appended at the top level.
std::string closedLoop(const std::string& ctrl, const std::string& extra = "") {
  return "{" + kTime + R"(, "initial": {"from": "hover"}, "controller": {)" + ctrl + "}" + extra + "}";
}

ClosedLoopLog oneRowLog(double z) {
  ClosedLoopLog log;
  ClosedLoopRow r;
  r.q[kZ] = z;
  log.rows.push_back(r);
  return log;
}

}  // namespace

TEST_CASE("Bad-input battery, API: closed-loop scenario files and writers",
          "[errors][battery][control]") {
  const std::string dir = scratchDir().string();
  std::vector<BatteryCase> c;
  test::addFileCases(c, "closed-loop scenario file", "closed_loop", {
      {"malformed", closedLoop(R"("type": "computed-torque",, )"), {"malformed JSON at byte"}},
      {"truncated", closedLoop("").substr(0, 40), {"malformed JSON at byte"}},
      {"empty", "", {"empty"}},
      {"binary", std::string("\x89PNG\r\n\x1a\n\x00\x00", 10), {"binary"}},
      {"top level not an object", "[]", {"top level"}},
      {"duplicate key in the gains", closedLoop(R"("gains": {"altitude": {"kp": 1, "kp": 2}})"),
       {"field 'controller.gains.altitude.kp'", "duplicate key"}},
      {"duplicate controller", closedLoop(R"("type": "computed-torque")", R"(, "controller": {})"),
       {"field 'controller'", "duplicate key"}},
      {"duplicate key in a reference move", closedLoop(R"("reference": {"z": [{"t0": 0, "t1": 1, "to": 1, "to": 2}]})"),
       {"field 'controller.reference.z[0].to'", "duplicate key"}},
      {"duplicate target", closedLoop(R"("targets": {"z_rms": 1, "z_rms": 2})"), {"field 'controller.targets.z_rms'", "duplicate key"}},
      {"duplicate plant key", closedLoop("", R"(, "loads": "all", "loads": "none")"), {"field 'loads'", "duplicate key"}},
      {"wrong type", closedLoop(R"("tilt_servo": 1)"), {"field 'controller.tilt_servo'", "expected a string"}},
      {"wrong type of a gain", closedLoop(R"("gains": {"yaw": {"kp": "34"}})"), {"field 'controller.gains.yaw.kp'", "expected a number"}},
      {"wrong type of a reference", closedLoop(R"("reference": {"z": {"t0": 0}})"), {"field 'controller.reference.z'", "array"}},
      {"wrong type of a flag", closedLoop(R"("compensate_drag": "yes")"), {"field 'controller.compensate_drag'", "true or false"}},
      {"unknown key", closedLoop(R"("gainz": {})"), {"field 'controller.gainz'", "did you mean 'gains'"}},
      {"unknown gain", closedLoop(R"("gains": {"altitude": {"kq": 1}})"), {"field 'controller.gains.altitude.kq'"}},
      {"unknown target metric", closedLoop(R"("targets": {"z_rsm": 0.001})"), {"field 'controller.targets.z_rsm'", "did you mean 'z_rms'"}},
      {"unknown controller type", closedLoop(R"("type": "lqr")"), {"field 'controller.type'", "computed-torque"}},
      {"no controller", "{" + kTime + "}", {"field 'controller'", "missing"}},
      {"torques with a controller", closedLoop("", R"(, "torques": {"T1c3": 0})"), {"field 'torques'"}},
      {"move that ends before it starts", closedLoop(R"("reference": {"z": [{"t0": 2, "t1": 1, "to": 1}]})"),
       {"field 'controller.reference.z[0].t1'", "t1 > t0"}},
      {"overlapping moves", closedLoop(R"("reference": {"x": [{"t0": 0, "t1": 2, "to": 1}, {"t0": 1, "t1": 3, "to": 0}]})"),
       {"field 'controller.reference.x[1].t0'"}},
      {"move without a target", closedLoop(R"("reference": {"y": [{"t0": 0, "t1": 2}]})"), {"field 'controller.reference.y[0].to'", "missing"}},
      {"zero mass scale", closedLoop(R"("model_mass_scale": 0)"), {"field 'controller.model_mass_scale'", "positive"}},
      {"negative azimuth threshold", closedLoop(R"("azimuth_tilt_threshold_deg": -1)"),
       {"field 'controller.azimuth_tilt_threshold_deg'", "positive"}},
      {"zero azimuth ramp", closedLoop(R"("azimuth_ramp_deg": 0)"), {"field 'controller.azimuth_ramp_deg'", "positive"}},
      {"azimuth ramp of 45 deg", closedLoop(R"("azimuth_ramp_deg": 45)"),
       {"field 'controller.azimuth_ramp_deg'", "(0, 45)", "got 45"}},
      {"overflow in a gain", closedLoop(R"("gains": {"tilt": {"kp": 1e999}})"), {"field 'controller.gains.tilt.kp'", "overflows"}},
      {"NaN literal in a reference", closedLoop(R"("reference": {"yaw": [{"t0": 0, "t1": 1, "to_deg": NaN}]})"),
       {"malformed JSON", "NaN or Infinity"}},
      {"zero mass in params", closedLoop("", R"(, "params": {"m3": 0})"), {"field 'params'", "parameter 'm3'"}},
      {"non-axisymmetric rotor in params", closedLoop("", R"(, "params": {"J31": 1e-6})"), {"field 'params'", "axisymmetric"}},
      {"gimbal lock in the initial state", "{" + kTime + R"(, "initial": {"q": {"phi2p": -1.5707963267948966}}, "controller": {}})",
       {"field 'initial.q'", "gimbal lock"}},
      {"state vector of the wrong length", "{" + kTime + R"(, "initial": {"q": [0, 0, 0]}, "controller": {}})",
       {"field 'initial.q'", "got 3"}},
      {"negative t_end", R"({"time": {"t_end": -2, "dt_out": 0.1}, "controller": {}})", {"field 'time.t_end'"}},
      {"zero dt_out", R"({"time": {"t_end": 2, "dt_out": 0}, "controller": {}})", {"field 'time.dt_out'"}},
  }, [](const std::string& p) { io::loadClosedLoopScenario(p); }, kScenario, "scenario '");
  c.push_back({"closed-loop scenario file: missing", [dir] { io::loadClosedLoopScenario(dir + "/none.json"); },
               kScenario, {"none.json", "cannot open", "No such file or directory"}});
  c.push_back({"closed-loop scenario file: a directory", [dir] { io::loadClosedLoopScenario(dir); }, kScenario,
               {dir, "directory"}});

  // The writers: unwritable paths, and a failed write that keeps the previous file.
  const std::string missing = dir + "/no_such_dir/trajectory.csv";
  const std::string csv = test::writeFile(scratchDir() / "previous_trajectory.csv", "t,x\n0,0\n");
  c.push_back({"writeClosedLoopCsv: a NaN value keeps the previous file",
               [csv] { io::writeClosedLoopCsv(oneRowLog(std::numeric_limits<double>::quiet_NaN()), csv); }, kRuntime,
               {csv, "non-finite", "'z'"}, [csv] { return test::fileIntact(csv, "t,x\n0,0\n"); }});
  c.push_back({"writeClosedLoopCsv: a missing directory", [missing] { io::writeClosedLoopCsv(oneRowLog(0), missing); },
               kArgument, {missing, "No such file or directory"}});
  c.push_back({"writeClosedLoopCsv: /dev/full", [] { io::writeClosedLoopCsv(oneRowLog(0), "/dev/full"); }, kRuntime,
               {"/dev/full", "No space left on device"}});
  c.push_back({"writeMetricsJson: a directory",
               [dir] { io::writeMetricsJson(dir, "s", ClosedLoopMetrics(), {}, IntegratorStats()); }, kArgument,
               {dir, "directory"}});
  c.push_back({"writeMetricsJson: under /proc",
               [] { io::writeMetricsJson("/proc/self/metrics.json", "s", ClosedLoopMetrics(), {}, IntegratorStats()); },
               kArgument, {"/proc/self/metrics.json"}});
  c.push_back({"writeMetricsJson: an empty path", [] { io::writeMetricsJson("", "s", ClosedLoopMetrics(), {}, IntegratorStats()); },
               kArgument, {"empty"}});
  const std::size_t passed = test::checkBattery(c, "bad-input battery (API: closed loop)");
  CHECK(passed == c.size());
}

TEST_CASE("Shipped closed-loop scenarios load strictly, every metric may be a target",
          "[io][control]") {
  for (const char* f : {"altitude_yaw", "xy", "mission"}) {
    INFO(f);
    CHECK_NOTHROW(io::loadClosedLoopScenario(std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/" + f + ".json"));
  }
  ClosedLoopLog log;
  for (int k = 0; k < 3; ++k) {
    ClosedLoopRow r;
    r.t = k;
    r.u.x.pos = r.u.y.pos = r.u.z.pos = k;  // every axis moves: the overshoot metrics exist
    log.rows.push_back(r);
  }
  const ClosedLoopMetrics m = computeMetrics(log);
  const auto& known = io::detail::targetMetricNames();
  for (const auto& kv : m.values) {
    INFO(kv.first);
    CHECK(std::find(known.begin(), known.end(), kv.first) != known.end());
  }
  CHECK(m.values.size() == known.size());
}

TEST_CASE("The azimuth settings of a closed-loop file are honoured (the loader's counterpart of the "
          "bad-input cases: identity of the value read and the option set)", "[control][io]") {
  const std::string p = test::writeFile(
      scratchDir() / "azimuth_settings.json",
      closedLoop(R"("azimuth_ramp_deg": 10, "azimuth_rest_deg": 45, "azimuth_tilt_threshold_deg": 0.01)"));
  const Scenario s = io::loadClosedLoopScenario(p);
  REQUIRE(s.controller);
  constexpr double kDeg = 3.14159265358979323846 / 180;
  CHECK(s.controller->options.azimuth_ramp == Approx(10 * kDeg).epsilon(1e-15));
  CHECK(s.controller->options.azimuth_rest == Approx(45 * kDeg).epsilon(1e-15));
  CHECK(s.controller->options.azimuth_tilt_threshold == Approx(0.01 * kDeg).epsilon(1e-15));
  // Without the keys: the defaults of ComputedTorqueOptions.
  const Scenario d = io::loadClosedLoopScenario(test::writeFile(scratchDir() / "azimuth_default.json", closedLoop("")));
  CHECK(d.controller->options.azimuth_ramp == kAzimuthRampDefault);
}
