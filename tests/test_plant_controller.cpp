// The plant/controller rule of scenario overrides (docs/scenarios.md, "Plant and controller";
// include/acuav/io/scenario_override.hpp) and the sweep's summary and memory, end to end through
// the CLI, run as child processes. Each test names its reference:
//  - the rule itself, an identity: after params.NAME the controller's parameters equal the
//    nominal scenario's, every one of them (`acuav params`), and a run with params.NAME equals
//    the run that also writes the nominal value into controller.params.NAME;
//  - a closed form: the steady altitude error of the PID with a controller mass 1.1 times the
//    plant's, Kd g (1 - 1/1.1) / Ki (the dynamic extension, tests/test_control_scenarios.cpp),
//    here reached through --set params.m1..m4 = m/1.1 with the controller left nominal;
//  - products and the Wilson interval written out in the test;
//  - the peak RSS of the child (getrusage) against a bound (100 MB) far below what an array of 10^7 run plans would take.
// Fails when the CLI is not built.
#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "acuav/model.hpp"
#include "cli_run.hpp"
#include "sweep_file.hpp"

namespace {

using Catch::Matchers::Contains;
using Run = acuav::test::CliRun;
using nlohmann::json;

std::string file(const std::string& name) { return (acuav::test::cliWorkDir("test_plant_controller") / name).string(); }
Run cli(const std::string& args) { return acuav::test::runCli(args, acuav::test::cliWorkDir("test_plant_controller")); }

/// `acuav params ARGS`, required to succeed, parsed.
json params(const std::string& args) {
  const Run r = cli("params " + args);
  INFO("acuav params " << args << "\n" << r.err);
  REQUIRE(r.status == 0);
  return json::parse(r.out);
}

/// "%.17g": the text that reads back to `v`.
std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

using Sweep = acuav::test::SweepFile;

Sweep sweep(const std::string& args, const std::string& name, std::string* err = nullptr) {
  // --quiet silences the summary on stderr; a caller that reads it does not pass it.
  const Run r = cli("sweep " + args + (err ? "" : " --quiet") + " --out '" + file(name) + "'");
  INFO("acuav sweep " << args << "\n" << r.err);
  REQUIRE(r.status == 0);
  if (err) *err = r.err;
  return acuav::test::readSweepFile(file(name));
}

const char* const kMasses[] = {"m1", "m2", "m3", "m4"};

}  // namespace

TEST_CASE("acuav params: params.NAME changes the plant only, the controller's parameters equal the nominal "
          "scenario's (identity), controller.params.NAME the controller only, model.NAME both",
          "[cli][params]") {
  if (!acuav::test::haveCli()) return;
  const json nominal = params("--scenario altitude-yaw");
  REQUIRE(nominal["controller"].is_object());
  CHECK(nominal["controller"] == nominal["plant"]);  // a controller without "params": the file's

  const json plant = params("--scenario altitude-yaw --set params.m1=0.6");
  CHECK(plant["controller"] == nominal["controller"]);
  json expected = nominal["plant"];
  expected["m1"] = 0.6;
  CHECK(plant["plant"] == expected);

  const json ctrl = params("--scenario altitude-yaw --set controller.params.m1=0.6");
  CHECK(ctrl["plant"] == nominal["plant"]);
  CHECK(ctrl["controller"] == expected);

  const json both = params("--scenario altitude-yaw --set model.m1=0.6");
  CHECK(both["plant"] == expected);
  CHECK(both["controller"] == expected);

  // --params replaces the plant only, too.
  const std::string p = file("p.json");
  {
    std::FILE* f = std::fopen(p.c_str(), "w");
    REQUIRE(f);
    std::fputs("{\"m1\": 0.6}", f);
    std::fclose(f);
  }
  const Run sim = cli("simulate --scenario altitude-yaw --t-end 0.02 --params '" + p + "' --metrics - --out '" +
                        file("p.csv") + "'");
  INFO(sim.err);
  REQUIRE(sim.status == 0);
  CHECK(json::parse(sim.out)["model_differences"] == json{{"m1", {{"plant", 0.6}, {"controller", 0.5243}}}});
}

TEST_CASE("acuav params: every parameter, Table 6.1 without a scenario, omega_switch the closed-form crossing "
          "of the drag fits, null controller in open loop", "[cli][params]") {
  if (!acuav::test::haveCli()) return;
  const json t = params("");
  CHECK(t["controller"].is_null());
  const acuav::Model m;
  std::size_t count = 0;
#define ACUAV_TEST_FIELD(name, def, kind) \
  ++count;                                \
  CHECK(t["plant"][#name] == json(m.name()));
  ACUAV_MODEL_PARAMETERS(ACUAV_TEST_FIELD)
#undef ACUAV_TEST_FIELD
  CHECK(t["plant"].size() == count);
  // Reference: the upper root of (pM2h - pM2) w^2 + (pM1h - pM1) w + pM0h = 0, Eq. (3.53).
  const double a = 1.508e-5 - 1.44e-6, b = -0.02154 - 6.779e-5, c = 7.674;
  const double root = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  CHECK(t["plant"]["omega_switch"].get<double>() == Approx(root).epsilon(1e-14));
  CHECK(params("--scenario hover --set params.m1=0.6")["controller"].is_null());
  const Run bad = cli("params --scenario altitude-yaw --set params.m1=abc");
  CHECK(bad.status == 2);
  CHECK(cli("params --set params.m1=1").status == 2);  // --set without a scenario
}

TEST_CASE("acuav simulate --set params.m1: the summary and metrics.json name m1 with the plant's and the "
          "controller's value, --mass-scale S gives controller masses S times the plant's", "[cli][params]") {
  if (!acuav::test::haveCli()) return;
  const std::string base = "simulate --scenario altitude-yaw --t-end 0.02 --metrics '" + file("m.json") + "' --out '" +
                           file("m.csv") + "'";
  Run r = cli(base + " --set params.m1=0.6");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("model: m1 differs: plant 0.59999999999999998, controller 0.52429999999999999"));
  json m = json::parse(acuav::test::readText(file("m.json")));
  CHECK(m["model_differences"] == json{{"m1", {{"plant", 0.6}, {"controller", 0.5243}}}});

  r = cli(base);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("model: the controller's model is the plant's"));
  CHECK(json::parse(acuav::test::readText(file("m.json")))["model_differences"] == json::object());

  r = cli(base + " --mass-scale 1.1");
  REQUIRE(r.status == 0);
  m = json::parse(acuav::test::readText(file("m.json")))["model_differences"];
  CHECK(m.size() == 4);
  const acuav::Model nominal;
  const double mass[] = {nominal.m1(), nominal.m2(), nominal.m3(), nominal.m4()};
  for (int k = 0; k < 4; ++k) {
    CHECK(m[kMasses[k]]["plant"].get<double>() == mass[k]);
    CHECK(m[kMasses[k]]["controller"].get<double>() == mass[k] * 1.1);
  }
}

TEST_CASE("acuav simulate --set params.m1..m4 = m/1.1 with the controller left nominal: the steady altitude "
          "error equals the closed form Kd g (1 - 1/1.1) / Ki", "[cli][params][control]") {
  if (!acuav::test::haveCli()) return;
  const acuav::Model nominal;
  const double mass[] = {nominal.m1(), nominal.m2(), nominal.m3(), nominal.m4()};
  std::string sets;
  for (int k = 0; k < 4; ++k) sets += std::string(" --set params.") + kMasses[k] + "=" + g17(mass[k] / 1.1);
  const Run r = cli("simulate --scenario altitude-yaw" + sets + " --metrics - --out '" + file("cf.csv") + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json m = json::parse(r.out);
  // The gains of examples/scenarios/altitude_yaw.json (Eq. 6.3).
  const double kd = 98.4643, ki = 33457.1247;
  const double predicted = kd * nominal.g() * (1 - 1 / 1.1) / ki;
  // Converged by t = 10 s to well below 1e-6 of the error (the stationary rows of
  // test_control_scenarios.cpp); with the controller following the plant the error would be 0.
  CHECK(m["metrics"]["z_final"].get<double>() == Approx(predicted).epsilon(1e-6));
  CHECK(m["model_differences"].size() == 4);
}

TEST_CASE("acuav sweep: --vary params.m1 alone and with --sample give the same plant/controller split, the run "
          "equals the one with the nominal value written into controller.params.m1 (identity)",
          "[cli][params][sweep]") {
  if (!acuav::test::haveCli()) return;
  const std::string cl = "--scenario altitude-yaw --t-end 0.1 ";
  const Sweep alone = sweep(cl + "--vary params.m1=0.6", "alone.csv");
  const Sweep sampled = sweep(cl + "--vary params.m1=0.6 --sample 'initial.q.x+=uniform(0,1e-12)' --runs 1",
                              "sampled.csv");
  const Sweep pinned = sweep(cl + "--vary params.m1=0.6 --vary controller.params.m1=0.5243", "pinned.csv");
  for (const Sweep* s : {&alone, &sampled, &pinned}) {
    REQUIRE(s->rows.size() == 1);
    CHECK(s->at(0, "plant:m1") == "0.59999999999999998");
    CHECK(s->at(0, "controller:m1") == "0.52429999999999999");
  }
  const std::size_t a = alone.col("status"), p = pinned.col("status");
  REQUIRE(alone.header.size() - a == pinned.header.size() - p);
  for (std::size_t c = 0; a + c < alone.header.size(); ++c) {
    INFO("column " << alone.header[a + c]);
    CHECK(alone.rows[0][a + c] == pinned.rows[0][p + c]);
  }
  // model.m1 moves both; the controller then tracks with the plant's mass: other results.
  const Sweep both = sweep(cl + "--vary model.m1=0.6", "both.csv");
  CHECK(both.at(0, "controller:m1") == "0.59999999999999998");
  CHECK(both.at(0, "z_rms") != alone.at(0, "z_rms"));
}

TEST_CASE("acuav sweep --vary PATH*=SPEC and PATH+=SPEC: the value used is the scenario's times (plus) each "
          "value, in the column and the first line", "[cli][params][sweep]") {
  if (!acuav::test::haveCli()) return;
  const Sweep s = sweep("--scenario altitude-yaw --t-end 0.02 --vary 'params.m1*=0.9,1.1' --vary 'model.m2+=0.01'",
                        "rel.csv");
  // The first line writes each value as 17 significant digits, as every sweep header does.
  CHECK_THAT(s.first, Contains(" vary=params.m1*=" + g17(0.9) + "," + g17(1.1) + " vary=model.m2+=" + g17(0.01)));
  REQUIRE(s.rows.size() == 2);
  const acuav::Model m;
  CHECK(s.at(0, "params.m1") == g17(m.m1() * 0.9));
  CHECK(s.at(1, "params.m1") == g17(m.m1() * 1.1));
  CHECK(s.at(1, "plant:m1") == g17(m.m1() * 1.1));
  CHECK(s.at(1, "controller:m1") == g17(m.m1()));
  CHECK(s.at(0, "model.m2") == g17(m.m2() + 0.01));
  CHECK(s.at(0, "plant:m2") == g17(m.m2() + 0.01));
  CHECK(s.at(0, "controller:m2") == g17(m.m2() + 0.01));
}

TEST_CASE("acuav sweep: the summary line gives the pass rate with its Wilson 95 % interval written out in the "
          "test", "[cli][sweep]") {
  if (!acuav::test::haveCli()) return;
  std::string err;
  // Run 0 misses z_rms <= -1 (an RMS is >= 0), run 1 meets z_rms <= 1: one of two passes.
  sweep("--scenario altitude-yaw --t-end 0.02 --vary controller.targets.z_rms=-1,1", "rate.csv", &err);
  const double z = 1.959963984540054, n = 2, p = 0.5;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  char want[160];
  std::snprintf(want, sizeof want, "pass rate 50 %% (Wilson 95 %% interval [%.4g, %.4g] %%; 1 of 2 runs met every target)",
                100 * (centre - half), 100 * (centre + half));
  CHECK_THAT(err, Contains("2 ok, 0 stopped by an event, 0 failed; " + std::string(want)));
}

TEST_CASE("acuav sweep of 1e7 runs holds no plan array: the peak RSS up to its first (bad) run stays below "
          "100 MB", "[cli][sweep]") {
  if (!acuav::test::haveCli()) return;
  // Run 0 has t_end = -2 < t0: the sweep stops at its first run with exit 2. A plan of 1e7
  // stored rows (40 bytes each) or values (8 bytes each) alone would take 80-400 MB.
  const Run r = cli("sweep --scenario hover --vary 'time.t_end=-2:-1:10000000' --jobs 1 --quiet --out '" +
                      file("big.csv") + "'");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("sweep run 0"));
  rusage u{};
  REQUIRE(getrusage(RUSAGE_CHILDREN, &u) == 0);
  CHECK(u.ru_maxrss < 100 * 1024);  // kB
}
