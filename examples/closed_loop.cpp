// closed_loop: runs a closed-loop scenario (examples/scenarios/{altitude_yaw,xy,mission}.json)
// with the computed-torque controller of include/acuav/control/, writes the trajectory CSV
// (the 25 columns of `acuav simulate` plus the reference columns of control/closed_loop.hpp)
// and metrics.json, and prints a one-screen summary. Plot with scripts/plot_closed_loop.py.
//
//   closed_loop SCENARIO.json [--out DIR] [--integrator cvode-bdf|cvode-adams|rk4]
//               [--rk4-step H] [--tilt-servo acceleration|torque] [--mass-scale S] [--check]
//
// --out DIR      writes DIR/trajectory.csv and DIR/metrics.json (default: the current directory)
// --mass-scale S the controller's model has every mass times S (robustness; the plant keeps
//                the scenario's parameters)
// --check        exit status 3 when a target of the scenario is missed
// Exit status: 0 success, 2 bad input, 1 a failed run, 3 a missed target with --check.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include "acuav/acuav.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/metrics_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "acuav/scenario/run.hpp"

namespace {

int usage(const char* msg) {
  std::cerr << "closed_loop: " << msg << "\n"
            << "usage: closed_loop SCENARIO.json [--out DIR] [--integrator cvode-bdf|cvode-adams|rk4]\n"
            << "                   [--rk4-step H] [--tilt-servo acceleration|torque] [--mass-scale S] [--check]\n";
  return 2;
}

double number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(flag + ": expected a positive number, got '" + text + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, out_dir = ".", integrator, tilt;
  double rk4_step = 0, mass_scale = 0;
  bool check = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> const char* {
        if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
        return argv[++i];
      };
      if (a == "--out") out_dir = value();
      else if (a == "--integrator") integrator = value();
      else if (a == "--rk4-step") rk4_step = number(a, value());
      else if (a == "--tilt-servo") tilt = value();
      else if (a == "--mass-scale") mass_scale = number(a, value());
      else if (a == "--check") check = true;
      else if (a == "-h" || a == "--help") return usage("closed-loop simulation of a scenario"), 0;
      else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'");
      else if (scenario.empty()) scenario = a;
      else throw std::invalid_argument("more than one scenario given ('" + a + "')");
    }
    if (scenario.empty()) return usage("expected a scenario file");

    acuav::Scenario s = acuav::io::loadClosedLoopScenario(scenario);
    for (const auto& w : s.warnings) std::cerr << "closed_loop: warning: " << w << "\n";
    if (integrator == "cvode-bdf") s.integrator.method = acuav::IntegratorMethod::kCvodeBdf;
    else if (integrator == "cvode-adams") s.integrator.method = acuav::IntegratorMethod::kCvodeAdams;
    else if (integrator == "rk4") s.integrator.method = acuav::IntegratorMethod::kRk4;
    else if (!integrator.empty())
      throw std::invalid_argument("--integrator: expected cvode-bdf, cvode-adams or rk4, got '" + integrator + "'");
    if (rk4_step > 0) s.integrator.rk4_step = rk4_step;
    if (tilt == "torque") s.controller->options.tilt_mode = acuav::TiltServoMode::kTorque;
    else if (tilt == "acceleration") s.controller->options.tilt_mode = acuav::TiltServoMode::kAcceleration;
    else if (!tilt.empty())
      throw std::invalid_argument("--tilt-servo: expected acceleration or torque, got '" + tilt + "'");
    if (mass_scale > 0) s.controller->mass_scale = mass_scale;

    // The output directory is checked before the run: an unwritable --out is bad input (exit 2),
    // found before minutes of simulation, not after.
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec || !std::filesystem::is_directory(out_dir))
      throw std::invalid_argument("--out: cannot use '" + out_dir + "' as the output directory: " +
                                  (ec ? ec.message() : std::string("not a directory")));
    const std::string csv = (std::filesystem::path(out_dir) / "trajectory.csv").string();
    const std::string json = (std::filesystem::path(out_dir) / "metrics.json").string();
    // Both files go through io::AtomicFile: a failed run or write leaves the previous ones. The
    // rows stream into the CSV as the run goes (runScenario's observer).
    acuav::io::AtomicFile file(csv);  // throws acuav::InvalidInputError if unwritable
    acuav::io::ScenarioCsvObserver rows(file.stream(), /*closed_loop=*/true);
    rows.writeHeader();
    const acuav::ScenarioResult r = acuav::runScenario(s, rows);
    file.commit();
    acuav::io::writeMetricsJson(json, s.name, r.metrics, r.targets, r.integration.stats);
    std::cout << acuav::io::formatSummary(s.name, r.metrics, r.targets, r.integration.stats);
    std::cout << "  wrote " << csv << " and " << json << "\n";
    return check && !r.allPassed() ? 3 : 0;
  } catch (const acuav::InvalidInputError& e) {  // a bad scenario file or --out
    std::cerr << "closed_loop: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {  // a bad option
    std::cerr << "closed_loop: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "closed_loop: error: " << e.what() << "\n";
    return 1;
  }
}
