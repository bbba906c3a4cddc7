// Hover at the exact trim for 10 s with CVODE, written as CSV: the smallest complete program.
//   ./hover [out.csv]        (default hover.csv)
#include <acuav/acuav.hpp>
#include <acuav/integration/cvode.hpp>
#include <acuav/io/trajectory_csv.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  const char* out_path = argc > 1 ? argv[1] : "hover.csv";
  const acuav::Model model = acuav::Model::thesis();  // Table 6.1, all loads on
  const acuav::HoverTrim trim = acuav::hoverTrim(model);
  std::printf("hover trim: omega = %.6f rad/s, T = %.6f N m\n", trim.omega4, trim.T243);

  acuav::VecQ<double> q, qd;
  acuav::hoverState(trim, q, qd);
  // Constant torques: the joints free, the rotors at the trim.
  const acuav::ConstantTorque torque{acuav::VecTau<double>(0, 0, trim.T233, trim.T243)};

  acuav::CvodeOptions opt;  // BDF
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  acuav::CvodeIntegrator<acuav::ConstantTorque> sim(model, torque, opt);  // every load on: the model's

  std::ofstream file(out_path);
  acuav::io::TrajectoryCsvWriter csv(file);
  csv.writeHeader();
  const auto result = sim.integrate(0.0, acuav::stackState(q, qd), acuav::outputTimes(0.0, 10.0, 0.01),
                                    [&](double t, const acuav::VecX& x) { csv.writeRow(t, x, torque.Q); });

  const acuav::VecX& x = result.x_final;
  std::printf("t = %.1f s: |x, y, z| = %.3g m, |roll, pitch, yaw| = %.3g rad\n", result.t_final,
              x.head<3>().norm(), x.segment<3>(3).norm());
  std::cout << acuav::formatStats(result.stats) << "\nwrote " << csv.rows() << " rows to " << out_path << "\n";
  return file ? 0 : 1;
}
