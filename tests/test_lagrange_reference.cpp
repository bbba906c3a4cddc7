// Independent reference: qdd from Lagrange's equations.
//
// The library solves the 30 Newton-Euler equations of the five bodies (with the reactions) for
// qdd. Here the same vehicle is set up from scratch (tests/reference_kinematics.hpp): rotations,
// points, exact Jacobians by AutoDiff, M(q) from the kinetic energy, c = Mdot qd - dT/dq with
// dM/dq by nested AutoDiff, gravity -dV/dq, and every load and torque through its virtual power.
// Only acuav::forwardDynamics and the parameters of acuav::Model are taken from the library.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "reference_kinematics.hpp"

namespace {

constexpr double kQddRelTol = 1e-8;          // library vs Lagrange, relative to max(|qdd|_inf, 1)
constexpr double kGradientFdRelTol = 1e-6;   // nested AutoDiff dM/dq vs central differences
constexpr double kSymmetryTol = 1e-15;       // M(q) - M(q)^T, relative
constexpr double kActuationTol = 1e-12;      // virtual-power actuation vs the unit mapping
constexpr int kNumStates = 120;

struct State {
  ref::V10d q, qd;
  ref::V4d tau;
};

// Random state: angles within +-1 rad (pitch +-1.2 rad), moderate rates, rotor speeds of either
// sign with magnitude in [w_lo, w_hi] rad/s, random torques.
State randomState(std::mt19937& gen, double w_lo = 400, double w_hi = 900) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> speed(w_lo, w_hi);
  State s;
  s.q << 2 * u(gen), 2 * u(gen), 2 * u(gen), u(gen), 1.2 * u(gen), u(gen), u(gen), u(gen),
      3 * u(gen), 3 * u(gen);
  s.qd << 2 * u(gen), 2 * u(gen), 2 * u(gen), 2 * u(gen), 2 * u(gen), 2 * u(gen), 2 * u(gen),
      2 * u(gen), 0, 0;
  s.qd(ref::iTheta3) = (u(gen) < 0 ? -1 : 1) * speed(gen);
  s.qd(ref::iTheta4) = (u(gen) < 0 ? -1 : 1) * speed(gen);
  s.tau << 0.5 * u(gen), 0.5 * u(gen), u(gen), u(gen);
  return s;
}

// |lib - expected|_inf / max(|expected|_inf, 1), over all of qdd and, separately, over the eight
// body coordinates (x .. phi3) alone: the rotor accelerations (|M_D| / J33, some 1e4 rad/s^2)
// would otherwise set the scale for the much smaller body accelerations.
double relativeError(const ref::V10d& lib, const ref::V10d& expected) {
  const double all = (lib - expected).lpNorm<Eigen::Infinity>() /
                     std::max(expected.lpNorm<Eigen::Infinity>(), 1.0);
  const double body = (lib - expected).head<8>().lpNorm<Eigen::Infinity>() /
                      std::max(expected.head<8>().lpNorm<Eigen::Infinity>(), 1.0);
  return std::max(all, body);
}

// Runs kNumStates random states and returns the largest relative qdd error.
double maxQddError(const acuav::Model& model, const acuav::LoadOptions& opts, unsigned seed,
                   double w_lo = 400, double w_hi = 900, int n = kNumStates) {
  std::mt19937 gen(seed);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const State s = randomState(gen, w_lo, w_hi);
    const acuav::VecQ<double> q = s.q, qd = s.qd;
    const acuav::VecTau<double> Q = s.tau;
    const ref::V10d expected = ref::forwardDynamicsLagrange(model, s.q, s.qd, s.tau, opts);
    const ref::V10d lib = acuav::test::forwardDynamicsAt(model.withLoads(opts), q, qd, Q).qdd;
    const double err = relativeError(lib, expected);
    if (err > kQddRelTol) {
      INFO("state " << i << "\nq   = " << s.q.transpose() << "\nqd  = " << s.qd.transpose()
                    << "\ntau = " << s.tau.transpose() << "\nlib qdd = " << lib.transpose()
                    << "\nref qdd = " << expected.transpose()
                    << "\ndiff    = " << (lib - expected).transpose());
      CHECK(err <= kQddRelTol);
    }
    worst = std::max(worst, err);
  }
  return worst;
}

acuav::LoadOptions only(bool acuav::LoadOptions::*field) {
  acuav::LoadOptions o = acuav::LoadOptions::none();
  o.*field = true;
  return o;
}

}  // namespace

// ---- checks of the reference itself -------------------------------------------------------

TEST_CASE("Lagrange reference: M(q) is symmetric positive definite", "[lagrange][reference]") {
  const acuav::Model model;
  std::mt19937 gen(11);
  for (int i = 0; i < 20; ++i) {
    const State s = randomState(gen);
    const auto K = ref::kinematics<double>(model, s.q);
    const ref::M10d M = ref::massMatrix<double>(model, K);
    CHECK((M - M.transpose()).norm() <= kSymmetryTol * M.norm());
    const Eigen::SelfAdjointEigenSolver<ref::M10d> eig(M);
    CHECK(eig.eigenvalues().minCoeff() > 0);
  }
}

TEST_CASE("Lagrange reference: nested-AutoDiff dM/dq equals central differences of M",
          "[lagrange][reference]") {
  const acuav::Model model;
  std::mt19937 gen(12);
  const double h = 1e-5;
  for (int i = 0; i < 5; ++i) {
    const State s = randomState(gen);
    const auto dM = ref::massMatrixGradient(model, s.q);
    for (int k = 0; k < ref::kN; ++k) {
      ref::V10d qp = s.q, qm = s.q;
      qp(k) += h;
      qm(k) -= h;
      const ref::M10d fd = (ref::massMatrix<double>(model, ref::kinematics<double>(model, qp)) -
                            ref::massMatrix<double>(model, ref::kinematics<double>(model, qm))) /
                           (2 * h);
      const ref::M10d M = ref::massMatrix<double>(model, ref::kinematics<double>(model, s.q));
      INFO("k = " << k);
      CHECK((dM[k] - fd).norm() <= kGradientFdRelTol * std::max(M.norm(), 1e-3));
    }
  }
}

TEST_CASE("Lagrange reference: angular Jacobians equal those of the rotation derivatives",
          "[lagrange][reference]") {
  // w^(b) = colm(C^T Cdot) with Cdot from central differences along qd: checks the AutoDiff
  // extraction and the frame convention of Jw.
  const acuav::Model model;
  std::mt19937 gen(13);
  const State s = randomState(gen);
  const double h = 1e-6;
  const auto K = ref::kinematics<double>(model, s.q);
  const auto Pp = ref::pose<double>(model, ref::V10d(s.q + h * s.qd));
  const auto Pm = ref::pose<double>(model, ref::V10d(s.q - h * s.qd));
  for (int b = 0; b < ref::kNumFrames; ++b) {
    const ref::M3d Cdot = (Pp.C[b] - Pm.C[b]) / (2 * h);
    const ref::M3d W = K.pose.C[b].transpose() * Cdot;
    const ref::V3d w_fd = ref::axial<double>(ref::M3d(0.5 * (W - W.transpose())));
    INFO("frame " << b);
    CHECK((K.Jw[b] * s.qd - w_fd).norm() <= 1e-6 * std::max(w_fd.norm(), 1.0));
    CHECK((W + W.transpose()).norm() <= 1e-6 * std::max(W.norm(), 1.0));
  }
}

TEST_CASE("Lagrange reference: actuation from virtual power is the unit mapping "
          "T1c3->phi3, Tc22->phi2, T233->theta3, T243->theta4",
          "[lagrange][reference]") {
  const acuav::Model model;
  std::mt19937 gen(14);
  for (int i = 0; i < 20; ++i) {
    const State s = randomState(gen);
    const auto K = ref::kinematics<double>(model, s.q);
    const ref::V10d Qg = ref::actuationForces(K, s.tau);
    ref::V10d expected = ref::V10d::Zero();
    expected(ref::iPhi3) = s.tau(0);
    expected(ref::iPhi2) = s.tau(1);
    expected(ref::iTheta3) = s.tau(2);
    expected(ref::iTheta4) = s.tau(3);
    CHECK((Qg - expected).lpNorm<Eigen::Infinity>() <= kActuationTol);
  }
}

// ---- the library against the reference ----------------------------------------------------

TEST_CASE("qdd equals Lagrange's equations (independent formulation), loads off", "[lagrange]") {
  const acuav::Model model;
  const double worst = maxQddError(model, acuav::LoadOptions::none(), 2024);
  WARN("loads off: max relative qdd error vs Lagrange = " << worst);
  CHECK(worst <= kQddRelTol);
}

TEST_CASE("qdd equals Lagrange's equations (independent formulation), loads on", "[lagrange]") {
  const acuav::Model model;
  const double worst = maxQddError(model, acuav::LoadOptions{}, 2025);
  WARN("loads on: max relative qdd error vs Lagrange = " << worst);
  CHECK(worst <= kQddRelTol);
}

TEST_CASE("qdd equals Lagrange's equations (independent formulation), loads on, rotor speeds "
          "above omega_switch (high-speed drag fit)",
          "[lagrange]") {
  const acuav::Model model;
  REQUIRE(model.omega_switch() < 1100);
  const double worst = maxQddError(model, acuav::LoadOptions{}, 2026, 1100, 1400, 40);
  WARN("loads on, |w| in [1100, 1400]: max relative qdd error vs Lagrange = " << worst);
  CHECK(worst <= kQddRelTol);
}

TEST_CASE("qdd equals Lagrange's equations (independent formulation), each load alone",
          "[lagrange]") {
  const acuav::Model model;
  using L = acuav::LoadOptions;
  SECTION("lift") { CHECK(maxQddError(model, only(&L::lift), 31, 400, 900, 30) <= kQddRelTol); }
  SECTION("drag moment") {
    CHECK(maxQddError(model, only(&L::drag_moment), 32, 400, 900, 30) <= kQddRelTol);
  }
  SECTION("damping") {
    CHECK(maxQddError(model, only(&L::damping), 34, 400, 900, 30) <= kQddRelTol);
  }
  SECTION("translational drag") {
    CHECK(maxQddError(model, only(&L::translational_drag), 35, 400, 900, 30) <= kQddRelTol);
  }
  SECTION("downwash") {
    // The fin force (3.33) takes T_r = F_L3 + F_L4 from the lift fit, whether or not the lift
    // force itself is switched on.
    CHECK(maxQddError(model, only(&L::downwash), 33, 400, 900, 30) <= kQddRelTol);
  }
}

TEST_CASE("qdd equals Lagrange's equations (independent formulation), physically consistent "
          "rotor inertia and gravity off",
          "[lagrange]") {
  const acuav::Model model = acuav::Model().with([](acuav::ModelParameters& p) {
    p.J31 = p.J32 = p.J41 = p.J42 = 1.8e-5;  // J31 + J32 >= J33 (erratum 5)
    p.g = 0;
  });
  const double worst = maxQddError(model, acuav::LoadOptions{}, 2027, 400, 900, 40);
  WARN("consistent rotor inertia, g = 0: max relative qdd error vs Lagrange = " << worst);
  CHECK(worst <= kQddRelTol);
}
