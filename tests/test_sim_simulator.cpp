// The stepping Simulator (integration/simulator.hpp): the same trajectory as integrate() for a
// constant input (CVODE to its tolerance, RK4 bit for bit), a sampled PD agrees across the
// integrators, CVODE is not restarted at every step, and bad input is
// refused with messages that name the value.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/simulator.hpp"

using namespace acuav;
using Catch::Matchers::Contains;

namespace {
/// Tolerance between two CVODE runs at rtol 1e-10, atol 1e-12 over 1 s (m, rad, and /s):
/// both are within ~1e-8 of the exact solution.
constexpr double kCvodeAgreement = 1e-6;
/// Between CVODE and RK4 at 1 ms (RK4's global error is O(h^4) ~ 1e-12 x derivatives): looser.
constexpr double kCrossIntegrator = 1e-5;

struct Start {
  Model m;
  HoverTrim trim = hoverTrim(m);
  VecQ<double> q, qd;
  VecTau<double> Q;
  Start() {
    hoverState(trim, q, qd);
    q[kPhi2] = 0.02;
    Q = VecTau<double>(0.002, -0.001, trim.T233 * 1.01, trim.T243 * 1.01);
  }
};

/// CVODE BDF at rtol 1e-10, atol 1e-12, as the Simulator's options and as CvodeIntegrator's.
IntegratorOptions tightCvode() {
  IntegratorOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}
/// RK4 with the default 1 ms substeps.
SimulatorOptions rk4Simulator() {
  SimulatorOptions o;
  o.integrator.method = IntegratorMethod::kRk4;
  return o;
}

/// A 100 Hz PD with an integral term on phi2, phi3, and on the rotor speeds (sampled at the
/// step start, held over the step): the input jumps at every step.
VecTau<double> sampledPid(const Start& s, const VecQ<double>& q, const VecQ<double>& qd, double& integral) {
  const double e = 0.05 - q[kPhi2];
  integral += 0.01 * e;
  const double T2 = 0.2 * e + 0.5 * integral - 0.02 * qd[kPhi2];
  const double T1 = -0.05 * q[kPhi3] - 0.01 * qd[kPhi3];
  const double dw = s.trim.omega4 - qd[kTheta4];
  return VecTau<double>(T1, T2, s.trim.T233 - 1e-3 * dw, s.trim.T243 + 1e-3 * dw);
}
}  // namespace

TEST_CASE("Simulator with CVODE, constant input, 100 steps of 10 ms: the trajectory of one integrate() call "
          "to the tolerance, in one solver run (no restart)",
          "[sim][simulator][cvode]") {
  const Start s;
  SimulatorOptions so;
  so.integrator = tightCvode();
  Simulator sim(s.m, s.q, s.qd, so);
  sim.setTorques(s.Q);

  CvodeIntegrator<ConstantTorque> ref(s.m, ConstantTorque{s.Q}, cvodeOptions(tightCvode(), false));
  Trajectory tr;
  const IntegrationResult r = ref.integrate(0.0, stackState(s.q, s.qd), outputTimes(0, 1, 0.01), tr);
  double worst = 0;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    sim.step(0.01);
    worst = std::max(worst, (sim.x() - tr.x[k]).head<8>().cwiseAbs().maxCoeff());
  }
  CHECK(sim.t() == Approx(1.0).margin(1e-12));
  INFO("largest difference " << worst);
  CHECK(worst <= kCvodeAgreement);
  CHECK(sim.stats().restarts == 0);
  // Measured: the same solver run; a loop of integrate() per 10 ms restarts CVODE 100 times.
  long loop_steps = 0;
  CvodeIntegrator<ConstantTorque> loop(s.m, ConstantTorque{s.Q}, cvodeOptions(tightCvode(), false));
  VecX x = stackState(s.q, s.qd);
  for (int k = 0; k < 100; ++k) {
    const IntegrationResult rk = loop.integrate(0.01 * k, x, {0.01 * k, 0.01 * (k + 1)}, [](double, const VecX&) {});
    x = rk.x_final;
    loop_steps += rk.stats.steps;
  }
  std::printf("constant input, 1 s: integrate() once %ld steps; Simulator 100 x 10 ms %ld steps; "
              "integrate() per 10 ms %ld steps\n", r.stats.steps, sim.stats().steps, loop_steps);
  CHECK(sim.stats().steps <= 2 * r.stats.steps);
  CHECK(sim.stats().steps < loop_steps);
}

TEST_CASE("Simulator with RK4: step(h) is Rk4Integrator::step bit for bit, and 256 steps of 2^-10 s are "
          "Rk4Integrator::integrate on the same grid bit for bit",
          "[sim][simulator][rk4]") {
  const Start s;
  const double h = 1.0 / 1024;  // exact in binary: t = k h without rounding
  SimulatorOptions so = rk4Simulator();
  so.integrator.rk4_step = h;
  Simulator sim(s.m, s.q, s.qd, so);
  sim.setTorques(s.Q);

  Rk4Integrator<ConstantTorque> rk4(s.m, ConstantTorque{s.Q}, Rk4Options{h});
  VecX x = stackState(s.q, s.qd);
  rk4.step(0.0, x, h);
  sim.step(h);
  CHECK(sim.x() == x);
  CHECK(sim.t() == h);

  Trajectory tr;
  rk4.integrate(0.0, stackState(s.q, s.qd), outputTimes(0, 0.25, h), tr);
  for (std::size_t k = 2; k < tr.size(); ++k) sim.step(h);
  CHECK(sim.t() == 0.25);
  CHECK(sim.x() == tr.x.back());

  // step(dt) with dt > rk4_step takes ceil(dt / h) equal substeps.
  Simulator coarse(s.m, s.q, s.qd, so);
  coarse.setTorques(s.Q);
  coarse.step(4 * h);
  CHECK(coarse.stats().steps == 4);
  CHECK((coarse.x() - tr.x[4]).cwiseAbs().maxCoeff() <= 1e-13);
}

TEST_CASE("A sampled 100 Hz PD with an integral term: CVODE (reinitialised at each jump of Q) and RK4 at "
          "1 ms give the same trajectory (independent integrators), the step counts are reported",
          "[sim][simulator][jump]") {
  const Start s;
  auto run = [&](SimulatorOptions so) {
    Simulator sim(s.m, s.q, s.qd, so);
    double integral = 0;
    for (int k = 0; k < 100; ++k) {
      sim.setTorques(sampledPid(s, sim.q(), sim.qd(), integral));
      sim.step(0.01);
    }
    return std::make_pair(sim.x(), sim.stats());
  };
  SimulatorOptions cv;
  cv.integrator = tightCvode();
  const auto reinit = run(cv);
  const auto rk = run(rk4Simulator());
  std::printf("PD at 100 Hz, 1 s, rtol 1e-10: CVODE %ld steps (%ld restarts, %ld RHS); RK4 %ld steps\n",
              reinit.second.steps, reinit.second.restarts, reinit.second.totalRhsEvals(), rk.second.steps);
  CHECK((reinit.first - rk.first).head<8>().cwiseAbs().maxCoeff() <= kCrossIntegrator);
  CHECK(reinit.second.restarts == 99);  // Q changes at every step after the first
}

TEST_CASE("Simulator refuses bad input with one-line messages naming the value", "[sim][simulator][errors]") {
  const Start s;
  Simulator sim(s.m, s.q, s.qd);
  VecTau<double> bad = s.Q;
  bad[kT233] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(sim.setTorques(bad), Contains("Q[2] (T233)"));
  CHECK(sim.torques() == VecTau<double>::Zero());  // unchanged
  CHECK_THROWS_AS(sim.step(0.0), acuav::InvalidInputError);
  CHECK_THROWS_WITH(sim.step(-1e-3), Contains("dt"));
  CHECK_THROWS_WITH(sim.step(std::numeric_limits<double>::infinity()), Contains("dt"));
  CHECK(sim.t() == 0.0);

  VecQ<double> q = s.q;
  q[kPhi2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(Simulator(s.m, q, s.qd), Contains("q0[6] (phi2)"));
  SimulatorOptions so = rk4Simulator();
  so.integrator.rk4_step = 0;
  CHECK_THROWS_WITH(Simulator(s.m, s.q, s.qd, so), Contains("rk4_step"));
  so = SimulatorOptions{};
  so.integrator.jacobian = JacobianMethod::kExact;
  CHECK_THROWS_WITH(Simulator(s.m, s.q, s.qd, so), Contains("integrator.jacobian"));

  // A step that fails (the state diverges) leaves t, q, qd at their last good values.
  for (const IntegratorMethod method : {IntegratorMethod::kRk4, IntegratorMethod::kCvodeBdf}) {
    SimulatorOptions o;
    o.integrator.method = method;
    Simulator blow(s.m, s.q, s.qd, o);
    blow.step(0.01);
    const VecX before = blow.x();
    blow.setTorques(VecTau<double>(0, 1e300, 0, 0));
    CHECK_THROWS_AS(blow.step(0.01), IntegrationError);  // non-finite qdd or state: a divergence
    CHECK(blow.t() == 0.01);
    CHECK(blow.x() == before);
    blow.setTorques(VecTau<double>::Zero());
    CHECK_NOTHROW(blow.step(0.01));  // CVODE restarts from the last good state
  }
}

TEST_CASE("Simulator accessors: qdd() and reactions() equal the dense 30x30 solve at the state with the "
          "held Q (independent formulation), setState() continues like a fresh Simulator from that state "
          "(time invariance), and a dt below the resolution of t is refused", "[sim][simulator]") {
  const Start s;
  for (const IntegratorMethod method : {IntegratorMethod::kRk4, IntegratorMethod::kCvodeBdf}) {
    SimulatorOptions o;
    o.integrator = tightCvode();
    o.integrator.method = method;
    Simulator sim(s.m, s.q, s.qd, o);
    sim.setTorques(s.Q);
    sim.step(0.01);
    const DynamicsResult dense = forwardDynamicsDense(s.m, sim.q(), sim.qd(), s.Q);
    CHECK((sim.qdd() - dense.qdd).cwiseAbs().maxCoeff() <= 1e-9 * (1 + dense.qdd.cwiseAbs().maxCoeff()));
    CHECK((sim.reactions() - dense.R).cwiseAbs().maxCoeff() <= 1e-9 * (1 + dense.R.cwiseAbs().maxCoeff()));
    CHECK(sim.model().m1() == s.m.m1());
    CHECK(sim.stats().steps > 0);

    // setState: the state is replaced, t stays; the next steps equal a Simulator started there
    // (the dynamics do not depend on t), to CVODE's tolerance for both methods.
    VecQ<double> q2 = s.q, qd2 = s.qd;
    q2[kPhi2] = -0.03;
    qd2[kZ] = 0.1;
    sim.setState(q2, qd2);
    CHECK(sim.q() == q2);
    CHECK(sim.qd() == qd2);
    CHECK(sim.t() == 0.01);
    Simulator fresh(s.m, q2, qd2, o);
    fresh.setTorques(s.Q);
    for (int k = 0; k < 10; ++k) {
      sim.step(0.01);
      fresh.step(0.01);
    }
    CHECK((sim.x() - fresh.x()).cwiseAbs().maxCoeff() <= kCvodeAgreement);
    VecQ<double> bad = q2;
    bad[kZ] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(sim.setState(bad, qd2), Contains("q[2] (z)"));
  }
  // t = 1e6 s: 1e6 + 1e-12 rounds back to 1e6, so the step would not advance time.
  SimulatorOptions late;
  late.t0 = 1e6;
  Simulator sim(s.m, s.q, s.qd, late);
  CHECK_THROWS_WITH(sim.step(1e-12), Contains("below the resolution of t"));
  CHECK(sim.t() == 1e6);
}
