// The structured solve of structured_solve.hpp (qdd from the Kane form, R body by body) against
// the dense PartialPivLU solution of the full 30x30 augmented system, and the residual of that
// 30x30 system with the structured (qdd, R).
#include <catch2/catch.hpp>

#include <random>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "acuav/dynamics/structured_solve.hpp"

#include "random_states.hpp"

namespace {
constexpr double kAgreeTol = 1e-10;     // required agreement: <= 1e-10 relative (qdd and R)
constexpr double kResidualTol = 1e-10;  // required residual: K x - (A Q + f) <= 1e-10
constexpr int kRandomStates = 200;

using Vq = acuav::VecQ<double>;
using Vt = acuav::VecTau<double>;

using acuav::test::RandomState;
using acuav::test::randomState;
using acuav::test::relErr;
}  // namespace

TEST_CASE("structured solve equals the dense 30x30 LU solution (qdd and R) on random states, "
          "loads on and off",
          "[structured]") {
  const acuav::Model model;
  std::mt19937 rng(424242);
  acuav::Data ws;
  acuav::DenseDynamicsWorkspaceTpl<double> dws;
  double worst_qdd = 0, worst_R = 0;
  for (int n = 0; n < kRandomStates; ++n) {
    const RandomState s = randomState(rng);
    for (const acuav::LoadOptions opt : {acuav::LoadOptions::none(), acuav::LoadOptions::all()}) {
      const acuav::DynamicsResult ref = acuav::forwardDynamicsDense(model.withLoads(opt), s.q, s.qd, s.Q, dws);
      const acuav::DynamicsResult st = acuav::forwardDynamics(model.withLoads(opt), ws, s.q, s.qd, s.Q);
      const double eq = relErr(st.qdd, ref.qdd), eR = relErr(st.R, ref.R);
      worst_qdd = std::max(worst_qdd, eq);
      worst_R = std::max(worst_R, eR);
      INFO("state " << n << " loads " << (opt.lift ? "on" : "off") << ": qdd " << eq << ", R " << eR);
      REQUIRE(eq <= kAgreeTol);
      REQUIRE(eR <= kAgreeTol);
      // Forces and moments separately: the moments are much smaller than the forces.
      REQUIRE(relErr(st.R.tail<8>(), ref.R.tail<8>()) <= kAgreeTol);
    }
  }
  WARN("worst relative difference structured vs dense LU: qdd " << worst_qdd << ", R " << worst_R);
}

TEST_CASE("the structured (qdd, R) solves the 30x30 system: residual K x - (A Q + f) <= 1e-10",
          "[structured]") {
  using namespace acuav;
  const Model model;
  std::mt19937 rng(99);
  Data ws;
  double worst = 0;
  for (int n = 0; n < kRandomStates; ++n) {
    const RandomState s = randomState(rng);
    for (const LoadOptions opt : {LoadOptions::none(), LoadOptions::all()}) {
      const DynamicsResult r = acuav::forwardDynamics(model.withLoads(opt), ws, s.q, s.qd, s.Q);
      AugmentedSystemTpl<double> sys;
      assembleAugmentedMatrix(model, ws.kin, ws.loads, sys);
      Vec30<double> x;
      x << r.qdd, r.R;
      const Vec30<double> b = sys.A * s.Q + sys.f;
      const Vec30<double> res = sys.K * x - b;
      // Absolute residual [N, N m]; the right-hand side is O(1..100) here.
      const double e = res.cwiseAbs().maxCoeff();
      worst = std::max(worst, e / std::max(1.0, b.cwiseAbs().maxCoeff()));
      INFO("state " << n << ": max |K x - (A Q + f)| = " << e << ", max |b| = " << b.cwiseAbs().maxCoeff());
      REQUIRE(e <= kResidualTol * std::max(1.0, b.cwiseAbs().maxCoeff()));
      REQUIRE(e <= kResidualTol * 100);
    }
  }
  WARN("worst scaled residual: " << worst);
}

TEST_CASE("structured solve: hover trim gives qdd = 0 and the reactions carry the upper weight",
          "[structured]") {
  using namespace acuav;
  const Model model;
  const HoverTrim t = hoverTrim(model);
  Vq q, qd;
  hoverState(t, q, qd);
  const DynamicsResult r = acuav::test::forwardDynamicsAt(model, q, qd, Vt(0, 0, t.T233, t.T243));
  CHECK(r.qdd.cwiseAbs().maxCoeff() <= 1e-9);
  // At rest with zero tilt the upper assembly is in equilibrium under Fc2 (= F1c, the force of
  // B1 on the cross-link), its weight and the lift: F1c3 = (m2 + m3 + m4) g - lift = -m1 g.
  const double lift = liftMagnitude(model, t.omega3) + liftMagnitude(model, t.omega4);
  CHECK(r.R[kF1c3] == Approx((model.m2() + model.m3() + model.m4()) * model.g() - lift).epsilon(1e-9));
  CHECK(r.R[kF1c3] == Approx(-model.m1() * model.g()).epsilon(1e-6));
}

TEST_CASE("structured solve: singular and invalid configurations", "[structured][errors]") {
  using namespace acuav;
  const Model model;
  Vq q = Vq::Zero(), qd = Vq::Zero();
  const Vt Q = Vt::Zero();
  Data ws;
  SECTION("gimbal lock of the base") {
    q[kPitch] = -1.5707963267948966;
    REQUIRE_THROWS_AS(forwardDynamics(model, ws, q, qd, Q), SingularConfigurationError);
  }
  SECTION("a non-finite result") {
    qd[kPitch] = 1e200;
    REQUIRE_THROWS_AS(forwardDynamics(model, ws, q, qd, Q), SingularConfigurationError);
  }
  SECTION("non-finite input") {
    q[kX] = std::numeric_limits<double>::infinity();
    REQUIRE_THROWS_AS(forwardDynamics(model, ws, q, qd, Q), acuav::InvalidInputError);
  }
}

TEST_CASE("Dense solve: the rcond check refuses a singular 30x30 matrix, and a non-finite result "
          "is an error, never a NaN (forwardDynamicsDense, direct_dynamics.hpp)",
          "[dynamics][errors]") {
  const acuav::VecQ<double> q = acuav::VecQ<double>::Zero(), qd = acuav::VecQ<double>::Zero();
  SECTION("no mass and no inertia anywhere: the qdd columns of [N -D] vanish, rcond = 0") {
    acuav::ModelParameters p;
    p.m1 = p.m2 = p.m3 = p.m4 = 0;
    p.J11 = p.J12 = p.J13 = p.J21 = p.J22 = p.J23 = 0;
    p.J31 = p.J32 = p.J33 = p.J41 = p.J42 = p.J43 = 0;
    // No model can be built so, naming the first parameter ...
    CHECK_THROWS_WITH(acuav::Model(p), Catch::Contains("'m1'"));
    // ... and the factorisation stage still refuses the singular matrix: the stages run by hand
    // as prepareDynamics() runs them, with the qdd columns of [N -D] (the mass and inertia terms,
    // Eq. 3.85) set to zero, which is the matrix such a model would give.
    const acuav::Model m;
    acuav::DenseDynamicsWorkspaceTpl<double> ws;
    acuav::computeKinematics(m, q, qd, ws.kin);
    acuav::computeLoads(m, qd, ws.kin, ws.loads);
    acuav::assembleAugmentedMatrix(m, ws.kin, ws.loads, ws.sys);
    ws.sys.K.leftCols<acuav::kNq>().setZero();
    CHECK_THROWS_AS(acuav::detail::factorise(ws, q), acuav::SingularConfigurationError);
    CHECK_THROWS_WITH(acuav::detail::factorise(ws, q), Catch::Contains("ill-conditioned (rcond = 0"));
  }
  SECTION("finite torques of 1e308 N m: the rotor accelerations 1e308 / J33 overflow") {
    const acuav::Model m;
    const acuav::VecTau<double> Q(0, 0, 1e308, -1e308);
    CHECK_THROWS_AS(acuav::forwardDynamicsDense(m, q, qd, Q), acuav::SingularConfigurationError);
    CHECK_THROWS_WITH(acuav::forwardDynamicsDense(m, q, qd, Q), Catch::Contains("non-finite result"));
  }
}

