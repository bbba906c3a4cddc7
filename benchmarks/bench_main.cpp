// acuav_bench: Google Benchmark suite of the dynamics paths, with MuJoCo's mj_forward on the
// same model as the peer (docs/performance.md). Before any timing, main() checks that the
// timed paths agree (structured / reduced vs dense LU to 1e-10, MuJoCo vs acuav to 1e-6) and
// aborts otherwise. The checks print on stderr, so that --benchmark_format=json on stdout is
// valid JSON.
#include <benchmark/benchmark.h>

#include "acuav/analysis/linearize.hpp"
#include "bench_common.hpp"

namespace {

using namespace acuav_bench;

const acuav::Model kModel;  // Table 6.1

void BM_ForwardDynamics(benchmark::State& st) {  // acuav::forwardDynamics as shipped
  BenchState s;
  acuav::Data ws;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto r = acuav::forwardDynamics(kModel, ws, s.q, s.qd, s.Q);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ForwardDynamics);

void BM_ForwardDynamicsDenseLU(benchmark::State& st) {  // assemble 30x30 + PartialPivLU
  BenchState s;
  DenseLuPath path;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto r = path(kModel, s.q, s.qd, s.Q);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ForwardDynamicsDenseLU);

void BM_ReducedDynamics(benchmark::State& st) {  // qdd only
  BenchState s;
  acuav::Data ws;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto r = acuav::reducedDynamics(kModel, ws, s.q, s.qd, s.Q);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ReducedDynamics);

void BM_ControllerEval(benchmark::State& st) {  // one Q(t, q, qd), as the integrators call it
  BenchState s;
  const acuav::ComputedTorqueController ctrl = missionController(kModel);
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto Q = ctrl(5.0, s.q, s.qd);
    benchmark::DoNotOptimize(Q);
  }
}
BENCHMARK(BM_ControllerEval);

void BM_ClosedLoopRhs(benchmark::State& st) {  // controller + plant: one RHS of CVODE / RK4
  BenchState s;
  acuav::ComputedTorqueController ctrl = missionController(kModel);
  acuav::Data ws;
  acuav::VecX x, xd;
  x << s.q, s.qd;
  for (auto _ : st) {
    benchmark::DoNotOptimize(x.data());
    acuav::detail::evaluateRhs(kModel, ctrl, 5.0, x, xd, ws);
    benchmark::DoNotOptimize(xd.data());
  }
}
BENCHMARK(BM_ClosedLoopRhs);

void BM_Kinematics(benchmark::State& st) {
  BenchState s;
  acuav::KinematicsTpl<double> kin;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    acuav::computeKinematics(kModel, s.q, s.qd, kin);
    benchmark::DoNotOptimize(kin);
  }
}
BENCHMARK(BM_Kinematics);

void BM_Loads(benchmark::State& st) {
  BenchState s;
  const auto kin = acuav::computeKinematics(kModel, s.q, s.qd);
  acuav::LoadsTpl<double> loads;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.qd.data());
    acuav::computeLoads(kModel, s.qd, kin, loads);
    benchmark::DoNotOptimize(loads);
  }
}
BENCHMARK(BM_Loads);

// d qdd / d(q, qd, Q) with 24 fixed-size directions, through the reduced path. (The 30x30 path
// cannot take 24 fixed directions: its Matrix<AutoDiffScalar<24>, 30, 30> is 180 kB, over
// Eigen's 128 kB EIGEN_STACK_ALLOCATION_LIMIT; integration/jacobian.hpp uses passes of 10.)
void BM_AutodiffJacobian(benchmark::State& st) {
  BenchState s;
  const acuav::ModelTpl<AD> m_ad = kModel.cast<AD>();
  acuav::DataTpl<AD> ws;
  auto solver = [&](const acuav::ModelTpl<AD>& m, const VecQ<AD>& q, const VecQ<AD>& qd,
                    const VecTau<AD>& Q) { return acuav::reducedDynamics(m, ws, q, qd, Q); };
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    auto J = autodiffJacobian(m_ad, s.q, s.qd, s.Q, solver);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_AutodiffJacobian);

// One A (20x20) and B (20x4) at the state (analysis/linearize.hpp): 14 AutoDiff directions
// through reducedDynamics (the yaw column by symmetry), G from the double solve. Target:
// <= 50 x BM_ReducedDynamics in the same run. With dR/dx and dR/du as well (the AutoDiff
// reactions of recoverReactions and four linear solves): BM_LinearizeWithReactions.
void linearizeLoop(benchmark::State& st, bool reactions) {
  BenchState s;
  acuav::PlantLinearizer lin(kModel);
  acuav::PlantJacobians J;
  const acuav::VecX x = acuav::stackState(s.q, s.qd);
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.q.data());
    lin.compute(x, s.Q, J, reactions);
    benchmark::DoNotOptimize(J);
  }
}
void BM_Linearize(benchmark::State& st) { linearizeLoop(st, false); }
BENCHMARK(BM_Linearize);
void BM_LinearizeWithReactions(benchmark::State& st) { linearizeLoop(st, true); }
BENCHMARK(BM_LinearizeWithReactions);

void BM_Rk4Step(benchmark::State& st) {  // one RK4 step (4 x forwardDynamics), h = 1 ms
  const BenchState s0;
  Rk4Step step(kModel, s0.Q);
  StateX x0;
  x0 << s0.q, s0.qd;
  for (auto _ : st) {
    StateX x = x0;  // restart at the benchmark point: no drift
    benchmark::DoNotOptimize(x.data());
    step(x, 1e-3);
    benchmark::DoNotOptimize(x.data());
  }
  st.SetLabel(Rk4Step::kLibrary ? "acuav::Rk4Integrator::step" : "inline RK4");
}
BENCHMARK(BM_Rk4Step);

#ifdef ACUAV_BENCH_MUJOCO
// mj_forward on the same model, state and applied loads (xfrc_applied set once: MuJoCo does
// not compute the aerodynamic loads; acuav's timings include them).
void BM_MujocoForward(benchmark::State& st) {
  BenchState s;
  const acuav::Model cm = consistentModel();
  MujocoPeer peer(cm);
  const auto kin = acuav::computeKinematics(cm, s.q, s.qd);
  acuav::LoadsTpl<double> loads;
  acuav::computeLoads(cm, s.qd, kin, loads);
  peer.setState(s.q, s.qd, s.Q, kin, &loads);
  for (auto _ : st) {
    benchmark::DoNotOptimize(peer.data()->qpos);
    mj_forward(peer.model(), peer.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MujocoForward);
#endif

#ifdef ACUAV_BENCH_CVODE
/// CVODE's counters of the last run, on a benchmark.
void setCvodeCounters(benchmark::State& st, const acuav::IntegratorStats& stats) {
  st.counters["steps"] = static_cast<double>(stats.steps);
  st.counters["rhs"] = static_cast<double>(stats.totalRhsEvals());
  st.counters["jac"] = static_cast<double>(stats.jacobian_evals);
}

// The open-loop scenario through CVODE at rtol 1e-8 (bench_common.hpp: OpenLoopCvode): one
// complete integrate() per iteration, the integrator set up once outside the loop. The counters
// are CVODE's own: steps, RHS evaluations (integrator + difference-quotient Jacobians) and
// Jacobian evaluations. Every setting is registered next to its "-stock" twin (SUNDIALS' own
// kernels), so that BM_CvodeOpenLoop5s/bdf-dq and .../bdf-dq-stock are timed in one run.
void BM_CvodeOpenLoop(benchmark::State& st, double t_end, const CvodeSetting* c) {
  OpenLoopCvode run(t_end, *c);
  acuav::IntegrationResult r;
  for (auto _ : st) {
    r = run.run();
    benchmark::DoNotOptimize(r.x_final.data());
  }
  setCvodeCounters(st, r.stats);
}

// A closed-loop scenario through runScenario() (bench_common.hpp: ClosedLoopRun), as
// `acuav simulate` runs it: one complete run per iteration, no output; CVODE's counters and the
// real-time factor RTF (simulated seconds per CPU second).
void BM_ClosedLoopScenario(benchmark::State& st, const acuav::Scenario* scenario) {
  const ClosedLoopRun run(*scenario);
  acuav::IntegrationResult r;
  for (auto _ : st) {
    r = run.run();
    benchmark::DoNotOptimize(r.x_final.data());
  }
  setCvodeCounters(st, r.stats);
  st.counters["RTF"] = benchmark::Counter((run.s.t_end - run.s.t0) * static_cast<double>(st.iterations()),
                                          benchmark::Counter::kIsRate);
}

void registerCvodeBenchmarks() {
  for (const double t_end : {5.0, 10.0})
    for (const CvodeSetting& c : cvodeSettings()) {
      const std::string name = std::string("BM_CvodeOpenLoop") + (t_end == 5.0 ? "5s/" : "10s/") + c.name;
      benchmark::RegisterBenchmark(name.c_str(), BM_CvodeOpenLoop, t_end, &c)
          ->Unit(benchmark::kMillisecond);
    }
  static const acuav::Scenario mission = acuav::missionScenario(), altitude_yaw = acuav::altitudeYawScenario();
  benchmark::RegisterBenchmark("BM_ClosedLoopMission", BM_ClosedLoopScenario, &mission)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ClosedLoopAltitudeYaw", BM_ClosedLoopScenario, &altitude_yaw)
      ->Unit(benchmark::kMillisecond);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  checkAgreementOrAbort(true);
#ifdef ACUAV_BENCH_CVODE
  registerCvodeBenchmarks();
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
