// `acuav sweep-report sweep.csv --out-dir D`: the report of a sweep (pass rates with Wilson
// intervals, metric quantiles, rank correlations, worst runs, PNG figures, report.md). The
// statistics and plots are scripts/sweep_report.py (numpy, scipy, matplotlib); this command
// finds that script and a Python that has them, and runs it with the same arguments
// (docs/cli.md, "acuav sweep-report").

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>
#include <vector>

#include "command.hpp"

namespace acuav::cli {
namespace {

struct SweepReportArgs {
  std::string csv, out_dir, worst, plots = "summary";
  std::vector<std::string> worst_by, metric;
};

/// sweep_report.py, looked up in order: $ACUAV_SWEEP_REPORT_PY; next to the executable
/// (<bin>/../share/acuav/ when installed, <bin>/../scripts/ in a build tree inside the source);
/// the source tree this program was compiled from.
std::string sweepReportScript() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("ACUAV_SWEEP_REPORT_PY"); env != nullptr && *env != '\0') {
    if (!fs::is_regular_file(env)) throw UsageError(std::string("ACUAV_SWEEP_REPORT_PY: no such file '") + env + "'");
    return env;
  }
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / "share" / "acuav" / "sweep_report.py");
    candidates.push_back(exe.parent_path() / ".." / "scripts" / "sweep_report.py");
  }
  candidates.push_back(fs::path(__FILE__).parent_path() / ".." / ".." / "scripts" / "sweep_report.py");
  for (const fs::path& p : candidates)
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  std::string tried;
  for (const fs::path& p : candidates) tried += (tried.empty() ? "" : ", ") + p.lexically_normal().string();
  throw UsageError("sweep-report: cannot find sweep_report.py (looked at " + tried + "; set ACUAV_SWEEP_REPORT_PY)");
}

/// $ACUAV_PYTHON, else /usr/bin/python3 (Debian's, with python3-numpy/scipy/matplotlib), else
/// python3 on PATH.
std::string sweepReportPython() {
  if (const char* env = std::getenv("ACUAV_PYTHON"); env != nullptr && *env != '\0') return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

int runSweepReport(const SweepReportArgs& a) {
  const std::string script = sweepReportScript(), python = sweepReportPython();
  std::vector<std::string> args{python, script, a.csv, "--out-dir", a.out_dir, "--plots", a.plots};
  if (!a.worst.empty()) args.insert(args.end(), {"--worst", a.worst});
  for (const std::string& m : a.worst_by) args.insert(args.end(), {"--worst-by", m});
  for (const std::string& m : a.metric) args.insert(args.end(), {"--metric", m});
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());  // NOLINT(performance-inefficient-vector-operation): error-message / setup path, not the hot loop
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("sweep-report: fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::execvp(argv[0], argv.data());
    const std::string msg = "acuav: sweep-report: cannot run '" + python + "': " + std::strerror(errno) +
                            " (set ACUAV_PYTHON to a Python 3 with numpy, scipy and matplotlib)\n";
    const ssize_t ignored = ::write(STDERR_FILENO, msg.data(), msg.size());
    static_cast<void>(ignored);
    ::_exit(kExitBadInput);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("sweep-report: waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  throw std::runtime_error("sweep-report: " + script + " ended by signal " + std::to_string(WTERMSIG(status)));
}

const CommandRegistrar kSweepReport{Command{
    "sweep-report",
    "Report of a sweep: pass rates (Wilson 95 %), metric quantiles, rank correlations, worst runs, plots",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SweepReportArgs>();
      sub.add_option("csv", a->csv, "the output of acuav sweep or sweep-merge")->required()->type_name("sweep.csv");
      sub.add_option("--out-dir", a->out_dir, "folder for report.md, report.json and the PNGs (created, with its parents)")
          ->required()
          ->type_name("D");
      sub.add_option("--worst", a->worst, "how many worst runs to list (default 10)")->type_name("N");
      sub.add_option("--worst-by", a->worst_by, "list the worst runs by this metric (repeatable; default: the targets' metrics)")
          ->type_name("METRIC")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_option("--metric", a->metric, "report only this metric (repeatable; default: every metric column)")
          ->type_name("METRIC")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_option("--plots", a->plots,
                     "summary (default): the pass rates, the sensitivity and the --worst-by metrics; all: every metric that varies; none")
          ->type_name("summary|all|none")
          ->check(CLI::IsMember({"summary", "all", "none"}));
      sub.footer(
          "Columns: run, the parameters (--vary and --sample paths), status, reason, then the\n"
          "  results. A result column named pass:X (or pass_X, X_pass, X_passed, all_passed) holding\n"
          "  only true/false (1/0) is a target; every other numeric result is a metric. status = ok is\n"
          "  a target too.\n"
          "report.md has, in this order:\n"
          "  - targets: the pass rate with its Wilson 95 % score interval;\n"
          "  - metrics: the 5, 50 and 95 % quantiles and the maximum (failed runs left out, counted);\n"
          "    a metric with one value in every run says 'constant: VALUE' and gets no figure;\n"
          "  - sensitivity: Spearman's rank correlation of each metric with each parameter;\n"
          "  - the worst runs (largest values; failed runs first) with their parameters;\n"
          "  - the figures: pass_rates.png, sensitivity.png, and hist_<metric>.png and\n"
          "    scatter_<metric>.png (one panel per parameter) of the --worst-by metrics\n"
          "    (--plots all: of every metric that varies).\n"
          "  report.json holds the same numbers. The input is checked before anything is drawn,\n"
          "  and the files go into place only when all are written: a failed report leaves D as it\n"
          "  was.\n"
          "Runs scripts/sweep_report.py (installed as share/acuav/sweep_report.py; or\n"
          "  $ACUAV_SWEEP_REPORT_PY) with $ACUAV_PYTHON, else /usr/bin/python3: it needs numpy,\n"
          "  scipy and matplotlib (Debian: python3-numpy python3-scipy python3-matplotlib).\n"
          "Example: acuav sweep-report sweep.csv --out-dir report\n"
          "Exit status: 0 success; 2 a failed report (not a sweep output, a bad field, an --out-dir\n"
          "  that cannot be written, no Python with those modules), one line on stderr.");
      return [a]() { return runSweepReport(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
