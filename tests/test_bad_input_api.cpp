// The bad-input battery at the C++ API, part 1: parameter files and parameters,
// open-loop scenario files (io::loadScenario), the dynamics, the Stewart mechanism and output
// files. One table; each case must end in the documented exception type (checked by type) with a
// one-line message that names the offending file, key, field, component or value. Never a
// crash, a NaN result, or an undocumented exception.
//
// Reference: the \throws clauses of io/params_json.hpp, io/scenario_json.hpp, io/atomic_file.hpp,
// dynamics/direct_dynamics.hpp, mechanism/stewart.hpp, model.hpp, and docs/cli.md. The other
// parts: test_bad_input_control.cpp (closed-loop scenarios and writers), test_bad_input_sim.cpp
// (integrators) and test_bad_input_cli.cpp (the programs). They are split so that each compiles
// without the headers the others need (computed_torque.hpp, CVODE).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "bad_input_helpers.hpp"

namespace {

using namespace acuav;
using test::BatteryCase;
using test::expectType;
using test::scratchDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHalfPi = 1.5707963267948966;

const test::ExpectedType kParam = expectType<InvalidParameterError>("InvalidParameterError");
const test::ExpectedType kScenario = expectType<io::ScenarioError>("io::ScenarioError");
const test::ExpectedType kArgument = expectType<InvalidInputError>("InvalidInputError");
const test::ExpectedType kSingular = expectType<SingularConfigurationError>("SingularConfigurationError");
const test::ExpectedType kKinematics = expectType<stewart::ForwardKinematicsError>("stewart::ForwardKinematicsError");
const test::ExpectedType kRuntime = expectType<std::runtime_error>("std::runtime_error");

const std::string kTime = R"("time": {"t_end": 0.1, "dt_out": 0.05})";
/// A valid open-loop scenario with `extra` (", ..." members) appended.
std::string scenario(const std::string& extra) { return "{" + kTime + extra + "}"; }

/// Table 6.1 with one parameter changed (built, so validated: throws for an invalid value).
Model withParameter(double ModelParameters::*field, double v) {
  return Model().with([&](ModelParameters& p) { p.*field = v; });
}

VecQ<double> hoverQd() {
  VecQ<double> qd = VecQ<double>::Zero();
  qd[kTheta3] = -627.79;
  qd[kTheta4] = 627.79;
  return qd;
}

VecQ<double> qWith(int i, double v) {
  VecQ<double> q = VecQ<double>::Zero();
  q[i] = v;
  return q;
}

/// forwardDynamics; a NaN that came back without an exception is a failure of its own.
void dynamicsAt(const VecQ<double>& q, const VecQ<double>& qd, const VecTau<double>& Q,
                const Model& m = Model()) {
  const DynamicsResult r = acuav::test::forwardDynamicsAt(m, q, qd, Q);
  if (!r.qdd.allFinite() || !r.R.allFinite()) throw std::logic_error("NaN result returned silently");
}

void addParameterCases(std::vector<BatteryCase>& c, const std::string& dir) {
  test::addFileCases(c, "parameter file", "params", {
      {"malformed", "{\"m1\": 0.5,, }", {"malformed JSON at byte"}},
      {"truncated", "{\"m1\": 0.5, \"m2\": 0.2", {"malformed JSON at byte"}},
      {"empty", "", {"empty"}},
      {"blank", " \n\t\n", {"empty"}},
      {"binary", std::string("\x7f" "ELF\x02\x01\x00\x00", 8), {"binary"}},
      {"top-level array", "[0.5, 0.2]", {"JSON object"}},
      {"top-level number", "0.5", {"JSON object"}},
      {"wrong type: string", R"({"m1": "0.5"})", {"parameter 'm1'", "expected a number", "string"}},
      {"wrong type: boolean", R"({"l0": true})", {"parameter 'l0'", "boolean"}},
      {"wrong type: null", R"({"J11": null})", {"parameter 'J11'", "null"}},
      {"wrong type: array", R"({"g": [9.81]})", {"parameter 'g'", "array"}},
      {"unknown key", R"({"omega_swich": 1000})", {"unknown parameter 'omega_swich'", "omega_switch"}},
      {"duplicate key", R"({"m1": 0.5, "m2": 0.2, "m1": 0.6})", {"parameter 'm1'", "duplicate"}},
      {"zero mass", R"({"m1": 0})", {"parameter 'm1'", "positive"}},
      {"negative mass", R"({"m4": -0.0221})", {"parameter 'm4'", "positive"}},
      {"zero length", R"({"l0": 0})", {"parameter 'l0'", "positive"}},
      {"negative length", R"({"r_shaft": -0.003})", {"parameter 'r_shaft'", "positive"}},
      {"zero inertia (not positive definite)", R"({"J13": 0})", {"parameter 'J13'", "positive definite"}},
      {"negative rotor inertia", R"({"J33": -3.4e-5})", {"parameter 'J33'", "positive definite"}},
      {"non-axisymmetric rotor B3", R"({"J31": 7e-7, "J32": 8e-7})", {"parameter 'J32'", "axisymmetric"}},
      {"non-axisymmetric rotor B4", R"({"J42": 1e-6})", {"parameter 'J42'", "axisymmetric"}},
      {"overflow (1e999 = inf)", R"({"h0": 1e999})", {"parameter 'h0'", "overflows"}},
      {"NaN literal", R"({"m1": NaN})", {"NaN or Infinity"}},
      {"Infinity literal", R"({"CD": -Infinity})", {"NaN or Infinity"}},
      {"negative drag coefficient", R"({"cDrag": -1})", {"parameter 'cDrag'", "non-negative"}},
      {"zero switch speed", R"({"omega_switch": 0})", {"parameter 'omega_switch'"}},
  }, [](const std::string& p) { io::loadModel(p); }, kParam);
  c.push_back({"parameter file: missing", [dir] { io::loadModel(dir + "/no_such.json"); }, kParam,
               {"no_such.json", "No such file or directory"}});
  c.push_back({"parameter file: a directory", [dir] { io::loadModel(dir); }, kParam, {dir, "directory"}});
  // NaN / Inf in every kind of parameter (mass, inertia, offset, length, fit, >= 0), set in code.
  using P = ModelParameters;
  const std::vector<std::tuple<std::string, double P::*, double>> nan_params = {
      {"m2", &P::m2, kNaN}, {"J21", &P::J21, kInf}, {"c1", &P::c1, kNaN},
      {"hf", &P::hf, -kInf}, {"pF1", &P::pF1, kNaN}, {"g", &P::g, kInf},
      {"gamma", &P::gamma, kNaN}, {"Kd", &P::Kd, kNaN}};
  for (const auto& [key, field, v] : nan_params) {
    c.push_back({"Model: non-finite " + key, [field = field, v = v] { withParameter(field, v); }, kParam,
                 {"parameter '" + key + "'", "finite"}});
  }
  c.push_back({"modelFromJson: NaN in a json object built in code",
               [] { io::modelFromJson(nlohmann::json{{"d0", kNaN}}); }, kParam, {"parameter 'd0'"}});
}

void addScenarioCases(std::vector<BatteryCase>& c, const std::string& dir) {
  test::addFileCases(c, "scenario file", "scenario", {
      {"malformed", "{" + kTime + ",, }", {"malformed JSON at byte"}},
      {"truncated", "{" + kTime + ", \"initial\": {\"q\": [0, 0", {"malformed JSON at byte"}},
      {"empty", "", {"empty"}},
      {"binary", std::string("{\"time\"\x00\x01\x02", 9), {"binary"}},
      {"top level not an object", "[1, 2, 3]", {"top level"}},
      {"wrong type", scenario(R"(, "loads": {"lift": "yes"})"), {"field 'loads.lift'", "true or false"}},
      {"wrong type of a time", R"({"time": {"t_end": "1s", "dt_out": 0.1}})", {"field 'time.t_end'", "string"}},
      {"unknown key", scenario(R"(, "torqes": {})"), {"field 'torqes'", "did you mean 'torques'"}},
      {"unknown nested key", R"({"time": {"t_end": 1, "dtout": 0.1}})", {"field 'time.dtout'", "unknown key"}},
      {"duplicate top-level key", scenario(", " + kTime), {"field 'time'", "duplicate key"}},
      {"duplicate nested key", R"({"time": {"t_end": 1, "t_end": 2, "dt_out": 0.1}})", {"field 'time.t_end'", "duplicate key"}},
      {"duplicate key in a torque channel", scenario(R"(, "torques": {"T1c3": {"points": [[0, 0]], "points": [[1, 1]]}})"),
       {"field 'torques.T1c3.points'", "duplicate key"}},
      {"duplicate key in inline params", scenario(R"(, "params": {"m1": 0.5, "m1": 0.6})"), {"field 'params.m1'", "duplicate key"}},
      {"zero mass in params", scenario(R"(, "params": {"m2": 0})"), {"field 'params'", "parameter 'm2'", "positive"}},
      {"negative length in params", scenario(R"(, "params": {"b0": -0.11})"), {"field 'params'", "parameter 'b0'"}},
      {"non-axisymmetric rotor in params", scenario(R"(, "params": {"J41": 1e-6})"), {"field 'params'", "axisymmetric"}},
      {"non-positive-definite inertia in params", scenario(R"(, "params": {"J22": -1e-4})"), {"field 'params'", "parameter 'J22'"}},
      {"params file missing", scenario(R"(, "params": "no_such_params.json")"), {"field 'params'", "no_such_params.json"}},
      {"overflow in the initial state", scenario(R"(, "initial": {"q": [0, 0, 0, 0, 1e999, 0, 0, 0, 0, 0]})"),
       {"field 'initial.q[4]'", "overflows"}},
      {"overflow in a torque", scenario(R"(, "torques": {"T1c3": 1e400})"), {"field 'torques.T1c3'", "overflows"}},
      {"NaN literal in the state", scenario(R"(, "initial": {"qd": {"z_dot": NaN}})"), {"malformed JSON", "NaN or Infinity"}},
      {"Infinity literal in a torque", scenario(R"(, "torques": {"T233": Infinity})"), {"malformed JSON", "NaN or Infinity"}},
      {"state vector too short", scenario(R"(, "initial": {"q": [0, 0, 0, 0, 0, 0, 0, 0, 0]})"), {"field 'initial.q'", "10", "got 9"}},
      {"rate vector too long", scenario(R"(, "initial": {"qd": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]})"), {"field 'initial.qd'", "got 11"}},
      {"torque point of the wrong length", scenario(R"(, "torques": {"Tc22": {"points": [[0, 0, 1]]}})"), {"field 'torques.Tc22.points[0]'"}},
      {"gimbal lock +90 deg", scenario(R"(, "initial": {"q": {"phi2p": 1.5707963267948966}})"), {"field 'initial.q'", "gimbal lock"}},
      {"gimbal lock -90 deg", scenario(R"(, "initial": {"q": [0, 0, 0, 0, -1.5707963267948966, 0, 0, 0, 0, 0]})"), {"field 'initial.q'", "gimbal lock"}},
      {"negative t_end", R"({"time": {"t_end": -1, "dt_out": 0.1}})", {"field 'time.t_end'"}},
      {"zero dt_out", R"({"time": {"t_end": 1, "dt_out": 0}})", {"field 'time.dt_out'", "positive"}},
      {"zero max_steps", scenario(R"(, "integrator": {"max_steps": 0})"), {"field 'integrator.max_steps'"}},
      {"zero rtol", scenario(R"(, "integrator": {"rtol": 0})"), {"field 'integrator.rtol'", "positive"}},
      {"hover without lift", scenario(R"(, "loads": "none", "initial": {"from": "hover"})"), {"field 'initial.from'", "hover"}},
  }, [](const std::string& p) { io::loadScenario(p); }, kScenario, "scenario '");
  const std::string params = test::writeFile(scratchDir() / "dup_params.json", R"({"m1": 0.5, "m1": 0.6})");
  const std::string p = test::writeFile(scratchDir() / "scenario_params_file.json", scenario(R"(, "params": "dup_params.json")"));
  c.push_back({"scenario file: its params file has a duplicate key", [p] { io::loadScenario(p); }, kScenario,
               {"field 'params'", params, "parameter 'm1'", "duplicate"}});
  c.push_back({"scenario file: missing", [dir] { io::loadScenario(dir + "/no_such_scenario.json"); }, kScenario,
               {"no_such_scenario.json", "cannot open", "No such file or directory"}});
  c.push_back({"scenario file: a directory", [dir] { io::loadScenario(dir); }, kScenario, {dir, "directory"}});
}

void addDynamicsCases(std::vector<BatteryCase>& c) {
  const VecQ<double> z = VecQ<double>::Zero();
  const VecTau<double> Q0 = VecTau<double>::Zero();
  for (int i : {0, 3, 7, 9})
    c.push_back({"forwardDynamics: NaN in q[" + std::to_string(i) + "]", [=] { dynamicsAt(qWith(i, kNaN), hoverQd(), Q0); },
                 kArgument, {"q[" + std::to_string(i) + "]", "finite"}});
  for (int i : {2, 8})
    c.push_back({"forwardDynamics: Inf in qd[" + std::to_string(i) + "]", [=] { dynamicsAt(z, qWith(i, kInf), Q0); },
                 kArgument, {"qd[" + std::to_string(i) + "]", "finite"}});
  for (int i : {0, 3}) {
    VecTau<double> Q = Q0;
    Q[i] = i == 0 ? kNaN : -kInf;
    c.push_back({"forwardDynamics: non-finite torque Q[" + std::to_string(i) + "]", [=] { dynamicsAt(z, hoverQd(), Q); },
                 kArgument, {"Q[" + std::to_string(i) + "]", "finite"}});
  }
  for (double pitch : {kHalfPi, -kHalfPi, kHalfPi + 1e-9, 3 * kHalfPi})
    c.push_back({"forwardDynamics: gimbal lock, pitch " + std::to_string(pitch),
                 [=] { dynamicsAt(qWith(kPitch, pitch), hoverQd(), Q0); }, kSingular, {"gimbal lock", "phi2'"}});
  c.push_back({"forwardDynamicsDense: gimbal lock", [=] { forwardDynamicsDense(Model(), qWith(kPitch, -kHalfPi), z, Q0); },
               kSingular, {"gimbal lock"}});
  // No model holds an invalid parameter: building one names it.
  c.push_back({"Model: a NaN parameter",
               [=] { dynamicsAt(z, hoverQd(), Q0, withParameter(&ModelParameters::m1, kNaN)); }, kParam,
               {"'m1'", "finite"}});
  c.push_back({"hoverTrim: no lift", [] { hoverTrim(Model().withLoads(LoadOptions::none())); }, kArgument, {"lift"}});
  // pF2 < 0: the lift pF2 w^2 + pF1 w peaks at pF1^2 / (4 |pF2|) = 0.25 N per rotor, far below
  // m g / 2 = 4.05 N, so z_dd = 0 has no root; hoverTrim refuses the fit up front, naming pF2.
  c.push_back({"hoverTrim: the lift cannot carry the weight", [] {
                 hoverTrim(Model().with([](ModelParameters& p) {
                   p.pF2 = -1e-6;
                   p.pF1 = 1e-3;
                 }));
               }, kArgument, {"hoverTrim", "pF2"}});
  // The weight (m1 + m2 + m3 + m4) g overflows a double (1e308 * 9.81 > DBL_MAX = 1.8e308): the
  // mass is named, at every entry point, not the lift fit.
  c.push_back({"hoverTrim: a mass whose weight overflows",
               [] { hoverTrim(withParameter(&ModelParameters::m1, 1e308)); }, kParam, {"'m1'", "weight"}});
  c.push_back({"Model: a mass whose weight overflows",
               [=] { dynamicsAt(z, hoverQd(), Q0, withParameter(&ModelParameters::m1, 1e308)); }, kParam, {"'m1'", "weight"}});
  c.push_back({"Model: a gravity whose weight overflows (m1 = 10 kg, g = 1e308)", [=] {
                 dynamicsAt(z, hoverQd(), Q0, Model().with([](ModelParameters& p) {
                   p.g = 1e308;
                   p.m1 = 10;
                 }));
               }, kParam, {"'g'", "weight"}});
  // g = 0: the lift that balances the weight is zero, so there is no hover to trim.
  c.push_back({"hoverTrim: no gravity", [] { hoverTrim(withParameter(&ModelParameters::g, 0.0)); }, kArgument,
               {"'g'", "no hover trim exists without gravity"}});
  // m2 > 0 with J21 = J22 = J23 = 0 at hover: M has the null vector phi3_dot = 1,
  // theta3_dot = theta4_dot = -1 (B2 turns about its shaft, the rotors stand still in space;
  // closed form in tests/test_stewart.cpp), so it is refused up front, naming J23 and m2.
  c.push_back({"Model: a platform with mass and no axial inertia", [=] {
                 Model::ValidateOptions opt;
                 opt.allow_massless_platform = true;
                 ModelParameters p;
                 p.J21 = p.J22 = p.J23 = 0;
                 dynamicsAt(z, hoverQd(), Q0, Model(p, opt));
               }, kParam, {"'J23'", "m2 = ", "singular at phi2 = 0"}});
}

void addStewartCases(std::vector<BatteryCase>& c) {
  const stewart::Geometry g0;  // phi3'' = 0: the neutral pose is singular
  c.push_back({"Stewart: leg forces at the singular neutral pose",
               [g0] { stewart::legForces(g0, 0.0, 0.0, Eigen::Vector3d(0, 0, 0.01)); }, kSingular,
               {"singular pose", "cond(H)"}});
  c.push_back({"Stewart: leg forces on the singular line phi3 = 0",
               [g0] { stewart::legForces(g0, 0.2, 0.0, Eigen::Vector3d(0.01, 0, 0)); }, kSingular, {"singular pose"}});
  c.push_back({"Stewart: M1c from the torques at zero tilt",
               [] { stewart::m1cFromActuation(0.0, 0.3, VecTau<double>(0, 0, -0.61, 0.61)); }, kSingular, {"sin(phi2)"}});
  c.push_back({"Stewart: infeasible leg lengths", [g0] { stewart::forwardKinematics(g0, Eigen::Vector3d(1, 1, 1)); },
               kKinematics, {"infeasible"}});
  c.push_back({"Stewart: inconsistent leg lengths", [g0] {
                 const Eigen::Vector2d r = g0.lengthRange();
                 stewart::forwardKinematics(g0, Eigen::Vector3d(r(0) + 1e-4, r(1) - 1e-4, r(0) + 1e-4));
               }, kKinematics, {"Stewart"}});
  c.push_back({"Stewart: negative leg length", [g0] { stewart::forwardKinematics(g0, Eigen::Vector3d(0.15, -0.1, 0.15)); },
               kArgument, {"s2", "positive"}});
  c.push_back({"Stewart: NaN leg length", [g0] { stewart::forwardKinematics(g0, Eigen::Vector3d(kNaN, 0.15, 0.15)); },
               kArgument, {"s1"}});
  c.push_back({"Stewart: NaN tilt", [g0] { stewart::computeLegs(g0, kNaN, 0.0); }, kArgument, {"phi2"}});
  c.push_back({"Stewart: Inf moment", [g0] { stewart::legForces(g0, 0.2, 0.5, Eigen::Vector3d(0, kInf, 0)); },
               kArgument, {"M1c"}});
  c.push_back({"Stewart: non-positive d0", [] { stewart::Geometry::fromModel(withParameter(&ModelParameters::d0, 0.0)); },
               kParam, {"parameter 'd0'"}});
  c.push_back({"Stewart: gamma outside (0, pi)", [] { stewart::Geometry::fromModel(withParameter(&ModelParameters::gamma, 4.0)); },
               kParam, {"parameter 'gamma'"}});
}

void addOutputCases(std::vector<BatteryCase>& c, const std::string& dir) {
  const std::string missing = dir + "/no_such_dir/out.csv";
  c.push_back({"AtomicFile: empty path", [] { io::AtomicFile f(""); }, kArgument, {"empty"}});
  c.push_back({"AtomicFile: a directory", [dir] { io::AtomicFile f(dir); }, kArgument, {dir, "directory"}});
  c.push_back({"AtomicFile: a missing directory", [missing] { io::AtomicFile f(missing); }, kArgument,
               {missing, "No such file or directory"}});
  c.push_back({"AtomicFile: under /proc", [] { io::AtomicFile f("/proc/acuav_no_such/out.csv"); }, kArgument,
               {"/proc/acuav_no_such/out.csv", "cannot write"}});
  c.push_back({"AtomicFile: a full device (/dev/full)", [] {
                 io::AtomicFile f("/dev/full");
                 f.stream() << std::string(1 << 16, 'x');
                 f.commit();
               }, kRuntime, {"/dev/full", "No space left on device"}});
  const std::string prev = test::writeFile(scratchDir() / "previous.csv", "old content\n");
  c.push_back({"AtomicFile: a failed write keeps the previous file", [prev] {
                 io::AtomicFile f(prev);
                 f.stream() << "new content, partly written";
                 f.stream().setstate(std::ios::badbit);  // what a failing disk does to the stream
                 f.commit();
               }, kRuntime, {prev, "failed", "left as it was"}, [prev] { return test::fileIntact(prev, "old content\n"); }});
  c.push_back({"AtomicFile: no commit (an exception) keeps the previous file", [prev] {
                 io::AtomicFile f(prev);
                 f.stream() << "new content";
                 throw std::runtime_error("the run failed before commit()");
               }, kRuntime, {"before commit"}, [prev] { return test::fileIntact(prev, "old content\n"); }});
  c.push_back({"saveModel: a missing directory", [missing] { io::saveModel(Model(), missing); }, kParam,
               {missing, "cannot write parameter file"}});
  c.push_back({"saveModel: /dev/full", [] { io::saveModel(Model(), "/dev/full"); }, kParam,
               {"/dev/full", "No space left on device"}});
}

}  // namespace

TEST_CASE("Bad-input battery, API: parameters, scenario files, dynamics, Stewart, outputs",
          "[errors][battery]") {
  const std::string dir = scratchDir().string();
  std::vector<BatteryCase> cases;
  addParameterCases(cases, dir);
  addScenarioCases(cases, dir);
  addDynamicsCases(cases);
  addStewartCases(cases);
  addOutputCases(cases, dir);
  const std::size_t passed = test::checkBattery(cases, "bad-input battery (API: io, dynamics, Stewart)");
  CHECK(passed == cases.size());
}

TEST_CASE("Strict JSON parser: the field of a duplicate key or an overflow, at any depth",
          "[errors][io]") {
  using io::detail::JsonTextError;
  auto fieldOf = [](const std::string& text) {
    try {
      io::detail::parseJsonStrict(text);
    } catch (const JsonTextError& e) {
      return e.field();
    }
    return std::string("(none)");
  };
  CHECK(fieldOf(R"({"a": 1, "a": 2})") == "a");
  CHECK(fieldOf(R"({"a": {"b": [1, {"c": 1, "c": 2}]}})") == "a.b[1].c");
  CHECK(fieldOf(R"({"a": [[1, 2], [3, 1e999]]})") == "a[1][1]");
  CHECK(fieldOf(R"({"a": {"x": 1}, "b": {"x": 1}})") == "(none)");  // equal keys in two objects
  CHECK(fieldOf(R"([{"k": 1}, {"k": 2}])") == "(none)");
  for (const char* f : {"hover", "open_loop", "free"}) {  // the shipped files still load
    INFO(f);
    CHECK_NOTHROW(io::loadScenario(std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/" + f + ".json"));
  }
}

TEST_CASE("AtomicFile: rename on commit, permissions and symlinks kept, devices in place", "[io]") {
  namespace fs = std::filesystem;
  const fs::path dir = scratchDir() / "atomic";
  fs::create_directories(dir);
  const std::string p = (dir / "out.txt").string();
  {
    io::AtomicFile f(p);
    f.stream() << "first\n";
    CHECK_FALSE(fs::exists(p));  // nothing at the destination before commit()
    CHECK(fs::exists(f.temporaryPath()));
    f.commit();
    CHECK(f.committed());
  }
  CHECK(test::readText(p) == "first\n");
  const fs::perms mode = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read;
  fs::permissions(p, mode);
  {
    io::AtomicFile f(p);
    f.stream() << "second\n";
    f.commit();
    f.commit();  // a no-op
  }
  CHECK(test::readText(p) == "second\n");
  CHECK((fs::status(p).permissions() & fs::perms::all) == mode);
  const fs::path link = dir / "link.txt";
  fs::create_symlink(p, link);
  {
    io::AtomicFile f(link.string());
    f.stream() << "through the link\n";
    f.commit();
  }
  CHECK(fs::is_symlink(link));
  CHECK(test::readText(p) == "through the link\n");
  {
    io::AtomicFile f("/dev/null");  // written in place: never replaced by a regular file
    f.stream() << "discarded\n";
    f.commit();
  }
  CHECK(fs::is_character_file("/dev/null"));
  CHECK(test::temporaryFilesIn(dir).empty());
  CHECK(test::temporaryFilesIn("/dev").empty());
}
