// `acuav sweep`: run a scenario, open or closed loop, over a parameter grid (every point a full
// integration through the library's runner, as `acuav simulate` does it) and write one summary
// row per run; `--jobs N` runs them on N threads, `--shard K/N` runs only every N-th of them
// (docs/cli.md, "acuav sweep"). This file parses the flags; the plan is the library's
// (io/sweep_plan.hpp on scenario/sweep_design.hpp), and so are the file format and its writer
// (io/sweep_csv.hpp). The merge of shards is cmd_sweep_merge.cpp.
//
// Determinism: a run depends only on its index. Every thread owns its integrator (CVODE: its
// own SUNContext), the base scenario JSON is only read, and the rows of each chunk of runs are
// written in run order, so the file is byte-identical for every --jobs, and memory does not grow
// with the number of runs.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/number_format.hpp"
#include "acuav/io/sweep_csv.hpp"
#include "acuav/io/sweep_plan.hpp"
#include "acuav/scenario/sweep_design.hpp"
#include "common.hpp"
#include "scenario_source.hpp"

namespace acuav::cli {
namespace {

constexpr unsigned kSweepMaxJobs = 1024;

struct SweepArgs {
  std::string scenario, out, t_end, jobs = "1", shard;
  std::vector<std::string> vary, sample;
  std::string runs, seed;
  bool quiet = false;
};

/// "K/N" with 1 <= K <= N.
SweepShard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::string msg = "--shard: expected K/N with 1 <= K <= N (run the K-th of N slices), got '" + text + "'";
  if (slash == std::string::npos) throw UsageError(msg);
  const std::size_t k = io::parseSweepCount("--shard: K of K/N", text.substr(0, slash), 1, kSweepMaxRuns);
  const std::size_t n = io::parseSweepCount("--shard: N of K/N", text.substr(slash + 1), 1, kSweepMaxRuns);
  if (k > n) throw UsageError(msg);
  return {k, n};
}

std::string sweepSeconds(double t) { return io::formatShort(t, 6); }

int runSweep(const SweepArgs& a) {
  // 1. The scenario, read once; the base must itself be a valid scenario.
  io::ScenarioSource source = readScenarioSource(a.scenario);
  CommandFiles files;  // --out may not be the scenario or a file it reads
  addScenarioInputs(files, source);
  files.output("--out", a.out);
  files.check();
  const Scenario base = source.load();  // every check of the file, with its message
  for (const auto& w : base.warnings) std::cerr << "acuav: warning: " << source.path << ": " << w << "\n";
  try {
    validateScenario(base);
  } catch (const InvalidInputError& e) {
    throw UsageError(std::string("--scenario: ") + e.what());
  }
  std::optional<double> t_end;
  if (!a.t_end.empty()) t_end = parseFiniteNumber("--t-end", a.t_end);
  io::SweepPlan plan = io::makeSweepPlan(std::move(source), base, t_end, {}, a.t_end);

  // 2. The grid, its slice and the threads.
  for (const std::string& v : a.vary) io::addSweepAxis(plan, v);
  io::addSweepSamples(plan, a.sample, a.runs, a.seed);
  const io::SweepColumns cols = io::sweepColumns(plan, base);
  const SweepShard shard = a.shard.empty() ? SweepShard{} : parseShard(a.shard);
  const std::size_t count = shard.count(plan.design.runs);
  const unsigned jobs =
      sweepThreads(static_cast<unsigned>(io::parseSweepCount("--jobs", a.jobs, 0, kSweepMaxJobs)), count);

  // 3. The output: fails now if it cannot be written.
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);

  // 4. The first lines, then the runs of this shard, a chunk at a time in run order.
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  double next_report = 1.0;
  auto tick = [&](std::size_t done) {
    if (a.quiet || wall() < next_report) return;
    next_report = wall() + 1.0;
    std::cerr << "acuav sweep: " << done << " of " << count << " runs done, " << sweepSeconds(wall()) << " s wall\n";
  };
  const io::SweepCounts n = io::writeSweep(out->stream(), plan, cols, shard, jobs, tick);

  // 5. Rename, report.
  out->commit();
  if (a.quiet) return 0;
  std::cerr << "acuav sweep: " << count << " of " << plan.design.runs << " runs";
  if (shard.n > 1) std::cerr << " (shard " << shard.k << "/" << shard.n << ")";
  std::cerr << " in " << sweepSeconds(wall()) << " s wall on " << jobs << (jobs == 1 ? " thread" : " threads") << ": "
            << n.ok << " ok, " << n.event << " stopped by an event, " << n.failed() << " failed; "
            << io::passRateText(n.passed, count, !cols.targets.empty()) << " -> " << a.out << "\n";
  return 0;
}

// ---- registration ----------------------------------------------------------------------------

const char* const kSweepFooter =
    "Grid: each --vary PATH=SPEC is one axis; several make the Cartesian product, the first\n"
    "  --vary varying slowest (run = i1 n2 n3 ... + i2 n3 ... + ... , 0-based).\n"
    "  PATH: keys of the scenario JSON joined by '.', array elements as [i] (or .i), e.g.\n"
    "        torques.T1c3.points[1][1], time.t_end, integrator.rtol; the PLANT's parameters\n"
    "        params.NAME (the plant only: the controller keeps the scenario's nominal model),\n"
    "        the CONTROLLER's model controller.params.NAME, both model.NAME (whatever form\n"
    "        \"params\" has in the file; the same rule as --set), controller.gains.altitude.kp,\n"
    "        controller.targets.z_rms, controller.model_mass_scale. A key the file lacks is\n"
    "        added if the scenario schema has it; array elements must exist.\n"
    "  SPEC: a:b:n  n evenly spaced values a + (b - a) k / (n - 1), both ends included\n"
    "        (evaluated per run); v1,v2,...  the values listed. PATH*=SPEC multiplies the\n"
    "        scenario's value by each (params.m1*=0.9,1,1.1), PATH+=SPEC adds it.\n"
    "  Every point is checked like a scenario file; a bad point (e.g. t_end < t0) stops the\n"
    "  sweep with exit 2 and names the run.\n"
    "Sampling (Monte Carlo): each --sample PATH=DIST draws PATH from DIST in each of --runs N\n"
    "  samples; PATH*=DIST multiplies the scenario's value by the draw (params.m1*=uniform(0.9,1.1)\n"
    "  is +-10 %), PATH+=DIST adds it (initial.q.x+=normal(0,1e-3)).\n"
    "  DIST: normal(mu,sigma) | uniform(a,b) | lognormal(mu,sigma) (of log x) |\n"
    "        truncnormal(mu,sigma,a,b) (normal conditioned on [a, b]).\n"
    "  Parameter k (the k-th --sample, 0-based) of sample s is a function of (--seed, s, k) only\n"
    "  (Philox4x32-10, a counter-based generator): the same draws on every thread and shard.\n"
    "  With --vary, every grid point gets the same N samples: run = g N + s. Each sampled PATH\n"
    "  is a column after the --vary columns (the value used, after *= or +=).\n"
    "  A sampled params.NAME changes the PLANT only, controller.params.NAME the controller's\n"
    "  model, model.NAME both. *= and += start from the file's value, else the loaded one\n"
    "  (Table 6.1, the hover start's initial.q.phi1p, ...).\n"
    "Output: a first line '# acuav-sweep/1 runs=N ...' (the grid, scenario digest, t_end), then\n"
    "  CSV: run, one column per PATH, closed loop: plant:NAME,controller:NAME for every\n"
    "  parameter in which the two models differ or that a PATH changes, status (ok | event |\n"
    "  failed), reason, t_final,\n"
    "  x y z phi1p phi2p phi3p at t_final, max_abs_phi1p max_abs_phi2p max_abs_phi2 (over the\n"
    "  metrics samples), steps, rhs_evals (every right-hand side). Closed loop (a scenario with a\n"
    "  \"controller\") adds the metrics x_rms ... yaw_reached_deg (empty when a run has none),\n"
    "  pass:<metric> (1/0) per target of the scenario and all_passed. One row per run, by run\n"
    "  index, 17 significant digits;\n"
    "  the same bytes for every --jobs. A failed run (CVODE error, gimbal lock, divergence) is\n"
    "  a row with its last output time, not an abort. Written to a temporary, then renamed.\n"
    "  The last line on stderr gives the counts and the pass rate (every target met; without\n"
    "  targets: ok) with its Wilson 95 % interval.\n"
    "Sharding: --shard K/N runs the runs i with i % N = K - 1 (round robin); the rows keep\n"
    "  their global index. Merge the N outputs with\n"
    "    acuav sweep-merge --out sweep.csv shard_*.csv\n"
    "  which gives the same bytes as the unsharded sweep.\n"
    "Example: 200 amplitudes of the T1c3 ramp of the open-loop scenario on 2 threads:\n"
    "  acuav sweep --scenario open-loop --vary 'torques.T1c3.points[1][1]=0:1e-4:200' \\\n"
    "              --jobs 2 --out sweep.csv\n"
    "Monte-Carlo example: the mission with the plant's base mass +-10 % (the controller keeps\n"
    "  its model), 1000 runs; then the report (acuav sweep-report):\n"
    "  acuav sweep --scenario mission --sample 'params.m1*=uniform(0.9,1.1)' --runs 1000 \\\n"
    "              --seed 1 --jobs 2 --out mc.csv\n"
    "Exit status: 0 success (also with failed runs); 2 bad input (scenario, --vary, --sample,\n"
    "  --runs, --seed, --shard, --jobs, --t-end, unwritable --out, --out the same file as the\n"
    "  scenario or a parameter file it reads), one line on stderr; the previous --out stays intact.";

const CommandRegistrar kSweep{Command{
    "sweep",
    "Run a scenario (open or closed loop) over a parameter grid (--vary) and/or Monte-Carlo samples (--sample), on --jobs threads or as --shard K/N, one summary row per run",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SweepArgs>();
      sub.add_option("--scenario", a->scenario, "scenario NAME (hover, open-loop, free, ...) or a FILE.json")
          ->required()
          ->type_name("NAME|FILE");
      sub.add_option("--vary", a->vary, "one grid axis: PATH=a:b:n or PATH=v1,v2,... (repeatable; see below)")
          ->type_name("PATH=SPEC")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_option("--sample", a->sample, "one sampled parameter: PATH=DIST, PATH*=DIST or PATH+=DIST (repeatable; see below)")
          ->type_name("PATH=DIST")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_option("--runs", a->runs, "Monte-Carlo samples (per grid point with --vary); needs --sample")->type_name("N");
      sub.add_option("--seed", a->seed, "seed of the sampler, 0 ... 2^64-1 (default 0)")->type_name("S");
      sub.add_option("--t-end", a->t_end, "end time of every run [s] (default: the scenario's time.t_end)")->type_name("T");
      sub.add_option("--jobs", a->jobs, "threads (default 1; 0 = one per core)")->type_name("N");
      sub.add_option("--shard", a->shard, "run only the K-th of N round-robin slices of the grid (1-based)")
          ->type_name("K/N");
      sub.add_flag("--quiet", a->quiet, "print nothing but warnings and errors (no progress, no final counts)");
      sub.add_option("--out", a->out, "summary CSV (written to a temporary file, renamed on success; missing folders are created)")
          ->required()
          ->type_name("sweep.csv");
      sub.footer(kSweepFooter);
      return [a]() { return runSweep(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
