// acuav_callgrind_driver PATH N: calls one path N times on the benchmark state, for
// instruction counts with valgrind --tool=callgrind (see run_callgrind.sh, which takes the
// difference of two runs, N2 - N1 calls, so that start-up and the agreement check cancel).
// PATH: forward | dense | reduced | kinematics | loads | autodiff | rk4 | mujoco
//       | controller (one computed-torque evaluation) | closed-loop-rhs (controller + plant)
//       | mission | altitude-yaw: N complete runs of the 15 s closed-loop mission (10 s
//         altitude-yaw) through runScenario(), CVODE
//       | cvode5[:SETTING] | cvode10[:SETTING]: N complete runs of the open-loop scenario (5 s or
//       10 s, rtol 1e-8) through CVODE, SETTING one of bench_common.hpp's cvodeSettings()
//       (default bdf-dq; bdf-dq-stock etc. with SUNDIALS' own kernels); prints CVODE's counters.
#include <cstring>
#include <string>

#include "bench_common.hpp"

using namespace acuav_bench;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s PATH N\n", argv[0]);
    return 1;
  }
  const std::string path = argv[1];
  const long n = std::atol(argv[2]);
  checkAgreementOrAbort(false);
  const acuav::Model model;
  BenchState s;
  volatile double sink = 0;
  if (path == "forward") {
    acuav::Data ws;
    for (long i = 0; i < n; ++i) sink = sink + acuav::forwardDynamics(model, ws, s.q, s.qd, s.Q).qdd[0];
  } else if (path == "dense") {
    DenseLuPath p;
    for (long i = 0; i < n; ++i) sink = sink + p(model, s.q, s.qd, s.Q).qdd[0];
  } else if (path == "reduced") {
    acuav::Data ws;
    for (long i = 0; i < n; ++i) sink = sink + acuav::reducedDynamics(model, ws, s.q, s.qd, s.Q)[0];
  } else if (path == "kinematics") {
    acuav::KinematicsTpl<double> k;
    for (long i = 0; i < n; ++i) {
      acuav::computeKinematics(model, s.q, s.qd, k);
      sink = sink + k.a0[3][0];
    }
  } else if (path == "loads") {
    const auto k = acuav::computeKinematics(model, s.q, s.qd);
    acuav::LoadsTpl<double> L;
    for (long i = 0; i < n; ++i) {
      acuav::computeLoads(model, s.qd, k, L);
      sink = sink + L.force[0][0];
    }
  } else if (path == "autodiff") {
    const acuav::ModelTpl<AD> m_ad = model.cast<AD>();
    acuav::DataTpl<AD> ws;
    auto solver = [&](const acuav::ModelTpl<AD>& m, const VecQ<AD>& q, const VecQ<AD>& qd,
                      const VecTau<AD>& Q) { return acuav::reducedDynamics(m, ws, q, qd, Q); };
    for (long i = 0; i < n; ++i) sink = sink + autodiffJacobian(m_ad, s.q, s.qd, s.Q, solver)(0, 0);
  } else if (path == "rk4") {
    Rk4Step step(model, s.Q);
    StateX x0;
    x0 << s.q, s.qd;
    for (long i = 0; i < n; ++i) {
      StateX x = x0;
      step(x, 1e-3);
      sink = sink + x[0];
    }
  } else if (path == "controller") {
    const acuav::ComputedTorqueController ctrl = missionController(model);
    for (long i = 0; i < n; ++i) sink = sink + ctrl(5.0, s.q, s.qd)[0];
  } else if (path == "closed-loop-rhs") {
    acuav::ComputedTorqueController ctrl = missionController(model);
    acuav::Data ws;
    acuav::VecX x, xd;
    x << s.q, s.qd;
    for (long i = 0; i < n; ++i) {
      acuav::detail::evaluateRhs(model, ctrl, 5.0, x, xd, ws);
      sink = sink + xd[15];
    }
#ifdef ACUAV_BENCH_CVODE
  } else if (path == "mission" || path == "altitude-yaw") {
    const ClosedLoopRun run(path == "mission" ? acuav::missionScenario() : acuav::altitudeYawScenario());
    acuav::IntegrationResult r;
    for (long i = 0; i < n; ++i) {
      r = run.run();
      sink = sink + r.x_final[0];
    }
    std::printf("%s: %s\n", path.c_str(), acuav::formatStats(r.stats).c_str());
  } else if (path.rfind("cvode5", 0) == 0 || path.rfind("cvode10", 0) == 0) {
    const bool ten = path.rfind("cvode10", 0) == 0;
    const std::size_t colon = path.find(':');
    const std::string setting = colon == std::string::npos ? "bdf-dq" : path.substr(colon + 1);
    const CvodeSetting* c = findCvodeSetting(setting);
    if (!c || path.substr(0, colon) != (ten ? "cvode10" : "cvode5")) {
      std::fprintf(stderr, "unknown path '%s' (settings:", path.c_str());
      for (const auto& k : cvodeSettings()) std::fprintf(stderr, " %s", k.name);
      std::fprintf(stderr, ")\n");
      return 1;
    }
    OpenLoopCvode run(ten ? 10.0 : 5.0, *c);
    acuav::IntegrationResult r;
    for (long i = 0; i < n; ++i) {
      r = run.run();
      sink = sink + r.x_final[0];
    }
    std::printf("%s: %s\n", path.c_str(), acuav::formatStats(r.stats).c_str());
#endif
#ifdef ACUAV_BENCH_MUJOCO
  } else if (path == "mujoco") {
    const acuav::Model cm = consistentModel();
    MujocoPeer peer(cm);
    const auto k = acuav::computeKinematics(cm, s.q, s.qd);
    acuav::LoadsTpl<double> L;
    acuav::computeLoads(cm, s.qd, k, L);
    peer.setState(s.q, s.qd, s.Q, k, &L);
    for (long i = 0; i < n; ++i) {
      mj_forward(peer.model(), peer.data());
      sink = sink + peer.data()->qacc[0];
    }
#endif
  } else {
    std::fprintf(stderr, "unknown path '%s'\n", path.c_str());
    return 1;
  }
  std::printf("%s x %ld done (%g)\n", path.c_str(), n, static_cast<double>(sink));
  return 0;
}
