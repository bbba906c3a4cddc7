// `acuav sweep` and `acuav sweep-merge` end to end (docs/cli.md, "acuav sweep"), run as child
// processes. Each test names its reference:
//  - a sweep row against `acuav simulate` of the same scenario with the value written into the
//    file (an independent path: its own file, its own trajectory CSV): the same doubles;
//  - --jobs 1 against --jobs 2 and 0: the same bytes;
//  - the merged shards against the unsharded output: the same bytes;
//  - a closed-loop sweep row against the library's runScenario() of the same point;
//  - the exit status 2 with one line on stderr, and the previous --out left as it was, for bad
//    input (the contract of docs/cli.md);
//  - the library's plan (io/sweep_plan.hpp) against the closed forms of the grid and of the
//    uniform draw, and its writer (io/sweep_csv.hpp) against the CLI's file: the same bytes.
// Fails when the CLI is not built.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/scenario_source.hpp"
#include "acuav/io/sweep_csv.hpp"
#include "acuav/io/sweep_plan.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "acuav/scenario/run.hpp"
#include "acuav/scenario/sampling.hpp"
#include "acuav/scenario/sweep_design.hpp"
#include "cli_run.hpp"
#include "sweep_file.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const std::string kOpenLoop = std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/open_loop.json";
const std::string kAmplitude = "torques.T1c3.points[1][1]";  // the held value of the T1c3 ramp [N m]

using acuav::test::haveCli;
using Run = acuav::test::CliRun;

fs::path workDir() { return acuav::test::cliWorkDir("test_sweep"); }
std::string path(const std::string& name) { return (workDir() / name).string(); }
Run runCli(const std::string& args) { return acuav::test::runCli(args, workDir()); }
std::string slurp(const std::string& file) { return acuav::test::readText(file); }

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

using Sweep = acuav::test::SweepFile;
Sweep readSweep(const std::string& file) { return acuav::test::readSweepFile(file); }

void writeFile(const std::string& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary);
  f << text;
}

/// The open-loop scenario with the held T1c3 value set to `amplitude`, as a new file.
std::string openLoopWith(double amplitude, const std::string& name) {
  std::ifstream in(kOpenLoop);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  j["torques"]["T1c3"]["points"][1][1] = amplitude;
  const std::string file = path(name);
  writeFile(file, j.dump(2));
  return file;
}

/// "steps 141, rhs evals 175 (+100 for ...": the counters `acuav simulate` prints.
void simulateCounters(const std::string& err, long& steps, long& rhs) {
  const std::size_t s = err.find("steps "), r = err.find("rhs evals "), p = err.find("(+", r);
  REQUIRE(s != std::string::npos);
  REQUIRE(r != std::string::npos);
  steps = std::stol(err.substr(s + 6));
  rhs = std::stol(err.substr(r + 10)) + std::stol(err.substr(p + 2));
}

}  // namespace

TEST_CASE("acuav sweep: a row equals the final state of acuav simulate of the same scenario with that value "
          "written into the file",
          "[sweep][cli]") {
  if (!haveCli()) return;
  const std::string out = path("ab.csv");
  const Run r = runCli("sweep --scenario open-loop --t-end 2 --vary '" + kAmplitude + "=3e-5,7e-5' --quiet --out '" + out + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Sweep s = readSweep(out);
  REQUIRE(s.rows.size() == 2);
  CHECK(s.header.front() == "run");
  CHECK(s.header[1] == kAmplitude);
  for (std::size_t k = 0; k < 2; ++k) {
    const double amplitude = k == 0 ? 3e-5 : 7e-5;
    const auto& row = s.rows[k];
    CHECK(row[0] == std::to_string(k));
    CHECK(std::stod(row[1]) == amplitude);
    CHECK(row[s.col("status")] == "ok");
    CHECK(row[s.col("reason")].empty());

    // Reference: `acuav simulate` on a file that holds the value.
    const std::string traj = path("traj.csv");
    const Run sim = runCli("simulate --scenario '" + openLoopWith(amplitude, "ol.json") + "' --t-end 2 --out '" + traj + "'");  // not --quiet: the counters on stderr
    INFO(sim.err);
    REQUIRE(sim.status == 0);
    const acuav::io::CsvTable t = acuav::io::readCsv(traj);
    const std::vector<double>& last = t.rows.back();
    CHECK(std::stod(row[s.col("t_final")]) == last[0]);
    CHECK(last[0] == 2.0);
    for (const char* c : {"x", "y", "z", "phi1p", "phi2p", "phi3p"}) {
      INFO(c);
      CHECK(std::stod(row[s.col(c)]) == last[t.column(c)]);
    }
    double max_roll = 0, max_pitch = 0, max_phi2 = 0;
    for (const auto& tr : t.rows) {
      max_roll = std::max(max_roll, std::abs(tr[t.column("phi1p")]));
      max_pitch = std::max(max_pitch, std::abs(tr[t.column("phi2p")]));
      max_phi2 = std::max(max_phi2, std::abs(tr[t.column("phi2")]));
    }
    CHECK(std::stod(row[s.col("max_abs_phi1p")]) == max_roll);
    CHECK(std::stod(row[s.col("max_abs_phi2p")]) == max_pitch);
    CHECK(std::stod(row[s.col("max_abs_phi2")]) == max_phi2);
    CHECK(max_roll > 0);
    long steps = 0, rhs = 0;
    simulateCounters(sim.err, steps, rhs);
    CHECK(std::stol(row[s.col("steps")]) == steps);
    CHECK(std::stol(row[s.col("rhs_evals")]) == rhs);
  }
}

TEST_CASE("acuav sweep: --jobs 1 and 2 and 0 write the same bytes and the grid is row-major with the first --vary slowest",
          "[sweep][cli]") {
  if (!haveCli()) return;
  const std::string grid = " --scenario open-loop --t-end 1 --vary '" + kAmplitude +
                           "=0:1e-4:5' --vary torques.Tc22.points.1.1=0,5e-8,1e-7 --quiet";
  std::string ref;
  for (const char* jobs : {"1", "2", "0"}) {
    const std::string out = path(std::string("jobs") + jobs + ".csv");
    const Run r = runCli("sweep" + grid + " --jobs " + jobs + " --out '" + out + "'");
    INFO("--jobs " << jobs << ": " << r.err);
    REQUIRE(r.status == 0);
    const std::string bytes = slurp(out);
    if (ref.empty()) ref = bytes;
    CHECK(bytes == ref);
  }
  const Sweep s = readSweep(path("jobs1.csv"));
  CHECK_THAT(s.first, Contains("# acuav-sweep/1 runs=15 ") && Contains("vary=torques.T1c3.points[1][1]=0:0.0001:5") &&
                          Contains("vary=torques.Tc22.points[1][1]=0,4.9999999999999998e-08,9.9999999999999995e-08"));
  REQUIRE(s.rows.size() == 15);
  CHECK(s.header[2] == "torques.Tc22.points[1][1]");
  for (std::size_t i = 0; i < 15; ++i) {
    INFO("run " << i);
    CHECK(s.rows[i][0] == std::to_string(i));
    CHECK(std::stod(s.rows[i][1]) == (i / 3 == 4 ? 1e-4 : 1e-4 * static_cast<double>(i / 3) / 4));
    CHECK(std::stod(s.rows[i][2]) == std::vector<double>{0, 5e-8, 1e-7}[i % 3]);
    CHECK(s.rows[i][s.col("status")] == "ok");
  }
  // The torques move the vehicle: different points, different final yaw.
  CHECK(s.rows[0][s.col("phi3p")] != s.rows[14][s.col("phi3p")]);
}

TEST_CASE("acuav sweep --shard K/N: the merged shards are the bytes of the unsharded sweep", "[sweep][cli]") {
  if (!haveCli()) return;
  const std::string grid = " --scenario open-loop --t-end 1 --vary '" + kAmplitude + "=0:1e-4:10' --quiet";
  const std::string full = path("full.csv");
  REQUIRE(runCli("sweep" + grid + " --out '" + full + "'").status == 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = path("shard" + std::to_string(k) + ".csv");
    const Run r = runCli("sweep" + grid + " --jobs 2 --shard " + std::to_string(k) + "/3 --out '" + out + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const Sweep s = readSweep(out);
    for (const auto& row : s.rows) CHECK(std::stoi(row[0]) % 3 == k - 1);  // round robin
    CHECK(s.rows.size() == (k == 1 ? 4u : 3u));
    shards = " '" + out + "'" + shards;  // given in reverse order
  }
  const std::string merged = path("merged.csv");
  const Run m = runCli("sweep-merge --out '" + merged + "'" + shards);
  INFO(m.err);
  REQUIRE(m.status == 0);
  CHECK(slurp(merged) == slurp(full));

  // More shards than runs: the empty shards merge too.
  std::string many;
  for (int k = 1; k <= 12; ++k) {
    const std::string out = path("many" + std::to_string(k) + ".csv");
    REQUIRE(runCli("sweep" + grid + " --shard " + std::to_string(k) + "/12 --out '" + out + "'").status == 0);
    many += " '" + out + "'";
  }
  REQUIRE(runCli("sweep-merge --out '" + merged + "'" + many).status == 0);
  CHECK(slurp(merged) == slurp(full));
}

TEST_CASE("acuav sweep: a failed run and a run ended by an event are rows and not an abort", "[sweep][cli]") {
  if (!haveCli()) return;
  const std::string scenario = path("steps.json");
  writeFile(scenario, R"({"time": {"t_end": 0.5, "dt_out": 0.1}, "initial": {"from": "hover"},
    "torques": {"T1c3": 1e-4, "T233": -0.3, "T243": 0.3},
    "integrator": {"method": "cvode-bdf", "max_steps": 500000}, "events": {"z_min": -0.01}})");
  const std::string out = path("steps.csv");
  const Run r = runCli("sweep --scenario '" + scenario + "' --vary integrator.max_steps=1,500000 --jobs 2 --out '" + out + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.err, Contains("0 ok, 1 stopped by an event, 1 failed"));
  const Sweep s = readSweep(out);
  REQUIRE(s.rows.size() == 2);
  CHECK(s.rows[0][1] == "1");  // an integer stays an integer (integrator.max_steps)
  CHECK(s.rows[0][s.col("status")] == "failed");
  CHECK_THAT(s.rows[0][s.col("reason")], Contains("CV_TOO_MUCH_WORK"));
  CHECK(s.rows[0][s.col("t_final")] == "0");
  CHECK(s.rows[1][s.col("status")] == "event");
  CHECK_THAT(s.rows[1][s.col("reason")], Contains("ground"));
  const double t = std::stod(s.rows[1][s.col("t_final")]);
  CHECK(t > 0);
  CHECK(t < 0.5);
  CHECK(std::stod(s.rows[1][s.col("z")]) == Approx(-0.01).margin(1e-6));

  // A key the file does not have: a whole value is written as an integer, so an integer
  // setting can be swept (the loader's contract: max_steps is a positive integer, and 1 step
  // cannot reach 0.5 s), and a real-valued parameter reads it as the double (params.m1 = 1 kg).
  const std::string bare = path("steps_bare.json");
  writeFile(bare, R"({"time": {"t_end": 0.5, "dt_out": 0.1}, "initial": {"from": "hover"},
    "torques": {"T1c3": 1e-4, "T233": -0.3, "T243": 0.3}, "integrator": {"method": "cvode-bdf"}})");
  const Run b = runCli("sweep --scenario '" + bare + "' --vary integrator.max_steps=1 --vary params.m1=1 --out '" + out + "'");
  INFO(b.err);
  REQUIRE(b.status == 0);
  const Sweep sb = readSweep(out);
  REQUIRE(sb.rows.size() == 1);
  CHECK(sb.rows[0][sb.col("status")] == "failed");
  CHECK_THAT(sb.rows[0][sb.col("reason")], Contains("CV_TOO_MUCH_WORK"));
}

TEST_CASE("acuav sweep and sweep-merge: bad input exits 2 with one line and leaves --out as it was", "[sweep][cli]") {
  if (!haveCli()) return;
  const std::string out = path("keep.csv");
  const std::string o = " --out '" + out + "'";
  const std::string ol = "sweep --scenario open-loop --t-end 0.5 --quiet ";
  writeFile(path("file_not_folder"), "a regular file\n");  // an output under it cannot be created
  const std::pair<std::string, std::string> cases[] = {
      {ol + "--vary '" + kAmplitude + "'" + o, "expected PATH=SPEC"},
      {ol + "--vary '" + kAmplitude + "=1:2'" + o, "a:b:n"},
      {ol + "--vary '" + kAmplitude + "=0:1:0'" + o, "n of a:b:n"},
      {ol + "--vary '" + kAmplitude + "=1,,2'" + o, "value 2"},
      {ol + "--vary '" + kAmplitude + "=1,nan'" + o, "finite"},
      {ol + "--vary torques.T1c3.amplitude=1:2:3" + o, "no key 'amplitude' in 'torques.T1c3'"},
      {ol + "--vary 'torques.T1c3.points[7][1]=1'" + o, "has 2 elements"},
      {ol + "--vary torques.T233=1,2" + o, "expected a number"},
      {ol + "--vary time.t_end=1 --vary time.t_end=2" + o, "varied twice"},
      {ol + "--vary time.t_end=1,-1" + o, "sweep run 1 (time.t_end = -1)"},
      {ol + "--vary 'time.t_end*=1,x'" + o, "value 2"},
      {ol + "--vary 'time.t_end*=1,-1'" + o, "sweep run 1 (time.t_end = -"},
      {ol + "--vary '*=1'" + o, "expected PATH=SPEC"},
      {ol + "--shard 0/2" + o, "--shard"},
      {ol + "--shard 3/2" + o, "--shard"},
      {ol + "--shard 1" + o, "--shard"},
      {ol + "--jobs -1" + o, "--jobs"},
      {ol + "--jobs=-1" + o, "--jobs"},
      {ol + "--t-end -1" + o, "--t-end"},
      {"sweep --scenario no_such_scenario" + o, "unknown scenario"},
      {ol + "--out '" + path("file_not_folder") + "/x.csv'", "not a folder"},
  };
  for (const auto& [args, needle] : cases) {
    writeFile(out, "previous output\n");
    const Run r = runCli(args);
    INFO(args << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(needle));
    CHECK(slurp(out) == "previous output\n");
  }

  // sweep-merge: files of two different sweeps, a run twice, runs missing, not a sweep file.
  const std::string a = path("a.csv"), b = path("b.csv"), c = path("c.csv");
  REQUIRE(runCli(ol + "--vary '" + kAmplitude + "=0,1e-5' --shard 1/2 --out '" + a + "'").status == 0);
  REQUIRE(runCli(ol + "--vary '" + kAmplitude + "=0,2e-5' --shard 2/2 --out '" + b + "'").status == 0);
  REQUIRE(runCli(ol + "--vary 'torques.Tc22.points[1][1]=0,1e-8' --shard 2/2 --out '" + c + "'").status == 0);
  const std::string a2 = path("a2.csv");
  writeFile(a2, slurp(a));
  writeFile(path("junk.csv"), "run,x\n0,1\n");
  // A garbage field in a row: a's text with one field replaced (the row of run 0, line 3).
  auto corrupt = [&](const std::string& name, std::size_t column, const std::string& value) {
    const std::string t = slurp(a);
    const std::size_t row = t.find('\n', t.find('\n') + 1) + 1;
    std::size_t from = row;
    for (std::size_t c = 0; c < column; ++c) from = t.find(',', from) + 1;
    const std::size_t to = t.find_first_of(",\n", from);
    writeFile(path(name), t.substr(0, from) + value + t.substr(to));
    return "'" + path(name) + "' '" + b + "'";
  };
  const Sweep as = readSweep(a);
  std::string renamed = slurp(b);  // b's first line with another column header
  renamed.replace(renamed.find("\nrun,") + 5, 1, "T");
  const std::string b2 = path("b2.csv");
  writeFile(b2, slurp(a).substr(0, slurp(a).find('\n') + 1) + renamed.substr(renamed.find('\n') + 1));
  const std::pair<std::string, std::string> merges[] = {
      {"'" + a + "' '" + b + "'", "another sweep"},
      {"'" + a + "' '" + c + "'", "another sweep"},
      {"'" + a + "' '" + b2 + "'", "the column header differs"},
      {"'" + a + "' '" + a2 + "'", "run 0 appears twice"},
      {"'" + a + "' '" + a + "'", "given twice"},
      {"'" + a + "'", "1 of 2 runs missing (runs 1)"},
      {"'" + path("junk.csv") + "'", "not an acuav sweep output"},
      {"'" + path("none.csv") + "'", "cannot open"},
      // Every field is checked against its column (reference: the format docs/cli.md gives).
      {corrupt("g1.csv", as.col("t_final"), "garbage"),
       "g1.csv' line 3, column 't_final' (" + std::to_string(as.col("t_final") + 1) + "): expected a number, got 'garbage'"},
      {corrupt("g2.csv", as.col("status"), "okay"), "column 'status' (" + std::to_string(as.col("status") + 1) + "): expected ok, event or failed"},
      {corrupt("g3.csv", as.col("steps"), "1.5"), "column 'steps'"},
      {corrupt("g4.csv", as.col(kAmplitude), "1e5x"), "column '" + kAmplitude + "'"},
      {corrupt("g5.csv", as.col("x"), "0,1"), "g5.csv' line 3: " + std::to_string(as.header.size() + 1) + " fields, the header has"},
      {corrupt("g6.csv", as.col("reason"), "\"quoted\""), "column 'reason'"},
      {corrupt("g7.csv", 0, "x"), "column 'run' (1): expected a run number from 0 to 1"},
  };
  for (const auto& [args, needle] : merges) {
    writeFile(out, "previous output\n");
    const Run r = runCli("sweep-merge" + o + " " + args);
    INFO(args << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(needle));
    CHECK(slurp(out) == "previous output\n");
  }
  for (const auto& e : fs::directory_iterator(workDir()))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("acuav sweep of a closed-loop scenario: each row's metrics and target flags equal the library's "
          "runScenario() of that point (plant m1 and the controller's m1 varied separately), the same "
          "bytes for --jobs 1 and 2", "[sweep][cli][control]") {
  if (!haveCli()) return;
  const std::string out1 = path("cl1.csv"), out2 = path("cl2.csv");
  const std::string args = "sweep --scenario mission --t-end 2 --vary params.m1=0.5,0.6 --vary controller.params.m1=0.55 --quiet";
  const Run r1 = runCli(args + " --jobs 1 --out '" + out1 + "'");
  INFO(r1.err);
  REQUIRE(r1.status == 0);
  REQUIRE(runCli(args + " --jobs 2 --out '" + out2 + "'").status == 0);
  CHECK(slurp(out1) == slurp(out2));
  const Sweep s = readSweep(out1);
  REQUIRE(s.rows.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const double m1 = k == 0 ? 0.5 : 0.6;
    // The point written into the file's JSON before it is loaded, so that "initial": {"from":
    // "hover"} is the hover trim of this plant, as in the sweep (replacing ref.model after the
    // load would keep the nominal plant's trim: another initial state).
    const std::string file = std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/mission.json";
    nlohmann::json j = acuav::io::parseScenarioText(slurp(file), file);
    j["time"]["t_end"] = 2.0;
    j["params"] = nlohmann::json{{"m1", m1}};
    j["controller"]["params"] = nlohmann::json{{"m1", 0.55}};
    const acuav::Scenario ref = acuav::io::scenarioFromJson(j, file, std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios");
    REQUIRE(ref.model.m1() == m1);
    REQUIRE((ref.controller->model && ref.controller->model->m1() == 0.55));
    const acuav::ScenarioResult lib = acuav::runScenario(ref);
    const auto& row = s.rows[k];
    CHECK(row[s.col("status")] == "ok");
    for (const char* m : {"x_max", "z_rms", "z_max", "point_final", "pitch_max_deg", "yaw_final_deg"}) {
      INFO(m);
      CHECK(std::stod(row[s.col(m)]) == lib.metrics.at(m));
    }
    for (const auto& t : lib.targets) CHECK(row[s.col("pass:" + t.target.metric)] == (t.passed ? "1" : "0"));
    CHECK(row[s.col("all_passed")] == (lib.allPassed() ? "1" : "0"));
    CHECK(std::stol(row[s.col("steps")]) == lib.integration.stats.steps);
  }
}

TEST_CASE("sweep library: run r = g N + s is grid point g with draw s (closed forms), the rows are their fields, "
          "and io::writeSweep writes the bytes of acuav sweep",
          "[sweep][io]") {
  using namespace acuav;
  io::ScenarioSource src = io::scenarioSourceFromFile(kOpenLoop);
  const Scenario base = src.load();
  io::SweepPlan plan = io::makeSweepPlan(src, base, 0.3);
  io::addSweepAxis(plan, kAmplitude + "=0:1e-4:3");
  io::addSweepSamples(plan, {"params.m1*=uniform(0.9,1.1)"}, "2", "5");
  REQUIRE(plan.design.runs == 6);
  CHECK(plan.design.paths() == std::vector<std::string>{kAmplitude, "params.m1"});
  for (std::size_t r = 0; r < 6; ++r) {
    INFO("run " << r);
    const std::size_t g = r / 2, s = r % 2;
    const std::vector<double> p = plan.design.point(r);
    REQUIRE(p.size() == 2);
    // a + (b - a) k / (n - 1), the last exactly b; m1 times a + (b - a) u, u = uniform01(seed, s, 0).
    CHECK(p[0] == (g == 2 ? 1e-4 : 1e-4 * static_cast<double>(g) / 2));
    CHECK(p[1] == base.model.m1() * (0.9 + (1.1 - 0.9) * sampling::uniform01(5, s, 0)));
  }
  const io::SweepColumns cols = io::sweepColumns(plan, base);
  const std::string row3 = io::runSweepPoint(plan, 3, [&](std::size_t i, const std::vector<double>& p, const Scenario& sc,
                                                          const RunSummary& sum) {
    const std::vector<io::SweepField> f = cols.fields(i, p, sc, sum);
    CHECK(f.size() == cols.columns().size());
    std::string joined;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (k) joined += ',';
      f[k].appendTo(joined);
    }
    CHECK(joined + "\n" == cols.row(i, p, sc, sum));
    return joined + "\n";
  });
  std::ostringstream whole, shard;
  const io::SweepCounts n = io::writeSweep(whole, plan, cols, SweepShard{}, 2, [](std::size_t) {});
  CHECK(n.runs == 6);
  CHECK(n.ok + n.event + n.failed() == 6);
  CHECK(whole.str().find("\n" + row3) != std::string::npos);
  CHECK(io::writeSweep(shard, plan, cols, SweepShard{2, 4}, 1, [](std::size_t) {}).runs == 2);  // runs 1 and 5
  const Sweep part = [&] {
    writeFile(path("lib_shard.csv"), shard.str());
    return readSweep(path("lib_shard.csv"));
  }();
  REQUIRE(part.rows.size() == 2);
  CHECK(part.rows[0][0] == "1");
  CHECK(part.rows[1][0] == "5");
  if (!haveCli()) return;
  const std::string out = path("lib.csv");
  const Run r = runCli("sweep --scenario '" + kOpenLoop + "' --t-end 0.3 --vary '" + kAmplitude +
                       "=0:1e-4:3' --sample 'params.m1*=uniform(0.9,1.1)' --runs 2 --seed 5 --quiet --out '" + out + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(slurp(out) == whole.str());
}
