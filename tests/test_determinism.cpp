// Determinism: the same inputs give byte-identical output across two runs of a
// program: `acuav simulate` on the open-loop scenario (CVODE BDF with the reactions, RK4, CVODE
// Adams with the exact Jacobian and the Stewart columns) and on the closed-loop altitude-yaw
// scenario, and examples/closed_loop on the
// altitude-yaw and mission scenarios (trajectory.csv, and metrics.json but for the wall time). The second run of each pair has
// MALLOC_PERTURB_ set, so that glibc fills fresh and freed heap memory with a pattern: a result
// that read uninitialised memory would differ. Across --jobs values of `acuav sweep`:
// tests/test_sweep.cpp. Skipped when the programs are not built.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bad_input_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using acuav::test::readText;
using acuav::test::scratchDir;

/// Runs argv (with MALLOC_PERTURB_ when `perturb`) and requires a clean exit.
void runOk(std::vector<std::string> argv, bool perturb) {
  if (perturb) argv.insert(argv.begin(), {"env", "MALLOC_PERTURB_=165"});
  const acuav::test::ProcessResult r = acuav::test::runProcess(argv, "", 300);
  INFO("stderr: " << r.err);
  REQUIRE_FALSE(r.signaled);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
}

/// metrics.json without its one non-deterministic value, the wall time of the integrator.
std::string withoutWallTime(const std::string& metrics) {
  nlohmann::json j = nlohmann::json::parse(metrics);
  j["integrator"].erase("wall_seconds");
  return j.dump();
}

}  // namespace

TEST_CASE("acuav simulate: two runs of the same scenario write byte-identical CSV", "[determinism][cli]") {
  const std::string& cli = acuav::test::kAcuavProgram;
  if (!acuav::test::haveProgram(cli, "the acuav CLI")) return;
  const std::string dir = scratchDir().string();
  // phi3'' = pi/3 moves the singular pose of the legs off the start (docs/stewart.md).
  const std::string params = acuav::test::writeFile(scratchDir() / "phi3pp.json", R"({"phi3pp": 1.0471975511965976})");
  const std::vector<std::vector<std::string>> variants = {
      {"--scenario", "open-loop", "--reactions"},  // the whole 5 s, unstable: a difference grows
      {"--scenario", "open-loop", "--integrator", "rk4", "--rk4-step", "1e-3"},
      {"--scenario", "open-loop", "--integrator", "cvode-adams", "--jacobian", "exact", "--stewart",
       "--params", params},
      {"--scenario", "altitude-yaw"},  // closed loop through simulate
  };
  for (std::size_t v = 0; v < variants.size(); ++v) {
    std::string csv[2];
    for (int run = 0; run < 2; ++run) {
      const std::string out = dir + "/det_" + std::to_string(v) + "_" + std::to_string(run) + ".csv";
      std::vector<std::string> argv = {cli, "simulate", "--quiet", "--out", out};
      argv.insert(argv.end(), variants[v].begin(), variants[v].end());
      runOk(argv, run == 1);
      csv[run] = readText(out);
    }
    INFO("variant " << v);
    REQUIRE(acuav::test::countLines(csv[0]) >= 502);  // header + 501 rows (5 s) or more
    CHECK(csv[0] == csv[1]);
  }
}

TEST_CASE("examples/closed_loop: two runs write byte-identical trajectory.csv and metrics.json "
          "(but for the wall time)",
          "[determinism][control]") {
  const std::string& closed_loop = acuav::test::kClosedLoopProgram;
  if (!acuav::test::haveProgram(closed_loop, "examples/closed_loop")) return;
  for (const std::string name : {"altitude_yaw", "mission"}) {
    INFO(name);
    const std::string scenario = std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/" + name + ".json";
    std::string csv[2], metrics[2];
    for (int run = 0; run < 2; ++run) {
      const fs::path out = scratchDir() / (name + "_" + std::to_string(run));
      runOk({closed_loop, scenario, "--out", out.string()}, run == 1);
      csv[run] = readText(out / "trajectory.csv");
      metrics[run] = readText(out / "metrics.json");
    }
    REQUIRE(acuav::test::countLines(csv[0]) > 1000);  // 10 s or 15 s at dt_out 0.01
    CHECK(csv[0] == csv[1]);
    CHECK(withoutWallTime(metrics[0]) == withoutWallTime(metrics[1]));
  }
}
