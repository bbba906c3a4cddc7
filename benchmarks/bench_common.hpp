/// \file bench_common.hpp
/// \brief The state, the paths under test and the agreement checks shared by acuav_bench and
///        acuav_callgrind_driver (docs/performance.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "acuav/acuav.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/scenario/builtin.hpp"
#include "acuav/scenario/scenario.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"
#include "acuav/dynamics/structured_solve.hpp"

#if __has_include("acuav/integration/rk4.hpp")
#include "acuav/integration/rk4.hpp"
#define ACUAV_BENCH_HAVE_RK4 1
#endif

#if defined(ACUAV_BENCH_HAVE_CVODE)
#include <memory>
#include <string>
#include <vector>

#include "acuav/integration/cvode.hpp"
#include "acuav/integration/cvode_jacobian.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/scenario/run.hpp"
#define ACUAV_BENCH_CVODE 1
#endif

#if __has_include(<mujoco/mujoco.h>) && defined(ACUAV_BENCH_HAVE_MUJOCO)
#include "mujoco_model.hpp"
#define ACUAV_BENCH_MUJOCO 1
#endif

namespace acuav_bench {

using acuav::VecQ;
using acuav::VecTau;

/// A generic flight state: tilted platform, moving base, rotors near hover speed (the two drag
/// fits apart), every load on. Not a special pose: every influence coefficient is nonzero.
struct BenchState {
  VecQ<double> q, qd;
  VecTau<double> Q;
  BenchState() {
    q << 1.0, 2.0, 3.0, 0.1, -0.2, 0.3, 0.15, -0.25, 0.4, 1.1;
    qd << 0.5, -0.3, 0.2, 0.3, -0.2, 0.1, 0.4, -0.5, -640.0, 620.0;
    Q << 0.01, -0.02, -0.61, 0.60;
  }
};

/// The dense baseline: kinematics, loads, the 30x30 assembly, PartialPivLU factor and solve
/// (no condition estimate), i.e. forwardDynamics() as first shipped minus its rcond check.
struct DenseLuPath {
  acuav::DenseDynamicsWorkspaceTpl<double> ws;
  acuav::DynamicsResult operator()(const acuav::Model& m, const VecQ<double>& q,
                                   const VecQ<double>& qd, const VecTau<double>& Q) {
    acuav::computeKinematics(m, q, qd, ws.kin);
    acuav::computeLoads(m, qd, ws.kin, ws.loads);
    acuav::assembleAugmentedMatrix(m, ws.kin, ws.loads, ws.sys);
    ws.lu.compute(ws.sys.K);
    acuav::Vec30<double> rhs = ws.sys.f;
    rhs.noalias() += ws.sys.A * Q;
    const acuav::Vec30<double> x = ws.lu.solve(rhs);
    return {x.head<acuav::kNq>(), x.tail<acuav::kNR>()};
  }
};

/// Jacobian of qdd in (q, qd, Q) (10 x 24) by forward-mode autodiff with a fixed-size
/// derivative vector (no heap). `Solver` is called as solver(model, q, qd, Q) -> qdd.
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 24, 1>>;
template <typename Solver>
Eigen::Matrix<double, 10, 24> autodiffJacobian(const acuav::ModelTpl<AD>& m_ad,
                                               const VecQ<double>& q, const VecQ<double>& qd,
                                               const VecTau<double>& Q, Solver&& solver) {
  VecQ<AD> qa, qda;
  VecTau<AD> Qa;
  for (int i = 0; i < 10; ++i) {
    qa[i] = AD(q[i], 24, i);
    qda[i] = AD(qd[i], 24, 10 + i);
  }
  for (int i = 0; i < 4; ++i) Qa[i] = AD(Q[i], 24, 20 + i);
  const VecQ<AD> qdd = solver(m_ad, qa, qda, Qa);
  Eigen::Matrix<double, 10, 24> J;
  for (int i = 0; i < 10; ++i) J.row(i) = qdd[i].derivatives().transpose();
  return J;
}

/// One RK4 step of x = (q, qd) (four forwardDynamics evaluations, as shipped): the library's
/// Rk4Integrator when include/acuav/integration/rk4.hpp exists, otherwise the classic scheme
/// written out here with the same four evaluations.
#ifdef ACUAV_BENCH_HAVE_RK4
struct Rk4Step {
  static constexpr bool kLibrary = true;
  Rk4Step(const acuav::Model& m, const VecTau<double>& Q) : integ(m, acuav::ConstantTorque{Q}) {}
  acuav::Rk4Integrator<acuav::ConstantTorque> integ;
  void operator()(acuav::VecX& x, double h) { integ.step(0.0, x, h); }
};
#else
struct Rk4Step {
  static constexpr bool kLibrary = false;
  Rk4Step(const acuav::Model& m, const VecTau<double>& Q) : model(m), tau(Q) {}
  acuav::Model model;
  VecTau<double> tau;
  acuav::Data ws;
  using VecX = Eigen::Matrix<double, 20, 1>;
  VecX f(const VecX& x) {
    VecX xd;
    const VecQ<double> q = x.head<10>(), qd = x.tail<10>();
    xd << qd, acuav::forwardDynamics(model, ws, q, qd, tau).qdd;
    return xd;
  }
  void operator()(VecX& x, double h) {
    const VecX k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
};
#endif
using StateX = Eigen::Matrix<double, 20, 1>;

#ifdef ACUAV_BENCH_CVODE
/// CVODE settings compared on the open-loop scenario. Every one keeps the requested tolerances
/// (rtol 1e-8, the scenario's atol 1e-12); they differ only in how CVODE meets them. Each
/// setting comes twice: with acuav's kernels (CvodeOptions::optimized_kernels, the default)
/// and as "NAME-stock" with SUNDIALS' own (the same run bit for bit, at the library's cost).
struct CvodeSetting {
  const char* name;  ///< "bdf-dq", "bdf-dq-stock", ... (benchmark argument names, driver paths)
  acuav::CvodeMethod method;
  acuav::CvodeJacobian jacobian;
  acuav::CvodeNonlinearSolver nonlinear_solver;
  bool optimized_kernels;  ///< false: SUNDIALS' own vector, matrix and dense LU kernels
};
inline const std::vector<CvodeSetting>& cvodeSettings() {
  using M = acuav::CvodeMethod;
  using J = acuav::CvodeJacobian;
  using N = acuav::CvodeNonlinearSolver;
  static const std::vector<CvodeSetting> v = {
      {"bdf-dq", M::kBdf, J::kDifferenceQuotient, N::kNewton, true},  // the library's defaults
      {"bdf-dq-stock", M::kBdf, J::kDifferenceQuotient, N::kNewton, false},
      {"bdf-exact", M::kBdf, J::kExact, N::kNewton, true},
      {"bdf-exact-stock", M::kBdf, J::kExact, N::kNewton, false},
      {"adams-dq", M::kAdams, J::kDifferenceQuotient, N::kNewton, true},
      {"adams-dq-stock", M::kAdams, J::kDifferenceQuotient, N::kNewton, false},
      {"adams-exact", M::kAdams, J::kExact, N::kNewton, true},
      {"adams-exact-stock", M::kAdams, J::kExact, N::kNewton, false},
      {"adams-fixedpoint", M::kAdams, J::kDifferenceQuotient, N::kFixedPoint, true},
      {"adams-fixedpoint-stock", M::kAdams, J::kDifferenceQuotient, N::kFixedPoint, false},
  };
  return v;
}
inline const CvodeSetting* findCvodeSetting(const std::string& name) {
  for (const auto& c : cvodeSettings())
    if (name == c.name) return &c;
  return nullptr;
}

constexpr double kOpenLoopRtol = 1e-8;  ///< the tolerance of the target (docs/performance.md)

/// The open-loop scenario (examples/scenarios/open_loop.json, io::loadScenario) with t_end
/// overridden and rtol 1e-8 in place of the file's 1e-10; atol stays the file's 1e-12. The
/// integrator is set up once (as the CLI does: breakpoints at the ramps' corners, the file's
/// events); run() is one complete integrate() from t0 with the file's output grid (dt_out
/// 0.01 s) and an observer that keeps nothing.
struct OpenLoopCvode {
  acuav::Scenario s;
  std::vector<double> times;
  std::unique_ptr<acuav::CvodeIntegrator<acuav::TorqueSchedule>> sim;

  OpenLoopCvode(double t_end, const CvodeSetting& c)
      : s(acuav::io::loadScenario(std::string(ACUAV_BENCH_SCENARIO_DIR) + "/open_loop.json")) {
    s.t_end = t_end;
    times = acuav::outputTimes(s.t0, s.t_end, s.dt_out);
    acuav::CvodeOptions o;
    o.method = c.method;
    o.rtol = kOpenLoopRtol;
    o.atol = s.integrator.atol;
    o.max_steps = s.integrator.max_steps;
    o.jacobian = c.jacobian;
    o.nonlinear_solver = c.nonlinear_solver;
    o.optimized_kernels = c.optimized_kernels;
    sim = std::make_unique<acuav::CvodeIntegrator<acuav::TorqueSchedule>>(s.model, s.torques, o);
    if (c.jacobian == acuav::CvodeJacobian::kExact) acuav::useExactJacobian(*sim);
    sim->setBreakpoints(s.torques.breakpoints());
    sim->setEvents(s.events.build());
  }
  acuav::IntegrationResult run() {
    return sim->integrate(s.t0, s.x0(), times, [](double, const acuav::VecX&) {});
  }
};
#endif

/// The computed-torque controller of the built-in mission scenario (scenario/builtin.hpp), its
/// own model exact: BM_ControllerEval and BM_ClosedLoopRhs call it at the benchmark state and
/// t = 5 s (inside the x-y move).
inline acuav::ComputedTorqueController missionController(const acuav::Model& model) {
  const acuav::Scenario m = acuav::missionScenario(model);
  return acuav::ComputedTorqueController(acuav::controllerModel(m), m.controller->reference,
                                         m.controller->options);
}

#ifdef ACUAV_BENCH_CVODE
/// A built-in closed-loop scenario (the mission, 15 s, or altitude-yaw, 10 s: the same as
/// examples/scenarios/*.json) through runScenario(), the path of `acuav simulate`: CVODE BDF at
/// the scenario's own tolerances, from the plant's hover trim (Table 6.1, all loads), the
/// metrics sampled every 10 ms, an observer that stores nothing. run() is one complete run.
struct ClosedLoopRun {
  acuav::Scenario s;
  explicit ClosedLoopRun(acuav::Scenario scenario) : s(std::move(scenario)) {}
  acuav::IntegrationResult run() const { return acuav::runScenario(s).integration; }
};
#endif

inline double relErr(const Eigen::VectorXd& a, const Eigen::VectorXd& ref) {
  return (a - ref).norm() / ref.norm();
}

/// Agreement of the timed paths before any timing: the structured solve and the reduced path
/// against the dense 30x30 solve (1e-10), and MuJoCo against acuav (1e-6, gravity on, loads
/// off; then all loads and the actuation on). Aborts the program on a mismatch.
inline void checkAgreementOrAbort(bool verbose) {
  constexpr double kTolDense = 1e-10, kTolMujoco = 1e-6;
  const BenchState s;
  const acuav::Model thesis;
  DenseLuPath dense;
  for (const acuav::LoadOptions opt : {acuav::LoadOptions::none(), acuav::LoadOptions::all()}) {
    const acuav::Model m = thesis.withLoads(opt);
    acuav::Data data;
    const auto ref = dense(m, s.q, s.qd, s.Q);
    const auto st = acuav::forwardDynamics(m, data, s.q, s.qd, s.Q);
    const VecQ<double> red = acuav::reducedDynamics(m, data, s.q, s.qd, s.Q);
    const double e1 = relErr(st.qdd, ref.qdd), e2 = relErr(st.R, ref.R), e3 = relErr(red, ref.qdd);
    if (verbose)
      std::fprintf(stderr, "check acuav structured vs dense LU: qdd %.2e, R %.2e; reduced qdd %.2e\n",
                   e1, e2, e3);
    if (!(e1 <= kTolDense && e2 <= kTolDense && e3 <= kTolDense)) {
      std::fprintf(stderr, "ABORT: structured/reduced solve disagrees with the dense LU\n");
      std::exit(2);
    }
  }
#ifdef ACUAV_BENCH_MUJOCO
  const acuav::Model cm = consistentModel();
  MujocoPeer peer(cm);
  const auto kin = acuav::computeKinematics(cm, s.q, s.qd);
  struct Case {
    const char* name;
    acuav::LoadOptions opt;
    bool actuated;
  };
  for (const Case c : {Case{"gravity only, loads off, Q = 0", acuav::LoadOptions::none(), false},
                       Case{"all loads on, Q on", acuav::LoadOptions::all(), true}}) {
    const VecTau<double> Q = c.actuated ? s.Q : VecTau<double>::Zero();
    acuav::LoadsTpl<double> loads;
    const acuav::Model mc = cm.withLoads(c.opt);
    acuav::computeLoads(mc, s.qd, kin, loads);
    peer.setState(s.q, s.qd, Q, kin, &loads);
    mj_forward(peer.model(), peer.data());
    const VecQ<double> qdd_mj = peer.qddFromQacc(kin);
    acuav::Data data;
    const VecQ<double> qdd = acuav::forwardDynamics(mc, data, s.q, s.qd, Q).qdd;
    const double e = relErr(qdd_mj, qdd);
    if (verbose) std::fprintf(stderr, "check MuJoCo vs acuav (%s): qdd rel. diff %.2e\n", c.name, e);
    if (!(e <= kTolMujoco)) {
      std::fprintf(stderr, "ABORT: MuJoCo and acuav disagree (%s): %.3e > %.0e\n", c.name, e,
                   kTolMujoco);
      for (int i = 0; i < 10; ++i)
        std::fprintf(stderr, "  qdd[%d] acuav %.12g  mujoco %.12g\n", i, qdd[i], qdd_mj[i]);
      std::exit(2);
    }
  }
#endif
}

}  // namespace acuav_bench
