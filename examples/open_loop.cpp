// The open-loop scenario of the thesis' Section 6.2 (examples/scenarios/open_loop.json):
// hover trim, then ramps of T1c3 and Tc22; CVODE BDF; CSV output for scripts/plot_trajectory.py.
//   ./open_loop [scenario.json] [out.csv]
#include <acuav/acuav.hpp>
#include <acuav/io/scenario_json.hpp>
#include <acuav/io/trajectory_csv.hpp>
#include <acuav/scenario/run.hpp>

#include <exception>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  const std::string scenario_path =
      argc > 1 ? argv[1] : std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/open_loop.json";
  const std::string out_path = argc > 2 ? argv[2] : "open_loop.csv";
  try {
    const acuav::Scenario s = acuav::io::loadScenario(scenario_path);
    std::cout << s.name << ": " << s.description << "\n";

    // The scenario's integrator (CVODE BDF), its torque ramps with their corners as breakpoints
    // and its events, through the library's runner; the rows stream into the CSV.
    std::ofstream file(out_path);
    acuav::io::ScenarioCsvObserver csv(file, /*closed_loop=*/false);
    acuav::io::addReactionColumns(csv.writer(), s.model);  // F1c1 ... M242 after the torques
    csv.writeHeader();
    const auto r = acuav::runScenario(s, csv).integration;

    std::cout << "t = " << r.t_final << " s: phi2 = " << r.x_final[acuav::kPhi2]
              << " rad, x = " << r.x_final[acuav::kX] << " m\n"
              << acuav::formatStats(r.stats) << "\nwrote " << r.rows << " rows to " << out_path
              << "\nplot: /usr/bin/python3 scripts/plot_trajectory.py " << out_path << " --out-dir plots\n";
    return file ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "open_loop: " << e.what() << "\n";
    return 1;
  }
}
