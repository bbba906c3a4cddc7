// `acuav simulate`: integrate a scenario (examples/scenarios/*.json, docs/scenarios.md) with
// CVODE (BDF or Adams) or fixed-step RK4 and write the trajectory as CSV. An open-loop scenario
// takes its torques from the file ("torques"); a closed-loop scenario ("controller") runs the
// computed-torque controller of include/acuav/control/ and writes metrics.json as well.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(ACUAV_HAVE_CVODE)
#include "acuav/control/simulate.hpp"  // includes integration/cvode.hpp
#include "acuav/io/control_scenario_json.hpp"
#endif
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/stewart_columns.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "common.hpp"
#include "scenario_integrator.hpp"
#include "scenario_lookup.hpp"

namespace acuav::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateArgs {
  std::string scenario, out;
  std::string t_end, dt_out, rtol, atol, integrator, rk4_step, jacobian, max_steps;
  std::string metrics, mass_scale;
  ModelOption model;
  LoadFlags loads;
  bool reactions = false;
  bool stewart = false;
  bool check = false;
  bool quiet = false;
};

// ---- the output files ------------------------------------------------------------------------

/// Opens `path` through io::AtomicFile (temporary file, renamed on commit()); a path that cannot
/// be written is bad input (exit 2), named with the flag.
std::unique_ptr<io::AtomicFile> openOutput(const char* flag, const std::string& path) {
  try {
    return std::make_unique<io::AtomicFile>(path);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string(flag) + ": " + e.what());
  }
}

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

/// Column groups after the base 25 (and, closed loop, the controller's reference columns):
/// --reactions adds the twenty R (F1c1 ... M242), --stewart the legs s1 s2 s3 f1 f2 f3.
void addExtraColumns(io::TrajectoryCsvWriter& w, const SimulateArgs& a, const Model& model,
                     const LoadOptions& loads, const VecX& x0) {
  if (a.reactions) io::addReactionColumns(w, model, loads);
  if (!a.stewart) return;
  stewart::Geometry g;
  try {
    g = stewart::Geometry::fromModel(model);
  } catch (const std::exception& e) {
    throw UsageError(std::string("--stewart: ") + e.what());
  }
  // The forces need a regular pose from the first row on. With phi3'' = 0 the neutral pose (and
  // the whole line phi3 = 0) is singular (docs/stewart.md): say so now, not after the run.
  const double c = io::stewartCondition(model, x0);
  if (!(c <= stewart::kDefaultMaxCondition))
    throw UsageError("--stewart: the initial pose phi2 = " + formatNumber(x0[kPhi2]) + " rad, phi3 = " +
                     formatNumber(x0[kPhi3]) + " rad is singular for the legs (cond(H) = " + formatNumber(c) +
                     ", phi3'' = " + formatNumber(g.phi3pp) +
                     " rad): the leg forces are undefined there; set \"phi3pp\" in the parameter file, e.g. "
                     "1.0471975511965976 (pi/3, docs/stewart.md)");
  io::addStewartColumns(w, model, loads);
}

/// The command-line overrides of the time span and the integrator, parsed once.
struct RunOverrides {
  std::optional<double> t_end, dt_out, rtol, atol, rk4_step;
  std::optional<long> max_steps;
  std::optional<io::IntegratorKind> kind;
  std::optional<bool> exact_jacobian;

  explicit RunOverrides(const SimulateArgs& a) {
    auto positive = [](const char* flag, const std::string& text) {
      const double v = parseFiniteNumber(flag, text);
      if (!(v > 0)) throw UsageError(std::string(flag) + ": expected a positive number, got " + text);
      return v;
    };
    if (!a.t_end.empty()) t_end = parseFiniteNumber("--t-end", a.t_end);
    if (!a.dt_out.empty()) {
      dt_out = parseFiniteNumber("--dt-out", a.dt_out);
      if (!(*dt_out > 0)) throw UsageError("--dt-out: expected a positive interval [s], got " + a.dt_out);
    }
    if (!a.rtol.empty()) rtol = positive("--rtol", a.rtol);
    if (!a.atol.empty()) atol = positive("--atol", a.atol);
    if (!a.rk4_step.empty()) rk4_step = positive("--rk4-step", a.rk4_step);
    if (!a.max_steps.empty()) {
      const double v = positive("--max-steps", a.max_steps);
      if (v != std::floor(v) || v > 1e15) throw UsageError("--max-steps: expected a positive integer, got " + a.max_steps);
      max_steps = static_cast<long>(v);
    }
    if (!a.integrator.empty()) {
      if (a.integrator == "cvode-bdf") kind = io::IntegratorKind::kCvodeBdf;
      else if (a.integrator == "cvode-adams") kind = io::IntegratorKind::kCvodeAdams;
      else if (a.integrator == "rk4") kind = io::IntegratorKind::kRk4;
      else throw UsageError("--integrator: expected cvode-bdf, cvode-adams or rk4, got '" + a.integrator + "'");
    }
    if (!a.jacobian.empty()) {
      if (a.jacobian == "exact") exact_jacobian = true;
      else if (a.jacobian == "dq") exact_jacobian = false;
      else throw UsageError("--jacobian: expected exact or dq, got '" + a.jacobian + "'");
    }
  }

  /// Applies the overrides to the time span and the integrator settings of a scenario file.
  void apply(double t0, double& t_end_s, double& dt_out_s, io::IntegratorSettings& I) const {
    if (t_end) {
      if (*t_end < t0)
        throw UsageError("--t-end: expected a time >= t0 = " + formatNumber(t0) + " s, got " + formatNumber(*t_end));
      t_end_s = *t_end;
    }
    if (dt_out) dt_out_s = *dt_out;
    if (rtol) I.rtol = *rtol;
    if (atol) I.atol = *atol;
    if (rk4_step) I.rk4_step = *rk4_step;
    if (max_steps) I.max_steps = *max_steps;
    if (kind) I.kind = *kind;
    if (exact_jacobian) I.exact_jacobian = *exact_jacobian;
  }
};

std::vector<double> checkedOutputTimes(double t0, double t_end, double dt_out) {
  std::vector<double> times = outputTimes(t0, t_end, dt_out);
  if (times.size() > 50'000'000)
    throw UsageError("--dt-out: " + std::to_string(times.size()) + " rows; choose a larger interval");
  return times;
}

/// The integrator's name and settings, for the report.
std::string integratorLabel(const io::IntegratorSettings& I) {
  std::string label = io::integratorName(I.kind);
  if (I.kind == io::IntegratorKind::kRk4) return label + " (step " + fmt(I.rk4_step) + " s)";
  return label + " (rtol " + fmt(I.rtol) + ", atol " + fmt(I.atol) + ", Jacobian " +
         (I.exact_jacobian ? "exact" : "difference quotients") + ")";
}

/// The final report on stderr: span, wall time, rows, statistics.
void reportRun(const std::string& name, const std::string& label, double t0, const IntegrationResult& res,
               const std::string& out) {
  const double span = res.t_final - t0;
  const double wall = res.stats.wall_seconds;
  std::cerr << "acuav simulate: " << name << ": " << label << ": " << fmt(span) << " s simulated in "
            << fmt(wall, 4) << " s wall";
  if (wall > 0 && span > 0) std::cerr << " (" << fmt(span / wall, 4) << "x real time)";
  std::cerr << ", " << res.rows << " rows -> " << out << "\n";
  std::cerr << "acuav simulate: " << formatStats(res.stats) << "\n";
  if (res.event)
    std::cerr << "acuav simulate: stopped by the event '" << res.event->name << "' at t = "
              << formatNumber(res.event->t) << " s\n";
}

/// A failure of the run itself (divergence, gimbal lock, CVODE): exit 2 with one line that
/// carries the statistics up to the failure. The output is not written (a previous one stays
/// intact); the rows up to the failure, if any, are kept in `partial` and the line says where.
[[noreturn]] void failRun(const std::string& name, const std::string& label, const IntegratorStats& stats,
                          const std::exception& e, io::AtomicFile* partial = nullptr) {
  std::string kept;
  if (partial) kept = partial->keepPartial();
  throw UsageError("simulate '" + name + "': " + e.what() + " (output not written" +
                   (kept.empty() ? std::string() : "; the rows up to the failure are in '" + kept + "'") +
                   "; " + label + ", statistics up to t = " + fmt(stats.t_reached) + " s: " +
                   formatStats(stats) + ")");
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

/// Whether the scenario file has a "controller" object (a closed-loop scenario). A file that
/// does not parse is left to the loaders, which report the error.
bool isClosedLoopScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false, true);
  return !j.is_discarded() && j.is_object() && j.contains("controller");
}

io::ScenarioOverrides scenarioOverrides(const SimulateArgs& a) {
  io::ScenarioOverrides ov;
  if (!a.model.path.empty()) ov.model = a.model.load();
  const LoadFlags& lf = a.loads;
  if (lf.no_aero || lf.no_lift || lf.no_drag_moment || lf.no_downwash || lf.no_damping ||
      lf.no_translational_drag)
    ov.loads = lf.options();
  return ov;
}

int runOpenLoop(const SimulateArgs& a, const std::string& path) {
  if (!a.metrics.empty() || !a.mass_scale.empty() || a.check)
    throw UsageError(std::string(!a.metrics.empty() ? "--metrics" : (!a.mass_scale.empty() ? "--mass-scale" : "--check")) +
                     ": only for a closed-loop scenario (one with a \"controller\"); '" + path +
                     "' is open loop");
  // 1. Scenario, with --params, the load switches and the time/integrator flags in place of the file's.
  io::Scenario s = io::loadScenario(path, scenarioOverrides(a));
  for (const auto& wmsg : s.warnings) std::cerr << "acuav: warning: " << path << ": " << wmsg << "\n";
  RunOverrides(a).apply(s.t0, s.t_end, s.dt_out, s.integrator);
  const std::vector<double> times = checkedOutputTimes(s.t0, s.t_end, s.dt_out);

  // 2. Output: header now, rows as they come, rename at the end (a failure removes the
  //    temporary file and leaves a previous output intact).
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);
  io::TrajectoryCsvWriter writer(out->stream());
  addExtraColumns(writer, a, s.model, s.loads, s.x0());
  writer.writeHeader();

  // 3. Integrate.
  Progress progress{s.t0, s.t_end, a.quiet};
  const io::IntegratorSettings& I = s.integrator;
  const std::string label = integratorLabel(I);
  const IntegrationResult res = withScenarioIntegrator(s, [&](auto& sim) {
    try {
      return runIntegrator(sim, s, writer, times, progress);
    } catch (const UsageError&) {
      throw;
    } catch (const std::exception& e) {
      failRun(s.name, label, sim.stats(), e, out.get());
    }
  });
  out->commit();
  reportRun(s.name, label, s.t0, res, a.out);
  return 0;
}

#if defined(ACUAV_HAVE_CVODE)
/// metrics.json beside the trajectory unless --metrics names it.
std::string metricsPath(const SimulateArgs& a) {
  if (!a.metrics.empty()) return a.metrics;
  const std::filesystem::path dir = std::filesystem::path(a.out).parent_path();
  return (dir / "metrics.json").string();
}

int runClosedLoopFile(const SimulateArgs& a, const std::string& path) {
  // 1. Scenario (plant part as for open loop, then "controller"), overrides.
  io::ClosedLoopScenarioFile f = io::loadClosedLoopScenario(path, scenarioOverrides(a));
  for (const auto& wmsg : f.plant.warnings) std::cerr << "acuav: warning: " << path << ": " << wmsg << "\n";
  io::IntegratorSettings& I = f.plant.integrator;
  ControlScenario& c = f.control;
  RunOverrides(a).apply(c.t0, c.t_end, c.dt_out, I);
  if (I.exact_jacobian)
    throw UsageError("--jacobian exact: not available in closed loop (the controller is not differentiated); use dq");
  c.integrator = I.kind == io::IntegratorKind::kRk4          ? ClosedLoopIntegrator::kRk4
                 : I.kind == io::IntegratorKind::kCvodeAdams ? ClosedLoopIntegrator::kCvodeAdams
                                                             : ClosedLoopIntegrator::kCvode;
  c.rtol = I.rtol;
  c.atol = I.atol;
  c.rk4_step = I.rk4_step;
  c.max_steps = I.max_steps;
  if (!a.mass_scale.empty()) {
    c.controller_mass_scale = parseFiniteNumber("--mass-scale", a.mass_scale);
    if (!(c.controller_mass_scale > 0))
      throw UsageError("--mass-scale: expected a positive factor, got " + a.mass_scale);
  }
  checkedOutputTimes(c.t0, c.t_end, c.dt_out);
  const VecX x0 = c.x0 ? *c.x0 : scenarioInitialState(f.plant.model, f.plant.loads);

  // 2. Outputs: opened (and checked) before the run, committed after it.
  const ControlOutput* current = nullptr;
  auto add_columns = [&](io::TrajectoryCsvWriter& w) {
    w.addColumns(controlColumnNames(), [&current](double, const VecX&, const VecTau<double>&, double* out) {
      controlColumnValues(*current, out);
    });
    addExtraColumns(w, a, f.plant.model, f.plant.loads, x0);
  };
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);
  const std::string mpath = metricsPath(a);
  const std::unique_ptr<io::AtomicFile> mout = openOutput("--metrics", mpath);

  // 3. Run, then write the rows (the controller's outputs are part of each row).
  const std::string label = integratorLabel(I) + ", closed loop";
  ClosedLoopLog log;
  try {
    log = runControlScenario(f.plant.model, c, f.plant.loads);
  } catch (const std::exception& e) {
    IntegratorStats none;
    none.t_reached = c.t0;
    failRun(c.name, label, none, e);
  }
  io::TrajectoryCsvWriter writer(out->stream());
  add_columns(writer);
  writer.writeHeader();
  try {
    for (const ClosedLoopRow& r : log.rows) {
      current = &r.u;
      writer.writeRow(r.t, stackState(r.q, r.qd), r.u.Q);
    }
  } catch (const std::exception& e) {
    failRun(c.name, label, log.result.stats, e);
  }
  const ClosedLoopMetrics m = computeMetrics(log);
  const std::vector<TargetResult> targets = checkTargets(m, c.targets);
  mout->stream() << metricsJson(c.name, m, targets, log.result.stats);
  out->commit();
  mout->commit();

  // 4. Report: the one-screen summary on stdout, the statistics on stderr.
  std::cout << formatSummary(c.name, m, targets, log.result.stats);
  std::cout << "  wrote " << a.out << " and " << mpath << "\n";
  reportRun(c.name, label, c.t0, log.result, a.out);
  bool all = true;
  for (const TargetResult& t : targets) all = all && t.passed;
  return a.check && !all ? 3 : 0;
}
#endif

int runSimulate(const SimulateArgs& a) {
  const std::string path = resolveScenario(a.scenario);
  if (!isClosedLoopScenario(path)) return runOpenLoop(a, path);
#if defined(ACUAV_HAVE_CVODE)
  return runClosedLoopFile(a, path);
#else
  throw UsageError("--scenario " + a.scenario + ": closed-loop scenarios need SUNDIALS (CVODE); this acuav was built without it");
#endif
}

const CommandRegistrar kSimulateRegistrar{Command{
    "simulate",
    "Integrate a scenario (hover, open-loop, free, or a FILE.json) and write the trajectory as CSV",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SimulateArgs>();
      sub.add_option("--scenario", a->scenario,
                     "scenario NAME (hover, open-loop, free, altitude-yaw, xy, mission: "
                     "examples/scenarios/NAME.json, see docs/scenarios.md for the lookup) or a FILE.json")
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
      sub.add_flag("--stewart", a->stewart,
                   "append the Stewart legs s1 s2 s3 [m] and forces f1 f2 f3 [N] from R (docs/stewart.md); "
                   "needs a regular initial pose: set phi3pp in --params (phi3'' = 0 makes hover singular)");
      sub.add_option("--metrics", a->metrics,
                     "closed loop: the metrics file (default: metrics.json beside --out)")
          ->type_name("FILE");
      sub.add_option("--mass-scale", a->mass_scale,
                     "closed loop: the controller's model has every mass times S (robustness check)")
          ->type_name("S");
      sub.add_flag("--check", a->check, "closed loop: exit status 3 when a target of the scenario is missed");
      sub.add_flag("--quiet", a->quiet, "no progress lines (the final statistics are still printed)");
      sub.add_option("--out", a->out, "output CSV (written to a temporary file, renamed on success)")
          ->required()
          ->type_name("traj.csv");
      sub.footer(
          "Scenarios: open loop (the file gives the torques: hover, open-loop, free) or closed loop\n"
          "  (the file has a \"controller\": altitude-yaw, xy, mission; docs/control.md).\n"
          "Output: CSV, header\n"
          "  t x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4 x_dot ... theta4_dot T1c3 Tc22 T233 T243\n"
          "  [closed loop: + x_ref ... condition, the controller's reference and commands]\n"
          "  [+ F1c1 ... M242 with --reactions] [+ s1 s2 s3 f1 f2 f3 with --stewart],\n"
          "  comma-separated, SI units and radians, 17 significant digits, one row per output\n"
          "  time t0, t0 + DT, ..., t_end.\n"
          "Closed loop: also writes metrics.json (tracking errors, maxima, rotor speeds, targets)\n"
          "  and prints a one-screen summary on stdout.\n"
          "A run that takes more than a second prints progress on stderr (open loop); at the end it\n"
          "prints the integrator statistics and the wall time (stderr). An event of the scenario\n"
          "(ground, tilt limit) ends the run early; its time is the last row.\n"
          "Exit status: 0 success; 2 bad input (unknown scenario, bad scenario field, negative or\n"
          "NaN --t-end, --dt-out <= 0, unwritable --out, --stewart at a singular pose) or a failed\n"
          "run (divergence, gimbal lock, CVODE error; the one line names t and the statistics):\n"
          "nothing is written then, a previous output stays intact; 3 with --check, a\n"
          "closed-loop target was missed.\n"
          "Example: acuav simulate --scenario mission --out mission.csv   (also writes ./metrics.json)");
      return [a]() { return runSimulate(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
