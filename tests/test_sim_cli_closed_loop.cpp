// `acuav simulate` on the closed-loop scenarios and with --stewart: the CSV and metrics.json the
// CLI writes against the library run directly (recordScenario, an
// independent path through the C++ API), the scenarios' targets, the Stewart columns
// against Eq. (5.39) in closed form and against the mechanism header, and the bad-input exits.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics_at.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/run.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "cli_run.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using acuav::test::runCli;

namespace {
fs::path dir() { return acuav::test::cliWorkDir("test_sim_cli_closed_loop"); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string scenarioFile(const std::string& stem) {
  return std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/" + stem + ".json";
}
std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}
}  // namespace

TEST_CASE("acuav simulate --scenario altitude-yaw: CSV rows and metrics.json equal the library's "
          "own run, the scenario's targets hold", "[sim][cli][control]") {
  if (!acuav::test::haveCli()) return;
  const fs::path sub = dir() / "ay";
  fs::create_directories(sub);
  const acuav::test::CliRun r = runCli("simulate --scenario altitude-yaw --check --out " + q(sub / "traj.csv"), dir());
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("closed loop: altitude-yaw") && Contains("all targets met"));
  CHECK(lines(r.out) <= 25);  // one screen

  // The library run of the same file.
  const acuav::RecordedRun run = acuav::recordScenario(acuav::io::loadClosedLoopScenario(scenarioFile("altitude_yaw")));
  const acuav::ClosedLoopLog& log = run.log;
  const acuav::ClosedLoopMetrics& m = run.result.metrics;

  const acuav::io::CsvTable t = acuav::io::readCsv((sub / "traj.csv").string());
  REQUIRE(t.rows.size() == log.rows.size());
  REQUIRE(t.header.size() == 25 + acuav::controlColumnNames().size());
  CHECK(t.header[25] == "x_ref");
  for (std::size_t i = 0; i < t.rows.size(); i += 97) {
    const auto& row = t.rows[i];
    CHECK(row[0] == log.rows[i].t);
    for (int k = 0; k < 10; ++k) {
      CHECK(row[1 + k] == log.rows[i].q[k]);  // 17 digits: exact round trip
      CHECK(row[11 + k] == log.rows[i].qd[k]);
    }
    for (int k = 0; k < 4; ++k) CHECK(row[21 + k] == log.rows[i].u.Q[k]);
    CHECK(row[25 + 6] == log.rows[i].u.z.pos);  // z_ref
  }

  std::ifstream jf(sub / "traj.metrics.json");  // the default: --out without .csv, .metrics.json
  const nlohmann::json j = nlohmann::json::parse(jf);
  for (const char* k : {"z_rms", "yaw_rms_deg", "roll_max_deg", "pitch_max_deg", "omega3_min", "T233_max"})
    CHECK(j["metrics"][k].get<double>() == Approx(m.at(k)).epsilon(1e-12).margin(1e-300));
  // The scenario's targets: z RMS <= 1 mm, yaw RMS <= 0.05 deg, |phi1'|, |phi2'| <= 1 deg.
  CHECK(m.at("z_rms") <= 1e-3);
  CHECK(m.at("yaw_rms_deg") <= 0.05);
  CHECK(m.at("roll_max_deg") <= 1.0);
  CHECK(m.at("pitch_max_deg") <= 1.0);
}

TEST_CASE("acuav simulate --stewart: legs equal Eq. (5.39) in closed form at the hover pose and the "
          "mechanism header along a closed-loop run", "[sim][cli][stewart]") {
  if (!acuav::test::haveCli()) return;
  const double phi3pp = 1.0471975511965976;
  const fs::path params = dir() / "stewart_params.json";
  std::ofstream(params) << "{\"phi3pp\": " << "1.0471975511965976" << "}";
  const fs::path out = dir() / "xy_stewart.csv";
  const acuav::test::CliRun r = runCli("simulate --scenario xy --t-end 4 --stewart --reactions --params " + q(params) +
                                           " --metrics " + q(dir() / "xy_metrics.json") + " --out " + q(out),
                                       dir());
  INFO(r.err);
  REQUIRE(r.status == 0);
  const acuav::io::CsvTable t = acuav::io::readCsv(out.string());
  const std::size_t ns = t.header.size() - 7;
  REQUIRE(t.header[ns] == "s1");
  REQUIRE(t.header[ns + 5] == "f3");
  REQUIRE(t.header.back() == "f_defined");
  REQUIRE(t.header[ns - 20] == "F1c1");

  const acuav::Model model = acuav::Model().with([&](acuav::ModelParameters& p) { p.phi3pp = phi3pp; });
  const acuav::stewart::Geometry g = acuav::stewart::Geometry::fromModel(model);
  // Row 0 is the hover pose phi2 = phi3 = 0: s = sqrt(l0^2 + b0^2 + d0^2 - 2 b0 d0 cos phi3'').
  const double s0 = std::sqrt(g.l0 * g.l0 + g.b0 * g.b0 + g.d0 * g.d0 - 2 * g.b0 * g.d0 * std::cos(phi3pp));
  for (int k = 0; k < 3; ++k) CHECK(t.rows[0][ns + k] == Approx(s0).epsilon(1e-14));

  double peak = 0;
  for (std::size_t i = 0; i < t.rows.size(); i += 37) {
    const auto& row = t.rows[i];
    acuav::VecQ<double> qv, qdv;
    acuav::VecTau<double> Q;
    for (int k = 0; k < 10; ++k) {
      qv[k] = row[1 + k];
      qdv[k] = row[11 + k];
    }
    for (int k = 0; k < 4; ++k) Q[k] = row[21 + k];
    const acuav::stewart::Legs legs = acuav::stewart::computeLegs(g, qv[acuav::kPhi2], qv[acuav::kPhi3]);
    const acuav::DynamicsResult dr = acuav::test::forwardDynamicsAt(model, qv, qdv, Q);
    const acuav::Vec3<double> f = acuav::stewart::legForces(g, legs, acuav::stewart::m1cFromReactions(dr.R, Q));
    for (int k = 0; k < 3; ++k) {
      CHECK(row[ns + k] == Approx(legs.s[k]).epsilon(1e-14));
      CHECK(row[ns + 3 + k] == Approx(f[k]).epsilon(1e-9).margin(1e-12));
      peak = std::max(peak, std::abs(row[ns + 3 + k]));
    }
    CHECK(row[ns + 6] == 1);  // f_defined: phi3'' = pi/3 keeps every pose of the run regular
    // The reactions columns are those of the same solution (M1c1 is R index 12).
    CHECK(row[ns - 20 + 12] == Approx(dr.R[12]).epsilon(1e-9).margin(1e-14));
  }
  CHECK(peak > 0);  // the x manoeuvre loads the legs
  // The summary reports the peak |f_k| over the rows: the maxima of the CSV's own columns (4 digits).
  const std::size_t at = r.out.find("peak leg forces");
  REQUIRE(at != std::string::npos);
  std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  for (int k = 0; k < 3; ++k) {
    double col_max = 0;
    for (const auto& row : t.rows) col_max = std::max(col_max, std::abs(row[ns + 3 + k]));
    const std::string key = "|f" + std::to_string(k + 1) + "| ";
    const std::size_t p = line.find(key);
    REQUIRE(p != std::string::npos);
    CHECK(std::stod(line.substr(p + key.size())) == Approx(col_max).epsilon(1e-3));
  }
}

TEST_CASE("acuav simulate: closed-loop and --stewart bad input exits 2 with one line and keeps a "
          "previous output", "[sim][cli]") {
  if (!acuav::test::haveCli()) return;
  const fs::path out = dir() / "keep.csv";
  std::ofstream(out) << "previous\n";
  const std::string o = " --out " + q(out);
  const std::pair<std::string, std::string> cases[] = {
      {"simulate --scenario open-loop --metrics m.json" + o, "--metrics"},
      {"simulate --scenario open-loop --check" + o, "--check"},
      {"simulate --scenario xy --jacobian exact" + o, "--jacobian"},
      {"simulate --scenario xy --mass-scale 0" + o, "--mass-scale"},
      {"simulate --scenario xy --mass-scale nan" + o, "--mass-scale"},
      {"simulate --scenario xy --t-end -1" + o, "--t-end"},
      {"simulate --scenario xy --dt-out 0" + o, "--dt-out"},
      {"simulate --scenario xy --metrics " + q(out / "m.json") + o, "is a file, not a folder"},  // out: keep.csv
      // Options that the integrator that runs does not read.
      {"simulate --scenario xy --integrator rk4 --rtol 1e-6" + o, "--rtol: only for the CVODE"},
      {"simulate --scenario xy --integrator rk4 --max-steps 10" + o, "--max-steps: only for the CVODE"},
      {"simulate --scenario xy --rk4-step 0.01" + o, "--rk4-step: only for --integrator rk4"},
      {"simulate --scenario open-loop --controller-params " + q(dir() / "none.json") + o, "--controller-params"},
      {"simulate --scenario xy --set params.m9=1" + o, "unknown parameter 'm9'"},
      {"simulate --scenario xy --set 'controller.reference.yaw[3].to_deg=1'" + o, "--set"},
      {"simulate --scenario xy --set time.t_end" + o, "expected PATH=VALUE"},
      // "did you mean" for options and subcommands.
      {"simulate --scenario xy --rtl 1e-6" + o, "did you mean '--rtol'"},
      {"simulat --scenario xy" + o, "did you mean 'simulate'"},
  };
  for (const auto& [args, needle] : cases) {
    const acuav::test::CliRun r = runCli(args, dir());
    INFO(args << "\n" << r.err);
    CHECK(r.status == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(needle));
    CHECK(acuav::test::readText(out) == "previous\n");
  }
}

TEST_CASE("acuav simulate --check exits 3 when a closed-loop target is missed", "[sim][cli][control]") {
  if (!acuav::test::haveCli()) return;
  // The altitude-yaw scenario with a target no controller meets (z RMS <= 1e-15 m).
  std::ifstream in(scenarioFile("altitude_yaw"));
  nlohmann::json j = nlohmann::json::parse(in, nullptr, true, true);
  j["controller"]["targets"] = {{"z_rms", 1e-15}};
  j["time"]["t_end"] = 3.0;
  const fs::path file = dir() / "impossible.json";
  std::ofstream(file) << j.dump(2);
  const fs::path sub = dir() / "impossible";
  fs::create_directories(sub);
  const acuav::test::CliRun r = runCli("simulate --check --scenario " + q(file) + " --out " + q(sub / "t.csv"), dir());
  INFO(r.out << r.err);
  CHECK(r.status == 3);
  CHECK_THAT(r.out, Contains("MISSED"));
  CHECK(fs::exists(sub / "t.metrics.json"));  // the run itself succeeded: its outputs are kept
}

TEST_CASE("acuav simulate: the metrics do not depend on --dt-out (0.01 and 1 give the same maxima "
          "to 0.1 %), and --metrics - prints them on stdout", "[sim][cli][control]") {
  if (!acuav::test::haveCli()) return;
  nlohmann::json m[2];
  const char* dts[2] = {"0.01", "1"};
  for (int k = 0; k < 2; ++k) {
    const acuav::test::CliRun r = runCli(std::string("simulate --scenario mission --t-end 12 --quiet --metrics - --dt-out ") +
                                             dts[k] + " --out " + q(dir() / "dt.csv"), dir());
    INFO(r.err);
    REQUIRE(r.status == 0);
    m[k] = nlohmann::json::parse(r.out);
  }
  for (const char* key : {"x_max", "y_max", "z_max", "pitch_max_deg", "phi2_max_deg", "Tc22_max", "x_rms", "yaw_max_deg"}) {
    const double a = m[0]["metrics"][key].get<double>(), b = m[1]["metrics"][key].get<double>();
    INFO(key << ": " << a << " vs " << b);
    CHECK(std::abs(a - b) <= 1e-3 * std::abs(a));
  }
  CHECK(m[0]["metrics"]["pitch_max_deg"].get<double>() > 8);  // the peak of the manoeuvre, not a row near hover
}

TEST_CASE("acuav simulate --set PATH=VALUE equals the file with that value written in, --params changes the "
          "plant and --controller-params the controller's model", "[sim][cli][control]") {
  if (!acuav::test::haveCli()) return;
  // Reference: the same change written into a copy of the file.
  std::ifstream in(scenarioFile("mission"));
  nlohmann::json j = nlohmann::json::parse(in, nullptr, true, true);
  j["controller"]["params"] = j["params"];  // --set params.NAME changes the plant only
  j["params"] = {{"m1", 0.65}};
  j["controller"]["reference"]["yaw"][0]["to_deg"] = 30.0;
  j["time"]["t_end"] = 4.0;
  const fs::path file = dir() / "mission_set.json";
  std::ofstream(file) << j.dump(2);
  const std::string common = " --t-end 4 --quiet --metrics - --out " + q(dir() / "set.csv");
  const acuav::test::CliRun a = runCli("simulate --scenario " + q(file) + common, dir());
  const acuav::test::CliRun b = runCli("simulate --scenario mission --set params.m1=0.65 "
                                       "--set 'controller.reference.yaw[0].to_deg=30'" + common, dir());
  INFO(a.err << b.err);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  const nlohmann::json ma = nlohmann::json::parse(a.out)["metrics"], mb = nlohmann::json::parse(b.out)["metrics"];
  CHECK(ma == mb);
  CHECK(mb["yaw_reached_deg"].get<double>() == Approx(30).margin(0.05));

  // Plant m1 = 0.65 with a nominal controller (--controller-params) against the library's run.
  const fs::path nominal = dir() / "nominal.json", heavy = dir() / "heavy.json";
  std::ofstream(nominal) << "{}";
  std::ofstream(heavy) << "{\"m1\": 0.65}";
  const acuav::test::CliRun c = runCli("simulate --scenario mission --params " + q(heavy) + " --controller-params " +
                                       q(nominal) + common, dir());
  INFO(c.err);
  REQUIRE(c.status == 0);
  CHECK(c.err.find("triangle") == std::string::npos);  // the files do not set the rotor inertia: no warning
  // The models go in before the file's "initial": {"from": "hover"} is resolved, so the run
  // starts in this plant's hover trim, as the CLI's does (replacing ref.model after the load
  // would keep the nominal plant's trim: another initial state).
  acuav::io::ScenarioOverrides ov;
  ov.model = acuav::Model().with([](acuav::ModelParameters& p) { p.m1 = 0.65; });  // omega_switch derived again
  ov.controller_model = acuav::Model();
  acuav::Scenario ref = acuav::io::loadScenario(scenarioFile("mission"), ov);
  ref.t_end = 4;
  const acuav::ScenarioResult lib = acuav::runScenario(ref);
  const nlohmann::json mc = nlohmann::json::parse(c.out)["metrics"];
  for (const char* key : {"z_rms", "z_max", "point_final", "x_max"}) CHECK(mc[key].get<double>() == lib.metrics.at(key));
  CHECK(mc["z_rms"].get<double>() != ma["z_rms"].get<double>());  // the controller's model differs from the plant
}
