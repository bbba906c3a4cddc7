// `acuav simulate`: integrate a scenario (examples/scenarios/*.json, docs/scenarios.md) with
// CVODE (BDF or Adams) or fixed-step RK4 and write the trajectory as CSV.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(ACUAV_HAVE_CVODE)
#include "acuav/integration/cvode.hpp"  // src/CMakeLists.txt defines ACUAV_HAVE_CVODE with acuav::cvode
#endif
#include "acuav/integration/rk4.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "common.hpp"

namespace acuav::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateArgs {
  std::string scenario, out;
  std::string t_end, dt_out, rtol, atol, integrator, rk4_step, jacobian, max_steps;
  ModelOption model;
  LoadFlags loads;
  bool reactions = false;
  bool quiet = false;
};

// ---- scenario lookup -------------------------------------------------------------------------

/// Where a scenario NAME is looked up, in order (docs/scenarios.md):
///  1. every directory of $ACUAV_SCENARIO_PATH (colon-separated),
///  2. next to the executable: <bin>/../share/acuav/scenarios (installed),
///     <bin>/../examples/scenarios and <bin>/examples/scenarios (build trees inside the source),
///  3. the source tree this program was compiled from (<src>/examples/scenarios).
std::vector<fs::path> scenarioSearchDirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("ACUAV_SCENARIO_PATH")) {
    std::string s(env), cur;
    std::stringstream ss(s);
    while (std::getline(ss, cur, ':'))
      if (!cur.empty()) dirs.emplace_back(cur);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    dirs.push_back(bin / ".." / "share" / "acuav" / "scenarios");
    dirs.push_back(bin / ".." / "examples" / "scenarios");
    dirs.push_back(bin / "examples" / "scenarios");
  }
  dirs.push_back(fs::path(__FILE__).parent_path() / ".." / ".." / "examples" / "scenarios");
  return dirs;
}

/// FILE (contains '/' or ends in .json) or NAME (hover, open-loop = open_loop, free).
std::string resolveScenario(const std::string& arg) {
  const bool is_file = arg.find('/') != std::string::npos ||
                       (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".json") == 0);
  std::error_code ec;
  if (is_file) {
    if (!fs::is_regular_file(arg, ec))
      throw UsageError("--scenario: no such scenario file '" + arg + "'");
    return arg;
  }
  std::string stem = arg;
  for (char& c : stem)
    if (c == '-') c = '_';
  std::vector<std::string> tried;
  std::vector<std::string> available;
  for (const fs::path& d : scenarioSearchDirs()) {
    const fs::path p = d / (stem + ".json");
    if (fs::is_regular_file(p, ec)) return fs::weakly_canonical(p, ec).string();
    if (fs::is_directory(d, ec)) {
      tried.push_back(fs::weakly_canonical(d, ec).string());
      for (const auto& e : fs::directory_iterator(d, ec))
        if (e.path().extension() == ".json") available.push_back(e.path().stem().string());
    }
  }
  std::string msg = "--scenario: unknown scenario '" + arg + "'";
  if (!tried.empty()) {
    msg += " (looked in";
    for (const auto& t : tried) msg += " " + t;
    msg += ")";
  }
  std::sort(available.begin(), available.end());
  available.erase(std::unique(available.begin(), available.end()), available.end());
  if (!available.empty()) {
    msg += "; available:";
    for (const auto& a : available) msg += " " + a;
  }
  throw UsageError(msg + "; or give a FILE.json");
}

// ---- the output file -------------------------------------------------------------------------

/// Writes to "<out>.tmp.<pid>" and renames to <out> on success; removes the temporary on failure.
class AtomicOutput {
 public:
  explicit AtomicOutput(const std::string& path) : path_(path) {
    std::error_code ec;
    if (path.empty()) throw UsageError("--out: expected a file name, got an empty string");
    if (fs::is_directory(path, ec)) throw UsageError("--out: '" + path + "' is a directory; expected a file name");
    tmp_ = path + ".tmp." + std::to_string(::getpid());
    file_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!file_) {
      const int err = errno;
      throw UsageError("--out: cannot write '" + path + "': " + std::strerror(err));
    }
  }
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput() {
    if (!committed_) {
      file_.close();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  std::ostream& stream() { return file_; }
  void commit() {
    file_.flush();
    if (!file_) throw std::runtime_error("--out: writing '" + tmp_ + "' failed (disk full?)");
    file_.close();
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) throw std::runtime_error("--out: cannot rename '" + tmp_ + "' to '" + path_ + "': " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  std::ofstream file_;
  bool committed_ = false;
};

// ---- the run ---------------------------------------------------------------------------------

std::string fmt(double v, int digits = 6) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

/// Prints progress on stderr once the run has taken a second of wall time, then every second.
struct Progress {
  double t0, t_end;
  bool quiet;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double next_report = 1.0;
  void operator()(double t) {
    if (quiet) return;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (wall < next_report) return;
    next_report = wall + 1.0;
    const double frac = t_end > t0 ? (t - t0) / (t_end - t0) : 1.0;
    std::cerr << "acuav simulate: t = " << fmt(t, 4) << " s of " << fmt(t_end, 4) << " s ("
              << fmt(100 * frac, 3) << "%), " << fmt(wall, 3) << " s wall\n";
  }
};

/// Column groups beyond the base 25: --reactions adds the twenty R (F1c1 ... M242). Further
/// groups (e.g. --stewart: s1 s2 s3 f1 f2 f3) belong here, in this order, after the reactions.
void addExtraColumns(io::TrajectoryCsvWriter& w, const SimulateArgs& a, const io::Scenario& s) {
  if (a.reactions) io::addReactionColumns(w, s.model, s.loads);
}

template <typename Integrator>
IntegrationResult runIntegrator(Integrator& sim, const io::Scenario& s, io::TrajectoryCsvWriter& w,
                                const std::vector<double>& times, Progress& progress) {
  sim.setEvents(s.events.build());
  sim.setBreakpoints(s.torques.breakpoints());
  auto observer = [&](double t, const VecX& x) {
    w.writeRow(t, x, s.torques.at(t));
    progress(t);
  };
  return sim.integrate(s.t0, s.x0(), times, observer);
}

int runSimulate(const SimulateArgs& a) {
  // 1. Scenario, with --params and the load switches in place of the file's settings.
  const std::string path = resolveScenario(a.scenario);
  io::ScenarioOverrides ov;
  if (!a.model.path.empty()) ov.model = a.model.load();
  const LoadFlags& lf = a.loads;
  if (lf.no_aero || lf.no_lift || lf.no_drag_moment || lf.no_downwash || lf.no_damping ||
      lf.no_translational_drag)
    ov.loads = lf.options();
  io::Scenario s = io::loadScenario(path, ov);
  for (const auto& wmsg : s.warnings) std::cerr << "acuav: warning: " << path << ": " << wmsg << "\n";

  // 2. Command-line overrides.
  if (!a.t_end.empty()) {
    s.t_end = parseFiniteNumber("--t-end", a.t_end);
    if (s.t_end < s.t0)
      throw UsageError("--t-end: expected a time >= t0 = " + formatNumber(s.t0) + " s, got " + a.t_end);
  }
  if (!a.dt_out.empty()) {
    s.dt_out = parseFiniteNumber("--dt-out", a.dt_out);
    if (!(s.dt_out > 0)) throw UsageError("--dt-out: expected a positive interval [s], got " + a.dt_out);
  }
  auto positive = [](const char* flag, const std::string& text) {
    const double v = parseFiniteNumber(flag, text);
    if (!(v > 0)) throw UsageError(std::string(flag) + ": expected a positive number, got " + text);
    return v;
  };
  if (!a.rtol.empty()) s.integrator.rtol = positive("--rtol", a.rtol);
  if (!a.atol.empty()) s.integrator.atol = positive("--atol", a.atol);
  if (!a.rk4_step.empty()) s.integrator.rk4_step = positive("--rk4-step", a.rk4_step);
  if (!a.max_steps.empty()) {
    const double v = positive("--max-steps", a.max_steps);
    if (v != std::floor(v) || v > 1e15) throw UsageError("--max-steps: expected a positive integer, got " + a.max_steps);
    s.integrator.max_steps = static_cast<long>(v);
  }
  if (!a.integrator.empty()) {
    if (a.integrator == "cvode-bdf") s.integrator.kind = io::IntegratorKind::kCvodeBdf;
    else if (a.integrator == "cvode-adams") s.integrator.kind = io::IntegratorKind::kCvodeAdams;
    else if (a.integrator == "rk4") s.integrator.kind = io::IntegratorKind::kRk4;
    else throw UsageError("--integrator: expected cvode-bdf, cvode-adams or rk4, got '" + a.integrator + "'");
  }
  if (!a.jacobian.empty()) {
    if (a.jacobian == "exact") s.integrator.exact_jacobian = true;
    else if (a.jacobian == "dq") s.integrator.exact_jacobian = false;
    else throw UsageError("--jacobian: expected exact or dq, got '" + a.jacobian + "'");
  }
  const std::vector<double> times = outputTimes(s.t0, s.t_end, s.dt_out);
  if (times.size() > 50'000'000)
    throw UsageError("--dt-out: " + std::to_string(times.size()) + " rows; choose a larger interval");

  // 3. Output: header now, rows as they come, rename at the end.
  AtomicOutput out(a.out);
  io::TrajectoryCsvWriter writer(out.stream());
  addExtraColumns(writer, a, s);
  writer.writeHeader();

  // 4. Integrate.
  Progress progress{s.t0, s.t_end, a.quiet};
  const io::IntegratorSettings& I = s.integrator;
  std::string label = io::integratorName(I.kind);
  IntegrationResult res;
  IntegratorStats stats;
  try {
    if (I.kind == io::IntegratorKind::kRk4) {
      label += " (step " + fmt(I.rk4_step) + " s)";
      Rk4Integrator<io::TorqueSchedule> sim(s.model, s.torques, s.loads, Rk4Options{I.rk4_step});
      try {
        res = runIntegrator(sim, s, writer, times, progress);
      } catch (...) {
        stats = sim.stats();
        throw;
      }
    } else {
#if defined(ACUAV_HAVE_CVODE)
      CvodeOptions o;
      o.method = I.kind == io::IntegratorKind::kCvodeAdams ? CvodeMethod::kAdams : CvodeMethod::kBdf;
      o.rtol = I.rtol;
      o.atol = I.atol;
      o.max_steps = I.max_steps;
      o.max_step = I.max_step;
      o.jacobian = I.exact_jacobian ? CvodeJacobian::kExact : CvodeJacobian::kDifferenceQuotient;
      label += " (rtol " + fmt(I.rtol) + ", atol " + fmt(I.atol) + ", Jacobian " +
               (I.exact_jacobian ? "exact" : "difference quotients") + ")";
      CvodeIntegrator<io::TorqueSchedule> sim(s.model, s.torques, s.loads, o);
      try {
        res = runIntegrator(sim, s, writer, times, progress);
      } catch (...) {
        stats = sim.stats();
        throw;
      }
#else
      throw UsageError(std::string("--integrator ") + io::integratorName(I.kind) +
                       ": this acuav was built without SUNDIALS (CVODE); use --integrator rk4");
#endif
    }
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    // A failure of the run itself (divergence, gimbal lock, CVODE): exit 1, nothing written.
    std::cerr << "acuav simulate: " << label << " failed; statistics up to t = " << fmt(stats.t_reached)
              << " s: " << formatStats(stats) << "\n";
    throw std::runtime_error("simulate '" + s.name + "': " + e.what() + " (no output written)");
  }
  out.commit();

  // 5. Report (stderr).
  const double span = res.t_final - s.t0;
  const double wall = res.stats.wall_seconds;
  std::cerr << "acuav simulate: " << s.name << ": " << label << ": " << fmt(span) << " s simulated in "
            << fmt(wall, 4) << " s wall";
  if (wall > 0 && span > 0) std::cerr << " (" << fmt(span / wall, 4) << "x real time)";
  std::cerr << ", " << res.rows << " rows -> " << a.out << "\n";
  std::cerr << "acuav simulate: " << formatStats(res.stats) << "\n";
  if (res.event)
    std::cerr << "acuav simulate: stopped by the event '" << res.event->name << "' at t = "
              << formatNumber(res.event->t) << " s\n";
  return 0;
}

const CommandRegistrar kRegistrar{Command{
    "simulate",
    "Integrate a scenario (hover, open-loop, free, or a FILE.json) and write the trajectory as CSV",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SimulateArgs>();
      sub.add_option("--scenario", a->scenario,
                     "scenario NAME (hover, open-loop, free: examples/scenarios/NAME.json, see "
                     "docs/scenarios.md for the lookup) or a FILE.json")
          ->required()
          ->type_name("NAME|FILE");
      a->model.add(sub);
      sub.add_option("--t-end", a->t_end, "end time [s] (default: the scenario's time.t_end)")->type_name("T");
      sub.add_option("--dt-out", a->dt_out, "output interval [s] (default: the scenario's time.dt_out)")->type_name("DT");
      sub.add_option("--rtol", a->rtol, "CVODE relative tolerance (default: scenario, else 1e-8)")->type_name("R");
      sub.add_option("--atol", a->atol, "CVODE absolute tolerance (default: scenario, else 1e-10)")->type_name("A");
      sub.add_option("--integrator", a->integrator, "cvode-bdf (default), cvode-adams or rk4")
          ->type_name("cvode-bdf|cvode-adams|rk4");
      sub.add_option("--rk4-step", a->rk4_step, "RK4 fixed step [s] (default: scenario, else 1e-3)")->type_name("H");
      sub.add_option("--jacobian", a->jacobian,
                     "CVODE Newton matrix: dq = CVODE's difference quotients (default), exact = "
                     "automatic differentiation")
          ->type_name("dq|exact");
      sub.add_option("--max-steps", a->max_steps, "CVODE steps per output interval (default 500000)")->type_name("N");
      a->loads.add(sub);
      sub.add_flag("--reactions", a->reactions, "append the 20 reactions F1c1 ... M242 (Eq. 3.85)");
      sub.add_flag("--quiet", a->quiet, "no progress lines (the final statistics are still printed)");
      sub.add_option("--out", a->out, "output CSV (written to a temporary file, renamed on success)")
          ->required()
          ->type_name("traj.csv");
      sub.footer(
          "Output: CSV, header\n"
          "  t x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4 x_dot ... theta4_dot T1c3 Tc22 T233 T243\n"
          "  [+ F1c1 ... M242 with --reactions], comma-separated, SI units and radians,\n"
          "  17 significant digits, one row per output time t0, t0 + DT, ..., t_end.\n"
          "A run that takes more than a second prints progress on stderr; at the end it prints the\n"
          "integrator statistics and the wall time (stderr). An event of the scenario (ground,\n"
          "tilt limit) ends the run early; its time is the last row.\n"
          "Exit status: 0 success; 2 bad input (unknown scenario, bad scenario field, negative or\n"
          "NaN --t-end, --dt-out <= 0, unwritable --out); 1 the run failed (divergence,\n"
          "gimbal lock, CVODE error): nothing is written then.");
      return [a]() { return runSimulate(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
