// `acuav sweep`: run a scenario, open or closed loop, over a parameter grid (every point a full
// integration through the library's runner, as `acuav simulate` does it) and write one summary
// row per run; `--jobs N` runs them on N threads, `--shard K/N` runs only every N-th of them
// (docs/cli.md, "acuav sweep"). The plan is in sweep_plan.hpp, the file format in
// sweep_output.hpp, the merge of shards in cmd_sweep_merge.cpp.
//
// Determinism: a run depends only on its grid point. Every thread owns its integrator (CVODE:
// its own SUNContext), the base scenario JSON is only read, and the rows of each chunk of runs
// are stored by run index and written in that order, so the file is byte-identical for every
// --jobs, and memory does not grow with the number of runs.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "acuav/io/number_format.hpp"
#include "acuav/scenario/parallel_for.hpp"
#include "acuav/scenario/sweep.hpp"
#include "common.hpp"
#include "scenario_source.hpp"
#include "sweep_output.hpp"
#include "sweep_plan.hpp"
#include "sweep_sample.hpp"

namespace acuav::cli {
namespace {

constexpr unsigned kSweepMaxJobs = 1024;

struct SweepArgs {
  std::string scenario, out, t_end, jobs = "1", shard;
  std::vector<std::string> vary, sample;
  std::string runs, seed;
  bool quiet = false;
};

/// A grid point that makes a bad scenario: bad input of the whole sweep (exit 2).
struct BadRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One row of the output, and its status for the report.
struct SweepRow {
  std::string text;  ///< with its '\n'
  RunSummary::Status status = RunSummary::Status::kOk;
  bool passed = false;  ///< sweepPassed()
};

/// Runs handed to the threads at a time: their rows are written, in run order, before the next
/// are run, so memory does not grow with the number of runs.
constexpr std::size_t kSweepChunkPerJob = 256;

/// Run `index` = g N + s: grid point g with sample s of the N per point (sweep_sample.hpp); its
/// values (the grid's, then the draws), its scenario, its run, its CSV row.
SweepRow runSweepPoint(const SweepPlan& plan, const SweepSampling& sampling, const SweepColumns& cols, std::size_t index) {
  const std::size_t per = sampling.perPoint();
  std::vector<double> point = plan.gridPoint(index / per);
  if (sampling.active()) {
    const std::vector<double> drawn = sampling.point(index % per);
    point.insert(point.end(), drawn.begin(), drawn.end());
  }
  Scenario s;
  try {
    s = plan.scenarioAt(point);
  } catch (const std::exception& e) {
    std::string values;
    for (std::size_t a = 0; a < point.size(); ++a)
      values += (a ? ", " : "") + cols.paths[a] + " = " + io::formatNumber(point[a]);
    throw BadRun("sweep run " + std::to_string(index) + (values.empty() ? "" : " (" + values + ")") + ": " + e.what());
  }
  const RunSummary r = summarizeRun(s);
  return {cols.row(index, point, s, r), r.status, sweepPassed(r, cols.targets.empty())};
}

unsigned parseJobs(const std::string& text) {
  const std::size_t j = parseCount("--jobs", text, 0, kSweepMaxJobs);
  if (j > 0) return static_cast<unsigned>(j);
  return std::max(1u, std::thread::hardware_concurrency());
}

/// "K/N" with 1 <= K <= N.
std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::string msg = "--shard: expected K/N with 1 <= K <= N (run the K-th of N slices), got '" + text + "'";
  if (slash == std::string::npos) throw UsageError(msg);
  const std::size_t k = parseCount("--shard: K of K/N", text.substr(0, slash), 1, kSweepMaxRuns);
  const std::size_t n = parseCount("--shard: N of K/N", text.substr(slash + 1), 1, kSweepMaxRuns);
  if (k > n) throw UsageError(msg);
  return {k, n};
}

std::string sweepSeconds(double t) { return io::formatShort(t, 6); }

int runSweep(const SweepArgs& a) {
  // 1. The scenario, read once; the base must itself be a valid scenario.
  SweepPlan plan;
  plan.source = readScenarioSource(a.scenario);
  CommandFiles files;  // --out may not be the scenario or a file it reads
  addScenarioInputs(files, plan.source);
  files.output("--out", a.out);
  files.check();
  const Scenario base = plan.source.load();  // every check of the file, with its message
  for (const auto& w : base.warnings) std::cerr << "acuav: warning: " << plan.source.path << ": " << w << "\n";
  try {
    validateScenario(base);
  } catch (const InvalidInputError& e) {
    throw UsageError(std::string("--scenario: ") + e.what());
  }
  plan.full = writtenOutDocument(plan.source.doc, base);
  if (!a.t_end.empty()) {
    plan.t_end = parseFiniteNumber("--t-end", a.t_end);
    if (*plan.t_end < base.t0)
      throw UsageError("--t-end: expected a time >= t0 = " + io::formatNumber(base.t0) + " s, got " + a.t_end);
  }

  // 2. The grid, its slice and the threads.
  for (const std::string& v : a.vary) addSweepAxis(plan, v);
  const SweepSampling sampling = addSweepSamples(plan, a.sample, a.runs, a.seed);
  SweepColumns cols;
  for (const SweepAxis& ax : plan.grid.axes) cols.paths.push_back(ax.path);
  for (const auto& p : sampling.plan.params) cols.paths.push_back(p.path);
  cols.closed_loop = base.closedLoop();
  if (base.closedLoop()) cols.model_names = sweepModelColumns(base, cols.paths);
  if (base.controller)
    for (const ControlTarget& t : base.controller->targets) cols.targets.push_back(t.metric);
  const std::pair<std::size_t, std::size_t> shard =
      a.shard.empty() ? std::pair<std::size_t, std::size_t>{1, 1} : parseShard(a.shard);
  const std::size_t shard_k = shard.first, shard_n = shard.second;  // plain variables: lambdas capture them (C++17)
  const unsigned jobs_wanted = parseJobs(a.jobs);
  const std::size_t count = shard_k - 1 < plan.runs ? (plan.runs - shard_k) / shard_n + 1 : 0;
  const unsigned jobs = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(jobs_wanted, count)));

  // 3. The output: fails now if it cannot be written.
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);

  // 4. The first lines now; then the runs, this shard's indices shard_k - 1, shard_k - 1 +
  //    shard_n, ..., a chunk at a time, each chunk's rows written in run order.
  std::string first = kSweepMagic + std::to_string(plan.runs) + " scenario=" +
                      std::filesystem::path(plan.source.path).stem().string() + " digest=fnv1a64:" +
                      sweepDigest(plan.source.doc.dump()) + " t_end=" +
                      (plan.t_end ? io::formatNumber(*plan.t_end) : std::string("scenario"));
  for (const SweepAxis& ax : plan.grid.axes) first += " vary=" + ax.path + ax.spec;
  first += sampling.describe();
  std::ostream& os = out->stream();
  os << first << '\n' << cols.header();
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::atomic<std::size_t> done{0};
  double next_report = 1.0;
  auto tick = [&] {
    if (a.quiet || wall() < next_report) return;
    next_report = wall() + 1.0;
    std::cerr << "acuav sweep: " << done.load() << " of " << count << " runs done, " << sweepSeconds(wall()) << " s wall\n";
  };
  const std::size_t chunk = kSweepChunkPerJob * jobs;
  std::vector<SweepRow> rows(std::min(chunk, count));
  std::size_t ok = 0, event = 0, passed = 0;
  for (std::size_t from = 0; from < count; from += chunk) {
    const std::size_t n = std::min(chunk, count - from);
    try {
      parallelFor(n, jobs, [&](std::size_t k) {
        rows[k] = runSweepPoint(plan, sampling, cols, shard_k - 1 + (from + k) * shard_n);
        ++done;
      }, tick);
    } catch (const BadRun& e) {
      throw UsageError(e.what());
    }
    for (std::size_t k = 0; k < n; ++k) {
      os << rows[k].text;
      ok += rows[k].status == RunSummary::Status::kOk;
      event += rows[k].status == RunSummary::Status::kEvent;
      passed += rows[k].passed;
    }
  }

  // 5. Rename, report.
  out->commit();
  if (a.quiet) return 0;
  std::cerr << "acuav sweep: " << count << " of " << plan.runs << " runs";
  if (shard_n > 1) std::cerr << " (shard " << shard_k << "/" << shard_n << ")";
  std::cerr << " in " << sweepSeconds(wall()) << " s wall on " << jobs << (jobs == 1 ? " thread" : " threads") << ": "
            << ok << " ok, " << event << " stopped by an event, " << count - ok - event << " failed; "
            << passRateText(passed, count, !cols.targets.empty()) << " -> " << a.out << "\n";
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
