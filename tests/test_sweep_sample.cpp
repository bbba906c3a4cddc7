// `acuav sweep --sample PATH=SPEC --runs N --seed S` end to end (docs/cli.md, "Sampling"), run
// as child processes. Each test names its reference:
//  - the sampled column against the library's sampler, draw(dist, seed, s, k) (itself checked
//    against closed forms in test_sampling.cpp): the same doubles, so the CLI maps sample s and
//    parameter k to the right counter;
//  - a sampled run against the `--vary` run at the drawn value (an independent path through
//    the grid code): the same result columns;
//  - --jobs 1 against --jobs 2, and the merged shards against the unsharded output: the same
//    bytes;
//  - --vary x --sample: run r = g N + s, every grid point with the same N draws;
//  - bad input: exit 2 with one line on stderr that names the option.
// Skipped when the CLI is not built.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/scenario/sampling.hpp"
#include "cli_run.hpp"

namespace {

using Catch::Matchers::Contains;
using Run = acuav::test::CliRun;
namespace smp = acuav::sampling;

const std::string kAmp = "torques.T1c3.points[1][1]";  // the held T1c3 value of open_loop.json (5e-5 N m)

std::filesystem::path sampleDir() { return acuav::test::cliWorkDir("test_sweep_sample"); }
std::string file(const std::string& name) { return (sampleDir() / name).string(); }
Run acuavRun(const std::string& args) { return acuav::test::runCli(args, sampleDir()); }

/// A sweep file: its first line, then every line split at commas (the header first).
struct SampledSweep {
  std::string first;
  std::vector<std::vector<std::string>> lines;
  std::size_t column(const std::string& name) const {
    const auto& h = lines.at(0);
    for (std::size_t c = 0; c < h.size(); ++c)
      if (h[c] == name) return c;
    FAIL("no column '" << name << "'");
    return 0;
  }
  std::size_t runs() const { return lines.size() - 1; }
  const std::string& at(std::size_t run, const std::string& name) const { return lines.at(run + 1).at(column(name)); }
};

SampledSweep loadSweep(const std::string& path) {
  SampledSweep s;
  std::istringstream in(acuav::test::readText(path));
  std::getline(in, s.first);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields(1);
    for (char c : line) {
      if (c == ',') fields.emplace_back();
      else fields.back().push_back(c);
    }
    s.lines.push_back(fields);
  }
  return s;
}

/// `acuav sweep ARGS --quiet --out NAME`, required to succeed; the file's text.
std::string sweepTo(const std::string& args, const std::string& name) {
  const Run r = acuavRun("sweep " + args + " --quiet --out '" + file(name) + "'");
  INFO("acuav sweep " << args << "\n" << r.err);
  REQUIRE(r.status == 0);
  return acuav::test::readText(file(name));
}

const std::string kTwoParams = "--scenario open-loop --t-end 0.5 --sample '" + kAmp +
                               "=uniform(0,1e-4)' --sample 'integrator.rtol=lognormal(-20,0.5)' --runs 24 --seed 5";

}  // namespace

TEST_CASE("acuav sweep --sample: each sampled column holds draw(dist, seed, s, k) of the library", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  sweepTo(kTwoParams, "two.csv");
  const SampledSweep s = loadSweep(file("two.csv"));
  CHECK_THAT(s.first, Contains(" sample=" + kAmp + "=uniform(0,1e-4) sample=integrator.rtol=lognormal(-20,0.5) samples=24 seed=5"));
  CHECK_THAT(s.first, Contains("runs=24 "));
  REQUIRE(s.runs() == 24);
  CHECK(s.lines[0][1] == kAmp);
  CHECK(s.lines[0][2] == "integrator.rtol");
  const smp::Distribution amp = smp::parseDistribution("uniform(0,1e-4)");
  const smp::Distribution rtol = smp::parseDistribution("lognormal(-20,0.5)");
  for (std::size_t r = 0; r < s.runs(); ++r) {
    INFO("run " << r);
    CHECK(s.at(r, "run") == std::to_string(r));
    CHECK(std::stod(s.at(r, kAmp)) == smp::draw(amp, 5, r, 0));
    CHECK(std::stod(s.at(r, "integrator.rtol")) == smp::draw(rtol, 5, r, 1));
    CHECK(s.at(r, "status") == "ok");
  }
}

TEST_CASE("acuav sweep --sample: a sampled run equals the --vary run at the drawn value", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  sweepTo("--scenario open-loop --t-end 0.5 --sample '" + kAmp + "=normal(5e-5,1e-5)' --runs 4 --seed 11", "one.csv");
  const SampledSweep s = loadSweep(file("one.csv"));
  REQUIRE(s.runs() == 4);
  for (std::size_t r : {std::size_t{1}, std::size_t{3}}) {
    const std::string value = s.at(r, kAmp);  // 17 significant digits: the same double
    sweepTo("--scenario open-loop --t-end 0.5 --vary '" + kAmp + "=" + value + "'", "vary.csv");
    const SampledSweep v = loadSweep(file("vary.csv"));
    REQUIRE(v.runs() == 1);
    const std::size_t from = s.column("status");
    REQUIRE(v.column("status") == from);
    for (std::size_t c = from; c < s.lines[0].size(); ++c) {
      INFO("run " << r << ", column " << s.lines[0][c]);
      CHECK(v.lines[1].at(c) == s.lines[r + 1].at(c));
    }
  }
}

TEST_CASE("acuav sweep --sample params.m1 in closed loop: the plant's mass is drawn, the controller keeps "
          "the nominal model", "[sweep][cli][sample][control]") {
  if (!acuav::test::haveCli()) return;
  // Reference: the --vary run with the drawn plant m1 and the controller's m1 written as Table
  // 6.1's 0.5243 (model.hpp), i.e. a controller with a model of its own.
  const std::string cl = "--scenario mission --t-end 0.3 ";
  // initial.q.x += draw starts from the hover start's x = 0 (the file has no initial.q).
  sweepTo(cl + "--sample 'params.m1*=uniform(0.9,1.1)' --sample 'initial.q.x+=uniform(-0.001,0.001)' --runs 2 --seed 4",
          "cl.csv");
  const SampledSweep s = loadSweep(file("cl.csv"));
  REQUIRE(s.runs() == 2);
  const smp::Distribution scale = smp::parseDistribution("uniform(0.9,1.1)");
  const smp::Distribution shift = smp::parseDistribution("uniform(-0.001,0.001)");
  const std::string value = s.at(1, "params.m1"), x = s.at(1, "initial.q.x");
  CHECK(std::stod(value) == 0.5243 * smp::draw(scale, 4, 1, 0));
  CHECK(std::stod(x) == 0.0 + smp::draw(shift, 4, 1, 1));
  const std::string at = "--vary 'params.m1=" + value + "' --vary 'initial.q.x=" + x + "' ";
  sweepTo(cl + at + "--vary controller.params.m1=0.5243", "clv.csv");
  const SampledSweep v = loadSweep(file("clv.csv"));
  REQUIRE(v.runs() == 1);
  // model.m1 moves the controller's mass with the plant's, so it tracks differently: a control.
  sweepTo(cl + "--vary 'model.m1=" + value + "' --vary 'initial.q.x=" + x + "' ", "clf.csv");
  const SampledSweep f = loadSweep(file("clf.csv"));
  const std::size_t from = s.column("status");
  REQUIRE(v.column("status") == from + 1);
  bool differs = false;
  for (std::size_t c = from; c < s.lines[0].size(); ++c) {
    INFO("column " << s.lines[0][c]);
    CHECK(v.lines[1].at(c + 1) == s.lines[2].at(c));
    differs = differs || f.lines[1].at(c) != s.lines[2].at(c);
  }
  CHECK(differs);
}

TEST_CASE("acuav sweep --sample: the same bytes for --jobs 1 and 2 and for merged shards", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  const std::string one = sweepTo(kTwoParams + " --jobs 1", "j1.csv");
  CHECK(sweepTo(kTwoParams + " --jobs 2", "j2.csv") == one);
  std::string shards;
  for (int k = 1; k <= 5; ++k) {
    sweepTo(kTwoParams + " --shard " + std::to_string(k) + "/5", "s" + std::to_string(k) + ".csv");
    shards += " '" + file("s" + std::to_string(k) + ".csv") + "'";
  }
  const Run m = acuavRun("sweep-merge --out '" + file("merged.csv") + "'" + shards);
  INFO(m.err);
  REQUIRE(m.status == 0);
  CHECK(acuav::test::readText(file("merged.csv")) == one);
}

TEST_CASE("acuav sweep --sample: *= scales and += shifts the scenario's value by the draw", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  constexpr double kFileAmp = 5e-5;  // open_loop.json: points [[0.5, 0.0], [1.5, 5e-5]]
  sweepTo("--scenario open-loop --t-end 0.2 --sample '" + kAmp + "*=uniform(0.9,1.1)' --sample 'torques.T1c3.points[1][0]+=normal(0,0.01)' --runs 6 --seed 3",
          "ops.csv");
  const SampledSweep s = loadSweep(file("ops.csv"));
  CHECK_THAT(s.first, Contains(" sample=" + kAmp + "*=uniform(0.9,1.1) sample=torques.T1c3.points[1][0]+=normal(0,0.01) "));
  const smp::Distribution scale = smp::parseDistribution("uniform(0.9,1.1)");
  const smp::Distribution shift = smp::parseDistribution("normal(0,0.01)");
  for (std::size_t r = 0; r < s.runs(); ++r) {
    INFO("run " << r);
    CHECK(std::stod(s.at(r, kAmp)) == kFileAmp * smp::draw(scale, 3, r, 0));
    CHECK(std::stod(s.at(r, "torques.T1c3.points[1][0]")) == 1.5 + smp::draw(shift, 3, r, 1));
  }
}

TEST_CASE("acuav sweep --vary x --sample: run = g N + s, every grid point with the same N draws", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  sweepTo("--scenario open-loop --t-end 0.2 --vary 'integrator.rtol=1e-8,1e-10,1e-9' --sample '" + kAmp +
              "=uniform(0,1e-4)' --runs 4 --seed 9",
          "mix.csv");
  const SampledSweep s = loadSweep(file("mix.csv"));
  REQUIRE(s.runs() == 12);
  CHECK_THAT(s.first, Contains("runs=12 "));
  CHECK(s.lines[0][1] == "integrator.rtol");  // the --vary columns, then the --sample columns
  CHECK(s.lines[0][2] == kAmp);
  const double rtol[] = {1e-8, 1e-10, 1e-9};
  const smp::Distribution amp = smp::parseDistribution("uniform(0,1e-4)");
  for (std::size_t r = 0; r < 12; ++r) {
    INFO("run " << r);
    CHECK(std::stod(s.at(r, "integrator.rtol")) == rtol[r / 4]);
    CHECK(std::stod(s.at(r, kAmp)) == smp::draw(amp, 9, r % 4, 0));
  }
}

TEST_CASE("acuav sweep --sample: bad input exits 2 with one line naming the option", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  const std::string ol = "--scenario open-loop --t-end 0.1 ";
  const std::string good = "--sample '" + kAmp + "=uniform(0,1e-4)' ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {good, "--sample: give the number of samples with --runs N"},
      {"--runs 5", "--runs 5: no --sample PATH=SPEC to draw"},
      {"--seed 5", "--seed 5: no --sample PATH=SPEC to draw"},
      {good + "--runs 0", "--runs: expected a whole number from 1 to 10000000, got '0'"},
      {good + "--runs 5 --seed -1", "--seed: expected a whole number from 0 to 18446744073709551615, got '-1'"},
      {good + "--runs 5 --seed 18446744073709551616", "--seed: expected a whole number"},
      {"--sample '" + kAmp + "=normal(0,0)' --runs 5", "--sample '" + kAmp + "=normal(0,0)': distribution 'normal(0,0)': sigma must be > 0, got 0"},
      {"--sample '" + kAmp + "=gauss(0,1)' --runs 5", "unknown distribution 'gauss'"},
      {"--sample '" + kAmp + "' --runs 5", "expected PATH=SPEC, PATH*=SPEC or PATH+=SPEC"},
      {good + good + "--runs 5", "the path '" + kAmp + "' is sampled twice"},
      {good + "--vary '" + kAmp + "=0,1e-5' --runs 5", "the path '" + kAmp + "' is also a --vary axis"},
      {"--sample 'torques.nope=uniform(0,1)' --runs 5", "--sample 'torques.nope=uniform(0,1)'"},
  };
  for (const auto& [args, message] : cases) {
    INFO("acuav sweep " << ol << args);
    const Run r = acuavRun("sweep " + ol + args + " --quiet --out '" + file("bad.csv") + "'");
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains(message));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  CHECK_FALSE(std::filesystem::exists(file("bad.csv")));
}

TEST_CASE("acuav sweep-report on a sampled sweep: report.md names the sampled parameters (=, *=, +=)", "[sweep][cli][sample]") {
  if (!acuav::test::haveCli()) return;
  if (std::system("/usr/bin/python3 -c 'import numpy, scipy, matplotlib' > /dev/null 2>&1") != 0) {
    WARN("/usr/bin/python3 lacks numpy, scipy or matplotlib: skipped");
    return;
  }
  // The plots are checked by tests/test_sweep_report.py; here the sampled columns are found
  // through '=', '*=' and '+=' of the first line.
  sweepTo("--scenario open-loop --t-end 0.2 --sample '" + kAmp + "*=uniform(0.9,1.1)' --sample 'torques.T1c3.points[1][0]+=normal(0,0.01)' --sample 'integrator.rtol=lognormal(-20,0.5)' --runs 24 --seed 3",
          "rep.csv");
  const Run r = acuavRun("sweep-report '" + file("rep.csv") + "' --out-dir '" + file("rep") +
                         "' --worst 3 --worst-by steps --metric steps --plots none");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = acuav::test::readText(file("rep/report.md"));
  CHECK_THAT(md, Contains("24 runs (ok 24)"));
  CHECK_THAT(md, Contains("`" + kAmp + "` (sampled), `torques.T1c3.points[1][0]` (sampled), `integrator.rtol` (sampled)"));
  CHECK_THAT(md, Contains("## The 3 worst runs by steps"));
  CHECK(std::filesystem::exists(file("rep/report.json")));
  const Run bad = acuavRun("sweep-report '" + file("nothing.csv") + "' --out-dir '" + file("rep") + "'");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Contains("cannot read"));
}
