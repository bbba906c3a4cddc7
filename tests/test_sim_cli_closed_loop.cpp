// `acuav simulate` on the closed-loop scenarios and with --stewart: the CSV and metrics.json the
// CLI writes against the library run directly (runControlScenario + computeMetrics, an
// independent path through the C++ API), the targets of the control issue, the Stewart columns
// against Eq. (5.39) in closed form and against the mechanism header, and the bad-input exits.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "acuav/control/simulate.hpp"
#include "acuav/io/control_scenario_json.hpp"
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
          "own run; the issue's targets hold", "[sim][cli][control]") {
  if (!acuav::test::haveCli()) return;
  const fs::path sub = dir() / "ay";
  fs::create_directories(sub);
  const acuav::test::CliRun r = runCli("simulate --scenario altitude-yaw --check --out " + q(sub / "traj.csv"), dir());
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("closed loop: altitude-yaw") && Contains("all targets met"));
  CHECK(lines(r.out) <= 25);  // one screen

  // The library run of the same file.
  const acuav::io::ClosedLoopScenarioFile f = acuav::io::loadClosedLoopScenario(scenarioFile("altitude_yaw"));
  const acuav::ClosedLoopLog log = acuav::runControlScenario(f.plant.model, f.control, f.plant.loads);
  const acuav::ClosedLoopMetrics m = acuav::computeMetrics(log);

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

  std::ifstream jf(sub / "metrics.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  for (const char* k : {"z_rms", "yaw_rms_deg", "roll_max_deg", "pitch_max_deg", "omega3_min", "T233_max"})
    CHECK(j["metrics"][k].get<double>() == Approx(m.at(k)).epsilon(1e-12).margin(1e-300));
  // Targets of the control issue: z RMS <= 1 mm, yaw RMS <= 0.05 deg, |phi1'|, |phi2'| <= 1 deg.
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
  const std::size_t ns = t.header.size() - 6;
  REQUIRE(t.header[ns] == "s1");
  REQUIRE(t.header.back() == "f3");
  REQUIRE(t.header[ns - 20] == "F1c1");

  acuav::Model model;
  model.phi3pp = phi3pp;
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
    const acuav::DynamicsResult dr = acuav::forwardDynamics(model, qv, qdv, Q);
    const acuav::Vec3<double> f = acuav::stewart::legForces(g, legs, acuav::stewart::m1cFromReactions(dr.R, Q));
    for (int k = 0; k < 3; ++k) {
      CHECK(row[ns + k] == Approx(legs.s[k]).epsilon(1e-14));
      CHECK(row[ns + 3 + k] == Approx(f[k]).epsilon(1e-9).margin(1e-12));
      peak = std::max(peak, std::abs(row[ns + 3 + k]));
    }
    // The reactions columns are those of the same solution (M1c1 is R index 12).
    CHECK(row[ns - 20 + 12] == Approx(dr.R[12]).epsilon(1e-9).margin(1e-14));
  }
  CHECK(peak > 0);  // the x manoeuvre loads the legs
}

TEST_CASE("acuav simulate: closed-loop and --stewart bad input exits 2 with one line and keeps a "
          "previous output", "[sim][cli]") {
  if (!acuav::test::haveCli()) return;
  const fs::path out = dir() / "keep.csv";
  std::ofstream(out) << "previous\n";
  const std::string o = " --out " + q(out);
  const std::pair<std::string, std::string> cases[] = {
      // phi3'' = 0 (the default): the hover pose is on the singular line phi3 = 0.
      {"simulate --scenario hover --stewart" + o, "singular"},
      {"simulate --scenario open-loop --metrics m.json" + o, "--metrics"},
      {"simulate --scenario open-loop --check" + o, "--check"},
      {"simulate --scenario xy --jacobian exact" + o, "--jacobian"},
      {"simulate --scenario xy --mass-scale 0" + o, "--mass-scale"},
      {"simulate --scenario xy --mass-scale nan" + o, "--mass-scale"},
      {"simulate --scenario xy --t-end -1" + o, "--t-end"},
      {"simulate --scenario xy --dt-out 0" + o, "--dt-out"},
      {"simulate --scenario xy --metrics " + q(dir() / "no_such_dir" / "m.json") + o, "--metrics"},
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
  CHECK(fs::exists(sub / "metrics.json"));  // the run itself succeeded: its outputs are kept
}
