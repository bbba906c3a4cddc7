// Your own controller in the loop: a sampled 100 Hz PD with an integral term, stepped with
// acuav::Simulator (set the torques, then step, as in MuJoCo). From hover with the upper platform
// tilted by phi2 = 3 deg, it brings phi2 back to 0, holds the azimuth phi3 and the rotor speeds
// at the trim; the integral term takes up the steady torque that a pure PD would leave as an
// error. The torques are computed from the state at each sample and held for 10 ms.
//   ./custom_controller [cvode|rk4]        (default cvode)
// Exits 1 if the tilt error after 3 s exceeds 0.1 deg or the state is not finite.
#include <acuav/acuav.hpp>
#include <acuav/integration/simulator.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;  ///< one degree [rad]

/// The controller: its state (the integral) lives here, between samples.
struct TiltPid {
  double target = 0;  // phi2 [rad]
  double kp = 0.2, ki = 0.5, kd = 0.02, dt = 0.01;
  double integral = 0;
  double omega_trim = 0, T_trim = 0;  // rotor speed [rad/s] and torque [N m] of the hover trim

  acuav::VecTau<double> operator()(const acuav::VecQ<double>& q, const acuav::VecQ<double>& qd) {
    using namespace acuav;
    const double e = target - q[kPhi2];
    integral += dt * e;
    const double Tc22 = kp * e + ki * integral - kd * qd[kPhi2];
    const double T1c3 = -0.05 * q[kPhi3] - 0.01 * qd[kPhi3];  // hold the azimuth phi3 at 0
    const double dw = omega_trim - qd[kTheta4];               // upper rotor speed error
    return VecTau<double>(T1c3, Tc22, -(T_trim + 1e-3 * dw), T_trim + 1e-3 * dw);
  }
};
}  // namespace

int main(int argc, char** argv) {
  using namespace acuav;
  const bool rk4 = argc > 1 && std::strcmp(argv[1], "rk4") == 0;
  const Model model = Model::thesis();
  const HoverTrim trim = hoverTrim(model);
  VecQ<double> q0, qd0;
  hoverState(trim, q0, qd0);
  q0[kPhi2] = 3.0 * kDeg;  // the platform starts tilted by 3 deg

  SimulatorOptions opt;
  opt.integrator.method = rk4 ? IntegratorMethod::kRk4 : IntegratorMethod::kCvodeBdf;  // RK4: 1 ms substeps
  Simulator sim(model, q0, qd0, opt);

  TiltPid pid;
  pid.omega_trim = trim.omega4;
  pid.T_trim = trim.T243;
  std::printf("   t [s]   phi2 [deg]  integral   Tc22 [N m]   base pitch [deg]\n");
  for (int k = 0; k < 300; ++k) {  // 3 s at 100 Hz
    sim.setTorques(pid(sim.q(), sim.qd()));
    sim.step(pid.dt);
    if ((k + 1) % 50 == 0)
      std::printf("%8.2f %12.4f %10.5f %12.6f %14.4f\n", sim.t(), sim.q()[kPhi2] / kDeg,
                  pid.integral, sim.torques()[kTc22], sim.x()[kXPitch] / kDeg);
  }
  const double err_deg = std::abs(sim.q()[kPhi2] - pid.target) / kDeg;
  const IntegratorStats& st = sim.stats();
  std::printf("%s: %ld steps, %ld RHS evaluations, %ld restarts; final tilt error %.3g deg\n",
              rk4 ? "RK4" : "CVODE", st.steps, st.totalRhsEvals(), st.restarts, err_deg);
  return sim.x().allFinite() && err_deg <= 0.1 ? 0 : 1;
}
