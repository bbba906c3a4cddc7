// The controller's structured path (extended_control_matrices.hpp: the reduced Kane form in a
// forward-mode position pass and a reverse sweep of the velocity terms) against its independent
// reference, the dense path (the 30x30 LU of Eq. 3.86 and
// the implicit differentiation of its solve, extendedControlMatricesDense()), on 200 random
// states; the reduced affine split against the dense affineSplit(); reducedMassSolve() against
// the mass matrix; the torques against the rows of (ext) they solve; the closed-loop right-hand
// side that reuses the controller's split against the plant's own reduced solve.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "dynamics_at.hpp"
#include "acuav/control/computed_torque.hpp"
#include "acuav/integration/common.hpp"
#include "random_states.hpp"

namespace {

using acuav::test::randomState;
using acuav::test::RandomState;

constexpr int kStates = 200;
constexpr double kRelTol = 1e-10;  ///< the structured and dense formulations agree to rounding

/// max_i |a_i - b_i| / max(|b|_inf, 1): each output group relative to its own size.
template <typename A, typename B> double relGroup(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1.0);
}

/// States near the flight envelope of the scenarios (what the controller sees): base tilt and
/// platform tilt up to 0.3 rad, rates up to 2 rad/s, rotor speeds 500..750 rad/s.
RandomState flightState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomState s = randomState(rng);
  for (int i : {acuav::kRoll, acuav::kPitch, acuav::kPhi2, acuav::kPhi3}) s.q[i] = 0.3 * u(rng);
  for (int i = 0; i < acuav::kTheta3; ++i) s.qd[i] = 2.0 * u(rng);
  s.qd[acuav::kTheta3] = -625 - 125 * u(rng);
  s.qd[acuav::kTheta4] = 625 + 125 * u(rng);
  return s;
}

/// A reference that moves every tracked output (z, yaw, x, y) over the states' times.
acuav::FlightReference movingReference() {
  acuav::FlightReference ref;
  ref.z.moveTo(0, 3, 1.0);
  ref.yaw.rotateTo(0.5, 4, 1.0);
  ref.x.moveTo(0, 6, 2.0);
  ref.y.moveTo(1, 5, -1.0);
  return ref;
}

/// Table 6.1, its controller on movingReference(), and the scratch of extendedControlMatrices().
struct ControllerAtTableValues {
  acuav::Model m;
  acuav::ExtendedControlModel mad{m};
  acuav::ComputedTorqueController ctrl{m, movingReference()};
  acuav::ExtendedWorkspace ws;
  acuav::ExtendedControlMatrices e;
};

}  // namespace

TEST_CASE("Reduced affine split qdd = G Q + h equals the dense affineSplit (30x30 LU) on random "
          "states", "[control][structured]") {
  const acuav::Model m;
  std::mt19937 rng(1301);
  acuav::Data ws;
  acuav::ReducedSplit rs;
  double worst = 0;
  for (int n = 0; n < kStates; ++n) {
    const RandomState s = randomState(rng);
    const acuav::LoadOptions opt = n % 2 ? acuav::LoadOptions::all() : acuav::LoadOptions::none();
    acuav::reducedAffineSplit(m.withLoads(opt), ws, s.q, s.qd, rs);
    const acuav::AffineSplitTpl<double> ref = acuav::affineSplit(m.withLoads(opt), s.q, s.qd);
    const double e = std::max(relGroup(rs.G, ref.G), relGroup(rs.h, ref.h));
    worst = std::max(worst, e);
    INFO("state " << n << ": rel. error " << e);
    REQUIRE(e <= kRelTol);
  }
  WARN("reduced vs dense affine split: worst rel. error " << worst);
}

TEST_CASE("reducedMassSolve: M x = r with the mass matrix of computeMassMatrix (identity) on "
          "random states", "[control][structured]") {
  const acuav::Model m;
  std::mt19937 rng(1303);
  std::normal_distribution<double> g(0.0, 1.0);
  acuav::Data ws;
  double worst = 0;
  for (int n = 0; n < kStates; ++n) {
    const RandomState s = randomState(rng);
    acuav::reducedDynamics(m, ws, s.q, s.qd, acuav::VecTau<double>::Zero());
    acuav::MatQ<double> M;
    acuav::computeMassMatrix(m, ws.kin, M);
    acuav::VecQ<double> r;
    for (int i = 0; i < acuav::kNq; ++i) r[i] = g(rng);
    if (n < acuav::kNq) r = acuav::VecQ<double>::Unit(n);  // each unit force once (e_z: the controller's)
    const acuav::VecQ<double> x = acuav::reducedMassSolve(m, ws, r);
    // Residual relative to |M| |x| (backward error of the solve).
    const double e = (M * x - r).cwiseAbs().maxCoeff() /
                     (M.cwiseAbs().rowwise().sum().maxCoeff() * x.cwiseAbs().maxCoeff());
    worst = std::max(worst, e);
    INFO("state " << n << ": backward error " << e);
    REQUIRE(e <= 1e-14);
  }
  WARN("reducedMassSolve: worst backward error " << worst);
}

TEST_CASE("Extended control matrices and the controller's torques: the structured path equals the "
          "dense 30x30 path (independent formulation) to 1e-10 relative on 200 random states",
          "[control][structured]") {
  ControllerAtTableValues f;
  const acuav::ExtendedControlModel& mad = f.mad;
  const acuav::ComputedTorqueController& ctrl = f.ctrl;
  acuav::ExtendedWorkspace& ws = f.ws;
  acuav::ExtendedControlMatrices& e = f.e;
  std::mt19937 rng(1302);
  double worst_LM = 0, worst_Q = 0;
  for (int n = 0; n < kStates; ++n) {
    const RandomState s = n % 2 ? randomState(rng) : flightState(rng);
    // Every combination of the loads in turn (each branch of the position pass and of the
    // velocity sweep); all of them every third state.
    acuav::LoadOptions opt = acuav::LoadOptions::all();
    if (n % 3 != 0) {
      const int bits = n % 32;
      opt = {(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0, (bits & 16) != 0};
    }
    const acuav::ExtendedControlModel mad_loads(mad.value.withLoads(opt));
    acuav::extendedControlMatrices(mad_loads, s.q, s.qd, ws, e);
    const acuav::ExtendedControlMatrices d = acuav::extendedControlMatricesDense(mad_loads, s.q, s.qd);
    // The structured path takes Gz to have no velocity part (M, and so G, depends on q only);
    // the dense path differentiates Gz along the velocity directions too and finds it so.
    CHECK(d.gz_qd_dependence == 0.0);
    double err = std::max({relGroup(e.split.G, d.split.G), relGroup(e.split.h, d.split.h),
                           relGroup(e.Gz, d.Gz), std::abs(e.hz - d.hz) / std::max(std::abs(d.hz), 1.0)});
    for (int r = 0; r < 4; ++r) {  // each row of (ext) relative to its own size
      const double scale = std::max({d.M.row(r).cwiseAbs().maxCoeff(), std::abs(d.L[r]), 1.0});
      err = std::max(err, (e.M.row(r) - d.M.row(r)).cwiseAbs().maxCoeff() / scale);
      err = std::max(err, std::abs(e.L[r] - d.L[r]) / scale);
    }
    worst_LM = std::max(worst_LM, err);
    INFO("state " << n << ": rel. error of G, h, L, M " << err);
    REQUIRE(err <= kRelTol);

    // The controller: Q and every diagnostic.
    const double t = 0.037 * n;
    const acuav::ControlOutput a = ctrl.evaluate(t, s.q, s.qd);
    const acuav::ControlOutput b = ctrl.evaluateDense(t, s.q, s.qd);
    const double eQ = relGroup(a.Q, b.Q);
    worst_Q = std::max(worst_Q, eQ);
    INFO("state " << n << ": Q " << a.Q.transpose() << " vs dense " << b.Q.transpose());
    REQUIRE(eQ <= kRelTol);
    CHECK(relGroup(a.v, b.v) <= kRelTol);
    CHECK(relGroup(a.a_horizontal, b.a_horizontal) <= kRelTol);
    CHECK(std::abs(a.phi2_ref - b.phi2_ref) <= kRelTol);
    CHECK(std::abs(a.phi3_ref - b.phi3_ref) <= kRelTol);
    // The condition number (a diagnostic) comes from the eigenvalues of M^T M, which square the
    // conditioning: a relative change eps of M moves it by up to about cond^2 eps.
    const double tol_cond = std::max(kRelTol, 16 * std::numeric_limits<double>::epsilon() *
                                                  b.condition * b.condition);
    CHECK(std::abs(a.condition - b.condition) <= tol_cond * b.condition);
    // operator() (the integrators' call, no condition number) gives the same torques.
    CHECK((ctrl(t, s.q, s.qd) - a.Q).cwiseAbs().maxCoeff() == 0.0);
  }
  WARN("structured vs dense: worst rel. error of (G, h, L, M) " << worst_LM << ", of Q " << worst_Q);
}

TEST_CASE("Computed torque: Q solves the rows of (ext), L + M Q = v (identity, the altitude row "
          "with its kd Gz Q term), to 1e-12 relative on 200 random flight states, both tilt-servo "
          "modes (the 4x4 and the 3x3 solve)",
          "[control][structured]") {
  ControllerAtTableValues f;
  acuav::ExtendedControlMatrices& e = f.e;
  for (const acuav::TiltServoMode mode : {acuav::TiltServoMode::kAcceleration, acuav::TiltServoMode::kTorque}) {
    acuav::ComputedTorqueOptions opt;
    opt.tilt_mode = mode;
    const acuav::ComputedTorqueController ctrl(f.m, movingReference(), opt);
    const double kd = ctrl.options().altitude.kd;
    // kTorque sets Tc22 by its PD and solves the other three rows (3x3); its row kRowTiltAcc is
    // then the resulting acceleration (v[2] = L[2] + M.row(2) Q by definition), not a solved row.
    const bool torque = mode == acuav::TiltServoMode::kTorque;
    std::mt19937 rng(2716);
    double worst = 0;
    for (int n = 0; n < kStates; ++n) {
      const RandomState s = flightState(rng);
      const double t = 0.041 * n;
      const acuav::ControlOutput u = ctrl.evaluate(t, s.q, s.qd);
      acuav::extendedControlMatrices(f.mad, s.q, s.qd, f.ws, e);
      // The controller solves (M + kd e_0 Gz) Q = v - L (the altitude row carries z'' = hz + Gz Q
      // in its kd term, computed_torque.hpp) and reports v: so L + M Q (+ kd Gz Q in row 0) = v.
      for (int r = 0; r < 4; ++r) {
        if (torque && r == acuav::kRowTiltAcc) continue;
        double lhs = e.L[r] + e.M.row(r).dot(u.Q);
        if (r == acuav::kRowJerkZ) lhs += kd * e.Gz.dot(u.Q);
        const double scale = std::max({std::abs(e.L[r]), e.M.row(r).cwiseAbs().dot(u.Q.cwiseAbs()),
                                       std::abs(u.v[r]), 1.0});
        const double err = std::abs(lhs - u.v[r]) / scale;
        worst = std::max(worst, err);
        INFO((torque ? "torque" : "acceleration") << " mode, state " << n << ", row " << r
                                                  << ": L + M Q = " << lhs << ", v = " << u.v[r]);
        REQUIRE(err <= 1e-12);
      }
    }
    WARN((torque ? "torque" : "acceleration") << " mode: L + M Q = v, worst relative residual " << worst);
  }
}

// The trait that lets detail::evaluateRhs take the controller's split.
static_assert(acuav::detail::HasActuationStep<acuav::ComputedTorqueController>::value,
              "the computed-torque controller offers its split to the integrators' right-hand side");

TEST_CASE("Closed-loop right-hand side: with the plant's own model it takes qdd = G Q + h from "
          "the controller's pass at that state (identity: equal to the plant's direct reduced "
          "solve at that Q to 1e-12), another model or other loads take the plant's solve",
          "[control][structured]") {
  const acuav::Model m;
  const acuav::Model heavier = m.with([](acuav::ModelParameters& p) { p.m1 *= 1.1; });
  const acuav::Model no_loads = m.withLoads(acuav::LoadOptions::none());
  acuav::ComputedTorqueController ctrl(m, movingReference());
  std::mt19937 rng(4471);
  acuav::Data ws;
  double worst = 0;
  RandomState previous = flightState(rng);
  for (int n = 0; n < kStates; ++n) {
    const RandomState s = flightState(rng);
    const double t = 0.029 * n;
    acuav::VecX x;
    x << s.q, s.qd;
    // The controller's last evaluation is at another state: the right-hand side must use the
    // split of its own call at s, not a stale one.
    (void)ctrl(t, previous.q, previous.qd);
    acuav::VecX xd;
    acuav::detail::evaluateRhs(m, ctrl, t, x, xd, ws);
    const acuav::VecX xd_shared = xd;
    const acuav::ActuationStep st = ctrl.step(t, s.q, s.qd);
    const acuav::VecTau<double> Q = st.Q;
    REQUIRE(st.split != nullptr);
    REQUIRE(st.model != nullptr);
    CHECK(*st.model == m);
    CHECK(*st.model != heavier);
    CHECK(*st.model != no_loads);
    CHECK((Q.array() == ctrl(t, s.q, s.qd).array()).all());  // step() and operator() agree
    const acuav::ReducedSplit* split = st.split;
    // The path taken: G Q + h of this state's split, bit for bit.
    acuav::VecQ<double> gqh = split->h;
    gqh.noalias() += split->G * Q;
    CHECK((xd_shared.tail<acuav::kNq>() - gqh).cwiseAbs().maxCoeff() == 0.0);
    CHECK((xd_shared.head<acuav::kNq>() - s.qd).cwiseAbs().maxCoeff() == 0.0);
    // The identity qdd(Q) = G Q + h against the plant's direct reduced solve.
    const acuav::VecQ<double> ref_qdd = acuav::test::reducedDynamicsAt(m, s.q, s.qd, Q);
    const double err = relGroup(xd_shared.tail<acuav::kNq>(), ref_qdd);
    worst = std::max(worst, err);
    INFO("state " << n << ": G Q + h " << xd_shared.tail<acuav::kNq>().transpose() << " vs "
                  << ref_qdd.transpose());
    REQUIRE(err <= 1e-12);
    // Another plant: its own reduced solve, bit for bit.
    acuav::detail::evaluateRhs(heavier, ctrl, t, x, xd, ws);
    const acuav::VecQ<double> heavy_qdd = acuav::test::reducedDynamicsAt(heavier, s.q, s.qd, Q);
    CHECK((xd.tail<acuav::kNq>() - heavy_qdd).cwiseAbs().maxCoeff() == 0.0);
    previous = s;
  }
  WARN("G Q + h vs the plant's reduced solve: worst relative difference " << worst);
}
