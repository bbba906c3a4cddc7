// `acuav linearize`: the exact A = df/dx and B = df/du of x' = f(x, u) at a state (default: the
// hover trim), optionally with the tilt-servo PD closed (A + B K) or about the initial hover of
// a closed-loop scenario (the computed-torque loop), and its modal analysis
// (include/acuav/analysis/, docs/linearization.md); the JSON text is io/linear_model_json.hpp's.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/analysis/linearize.hpp"
#include "acuav/control/linearize_closed_loop.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/io/linear_model_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/scenario.hpp"
#include "common.hpp"
#include "scenario_lookup.hpp"

namespace acuav::cli {
namespace {

struct LinearizeArgs {
  bool trim = false;
  std::string state, torques, remove, tilt_servo, scenario, format = "json";
  ModelOption model;
  LoadFlags loads;
  CLI::Option* state_opt = nullptr;
  CLI::Option* remove_opt = nullptr;
};

/// Comma-separated names. \throws UsageError on an empty name (",," or a comma at either end).
std::vector<std::string> splitNames(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(',', begin);
    out.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (out.back().empty())
      throw UsageError("--remove: empty name at position " + std::to_string(out.size()) + " in '" + text +
                       "' (expected comma-separated state names)");
    if (end == std::string::npos) return out;
    begin = end + 1;
  }
}

std::string fixed(double v, const char* f = "%.4g") {
  char buf[40];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// The modal table for a person.
std::string modalTable(const LinearModel& m, const std::string& title) {
  const ModalAnalysis& ma = m.modal;
  const std::size_t n = m.x_names.size();
  std::string s = title + "\n" + std::to_string(n) + " states: " + std::to_string(n) +
                  " eigenvalues (with multiplicity) in " + std::to_string(ma.modes.size()) +
                  " distinct modes; controllable rank " + std::to_string(ma.controllable_rank) + "\n" +
                  "  a complex pair is listed once (im > 0) and counts twice; alg, geo: algebraic and geometric\n"
                  "  multiplicity; ctrl (PBH test at the eigenvalue): yes = every mode there can be moved by the\n"
                  "  torques, NO d/geo = d = n - rank [A - lambda I, B] independent directions there that no\n"
                  "  torque moves (listed below)\n";
  char line[200];
  std::snprintf(line, sizeof line, "%3s %12s %10s %10s %8s %14s %9s %3s %3s %8s  %s\n", "#", "re [1/s]", "im [1/s]",
                "wn [rad/s]", "zeta", "tau|T2 [s]", "period[s]", "alg", "geo", "ctrl", "dominant states");
  s += line;
  for (std::size_t k = 0; k < ma.modes.size(); ++k) {
    const Mode& md = ma.modes[k];
    const std::string tau = md.zero            ? "free (0)"
                            : md.re > 0        ? "T2 " + fixed(md.doubling_time)
                            : md.re < 0        ? "tau " + fixed(md.time_constant)
                                               : "-";
    const std::string ctrl = md.controllable ? "yes"
                                             : "NO " + std::to_string(md.uncontrollable_directions) + "/" +
                                                   std::to_string(md.geometric);
    std::string dom;
    for (const auto& d : md.dominant) dom += (dom.empty() ? "" : " ") + d;
    std::snprintf(line, sizeof line, "%3zu %12s %10s %10s %8s %14s %9s %3d %3d %8s  ", k + 1,
                  fixed(md.re).c_str(), fixed(md.im).c_str(), fixed(md.wn).c_str(),
                  md.zero ? "-" : fixed(md.zeta, "%.3f").c_str(), tau.c_str(),
                  md.period > 0 ? fixed(md.period).c_str() : "-", md.algebraic, md.geometric, ctrl.c_str());
    s += line + dom + "\n";
  }
  if (!ma.uncontrollable.empty()) {
    s += "Uncontrollable directions (PBH: w^H x evolves as exp(lambda t) whatever the torques):\n";
    for (const UncontrollableDirection& u : ma.uncontrollable) {
      std::string dom;
      for (const auto& d : u.dominant) dom += (dom.empty() ? "" : " ") + d;
      s += "  lambda = " + fixed(u.re) + (u.im != 0 ? " + " + fixed(u.im) + "i" : std::string()) + ": " + dom + "\n";
    }
  }
  return s + "Verdict: " + std::to_string(ma.unstable) + " unstable, " + std::to_string(ma.marginal) +
         " marginal (zero or on the imaginary axis), " + std::to_string(ma.stable) + " stable, of " +
         std::to_string(n) + " eigenvalues\n";
}

/// The operating point of --trim / --state / --torques: the state and the torques.
void operatingPoint(const LinearizeArgs& a, const Model& model, VecX& x, VecTau<double>& u,
                    std::string& title) {
  const bool have_state = !a.state.empty() || (a.state_opt && a.state_opt->count() > 0);
  const bool need_trim = !have_state || a.torques.empty();
  HoverTrim trim{};
  if (need_trim) {
    try {
      trim = hoverTrim(model);
    } catch (const InvalidInputError&) {
      throw;
    } catch (const std::runtime_error& e) {  // no convergence, a singular configuration
      throw UsageError(std::string("linearize: no hover trim: ") + e.what() +
                       " (give --state and --torques, or check the parameters)");
    }
  }
  if (have_state) {
    std::vector<const char*> names;
    for (const auto& n : stateNames()) names.push_back(n.c_str());
    x = parseVector<kNx>("--state", a.state, names.data());
    title = "state of --state";
  } else {
    VecQ<double> q, qd;
    hoverState(trim, q, qd);
    x = stackState(q, qd);
    title = "hover trim (omega3 = " + fixed(trim.omega3, "%.6g") + " rad/s, omega4 = " + fixed(trim.omega4, "%.6g") +
            " rad/s)";
  }
  if (!a.torques.empty()) {
    u = parseVector<kNQ>("--torques", a.torques, kTorqueNames.data());
    title += ", torques of --torques";
  } else {
    u << 0, 0, trim.T233, trim.T243;
    title += ", hover-trim torques";
  }
}

int runLinearize(const LinearizeArgs& a) {
  if (a.format != "json" && a.format != "table")
    throw UsageError("--format: expected json or table, got '" + a.format + "'");
  const bool have_state = !a.state.empty() || (a.state_opt && a.state_opt->count() > 0);
  if (a.trim && have_state) throw UsageError("--trim and --state exclude each other");
  if (!a.scenario.empty() && (a.trim || have_state || !a.torques.empty() || !a.tilt_servo.empty()))
    throw UsageError("--scenario: linearizes the scenario's controller about its initial state; it takes no "
                     "--trim, --state, --torques or --tilt-servo");
  LinearizeOptions opt;
  if (a.remove_opt && a.remove_opt->count() > 0) opt.remove = splitNames(a.remove);
  try {
    keptStates(opt.remove);
  } catch (const InvalidInputError& e) {
    throw UsageError(std::string("--remove: ") + e.what());
  }
  if (!a.tilt_servo.empty()) {
    const char* const gain_names[] = {"KP", "KD"};
    const Eigen::Vector2d g = parseVector<2>("--tilt-servo", a.tilt_servo, gain_names);
    opt.tilt_servo = TiltServoGains{g[0], g[1]};
  }
  const LoadFlags& lf = a.loads;
  const bool loads_given = lf.no_aero || lf.no_lift || lf.no_drag_moment || lf.no_downwash || lf.no_damping ||
                           lf.no_translational_drag;
  LinearModel lm;
  std::string title;
  if (!a.scenario.empty()) {
    const std::string path = resolveScenario(a.scenario);
    io::ScenarioOverrides ov;
    if (!a.model.path.empty()) ov.model = a.model.load();
    if (loads_given) ov.loads = lf.options();
    const Scenario sc = io::loadClosedLoopScenario(path, ov);
    for (const auto& w : sc.warnings) std::cerr << "acuav: warning: " << path << ": " << w << "\n";
    const Model& plant = sc.model;
    const VecX x0 = sc.x0();
    ComputedTorqueController controller(controllerModel(sc), sc.controller->reference, sc.controller->options);
    lm = linearizeClosedLoop(plant, controller, sc.t0, x0, opt);
    title = "closed loop '" + sc.name + "' (computed torque) about its initial state at t = " + fixed(sc.t0) + " s";
  } else {
    const Model model = a.model.load().withLoads(lf.options());
    VecX x;
    VecTau<double> u;
    operatingPoint(a, model, x, u, title);
    lm = linearize(model, x, u, opt);
    if (opt.tilt_servo)
      title += ", tilt servo KP = " + fixed(opt.tilt_servo->kp) + ", KD = " + fixed(opt.tilt_servo->kd);
  }
  requireFiniteOutput(Eigen::Map<const Eigen::VectorXd>(lm.A.data(), lm.A.size()), "A");
  requireFiniteOutput(Eigen::Map<const Eigen::VectorXd>(lm.B.data(), lm.B.size()), "B");
  const std::string out = a.format == "json" ? io::linearModelJson(lm) : modalTable(lm, title);
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

const CommandRegistrar kLinearizeRegistrar{Command{
    "linearize",
    "Exact linearization x' = A x + B u (AutoDiff) at the hover trim or a state, with modal analysis "
    "(eigenvalues, damping, dominant states, controllability)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<LinearizeArgs>();
      sub.add_flag("--trim", a->trim, "linearize at the hover trim (the default)");
      a->state_opt = sub.add_option("--state", a->state,
                                    "the state x = [q; qd]: 20 comma-separated numbers in the order of the CSV "
                                    "header (x ... theta4, x_dot ... theta4_dot)")
                         ->type_name("q1,...,q10,qd1,...,qd10");
      sub.add_option("--torques", a->torques, "u = T1c3,Tc22,T233,T243 [N m] (default: the hover-trim torques)")
          ->type_name("a,b,c,d");
      a->model.add(sub);
      a->loads.add(sub);
      a->remove_opt = sub.add_option("--remove", a->remove,
                     "drop these states from A and B (comma-separated CSV names, none empty), e.g. "
                     "x,y,phi3p,theta3,theta4: the coordinates that do not enter f")
          ->type_name("NAMES");
      sub.add_option("--tilt-servo", a->tilt_servo,
                     "close the tilt-servo PD T1c3 = u0 - KP phi3 - KD phi3', Tc22 = u0 - KP phi2 - KD phi2' "
                     "(on top of the torques) and linearize A + B K")
          ->type_name("KP,KD");
      sub.add_option("--scenario", a->scenario,
                     "a closed-loop scenario NAME (altitude-yaw, xy, mission) or FILE.json: linearize its "
                     "computed-torque controller plus the plant about the initial state")
          ->type_name("NAME|FILE");
      sub.add_option("--format", a->format, "json (default) or table (a modal table to read)")->type_name("json|table");
      sub.footer(
          "Output (json): one object {\"x\": [state names], \"u\": [input names], \"A\": [[...]], \"B\": [[...]],\n"
          "  \"modes\": [{\"re\", \"im\", \"wn\", \"zeta\", \"algebraic\", \"geometric\", \"stability\",\n"
          "  \"controllable\", \"uncontrollable_directions\", \"dominant\": [names]}],\n"
          "  \"verdict\": {\"unstable\", \"marginal\", \"stable\"}, \"controllable_rank\": r}, 17 significant\n"
          "  digits; state names as in the simulation CSV header.\n"
          "Modes: one per distinct eigenvalue (the computed eigenvalues clustered), with its algebraic and\n"
          "  geometric (n - rank(A - lambda I)) multiplicity; a complex pair is listed once (im > 0) and\n"
          "  stands for 2 x algebraic eigenvalues, so the modes account for all n. Sorted by decreasing\n"
          "  real part. A zero eigenvalue (free coordinates such as x) has re = im = wn = 0, zeta = 1.\n"
          "  controllable: the PBH test at the eigenvalue; uncontrollable_directions = n - rank\n"
          "  [A - lambda I, B], the combinations of states there that no torque moves. verdict: unstable,\n"
          "  marginal (zero or on the imaginary axis) and stable eigenvalues, with multiplicity (sum n).\n"
          "Method: A and B by forward-mode automatic differentiation through the structured solve\n"
          "  (exact, not finite differences); with --scenario the controller's dQ/dx by central\n"
          "  differences (it is not differentiable by AutoDiff). docs/linearization.md.\n"
          "Exit status: 0 success; 2 bad input (a singular state such as pitch = pi/2, a non-finite\n"
          "  number, an unknown state name, a bad flag or parameter file).\n"
          "Example: acuav linearize --format table --remove x,y,phi3p,theta3,theta4 --tilt-servo 2,0.5");
      return [a]() { return runLinearize(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
