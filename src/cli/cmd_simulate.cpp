// `acuav simulate`: run a scenario (examples/scenarios/*.json, docs/scenarios.md) with CVODE
// (BDF or Adams) or fixed-step RK4 through the library's runner (scenario/run.hpp) and write the
// trajectory as CSV. An open-loop scenario takes its torques from the file ("torques"); a
// closed-loop scenario ("controller") runs the computed-torque controller and writes its metrics
// (metrics.json) as well. Parse -> load -> run -> write.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/io/atomic_file.hpp"
#include "acuav/io/metrics_json.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/stewart_columns.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "acuav/scenario/run.hpp"
#include "common.hpp"
#include "scenario_source.hpp"

namespace acuav::cli {
namespace {

struct SimulateArgs {
  std::string scenario, out;
  std::string t_end, dt_out, rtol, atol, integrator, rk4_step, jacobian, max_steps, max_total_steps;
  std::string metrics, mass_scale, controller_params;
  std::vector<std::string> sets;
  ModelOption model;
  LoadFlags loads;
  bool reactions = false;
  bool stewart = false;
  bool check = false;
  bool quiet = false;
};

std::string shortNum(double v, int digits = 6) { return io::formatShort(v, digits); }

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
    std::cerr << "acuav simulate: t = " << shortNum(t, 4) << " s of " << shortNum(t_end, 4) << " s ("
              << shortNum(100 * frac, 3) << "%), " << shortNum(wall, 3) << " s wall\n";
  }
};

/// The largest |f_k| of the Stewart legs over the rows written with forces, and the rows at a
/// singular pose without them (--stewart; f_defined = 0, io/stewart_columns.hpp).
struct LegPeaks {
  double f[3] = {0, 0, 0};
  long rows = 0, singular = 0;
  double first_singular_t = 0, max_cond = 0;
};

/// Column groups after the base 25 (and, closed loop, the controller's columns): --reactions
/// adds the twenty R (F1c1 ... M242), --stewart the legs s1 s2 s3 f1 f2 f3 f_defined (their peak forces
/// go to `peaks`).
void addExtraColumns(io::TrajectoryCsvWriter& w, const SimulateArgs& a, const Model& model, LegPeaks& peaks) {
  if (a.reactions) io::addReactionColumns(w, model);
  if (!a.stewart) return;
  stewart::Geometry g;
  try {
    g = stewart::Geometry::fromModel(model);
  } catch (const std::exception& e) {
    throw UsageError(std::string("--stewart: ") + e.what());
  }
  // At a singular pose of the legs (with phi3'' = 0 the hover pose and the whole line phi3 = 0,
  // docs/stewart.md) the row keeps its lengths and has no forces (f_defined = 0).
  auto data = std::make_shared<Data>();
  w.addColumns(io::stewartColumnNames(), [model, g, data, &peaks](double t, const VecX& x,
                                                                  const VecTau<double>& Q, double* out) {
    const double cond = io::stewartColumnValues(model, *data, g, t, x, Q, out);
    ++peaks.rows;
    if (out[6] == 0) {
      if (peaks.singular++ == 0) peaks.first_singular_t = t;
      peaks.max_cond = std::max(peaks.max_cond, cond);
    }
    for (int k = 0; k < 3; ++k) peaks.f[k] = std::max(peaks.f[k], std::abs(out[3 + k]));
  });
}

/// The note on stderr about the rows without leg forces, or "" when every row has them.
std::string legSingularNote(const LegPeaks& p, double phi3pp) {
  if (p.singular == 0) return "";
  const std::string cond = std::isfinite(p.max_cond) ? shortNum(p.max_cond, 4) : std::string("infinity");
  return "acuav simulate: warning: --stewart: " + std::to_string(p.singular) + " of " +
         std::to_string(p.rows) + " rows (from t = " + shortNum(p.first_singular_t, 6) +
         " s) are at singular poses of the legs (cond(H) up to " + cond + " > " +
         shortNum(stewart::kDefaultMaxCondition, 4) + ", phi3'' = " + shortNum(phi3pp, 6) +
         " rad): their lengths are written, their forces are not defined (f1 f2 f3 = 0, f_defined = 0); "
         "phi3pp = 1.0471975511965976 (pi/3) avoids this (docs/stewart.md)\n";
}

/// "peak leg forces |f1| 1.23, |f2| ..., |f3| ... N (over the rows)".
std::string legPeaksLine(const LegPeaks& p) {
  return "peak leg forces |f1| " + shortNum(p.f[0], 4) + ", |f2| " + shortNum(p.f[1], 4) + ", |f3| " +
         shortNum(p.f[2], 4) + " N (Stewart legs, over the " + std::to_string(p.rows - p.singular) + " of " +
         std::to_string(p.rows) + " rows with forces)";
}

/// The command-line overrides of the time span and the integrator, parsed once; options that do
/// not apply to the integrator that runs are refused (one line, exit 2).
struct RunOverrides {
  std::optional<double> t_end, dt_out, rtol, atol, rk4_step;
  std::optional<long> max_steps, max_total_steps;
  std::optional<IntegratorMethod> kind;  ///< --integrator
  std::optional<JacobianMethod> jacobian;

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
    auto count = [&](const char* flag, const std::string& text) {
      const double v = positive(flag, text);
      if (v != std::floor(v) || v > 1e15) throw UsageError(std::string(flag) + ": expected a positive integer, got " + text);
      return static_cast<long>(v);
    };
    if (!a.max_steps.empty()) max_steps = count("--max-steps", a.max_steps);
    if (!a.max_total_steps.empty()) max_total_steps = count("--max-total-steps", a.max_total_steps);
    if (!a.integrator.empty()) {
      kind = parseIntegratorMethod(a.integrator);
      if (!kind)
        throw UsageError("--integrator: expected one of " + acuav::detail::optionChoices(kIntegratorMethodNames, false) +
                         ", got '" + a.integrator + "'");
    }
    if (!a.jacobian.empty()) {
      jacobian = parseJacobianMethod(a.jacobian);
      if (!jacobian)
        throw UsageError("--jacobian: expected one of " + acuav::detail::optionChoices(kJacobianMethodNames, true) +
                         ", got '" + a.jacobian + "'");
    }
  }

  /// Applies the overrides to the scenario.
  void apply(Scenario& s) const {
    if (t_end) {
      if (*t_end < s.t0)
        throw UsageError("--t-end: expected a time >= t0 = " + formatNumber(s.t0) + " s, got " + formatNumber(*t_end));
      s.t_end = *t_end;
    }
    if (dt_out) s.dt_out = *dt_out;
    IntegratorOptions& I = s.integrator;
    if (kind) I.method = *kind;
    const bool rk4 = I.method == IntegratorMethod::kRk4;
    const std::string method = std::string(integratorMethodName(I.method)) + (kind ? " (--integrator)" : " (the scenario's integrator.method)");
    auto cvodeOnly = [&](const char* flag, bool given) {
      if (given && rk4) throw UsageError(std::string(flag) + ": only for the CVODE integrators; the integrator is " + method);
    };
    cvodeOnly("--rtol", rtol.has_value());
    cvodeOnly("--atol", atol.has_value());
    cvodeOnly("--max-steps", max_steps.has_value());
    cvodeOnly("--jacobian", jacobian.has_value());
    if (rk4_step && !rk4) throw UsageError("--rk4-step: only for --integrator rk4; the integrator is " + method);
    if (rtol) I.rtol = *rtol;
    if (atol) I.atol = *atol;
    if (rk4_step) I.rk4_step = *rk4_step;
    if (max_steps) I.max_steps = *max_steps;
    if (max_total_steps) I.max_total_steps = *max_total_steps;
    if (jacobian) I.jacobian = *jacobian;
    if (s.controller && I.jacobian == JacobianMethod::kExact && !rk4)
      throw UsageError("--jacobian exact: not available in closed loop (the controller is not differentiated); use "
                       "scaled-dq (the default) or dq");
  }
};

/// The Newton matrix in the report's words.
const char* jacobianLabel(JacobianMethod k) {
  switch (k) {
    case JacobianMethod::kExact: return "exact";
    case JacobianMethod::kScaledDifferenceQuotient: return "scaled difference quotients";
    default: return "CVODE's difference quotients";
  }
}

/// The integrator's name and settings, for the report; RK4 says the step it takes.
std::string integratorLabel(const Scenario& s) {
  const IntegratorOptions& I = s.integrator;
  std::string label = integratorMethodName(I.method);
  if (I.method == IntegratorMethod::kRk4) {
    const double used = rk4StepUsed(s);
    if (used == I.rk4_step) return label + " (step " + shortNum(I.rk4_step) + " s)";
    return label + " (step " + shortNum(I.rk4_step) + " s requested; steps of at most " + shortNum(used) +
           " s: each step ends on an output time, --dt-out " + shortNum(s.dt_out) + ")";
  }
  return label + " (rtol " + shortNum(I.rtol) + ", atol " + shortNum(I.atol) + ", Jacobian " +
         jacobianLabel(effectiveJacobian(I, s.controller.has_value())) + ")";
}

/// The final report on stderr: span, wall time, rows, statistics.
void reportRun(const std::string& name, const std::string& label, double t0, const IntegrationResult& res,
               const std::string& out) {
  const double span = res.t_final - t0;
  const double wall = res.stats.wall_seconds;
  std::cerr << "acuav simulate: " << name << ": " << label << ": " << shortNum(span) << " s simulated in "
            << shortNum(wall, 4) << " s wall";
  if (wall > 0 && span > 0) std::cerr << " (" << shortNum(span / wall, 4) << "x real time)";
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
                   "; " + label + ", statistics up to t = " + shortNum(stats.t_reached) + " s: " +
                   formatStats(stats) + ")");
}

/// The metrics file: --metrics, or "<out without .csv>.metrics.json" beside --out.
std::string metricsPath(const SimulateArgs& a) {
  if (!a.metrics.empty()) return a.metrics;
  std::string base = a.out;
  if (base.size() > 4 && base.compare(base.size() - 4, 4, ".csv") == 0) base.resize(base.size() - 4);
  return base + ".metrics.json";
}

/// 1. The scenario: the file, --set, then --params / --controller-params / the load switches in
/// place of the file's, then the time and integrator flags.
Scenario loadSimulateScenario(const SimulateArgs& a) {
  ScenarioSource src = readScenarioSource(a.scenario);
  for (const std::string& set : a.sets) cli::applySet(src, set);  // not io::applySet (ADL)
  io::ScenarioOverrides ov;
  if (!a.model.path.empty() || (a.model.option && a.model.option->count() > 0)) ov.model = a.model.load();
  if (!a.controller_params.empty()) {
    std::vector<std::string> warnings;
    try {
      ov.controller_model = io::loadModel(a.controller_params, &warnings, {}, io::ModelWarnings::kSetKeysOnly);
    } catch (const InvalidParameterError& e) {
      throw UsageError(std::string("--controller-params: ") + e.what());
    }
    for (const auto& w : warnings) std::cerr << "acuav: warning: " << a.controller_params << ": " << w << "\n";
  }
  const LoadFlags& lf = a.loads;
  if (lf.no_aero || lf.no_lift || lf.no_drag_moment || lf.no_downwash || lf.no_damping || lf.no_translational_drag)
    ov.loads = lf.options();
  const bool closed = src.doc.is_object() && src.doc.contains("controller");
  if (!closed) {
    const char* flag = !a.metrics.empty()             ? "--metrics"
                       : !a.mass_scale.empty()        ? "--mass-scale"
                       : !a.controller_params.empty() ? "--controller-params"
                       : a.check                      ? "--check"
                                                      : nullptr;
    if (flag)
      throw UsageError(std::string(flag) + ": only for a closed-loop scenario (one with a \"controller\"); '" +
                       src.path + "' is open loop");
  }
  CommandFiles files;  // no output may be another output or an input
  addScenarioInputs(files, src);
  files.input("--params", a.model.path);
  files.input("--controller-params", a.controller_params);
  files.output("--out", a.out);
  if (closed && a.metrics != "-") files.output("--metrics", metricsPath(a));
  files.check();
  Scenario s = src.load(ov);
  for (const auto& w : s.warnings) std::cerr << "acuav: warning: " << src.path << ": " << w << "\n";
  RunOverrides(a).apply(s);
  if (!a.mass_scale.empty()) {
    s.controller->mass_scale = parseFiniteNumber("--mass-scale", a.mass_scale);
    if (!(s.controller->mass_scale > 0)) throw UsageError("--mass-scale: expected a positive factor, got " + a.mass_scale);
  }
  try {
    validateScenario(s);
    if (outputTimes(s.t0, s.t_end, s.dt_out).size() > 50'000'000)
      throw UsageError("--dt-out: more than 5e7 rows; choose a larger interval");
  } catch (const InvalidInputError& e) {
    throw UsageError(e.what());
  }
  return s;
}

int runSimulate(const SimulateArgs& a) {
  const Scenario s = loadSimulateScenario(a);
  const bool closed = s.closedLoop();
  const std::string label = integratorLabel(s) + (closed ? ", closed loop" : "");

  // 2. Outputs: opened (and checked) before the run, committed after it; the header now, the
  //    rows as they come.
  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);
  const bool metrics_stdout = a.metrics == "-";
  const std::string mpath = closed && !metrics_stdout ? metricsPath(a) : std::string();
  const std::unique_ptr<io::AtomicFile> mout = mpath.empty() ? nullptr : openOutput("--metrics", mpath);
  io::ScenarioCsvObserver csv(out->stream(), closed);
  LegPeaks peaks;
  addExtraColumns(csv.writer(), a, s.model, peaks);
  csv.writeHeader();

  // 3. Run.
  Progress progress{s.t0, s.t_end, a.quiet};
  ScenarioResult res;
  try {
    res = runScenario(s, [&](const ScenarioRow& row) {
      csv(row);
      progress(row.t);
    });
  } catch (const ScenarioRunError& e) {
    failRun(s.name, label, e.stats(), e, out.get());
  }
  out->commit();
  if (a.stewart) std::cerr << legSingularNote(peaks, s.model.phi3pp());
  if (!closed) {
    if (a.quiet) return 0;
    reportRun(s.name, label, s.t0, res.integration, a.out);
    if (a.stewart) std::cerr << "acuav simulate: " << legPeaksLine(peaks) << "\n";
    return 0;
  }

  // 4. Metrics and the one-screen summary (stdout; stderr when the metrics go to stdout).
  const IntegratorStats& stats = res.integration.stats;
  const std::vector<ParameterDifference> differences = modelDifferences(s);
  const std::string doc = io::metricsJson(s.name, res.metrics, res.targets, stats, differences);
  if (mout) {
    mout->stream() << doc;
    mout->commit();
  }
  if (metrics_stdout) std::cout << doc;  // the data asked for: also with --quiet
  const int status = a.check && !res.allPassed() ? 3 : 0;
  if (a.quiet) return status;
  std::ostream& summary = metrics_stdout ? std::cerr : std::cout;
  summary << io::formatSummary(s.name, res.metrics, res.targets, stats, &differences);
  if (a.stewart) summary << "  " << legPeaksLine(peaks) << "\n";
  summary << "  metrics every " << shortNum(res.metrics_dt) << " s of the integration; wrote " << a.out << " and "
          << (metrics_stdout ? std::string("the metrics to stdout") : mpath) << "\n";
  reportRun(s.name, label, s.t0, res.integration, a.out);
  return status;
}

const CommandRegistrar kSimulateRegistrar{Command{
    "simulate",
    "Integrate a scenario (hover, open-loop, free, altitude-yaw, xy, mission, or a FILE.json) and write the trajectory as CSV",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<SimulateArgs>();
      sub.add_option("--scenario", a->scenario,
                     "scenario NAME (hover, open-loop, free, altitude-yaw, xy, mission: "
                     "examples/scenarios/NAME.json, see docs/scenarios.md for the lookup) or a FILE.json")
          ->required()
          ->type_name("NAME|FILE");
      a->model.add(sub);
      a->model.option->description(
          "the PLANT's parameters: a JSON parameter file (keys m1 ... omega_switch, gamma, phi3pp; docs/cli.md); "
          "any subset overrides Table 6.1; replaces the scenario's \"params\". In closed loop the controller "
          "keeps the scenario's nominal model (its \"controller.params\", else its \"params\") unless "
          "--controller-params is given");
      sub.add_option("--controller-params", a->controller_params,
                     "closed loop: the CONTROLLER's model parameters (a parameter file; replaces the scenario's "
                     "\"controller.params\"); the plant keeps --params / \"params\"")
          ->type_name("P.json");
      addSetOption(sub, a->sets, "change one value of the scenario file before it is read");
      sub.add_option("--t-end", a->t_end, "end time [s] (default: the scenario's time.t_end)")->type_name("T");
      sub.add_option("--dt-out", a->dt_out,
                     "output interval [s] (default: the scenario's time.dt_out); the metrics do not depend on it")
          ->type_name("DT");
      sub.add_option("--integrator", a->integrator, "cvode-bdf (default), cvode-adams or rk4")
          ->type_name(acuav::detail::optionChoices(kIntegratorMethodNames, false));
      sub.add_option("--rtol", a->rtol, "CVODE only: relative tolerance (default: scenario, else 1e-8)")->type_name("R");
      sub.add_option("--atol", a->atol, "CVODE only: absolute tolerance (default: scenario, else 1e-10)")->type_name("A");
      sub.add_option("--jacobian", a->jacobian,
                     "CVODE only: Newton matrix (default: the scenario's integrator.jacobian, else "
                     "scaled-difference-quotient in closed loop and difference-quotient in open loop); "
                     "difference-quotient (dq) = CVODE's difference quotients, scaled-difference-quotient "
                     "(scaled-dq) = acuav's, increments sqrt(eps) max(|x_j|, 1) (docs/scenarios.md), exact = "
                     "automatic differentiation (open loop only); the names of the scenario file's "
                     "integrator.jacobian")
          ->type_name(acuav::detail::optionChoices(kJacobianMethodNames, true));
      sub.add_option("--max-steps", a->max_steps, "CVODE only: steps per output interval (default 500000)")->type_name("N");
      sub.add_option("--max-total-steps", a->max_total_steps,
                     "step budget of the whole run (default: the scenario's integrator.max_total_steps, else " +
                         std::to_string(kDefaultMaxTotalSteps) +
                         "): a run that needs more fails with 'step budget of N steps exhausted at t = ...'; RK4 "
                         "(duration / step) is refused before it starts")
          ->type_name("N");
      sub.add_option("--rk4-step", a->rk4_step,
                     "RK4 only: fixed step [s] (default: scenario, else 1e-3); a step never crosses an output "
                     "time, so the report says the step taken when --dt-out is smaller")
          ->type_name("H");
      a->loads.add(sub);
      sub.add_flag("--reactions", a->reactions, "append the 20 reactions F1c1 ... M242 (Eq. 3.85)");
      sub.add_flag("--stewart", a->stewart,
                   "append the Stewart legs s1 s2 s3 [m], forces f1 f2 f3 [N] from R and f_defined (docs/stewart.md); "
                   "rows at a singular pose of the legs (phi3'' = 0 makes hover singular) have f_defined = 0, "
                   "f1 f2 f3 = 0 and a note on stderr");
      sub.add_option("--metrics", a->metrics,
                     "closed loop: the metrics file, '-' for stdout (default: <out>.metrics.json, --out without .csv)")
          ->type_name("FILE|-");
      sub.add_option("--mass-scale", a->mass_scale,
                     "closed loop: the CONTROLLER's model has every mass times S (robustness check); the plant is unchanged")
          ->type_name("S");
      sub.add_flag("--check", a->check, "closed loop: exit status 3 when a target of the scenario is missed");
      sub.add_flag("--quiet", a->quiet, "print nothing but warnings and errors: no progress, statistics or closed-loop summary (--metrics - still writes the metrics to stdout)");
      sub.add_option("--out", a->out, "output CSV (written to a temporary file, renamed on success; missing folders are created)")
          ->required()
          ->type_name("traj.csv");
      sub.footer(
          "Scenarios: open loop (the file gives the torques: hover, open-loop, free) or closed loop\n"
          "  (the file has a \"controller\": altitude-yaw, xy, mission; docs/control.md).\n"
          "Models: --params, --no-aero, --set params.NAME=V change the PLANT only (the controller keeps\n"
          "  the scenario's nominal model); --controller-params, --mass-scale and\n"
          "  --set controller.params.NAME=V the CONTROLLER's model; --set model.NAME=V both. The\n"
          "  summary and the metrics (\"model_differences\") name every parameter in which they differ.\n"
          "Output: CSV, header\n"
          "  t x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4 x_dot ... theta4_dot T1c3 Tc22 T233 T243\n"
          "  [closed loop: + x_ref ... condition, the controller's reference and commands]\n"
          "  [+ F1c1 ... M242 with --reactions] [+ s1 s2 s3 f1 f2 f3 f_defined with --stewart],\n"
          "  comma-separated, SI units and radians, 17 significant digits, one row per output\n"
          "  time t0, t0 + DT, ..., t_end.\n"
          "Closed loop: also writes the metrics (tracking errors, reached values, maxima, rotor speeds,\n"
          "  targets; sampled every 10 ms of the integration, whatever --dt-out) and prints a\n"
          "  one-screen summary on stdout (lengths in mm).\n"
          "Files: missing folders of --out and --metrics are created. Two outputs that are one file, or\n"
          "  an output that is an input (--scenario, --params, ...), are refused before anything is written.\n"
          "A run that takes more than a second prints progress on stderr; at the end it prints the\n"
          "integrator statistics and the wall time (stderr). An event of the scenario (ground, tilt\n"
          "limit) ends the run early; its time is the last row.\n"
          "Exit status: 0 success; 2 bad input (unknown scenario, bad scenario field, negative or\n"
          "NaN --t-end, --dt-out <= 0, an option that does not apply (--rtol with rk4, --rk4-step\n"
          "with CVODE), unwritable --out, an RK4 run of more steps than\n"
          "--max-total-steps) or a failed run (divergence, gimbal lock: pitch phi2' crossing +-90 deg,\n"
          "the step budget exhausted, CVODE error; the one line names t and the statistics of the\n"
          "integrator that ran): nothing is written\n"
          "then, a previous output stays intact; 3 with --check, a closed-loop target was missed.\n"
          "Example: acuav simulate --scenario mission --out mission.csv   (also mission.metrics.json)\n"
          "         acuav simulate --scenario mission --set params.m1=0.65 --metrics - --out m.csv");
      return [a]() { return runSimulate(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
