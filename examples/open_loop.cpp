// The open-loop scenario of the thesis' Section 6.2 (examples/scenarios/open_loop.json):
// hover trim, then ramps of T1c3 and Tc22; CVODE BDF; CSV output for scripts/plot_trajectory.py.
//   ./open_loop [scenario.json] [out.csv]
#include <acuav/acuav.hpp>
#include <acuav/integration/cvode.hpp>
#include <acuav/io/scenario_json.hpp>
#include <acuav/io/trajectory_csv.hpp>

#include <exception>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  const std::string scenario_path =
      argc > 1 ? argv[1] : std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/open_loop.json";
  const std::string out_path = argc > 2 ? argv[2] : "open_loop.csv";
  try {
    const acuav::io::Scenario s = acuav::io::loadScenario(scenario_path);
    std::cout << s.name << ": " << s.description << "\n";

    acuav::CvodeOptions opt;
    opt.rtol = s.integrator.rtol;
    opt.atol = s.integrator.atol;
    acuav::CvodeIntegrator<acuav::io::TorqueSchedule> sim(s.model, s.torques, s.loads, opt);
    sim.setBreakpoints(s.torques.breakpoints());  // the ramps' corners
    sim.setEvents(s.events.build());

    std::ofstream file(out_path);
    acuav::io::TrajectoryCsvWriter csv(file);
    acuav::io::addReactionColumns(csv, s.model, s.loads);  // F1c1 ... M242 after the torques
    csv.writeHeader();
    const auto r = sim.integrate(s.t0, s.x0(), acuav::outputTimes(s.t0, s.t_end, s.dt_out),
                                 [&](double t, const acuav::VecX& x) { csv.writeRow(t, x, s.torques.at(t)); });

    std::cout << "t = " << r.t_final << " s: phi2 = " << r.x_final[acuav::kPhi2]
              << " rad, x = " << r.x_final[acuav::kX] << " m\n"
              << acuav::formatStats(r.stats) << "\nwrote " << csv.rows() << " rows to " << out_path
              << "\nplot: /usr/bin/python3 scripts/plot_trajectory.py " << out_path << " --out-dir plots\n";
    return file ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "open_loop: " << e.what() << "\n";
    return 1;
  }
}
