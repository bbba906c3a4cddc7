// The Stewart mechanism of Chapter 5 (include/acuav/mechanism/stewart.hpp) against closed forms,
// an independent loop closure (Eigen::AngleAxis), finite differences, automatic differentiation,
// the virtual-power identity, and the full Newton-Euler solution of the core (reactions R); and
// the `acuav stewart` subcommand against the C++ API. `./test_stewart "[.table]"` prints the
// cond(H) table of docs/stewart.md (and checks its closed-form and FK columns).
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "cli_run.hpp"

namespace {
namespace st = acuav::stewart;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLoopTol = 1e-12;       // loop closure, metres (required)
constexpr double kRoundTripTol = 1e-12;  // IK -> FK, radians (required)
constexpr double kFdStep = 1e-6;         // central differences, radians
constexpr double kFdTol = 1e-8;          // central differences: error ~ h^2 |s'''| ~ 1e-12 m
constexpr double kAdTol = 1e-14;         // AutoDiff vs analytic Jacobian, metres per radian
constexpr double kPowerTol = 1e-10;      // virtual power, watts (required)
constexpr double kActuationTol = 1e-12;  // (5.28)-(5.31) vs C12 Mc2, N m
constexpr double kCoreTol = 1e-9;        // M1c from (5.29)-(5.31) vs from R, m2 = J2 = 0 (required)
constexpr double kRecommendedPhi3pp = kPi / 3;  // docs/stewart.md

st::Geometry geometry(double phi3pp) {
  st::Geometry g;  // Table 6.1: b0 = 0.11, d0 = 0.075, l0 = 0.12; gamma = 2 pi / 3
  g.phi3pp = phi3pp;
  return g;
}

double uniform(std::mt19937& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

Eigen::Matrix3d aa(double angle, const Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace

TEST_CASE("Stewart geometry from the model: keys b0 d0 l0 gamma phi3pp (Table 6.1, Ch. 5)",
          "[stewart]") {
  const acuav::Model m = acuav::Model().with([](acuav::ModelParameters& p) { p.phi3pp = 0.3; });
  const st::Geometry g = st::Geometry::fromModel(m);
  CHECK(g.b0 == 0.11);
  CHECK(g.d0 == 0.075);
  CHECK(g.l0 == 0.12);
  CHECK(g.gamma == Approx(2 * kPi / 3).epsilon(1e-15));
  CHECK(g.phi3pp == 0.3);
  // legs 2 and 3 would swap sides: a valid model, but no Stewart geometry
  const acuav::Model swapped = m.with([](acuav::ModelParameters& p) { p.gamma = 4.0; });
  CHECK_THROWS_AS(st::Geometry::fromModel(swapped), acuav::InvalidParameterError);
  CHECK_THROWS_WITH(m.with([](acuav::ModelParameters& p) { p.d0 = -1; }), Catch::Contains("'d0'"));
}

TEST_CASE("Zero tilt, phi3''=0: closed form s = sqrt(l0^2 + (d0 - b0)^2), three-fold symmetry "
          "(Eqs. 5.36-5.40)",
          "[stewart]") {
  const st::Geometry g = geometry(0.0);
  const st::Legs L = st::computeLegs(g, 0.0, 0.0);
  const double s0 = std::sqrt(g.l0 * g.l0 + (g.d0 - g.b0) * (g.d0 - g.b0));
  const Eigen::Matrix3d R120 = aa(g.gamma, Vector3d::UnitZ());
  for (int k = 0; k < 3; ++k) {
    CHECK(L.s(k) == Approx(s0).epsilon(1e-15));
    CHECK(L.mu.col(k).norm() == Approx(1.0).epsilon(1e-15));
  }
  // Leg 2 is leg 1 turned by +gamma about u3, leg 3 by -gamma.
  CHECK((L.mu.col(1) - R120 * L.mu.col(0)).norm() < 1e-15);
  CHECK((L.mu.col(2) - R120.transpose() * L.mu.col(0)).norm() < 1e-15);
  CHECK((L.H.col(1) - R120 * L.H.col(0)).norm() < 1e-15);

  SECTION("a pure yaw phi3 (phi2 = 0) keeps three equal legs, law of cosines") {
    for (double pp : {0.0, 0.4, kRecommendedPhi3pp})
      for (double phi3 : {-0.5, 0.2, 0.5}) {
        const st::Geometry gp = geometry(pp);
        const st::Legs Ly = st::computeLegs(gp, 0.0, phi3);
        const double sy = std::sqrt(gp.l0 * gp.l0 + gp.b0 * gp.b0 + gp.d0 * gp.d0 -
                                    2 * gp.b0 * gp.d0 * std::cos(phi3 + pp));
        for (int k = 0; k < 3; ++k) CHECK(Ly.s(k) == Approx(sy).epsilon(1e-14));
      }
  }
}

TEST_CASE("Loop closure B + l0 u3 + d0 n_k = D_k + s_k mu_k (Eq. 5.34 with erratum 9), random "
          "tilts, independent AngleAxis rotations",
          "[stewart]") {
  std::mt19937 rng(5034);
  double worst = 0;
  for (double pp : {0.0, 0.5, kRecommendedPhi3pp}) {
    const st::Geometry g = geometry(pp);
    for (int trial = 0; trial < 200; ++trial) {
      const double phi2 = uniform(rng, -0.8, 0.8), phi3 = uniform(rng, -kPi, kPi);
      const st::Legs L = st::computeLegs(g, phi2, phi3);
      const Eigen::Matrix3d C12 = aa(phi3, Vector3d::UnitZ()) * aa(phi2, Vector3d::UnitY());
      const Vector3d B = Vector3d::Zero(), Q = B + g.l0 * Vector3d::UnitZ();
      const double a[3] = {0.0, g.gamma, -g.gamma};
      for (int k = 0; k < 3; ++k) {
        const Vector3d D = B + g.b0 * (aa(a[k], Vector3d::UnitZ()) * Vector3d::UnitX());
        const Vector3d E = Q + g.d0 * (C12 * aa(pp + a[k], Vector3d::UnitZ()) * Vector3d::UnitX());
        const double err = (E - (D + L.s(k) * L.mu.col(k))).norm();
        worst = std::max(worst, err);
        CHECK(err <= kLoopTol);
        CHECK(std::abs(L.mu.col(k).norm() - 1.0) < 1e-15);
        CHECK(L.s(k) == Approx((E - D).norm()).epsilon(1e-14));
      }
    }
  }
  INFO("max loop-closure error " << worst << " m");
  CHECK(worst <= kLoopTol);
}

TEST_CASE("Inverse then forward kinematics returns the tilt to 1e-12 on a grid over +-0.5 rad "
          "(identity FK(IK(phi)) = phi)",
          "[stewart]") {
  for (double pp : {kRecommendedPhi3pp, 0.9, -kRecommendedPhi3pp}) {
    const st::Geometry g = geometry(pp);
    double worst = 0;
    int max_it = 0;
    for (int i = -10; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j) {
        const double phi2 = 0.05 * i, phi3 = 0.05 * j;
        const st::Legs L = st::computeLegs(g, phi2, phi3);
        const st::ForwardResult r = st::forwardKinematics(g, L.s);
        worst = std::max({worst, std::abs(r.phi2 - phi2), std::abs(r.phi3 - phi3)});
        max_it = std::max(max_it, r.iterations);
        CHECK(r.residual < 1e-14);
      }
    INFO("phi3'' = " << pp << ": max tilt error " << worst << " rad, max iterations " << max_it);
    CHECK(worst <= kRoundTripTol);
    CHECK(max_it <= 10);
  }
}

TEST_CASE("Leg velocities from the analytic Jacobian vs central differences of the lengths",
          "[stewart]") {
  std::mt19937 rng(547);
  for (double pp : {0.0, kRecommendedPhi3pp}) {
    const st::Geometry g = geometry(pp);
    for (int trial = 0; trial < 100; ++trial) {
      const double phi2 = uniform(rng, -0.6, 0.6), phi3 = uniform(rng, -0.6, 0.6);
      const double w2 = uniform(rng, -2, 2), w3 = uniform(rng, -2, 2);
      const Vector3d sdot = st::legVelocities(g, phi2, phi3, w2, w3);
      const auto s = [&](double t) { return st::computeLegs(g, phi2 + w2 * t, phi3 + w3 * t).s; };
      const Vector3d fd = (s(kFdStep) - s(-kFdStep)) / (2 * kFdStep);
      CHECK((sdot - fd).norm() <= kFdTol);
    }
  }
}

TEST_CASE("Leg Jacobian vs forward-mode AutoDiff of the lengths (derivative, exact)", "[stewart]") {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  std::mt19937 rng(5040);
  const st::Geometry g = geometry(kRecommendedPhi3pp);
  const st::GeometryTpl<AD> gad = g.cast<AD>();
  for (int trial = 0; trial < 50; ++trial) {
    const double phi2 = uniform(rng, -0.6, 0.6), phi3 = uniform(rng, -0.6, 0.6);
    const AD p2(phi2, 2, 0), p3(phi3, 2, 1);
    const st::LegsTpl<AD> L = st::computeLegs(gad, p2, p3);
    const Eigen::Matrix<double, 3, 2> J = st::legJacobian(g, phi2, phi3);
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(L.s(k).value() - st::computeLegs(g, phi2, phi3).s(k)) < 1e-16);
      CHECK((L.s(k).derivatives().transpose() - J.row(k)).norm() <= kAdTol);
    }
    // The other algorithms instantiate with the AutoDiff scalar and give the double values.
    const acuav::Vec3<AD> M(AD(0.01), AD(-0.02), AD(0.003));
    const acuav::Vec3<AD> f = st::legForces(gad, L, M);
    const Vector3d fd = st::legForces(g, phi2, phi3, Vector3d(0.01, -0.02, 0.003));
    for (int k = 0; k < 3; ++k) CHECK(std::abs(f(k).value() - fd(k)) < 1e-12);
    const acuav::VecTau<AD> Q(AD(0.01), AD(0.02), AD(-0.6), AD(0.61));
    CHECK(std::abs(st::m1cFromActuation(p2, p3, Q)(0).value() -
                   st::m1cFromActuation(phi2, phi3, acuav::VecTau<double>(0.01, 0.02, -0.6, 0.61))(0)) <
          1e-14);
  }
}

TEST_CASE("Forward kinematics through AutoDiff: d(phi)/ds = (J^T J)^-1 J^T (implicit function "
          "theorem at a consistent solution)",
          "[stewart]") {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  const st::Geometry g = geometry(kRecommendedPhi3pp);
  const st::GeometryTpl<AD> gad = g.cast<AD>();
  for (const auto& tilt : {Eigen::Vector2d(0.2, -0.1), Eigen::Vector2d(-0.4, 0.3)}) {
    const Vector3d s = st::computeLegs(g, tilt(0), tilt(1)).s;
    const acuav::Vec3<AD> s_ad(AD(s(0), 3, 0), AD(s(1), 3, 1), AD(s(2), 3, 2));
    const st::ForwardResultTpl<AD> r = st::forwardKinematics(gad, s_ad);
    const Eigen::Matrix<double, 3, 2> J = st::legJacobian(g, tilt(0), tilt(1));
    const Eigen::Matrix<double, 2, 3> Jplus = (J.transpose() * J).inverse() * J.transpose();
    CHECK(std::abs(r.phi2.value() - tilt(0)) < 1e-12);
    CHECK((r.phi2.derivatives().transpose() - Jplus.row(0)).norm() < 1e-9);
    CHECK((r.phi3.derivatives().transpose() - Jplus.row(1)).norm() < 1e-9);
  }
}

TEST_CASE("omega_{2/1} of the tilt rates vs central differences of C12 (dC12/dt C12^T = ssm(w))",
          "[stewart]") {
  std::mt19937 rng(2010);
  for (int trial = 0; trial < 50; ++trial) {
    const double phi2 = uniform(rng, -1, 1), phi3 = uniform(rng, -kPi, kPi);
    const double w2 = uniform(rng, -2, 2), w3 = uniform(rng, -2, 2);
    const auto C = [&](double t) { return acuav::rotationZY(phi2 + w2 * t, phi3 + w3 * t); };
    const Eigen::Matrix3d Cdot = (C(kFdStep) - C(-kFdStep)) / (2 * kFdStep);
    const Vector3d w_fd = acuav::colm(Cdot * C(0).transpose());
    CHECK((st::platformAngularVelocity(phi2, phi3, w2, w3) - w_fd).norm() <= kFdTol);
  }
}

TEST_CASE("Virtual power: sum f_k sdot_k = M1c . omega_{2/1} for random tilts, rates and moments "
          "(Eqs. 5.46-5.52, f_k > 0 pushes E_k away from D_k)",
          "[stewart]") {
  std::mt19937 rng(5052);
  double worst = 0;
  for (double pp : {kRecommendedPhi3pp, 0.9}) {
    const st::Geometry g = geometry(pp);
    for (int trial = 0; trial < 500; ++trial) {
      const double phi2 = uniform(rng, -0.5, 0.5), phi3 = uniform(rng, -0.5, 0.5);
      const double w2 = uniform(rng, -3, 3), w3 = uniform(rng, -3, 3);
      const Vector3d M(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
      const st::Legs L = st::computeLegs(g, phi2, phi3);
      const Vector3d f = st::legForces(g, L, M);
      // The leg forces reproduce the moment about Q (Eq. 5.46).
      Vector3d M_back = Vector3d::Zero();
      for (int k = 0; k < 3; ++k) M_back += g.d0 * L.n.col(k).cross(f(k) * L.mu.col(k));
      CHECK((M_back - M).norm() < 1e-13);
      const double p_legs = f.dot(st::legVelocities(g, phi2, phi3, w2, w3));
      const double p_moment = M.dot(st::platformAngularVelocity(phi2, phi3, w2, w3));
      worst = std::max(worst, std::abs(p_legs - p_moment));
      CHECK(std::abs(p_legs - p_moment) <= kPowerTol);
    }
  }
  INFO("max virtual-power error " << worst << " W");
  CHECK(worst <= kPowerTol);
}

TEST_CASE("Singular poses are reported as errors naming the pose and cond(H) (docs/stewart.md)",
          "[stewart]") {
  SECTION("phi3'' = 0, neutral pose: the legs cannot carry T1c3") {
    const st::Geometry g = geometry(0.0);
    CHECK(st::conditionNumber(st::computeLegs(g, 0.0, 0.0).H) > 1e15);
    CHECK_THROWS_AS(st::legForces(g, 0.0, 0.0, Vector3d(0, 0, 0.01)),
                    acuav::SingularConfigurationError);
    CHECK_THROWS_WITH(st::legForces(g, 0.0, 0.0, Vector3d(0, 0, 0.01)),
                      Catch::Contains("cond(H)") && Catch::Contains("phi2 = 0 rad"));
  }
  SECTION("phi3'' = 0: the whole line phi3 = 0 is singular (mirror symmetry about the x-z plane)") {
    const st::Geometry g = geometry(0.0);
    for (double phi2 : {-0.4, 0.1, 0.3})
      CHECK_THROWS_AS(st::legForces(g, phi2, 0.0, Vector3d(0.01, 0, 0)),
                      acuav::SingularConfigurationError);
  }
  SECTION("phi3'' != 0 moves the singular point of the phi2 = 0 line to phi3 = -phi3''") {
    const st::Geometry g = geometry(kRecommendedPhi3pp);
    CHECK_THROWS_AS(st::legForces(g, 0.0, -kRecommendedPhi3pp, Vector3d(0, 0, 0.01)),
                    acuav::SingularConfigurationError);
    CHECK_NOTHROW(st::legForces(g, 0.0, 0.0, Vector3d(0, 0, 0.01)));
  }
  SECTION("near-singular: the bound max_condition is a user choice") {
    const st::Geometry g = geometry(0.0);
    const st::Legs L = st::computeLegs(g, 0.0, 1e-3);  // cond ~ l0 / (sqrt2 b0 1e-3) ~ 770
    const double c = st::conditionNumber(L.H);
    CHECK(c == Approx(g.l0 / (std::sqrt(2.0) * g.b0 * std::sin(1e-3))).epsilon(1e-6));
    st::ForceOptions opt;
    opt.max_condition = 100;
    CHECK_THROWS_AS(st::legForces(g, L, Vector3d(0, 0, 0.01), opt), acuav::SingularConfigurationError);
    CHECK_NOTHROW(st::legForces(g, L, Vector3d(0, 0, 0.01)));
  }
  SECTION("M1c from the actuation torques divides by sin(phi2) (Eq. 5.28)") {
    acuav::VecTau<double> Q(0.01, 0.02, -0.61, 0.61);
    CHECK_THROWS_AS(st::m1cFromActuation(0.0, 0.3, Q), acuav::SingularConfigurationError);
    CHECK_THROWS_WITH(st::m1cFromActuation(1e-9, 0.3, Q), Catch::Contains("sin(phi2)"));
  }
  SECTION("forward kinematics with phi3'' = 0: the neutral pose and the phi2 = 0 line") {
    const st::Geometry g = geometry(0.0);
    // The neutral lengths: the Jacobian is rank-deficient at the solution.
    CHECK_THROWS_AS(st::forwardKinematics(g, st::computeLegs(g, 0.0, 0.0).s),
                    acuav::SingularConfigurationError);
    // A pure yaw and its mirror image give the same lengths: the tilt is not determined, and
    // the result says so (the first start, the neutral pose, settles; both sides of the fold
    // fit exactly: +0.1 comes first).
    CHECK((st::computeLegs(g, 0.0, 0.1).s - st::computeLegs(g, 0.0, -0.1).s).norm() < 1e-15);
    const st::ForwardResult yaw = st::forwardKinematics(g, st::computeLegs(g, 0.0, -0.1).s);
    CHECK(yaw.ambiguous);
    CHECK(std::abs(yaw.phi2) < 1e-12);
    CHECK(std::abs(std::abs(yaw.phi3) - 0.1) < 1e-12);
    CHECK(std::abs(yaw.alternative_phi3 + yaw.phi3) < 1e-12);  // the mirror image -phi3
    CHECK(std::abs(yaw.alternative_phi2) < 1e-12);
    // Elsewhere a damped step leaves the singular start and Gauss-Newton finds the tilt.
    const st::ForwardResult r = st::forwardKinematics(g, st::computeLegs(g, 0.2, 0.1).s);
    CHECK(std::abs(r.phi2 - 0.2) < 1e-12);
    CHECK(std::abs(r.phi3 - 0.1) < 1e-12);
  }
}

// A test of sigma_min(J) / d0 >= 1e-9 alone would leave it to the start and to the last bit of s
// whether lengths within rounding of these double roots are refused, and an -march=x86-64-v3
// build (FMA) would change which ones; every case here must be refused.
TEST_CASE("Forward kinematics: lengths within rounding of the double roots at the pure yaws (0, -phi3'') and "
          "(0, pi - phi3'') are singular from every start and every rounding of s, and the fold line's small "
          "tilts still come back (closed form: s_k^2 = K - 2 b0 d0 cos(phi3 + phi3'') on phi2 = 0)",
          "[stewart]") {
  for (const double pp : {0.0, 0.3, -0.7}) {
    for (const double root : {-pp, kPi - pp}) {
      CAPTURE(pp, root);
      const st::Geometry g = geometry(pp);
      const Vector3d s0 = st::computeLegs(g, 0.0, root).s;
      const double K = g.l0 * g.l0 + g.b0 * g.b0 + g.d0 * g.d0;
      const double s_root = std::sqrt(K - 2 * g.b0 * g.d0 * std::cos(root + pp));
      for (int k = 0; k < 3; ++k) CHECK(std::abs(s0[k] - s_root) < 1e-15);
      int refused = 0, cases = 0;
      for (const double p3 : {0.0, 1e-9, -1e-8, 1e-6, 1e-4, 0.01, -0.05})
        for (const double p2 : {0.0, 1e-10, 1e-6, 0.01})
          for (int ulp = -8; ulp <= 8; ++ulp) {
            Vector3d s = s0;  // leg k moved by |ulp| (k + 1) / 2 units in the last place
            for (int k = 0; k < 3; ++k)
              for (int u = 0; u < std::abs(ulp) * (k + 1) / 2; ++u) s[k] = std::nextafter(s[k], ulp > 0 ? 1.0 : 0.0);
            st::ForwardOptions o;
            o.initial_phi2 = p2;
            o.initial_phi3 = p3 + root;
            ++cases;
            try {
              (void)st::forwardKinematics(g, s, o);
            } catch (const acuav::SingularConfigurationError&) {
              ++refused;
            }
          }
      CHECK(refused == cases);
      CHECK(cases == 476);
    }
  }
  for (const double pp : {0.0, 0.3, -0.7}) {
    CAPTURE(pp);
    const st::Geometry g = geometry(pp);
    // The test is local to the roots: a tilt of 1e-7 rad elsewhere on the small-tilt circle
    // (sigma_min 0.03-0.07 m) comes back to rounding, and so do tilts of 1e-4 and 1e-3 rad on the
    // fold line phi3 = -phi3'' itself, where sigma_min is only 0.02 phi2^2 (1e-10 to 2e-8 m).
    const st::ForwardResult r = st::forwardKinematics(g, st::computeLegs(g, 1e-7, 0.4).s);
    CHECK(std::abs(r.phi2 - 1e-7) < 1e-12);
    CHECK(std::abs(r.phi3 - 0.4) < 1e-6);
    for (const double tilt : {1e-4, 1e-3}) {
      const st::ForwardResult f = st::forwardKinematics(g, st::computeLegs(g, tilt, -pp).s);
      CHECK(std::abs(f.phi2 - tilt) < 1e-12);
      CHECK(std::abs(std::remainder(f.phi3 + pp, 2 * kPi)) < 1e-6);
    }
  }
  // The option: finite and >= 0.
  const st::Geometry g = geometry(0.3);
  const Vector3d s = st::computeLegs(g, 0.2, 0.1).s;
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    st::ForwardOptions o;
    o.double_root_margin = bad;
    CHECK_THROWS_WITH(st::forwardKinematics(g, s, o), Catch::Contains("double_root_margin"));
  }
}

TEST_CASE("Forward kinematics rejects infeasible and malformed lengths (documented errors)",
          "[stewart]") {
  using Reason = st::ForwardKinematicsError::Reason;
  const st::Geometry g = geometry(kRecommendedPhi3pp);
  const auto reason = [&](const Vector3d& s) {
    try {
      st::forwardKinematics(g, s);
    } catch (const st::ForwardKinematicsError& e) {
      return e.reason();
    }
    FAIL("no ForwardKinematicsError");
    return Reason::kNoConvergence;
  };
  const Eigen::Vector2d range = g.lengthRange();
  CHECK(reason(Vector3d(range(1) + 0.01, 0.15, 0.15)) == Reason::kInfeasible);  // too long
  CHECK(reason(Vector3d(0.15, range(0) - 0.001, 0.15)) == Reason::kInfeasible); // too short
  // Three lengths in range that no tilt produces (one leg is redundant, Section 2.2).
  Vector3d s = st::computeLegs(g, 0.2, -0.1).s;
  s(0) += 2e-3;
  CHECK(reason(s) == Reason::kInfeasible);
  CHECK_THROWS_WITH(st::forwardKinematics(g, s), Catch::Contains("not reachable by a tilt"));
  CHECK_THROWS_AS(st::forwardKinematics(g, Vector3d(0.15, -0.1, 0.15)), acuav::InvalidInputError);
  CHECK_THROWS_AS(st::forwardKinematics(g, Vector3d(0.15, std::nan(""), 0.15)), acuav::InvalidInputError);
  CHECK_THROWS_WITH(st::forwardKinematics(g, Vector3d(0.15, -0.1, 0.15)),
                    Catch::Contains("s2") && Catch::Contains("positive"));
  CHECK_THROWS_WITH(st::forwardKinematics(g, Vector3d(range(1) + 0.01, 0.15, 0.15)),
                    Catch::Contains("s1") && Catch::Contains("infeasible"));
  CHECK_THROWS_AS(st::computeLegs(g, std::nan(""), 0.0), acuav::InvalidInputError);
  CHECK_THROWS_AS(st::legForces(g, 0.1, 0.1, Vector3d(0, INFINITY, 0)), acuav::InvalidInputError);
}

TEST_CASE("Forward kinematics for every phi3'': 2000 random poses |phi2| <= 0.6, phi3 in "
          "(-pi, pi] per phi3'' come back to 1e-10 rad (identity FK(IK(phi)) = phi)",
          "[stewart]") {
  constexpr double kRandomRoundTripTol = 1e-10;
  int seed = 1200;
  for (double pp : {0.0, 0.1, 0.3, kPi / 3, -0.7}) {
    const st::Geometry g = geometry(pp);
    std::mt19937 rng(++seed);
    int failures = 0, ambiguous = 0, max_it = 0;
    double worst = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const double phi2 = uniform(rng, -0.6, 0.6), phi3 = uniform(rng, -kPi, kPi);
      const Vector3d s = st::computeLegs(g, phi2, phi3).s;
      try {
        const st::ForwardResult r = st::forwardKinematics(g, s);
        const double err = std::max(std::abs(r.phi2 - phi2), std::abs(std::remainder(r.phi3 - phi3, 2 * kPi)));
        worst = std::max(worst, err);
        max_it = std::max(max_it, r.iterations);
        if (!(err <= kRandomRoundTripTol)) ++failures;
        CHECK(r.phi3 > -kPi);
        CHECK(r.phi3 <= kPi);
        if (r.ambiguous) {  // only a genuine second fit may be reported: check it independently
          ++ambiguous;
          const Vector3d s_alt = st::computeLegs(g, r.alternative_phi2, r.alternative_phi3).s;
          CHECK((s_alt - s).cwiseAbs().maxCoeff() <= st::ForwardOptions{}.feasibility_tolerance);
          CHECK(std::abs(std::remainder(r.alternative_phi3 - r.phi3, 2 * kPi)) > 1e-6);
        }
      } catch (const std::exception& e) {
        ++failures;
        INFO("phi3'' = " << pp << ", phi2 = " << phi2 << ", phi3 = " << phi3 << ": " << e.what());
        CHECK(false);
      }
    }
    std::printf("[stewart] FK round trip, phi3'' = %g: %d failures / 2000, max error %.3g rad, "
                "max iterations %d, %d ambiguous (mirror image within the tolerance)\n",
                pp, failures, worst, max_it, ambiguous);
    CHECK(failures == 0);
    CHECK(worst <= kRandomRoundTripTol);
  }
}

TEST_CASE("Forward kinematics: the fold phi3 = -phi3'' of the length map (closed form of the "
          "mean of s_k^2) and the fields of ForwardOptions",
          "[stewart]") {
  using Reason = st::ForwardKinematicsError::Reason;
  const auto reason = [](const st::Geometry& g, const Vector3d& s, const st::ForwardOptions& o) {
    try {
      st::forwardKinematics(g, s, o);
    } catch (const st::ForwardKinematicsError& e) {
      return e.reason();
    }
    FAIL("no ForwardKinematicsError");
    return Reason::kInfeasible;
  };
  SECTION("mean_k s_k^2 = l0^2 + b0^2 + d0^2 - b0 d0 (1 + cos phi2) cos(phi3 + phi3''): the "
          "mirror pose (phi2, -2 phi3'' - phi3) has the same mean") {
    std::mt19937 rng(1201);
    for (double pp : {0.3, kPi / 3, -0.7}) {
      const st::Geometry g = geometry(pp);
      for (int trial = 0; trial < 20; ++trial) {
        const double phi2 = uniform(rng, -0.6, 0.6), phi3 = uniform(rng, -kPi, kPi);
        const Vector3d s = st::computeLegs(g, phi2, phi3).s;
        const double mean = s.squaredNorm() / 3;
        CHECK(mean == Approx(g.l0 * g.l0 + g.b0 * g.b0 + g.d0 * g.d0 -
                             g.b0 * g.d0 * (1 + std::cos(phi2)) * std::cos(phi3 + pp))
                          .epsilon(1e-14));
        CHECK(st::computeLegs(g, phi2, -2 * pp - phi3).s.squaredNorm() / 3 ==
              Approx(mean).epsilon(1e-14));
      }
    }
  }
  SECTION("both_sides = false (the neutral start only) misses "
          "the pose on the other side of the fold; the default finds it") {
    const st::Geometry g = geometry(0.3);
    const Vector3d s = st::computeLegs(g, 0.2, -0.45).s;  // a pose beyond the fold
    st::ForwardOptions one_side;
    one_side.both_sides = false;
    CHECK(reason(g, s, one_side) == Reason::kInfeasible);
    const st::ForwardResult r = st::forwardKinematics(g, s);
    CHECK(std::abs(r.phi2 - 0.2) < 1e-12);
    CHECK(std::abs(r.phi3 + 0.45) < 1e-12);
    CHECK_FALSE(r.ambiguous);
  }
  const st::Geometry g = geometry(kRecommendedPhi3pp);
  SECTION("max_iterations: one step is not enough -> kNoConvergence") {
    st::ForwardOptions few;
    few.max_iterations = 1;
    CHECK(reason(g, st::computeLegs(g, 0.4, 0.4).s, few) == Reason::kNoConvergence);
    CHECK_THROWS_WITH(st::forwardKinematics(g, st::computeLegs(g, 0.4, 0.4).s, few),
                      Catch::Contains("did not converge in 1 iterations"));
  }
  SECTION("feasibility_tolerance: lengths 1e-7 m off a pose are accepted only with a looser bound") {
    Vector3d s = st::computeLegs(g, 0.2, -0.1).s;
    s(1) += 1e-7;
    CHECK(reason(g, s, st::ForwardOptions{}) == Reason::kInfeasible);
    st::ForwardOptions loose;
    loose.feasibility_tolerance = 1e-6;
    const st::ForwardResult r = st::forwardKinematics(g, s, loose);
    CHECK(r.residual > 1e-9);
    CHECK(r.residual <= 1e-6);
    CHECK(std::abs(r.phi2 - 0.2) < 1e-5);
  }
  SECTION("max_step: 1e-3 rad per step needs more than 0.4 / 1e-3 steps from the neutral pose") {
    const Vector3d s = st::computeLegs(g, 0.4, 0.4).s;
    st::ForwardOptions slow;
    slow.both_sides = false;
    slow.max_step = 1e-3;
    CHECK(reason(g, s, slow) == Reason::kNoConvergence);  // 50 steps of 1e-3 rad
    slow.max_iterations = 1000;
    const st::ForwardResult r = st::forwardKinematics(g, s, slow);
    CHECK(r.iterations >= 400);
    CHECK(std::abs(r.phi2 - 0.4) < 1e-12);
    CHECK(std::abs(r.phi3 - 0.4) < 1e-12);
  }
  SECTION("step_tolerance: a looser bound stops earlier, still inside the quadratic phase") {
    const Vector3d s = st::computeLegs(g, 0.3, -0.2).s;
    st::ForwardOptions loose;
    loose.both_sides = false;
    loose.step_tolerance = 1e-8;  // the quadratic phase starts at steps of 1e-8 rad
    st::ForwardOptions tight = loose;
    tight.step_tolerance = 0;     // until the rounding floor
    const st::ForwardResult a = st::forwardKinematics(g, s, loose), b = st::forwardKinematics(g, s, tight);
    CHECK(a.iterations < b.iterations);
    CHECK(std::abs(a.phi2 - 0.3) < 1e-12);  // the error after a step of h is O(h^2)
    CHECK(std::abs(b.phi2 - 0.3) < 1e-14);
  }
  SECTION("min_singular_value, double_root_margin: phi3'' = 0, neutral lengths: rank-deficient J "
          "(sigma_min ~ 1e-17 d0) is refused by default and accepted with both bounds below it") {
    const st::Geometry g0 = geometry(0.0);
    const Vector3d s = st::computeLegs(g0, 0.0, 0.0).s;
    CHECK_THROWS_WITH(st::forwardKinematics(g0, s), Catch::Contains("rank-deficient"));
    st::ForwardOptions lax;
    lax.min_singular_value = 1e-30;
    CHECK_THROWS_WITH(st::forwardKinematics(g0, s, lax), Catch::Contains("double root of the lengths at the pure yaw (0, 0)"));
    lax.double_root_margin = 0;
    const st::ForwardResult r = st::forwardKinematics(g0, s, lax);
    CHECK(std::abs(r.phi2) < 1e-12);
    CHECK(std::abs(r.phi3) < 1e-12);
  }
  SECTION("initial_phi2/3: honoured first; it picks the side of an ambiguous pure yaw") {
    const st::Geometry g0 = geometry(0.0);
    const Vector3d s = st::computeLegs(g0, 0.0, 0.1).s;  // = the lengths of (0, -0.1)
    st::ForwardOptions from;
    from.initial_phi2 = 0.01;
    from.initial_phi3 = -0.09;
    const st::ForwardResult neg = st::forwardKinematics(g0, s, from);
    CHECK(neg.ambiguous);
    CHECK(std::abs(neg.phi3 + 0.1) < 1e-12);
    CHECK(std::abs(neg.alternative_phi3 - 0.1) < 1e-12);
    from.initial_phi3 = 0.09;
    const st::ForwardResult pos = st::forwardKinematics(g0, s, from);
    CHECK(std::abs(pos.phi3 - 0.1) < 1e-12);
    CHECK(std::abs(pos.alternative_phi3 + 0.1) < 1e-12);
    // From the solution itself: one rounding-level step.
    st::ForwardOptions at;
    at.initial_phi2 = 0.3;
    at.initial_phi3 = -0.2;
    CHECK(st::forwardKinematics(g, st::computeLegs(g, 0.3, -0.2).s, at).iterations == 1);
  }
  SECTION("ambiguity_tolerance: two fits closer than it are one pose") {
    const st::Geometry g0 = geometry(0.0);
    st::ForwardOptions wide;
    wide.ambiguity_tolerance = 0.5;  // > |0.1 - (-0.1)|
    CHECK_FALSE(st::forwardKinematics(g0, st::computeLegs(g0, 0.0, 0.1).s, wide).ambiguous);
  }
}

TEST_CASE("M1c from the actuation torques, Eqs. (5.28)-(5.31) re-derived, equals C12 Mc2 "
          "(definition, Eq. 5.24), and the printed (5.30) has the wrong Tc22 sign (erratum 8)",
          "[stewart]") {
  std::mt19937 rng(5030);
  for (int trial = 0; trial < 200; ++trial) {
    const double phi2 = uniform(rng, 0.05, 1.2) * (trial % 2 ? 1 : -1);
    const double phi3 = uniform(rng, -kPi, kPi);
    // Mc2 in F2 with Mc22 = Tc22 and Mc23 = T233 + T243 (Eqs. 5.18-5.19).
    const double Mc21 = uniform(rng, -1, 1), Tc22 = uniform(rng, -1, 1);
    const double T233 = uniform(rng, -1, 1), T243 = uniform(rng, -1, 1);
    const Vector3d M1c = acuav::rotationZY(phi2, phi3) * Vector3d(Mc21, Tc22, T233 + T243);
    const acuav::VecTau<double> Q(M1c(2), Tc22, T233, T243);  // T1c3 = M1c3 (5.22)
    CHECK((st::m1cFromActuation(phi2, phi3, Q) - M1c).norm() <= kActuationTol);
    // The printed (5.30): [(T233+T243) s3 - T1c3 s3 c2 - Tc22 c3 s2] / s2 misses by 2 Tc22 c3.
    const double s2 = std::sin(phi2), c2 = std::cos(phi2), s3 = std::sin(phi3), c3 = std::cos(phi3);
    const double printed = ((T233 + T243) * s3 - Q(0) * s3 * c2 - Tc22 * c3 * s2) / s2;
    CHECK(std::abs((M1c(1) - printed) - 2 * Tc22 * c3) < 1e-12);
  }
}

TEST_CASE("M1c from (5.29)-(5.31) equals M1c from the reactions R of the core when m2 = 0, "
          "J2 = 0 (independent formulation: the 30 x 30 Newton-Euler solve)",
          "[stewart][core]") {
  acuav::Model::ValidateOptions vopt;
  vopt.allow_massless_platform = true;
  acuav::ModelParameters p_massless;  // the assumption of Section 5.1: m2 = 0, J2 = 0
  p_massless.m2 = 0;
  p_massless.J21 = p_massless.J22 = p_massless.J23 = 0;
  const acuav::Model massless(p_massless, vopt);
  acuav::ModelParameters p_no_J2;  // m2 of Table 6.1, J2 = 0: refused (singular at phi2 = 0, see below)
  p_no_J2.J21 = p_no_J2.J22 = p_no_J2.J23 = 0;
  CHECK_THROWS_AS(acuav::Model(p_no_J2, vopt), acuav::InvalidParameterError);
  acuav::ModelParameters p_no_m2;  // J2 of Table 6.1, m2 = 0
  p_no_m2.m2 = 0;
  const acuav::Model no_m2(p_no_m2, vopt);
  const acuav::Model real;  // Table 6.1

  // The largest |M1c(5.29-5.31) - M1c(R)| over the states, absolute [N m] and relative.
  struct Diff {
    double abs = 0, rel = 0;
  };
  const auto compare = [](const acuav::Model& m, const std::vector<acuav::VecQ<double>>& qs,
                          const std::vector<acuav::VecQ<double>>& qds,
                          const std::vector<acuav::VecTau<double>>& Qs) {
    Diff d;
    for (std::size_t i = 0; i < qs.size(); ++i) {
      const auto res = acuav::test::forwardDynamicsAt(m, qs[i], qds[i], Qs[i]);
      const Vector3d from_R = st::m1cFromReactions(res.R, Qs[i]);
      const Vector3d from_act = st::m1cFromActuation(qs[i](acuav::kPhi2), qs[i](acuav::kPhi3), Qs[i]);
      d.abs = std::max(d.abs, (from_act - from_R).norm());
      d.rel = std::max(d.rel, (from_act - from_R).norm() / std::max(1e-3, from_R.norm()));
    }
    return d;
  };

  std::mt19937 rng(5031);
  // Random states, and states near hover (small rates, torques near the trim of Eq. 6.2).
  std::vector<acuav::VecQ<double>> q_rand, qd_rand, q_hover, qd_hover;
  std::vector<acuav::VecTau<double>> Q_rand, Q_hover;
  for (int trial = 0; trial < 100; ++trial) {
    acuav::VecQ<double> q, qd;
    for (int i = 0; i < 10; ++i) {
      q(i) = uniform(rng, -0.4, 0.4);
      qd(i) = uniform(rng, -1, 1);
    }
    q(acuav::kPhi2) = uniform(rng, 0.1, 0.5) * (trial % 2 ? 1 : -1);  // away from sin(phi2) = 0
    qd(acuav::kTheta3) = -627.8 + uniform(rng, -50, 50);
    qd(acuav::kTheta4) = 627.8 + uniform(rng, -50, 50);
    q_rand.push_back(q);
    qd_rand.push_back(qd);
    Q_rand.emplace_back(uniform(rng, -0.05, 0.05), uniform(rng, -0.05, 0.05),
                        -0.61 + uniform(rng, -0.05, 0.05), 0.61 + uniform(rng, -0.05, 0.05));
    q_hover.push_back(q);
    qd_hover.push_back(0.1 * qd);
    qd_hover.back()(acuav::kTheta3) = -627.79;
    qd_hover.back()(acuav::kTheta4) = 627.79;
    Q_hover.emplace_back(uniform(rng, -0.005, 0.005), uniform(rng, -0.005, 0.005),
                         -0.61009 + uniform(rng, -0.005, 0.005), 0.61009 + uniform(rng, -0.005, 0.005));
  }
  const Diff massless_d = compare(massless, q_rand, qd_rand, Q_rand);
  const Diff no_m2_d = compare(no_m2, q_rand, qd_rand, Q_rand);
  const Diff real_d = compare(real, q_rand, qd_rand, Q_rand);
  const Diff real_hover = compare(real, q_hover, qd_hover, Q_hover);
  // With the real platform the error is exactly |Mc23 - (T233 + T243)| / |sin(phi2)|.
  for (std::size_t i = 0; i < q_rand.size(); ++i) {
    const auto res = acuav::test::forwardDynamicsAt(real, q_rand[i], qd_rand[i], Q_rand[i]);
    const double delta = res.R(acuav::kMc23) - (Q_rand[i](acuav::kT233) + Q_rand[i](acuav::kT243));
    const double err = (st::m1cFromActuation(q_rand[i](acuav::kPhi2), q_rand[i](acuav::kPhi3), Q_rand[i]) -
                        st::m1cFromReactions(res.R, Q_rand[i])).norm();
    CHECK(err == Approx(std::abs(delta) / std::abs(std::sin(q_rand[i](acuav::kPhi2)))).epsilon(1e-9).margin(1e-12));
  }
  std::printf("[stewart] |M1c(5.29-5.31) - M1c(R)|: m2 = J2 = 0: %.3g N m; "
              "m2 = 0 only: %.3g N m; Table 6.1: %.3g N m (rel. %.3g); Table 6.1 near hover: "
              "%.3g N m (rel. %.3g)\n",
              massless_d.abs, no_m2_d.abs, real_d.abs, real_d.rel, real_hover.abs, real_hover.rel);
  CHECK(massless_d.abs <= kCoreTol);
  CHECK(no_m2_d.abs > 1e-6);       // with the platform inertia the two differ measurably
  CHECK(real_d.abs > 1e-6);
}

TEST_CASE("The mass matrix at phi2 = 0 needs J23 > 0 and nothing else of B2 (closed form: v^T M v = J23 "
          "for v = e_phi3 - e_theta3 - e_theta4), validate() refuses J23 = 0 unless the platform is "
          "massless", "[stewart][model]") {
  // With B1 at rest, phi3_dot = 1 and theta3_dot = theta4_dot = -1 turn B2 about its shaft while
  // the rotors stand still in space; C2, P1, P2 lie on the shaft and do not move. The kinetic
  // energy is then J23 / 2: 2 T = v^T M v = J23 exactly, whatever m2, J21 and J22.
  const auto massMatrix = [](const acuav::Model& m, double phi2) {
    acuav::VecQ<double> q = acuav::VecQ<double>::Zero(), qd = acuav::VecQ<double>::Zero();
    q[acuav::kPhi2] = phi2;
    acuav::KinematicsTpl<double> k;
    acuav::computeKinematics(m, q, qd, k);
    acuav::MatQ<double> M;
    acuav::computeMassMatrix(m, k, M);
    return M;
  };
  acuav::VecQ<double> v = acuav::VecQ<double>::Zero();
  v[acuav::kPhi3] = 1;
  v[acuav::kTheta3] = v[acuav::kTheta4] = -1;
  acuav::Model::ValidateOptions opt;
  opt.allow_massless_platform = true;
  const double eps = std::numeric_limits<double>::epsilon();

  acuav::ModelParameters no_J2;  // m2 of Table 6.1, J2 = 0
  no_J2.J21 = no_J2.J22 = no_J2.J23 = 0;
  acuav::ModelParameters p_massless = no_J2;  // Section 5.1: m2 = 0, J2 = 0
  p_massless.m2 = 0;
  acuav::ModelParameters only_J23;  // J23 = 0, the rest Table 6.1
  only_J23.J23 = 0;
  // The massless platform is the opt-in's idealisation and is accepted (usable only away from
  // phi2 = 0): v is a null vector of its M at phi2 = 0.
  const acuav::Model massless(p_massless, opt);
  {
    const acuav::MatQ<double> M = massMatrix(massless, 0.0);
    const double scale = M.cwiseAbs().maxCoeff();
    CHECK((M * v).cwiseAbs().maxCoeff() <= 16 * eps * scale);  // v is a null vector of M
    CHECK(Eigen::LLT<acuav::MatQ<double>>(massMatrix(massless, 0.2)).info() == Eigen::Success);  // regular off phi2 = 0
  }
  // With m2 of Table 6.1 and J21 = J22 = 0, v^T M v = J23 (the closed form above), for J23 > 0
  // positive definite; M is linear in J23, so J23 = 0 makes v a null vector.
  for (const double J23 : {6.7377e-4, 1e-7}) {
    acuav::ModelParameters p = no_J2;
    p.J23 = J23;
    const acuav::Model m(p, opt);
    const acuav::MatQ<double> M = massMatrix(m, 0.0);
    CHECK(v.dot(M * v) == Approx(J23).epsilon(1e-9));
    CHECK(Eigen::LLT<acuav::MatQ<double>>(M).info() == Eigen::Success);
  }
  // The parameter check refuses the singular models when they are built, naming J23 and m2.
  CHECK_THROWS_WITH(acuav::Model(no_J2, opt), Catch::Contains("'J23'") && Catch::Contains("m2 = 0.2566") &&
                                                  Catch::Contains("singular at phi2 = 0"));
  CHECK_THROWS_AS(acuav::Model(only_J23, opt), acuav::InvalidParameterError);
}

namespace {
// Runs `acuav stewart ARGS` in the per-process directory of tests/cli_run.hpp (removed at exit).
acuav::test::CliRun runStewartCli(const std::string& args) {
  return acuav::test::runCli("stewart " + args + " </dev/null", acuav::test::cliWorkDir("test_stewart"));
}
}  // namespace

TEST_CASE("CLI `acuav stewart`: JSON equals the C++ API to 17 digits, exit 2 on bad input or a "
          "singular or infeasible pose (src/cli/cmd_stewart.cpp)",
          "[stewart][cli]") {
  if (!acuav::test::haveCli()) return;
  const std::string params = (acuav::test::cliWorkDir("test_stewart") / "params.json").string();
  std::ofstream(params) << "{\"phi3pp\": 1.0471975511965976}";
  const st::Geometry g = geometry(kRecommendedPhi3pp);
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-15 * std::max(1.0, std::abs(b)); };

  SECTION("--tilt with --moment") {
    const acuav::test::CliRun r = runStewartCli("--tilt=-0.3,0.2 --moment 0.01,-0.02,0.003 --params '" + params + "'");
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const st::Legs L = st::computeLegs(g, -0.3, 0.2);
    const Vector3d f = st::legForces(g, L, Vector3d(0.01, -0.02, 0.003));
    for (int k = 0; k < 3; ++k) {
      CHECK(close(j["s"][k].get<double>(), L.s(k)));
      CHECK(close(j["f"][k].get<double>(), f(k)));
      for (int i = 0; i < 3; ++i) CHECK(close(j["mu"][k][i].get<double>(), L.mu(i, k)));
    }
    CHECK(close(j["cond"].get<double>(), st::conditionNumber(L.H)));
  }
  SECTION("--tilt without --moment prints no f, even at the singular neutral pose (phi3'' = 0)") {
    const acuav::test::CliRun r = runStewartCli("--tilt 0,0");
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    CHECK(j.count("f") == 0);
    CHECK(j["s"][0].get<double>() == Approx(0.125).epsilon(1e-15));
    CHECK(j["cond"].get<double>() > 1e15);
  }
  SECTION("--lengths") {
    const Vector3d s = st::computeLegs(g, 0.25, -0.35).s;
    std::ostringstream args;
    args.precision(17);
    args << "--lengths " << s(0) << "," << s(1) << "," << s(2) << " --params '" << params << "'";
    const acuav::test::CliRun r = runStewartCli(args.str());
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    CHECK(std::abs(j["phi2"].get<double>() - 0.25) < 1e-12);
    CHECK(std::abs(j["phi3"].get<double>() + 0.35) < 1e-12);
    CHECK(j["iterations"].get<int>() >= 1);
    CHECK(j["iterations"].get<int>() <= 10);
    CHECK(j["ambiguous"].get<bool>() == false);
    CHECK(j.count("alternative") == 0);
    CHECK(j["residual"].get<double>() <= 1e-9);
  }
  const auto lengthsArg = [](const Vector3d& s) {
    std::ostringstream os;
    os.precision(17);
    os << "--lengths " << s(0) << "," << s(1) << "," << s(2);
    return os.str();
  };
  SECTION("--lengths on the other side of the fold (phi3'' = 0.3, tilt 0.2,-0.45)") {
    const std::string p03 = (acuav::test::cliWorkDir("test_stewart") / "p03.json").string();
    std::ofstream(p03) << "{\"phi3pp\": 0.3}";
    const acuav::test::CliRun r =
        runStewartCli(lengthsArg(st::computeLegs(geometry(0.3), 0.2, -0.45).s) + " --params '" + p03 + "'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    CHECK(std::abs(j["phi2"].get<double>() - 0.2) < 1e-12);
    CHECK(std::abs(j["phi3"].get<double>() + 0.45) < 1e-12);
  }
  SECTION("--lengths of a pure yaw with phi3'' = 0: \"ambiguous\" with the mirror image; "
          "--initial picks the side") {
    const std::string s = lengthsArg(st::computeLegs(geometry(0.0), 0.0, 0.1).s);
    // phi3 = 0 stands for "either side" (the default start decides).
    for (const auto& [initial, phi3] : {std::pair<std::string, double>{"", 0.0},
                                        {" --initial 0,-0.09", -0.1}, {" --initial=0.01,0.09", 0.1}}) {
      const acuav::test::CliRun r = runStewartCli(s + initial);
      INFO("acuav stewart " << s << initial << "\n" << r.err);
      REQUIRE(r.status == 0);
      const nlohmann::json j = nlohmann::json::parse(r.out);
      const double got = j["phi3"].get<double>();
      CHECK(j["ambiguous"].get<bool>());
      CHECK(std::abs((phi3 == 0.0 ? std::abs(got) : got) - (phi3 == 0.0 ? 0.1 : phi3)) < 1e-12);
      CHECK(std::abs(j["alternative"][1].get<double>() + got) < 1e-12);
      CHECK(std::abs(j["alternative"][0].get<double>()) < 1e-12);
    }
  }
  SECTION("--initial at the solution: one iteration (the start is honoured)") {
    const acuav::test::CliRun r = runStewartCli(lengthsArg(st::computeLegs(g, 0.3, -0.2).s) +
                                                " --initial 0.3,-0.2 --params '" + params + "'");
    REQUIRE(r.status == 0);
    CHECK(nlohmann::json::parse(r.out)["iterations"].get<int>() == 1);
  }
  SECTION("--feasibility-tol: lengths 1e-7 m off a pose fail by default and pass with 1e-6") {
    Vector3d s = st::computeLegs(g, 0.2, -0.1).s;
    s(1) += 1e-7;
    const acuav::test::CliRun strict = runStewartCli(lengthsArg(s) + " --params '" + params + "'");
    CHECK(strict.status == 2);
    CHECK_THAT(strict.err, Catch::Contains("not reachable by a tilt") && Catch::Contains("tolerance 1e-09"));
    const acuav::test::CliRun loose =
        runStewartCli(lengthsArg(s) + " --feasibility-tol 1e-6 --params '" + params + "'");
    INFO(loose.err);
    REQUIRE(loose.status == 0);
    const nlohmann::json j = nlohmann::json::parse(loose.out);
    CHECK(j["residual"].get<double>() > 1e-9);
    CHECK(j["residual"].get<double>() <= 1e-6);
  }
  SECTION("--max-cond: phi3'' = 0, tilt (0, 1e-3): cond(H) = l0 / (sqrt 2 b0 sin 1e-3) = 771") {
    const std::string args = "--tilt 0,0.001 --moment 0,0,0.01";
    CHECK(runStewartCli(args).status == 0);  // default bound 1e6
    const acuav::test::CliRun r = runStewartCli(args + " --max-cond 100");
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("cond(H) = 771") && Catch::Contains("exceeds 100"));
    CHECK(runStewartCli(args + " --max-cond 1000").status == 0);
  }
  SECTION("--initial, --max-cond, --feasibility-tol: bad values and wrong companions, exit 2") {
    const std::string s = lengthsArg(st::computeLegs(g, 0.2, 0.1).s) + " --params '" + params + "'";
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {s + " --initial 0.1", "--initial"},
             {s + " --initial 0.1,nan", "--initial"},
             {s + " --initial 0.1,0.2,0.3", "--initial"},
             {"--tilt 0.1,0.2 --initial 0,0", "--initial goes with --lengths"},
             {"--tilt 0.1,0.2 --moment 0,0,0.01 --max-cond 0.5", "--max-cond: expected a number >= 1"},
             {"--tilt 0.1,0.2 --moment 0,0,0.01 --max-cond nan", "--max-cond"},
             {s + " --feasibility-tol 0", "--feasibility-tol: expected a positive finite length"},
             {s + " --feasibility-tol -1e-9", "--feasibility-tol"},
             {s + " --feasibility-tol inf", "--feasibility-tol"},
             {s + " --feasibility-tol abc", "--feasibility-tol"}}) {
      const acuav::test::CliRun r = runStewartCli(args);
      INFO("acuav stewart " << args << "\n" << r.err);
      CHECK(r.status == 2);
      CHECK(r.out.empty());
      CHECK_THAT(r.err, Catch::Contains(message));
      // One line of error (the parameter file may add its "acuav: warning:" lines before it).
      const std::size_t last = r.err.rfind('\n', r.err.size() - 2);
      CHECK(r.err.back() == '\n');
      CHECK(r.err.substr(last == std::string::npos ? 0 : last + 1).find("warning") == std::string::npos);
    }
  }
  SECTION("bad input, singular and infeasible poses: exit 2 with one line") {
    for (const std::string& args :
         {std::string("--tilt 0.1"), std::string("--tilt 0.1,0.2,0.3"), std::string("--tilt nan,0"),
          std::string("--tilt 0,inf"), std::string("--tilt 0.1,0.2 --moment 1,2"),
          std::string("--tilt 0.1,0.2 --moment 1,nan,0"), std::string("--lengths 0.15,0.15"),
          std::string("--tilt 0.1,0.2 --lengths 0.15,0.15,0.15"), std::string(""),
          std::string("--tilt 0,0 --moment 0,0,0.01"),          // phi3'' = 0: singular
          std::string("--tilt 0.3,0 --moment 0.01,0,0"),        // phi3'' = 0: the line phi3 = 0
          std::string("--lengths 0.3,0.15,0.15"),               // outside the reachable range
          std::string("--lengths 0.15,0.16,0.17 --params '" + params + "'"),  // no tilt gives them
          std::string("--lengths 0.125,0.125,0.125"),           // phi3'' = 0, neutral: singular
          std::string("--lengths 0.15,-0.1,0.15")}) {
      const acuav::test::CliRun r = runStewartCli(args);
      INFO("acuav stewart " << args << "\n" << r.err);
      CHECK(r.status == 2);
      CHECK(r.out.empty());
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') >= 1);
    }
  }
  std::filesystem::remove(params);
}

namespace {
// Forward kinematics on the 21 x 21 grid |phi2|, |phi3| <= 0.5 (step 0.05) of docs/stewart.md.
// A pose counts as recovered when FK returns it, or reports it as the alternative of an
// ambiguous result whose lengths fit (checked here by the inverse kinematics). A pose where J
// itself is rank-deficient (sigma_min(J) / d0 < 1e-6: the tilt is determined only to
// sqrt(eps) there) counts apart as singular, whether FK refuses it or returns it roughly.
struct GridFk {
  int failures = 0, singular = 0, ambiguous = 0;
};
GridFk gridForwardKinematics(const st::Geometry& g) {
  GridFk out;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) {
      const double p2 = 0.05 * i, p3 = 0.05 * j;
      const st::Legs L = st::computeLegs(g, p2, p3);
      if (st::detail::minSingularValue(st::legJacobian(g, L)) / g.d0 < 1e-6) {
        ++out.singular;
        continue;
      }
      try {
        const st::ForwardResult r = st::forwardKinematics(g, L.s);
        const auto near = [&](double a2, double a3) {
          return std::abs(a2 - p2) <= 1e-9 && std::abs(std::remainder(a3 - p3, 2 * kPi)) <= 1e-9;
        };
        if (r.ambiguous) {
          ++out.ambiguous;
          const Vector3d s_alt = st::computeLegs(g, r.alternative_phi2, r.alternative_phi3).s;
          if (!((s_alt - L.s).cwiseAbs().maxCoeff() <= 1e-9)) ++out.failures;
        }
        if (!near(r.phi2, r.phi3) && !(r.ambiguous && near(r.alternative_phi2, r.alternative_phi3)))
          ++out.failures;
      } catch (const std::exception&) {
        ++out.failures;
      }
    }
  return out;
}
const double kTablePhi3pp[] = {0.0, 0.1, 0.25, 0.5, 0.6, 0.75, 0.9, 1.0, kPi / 3, 1.25, kPi / 2};
}  // namespace

TEST_CASE("Forward kinematics on the 21 x 21 grid for every phi3'' of the table in docs/stewart.md: "
          "no failure, singular only at the pure yaw (0, -phi3'') where J loses rank",
          "[stewart]") {
  for (double pp : kTablePhi3pp) {
    const GridFk r = gridForwardKinematics(geometry(pp));
    // (0, -phi3'') is a grid point for phi3'' = 0, 0.1, 0.25, 0.5: all lengths equal there and
    // ds/dphi3 ~ sin(phi3 + phi3'') = 0 (the pure-yaw closed form).
    const bool on_grid = std::abs(std::remainder(pp / 0.05, 1.0)) < 1e-9 && pp <= 0.5;
    INFO("phi3'' = " << pp << ": " << r.failures << " failures, " << r.singular << " singular, "
                     << r.ambiguous << " ambiguous");
    CHECK(r.failures == 0);
    CHECK(r.singular == (on_grid ? 1 : 0));
    // Ambiguous on the pure-yaw line phi2 = 0: there s_k^2 = l0^2 + b0^2 + d0^2 -
    // 2 b0 d0 cos(phi3 + phi3'') for every leg, so the mirror image (0, -2 phi3'' - phi3) has
    // the same lengths (21 grid points, less the singular one). Each alternative's lengths are
    // checked above. More are genuine too: phi3'' = pi/2 has a second family, (phi2, 0) and a
    // (phi2', pi); near the singular curve of phi3'' = 0.5 a second fit lies 8e-4 rad away
    // within the 1e-9 m tolerance (sigma_min(J) / d0 = 6e-4 at (0.15, -0.5)).
    CHECK(r.ambiguous >= 21 - r.singular);
    if (pp == kPi / 2) CHECK(r.ambiguous == 41);
  }
}

// Not run by default (hidden tag): prints the cond(H) table of docs/stewart.md and checks it.
//   ./test_stewart "[.table]"
TEST_CASE("cond(H) over the tilt workspace for several phi3'' (table of docs/stewart.md)",
          "[.table]") {
  std::printf("| phi3'' [rad] | phi3'' [deg] | cond(H) at 0 | max cond, box 0.1 | "
              "max cond, box 0.25 | max cond, box 0.5 (at phi2, phi3) | "
              "min sigma(J)/d0, box 0.5 | FK fails / singular / ambiguous of 441 | "
              "leg range [mm], box 0.5 | box with cond <= 100 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (double pp : kTablePhi3pp) {
    const st::Geometry g = geometry(pp);
    const double c_neutral = st::conditionNumber(st::computeLegs(g, 0.0, 0.0).H);
    // Closed form at the neutral pose (docs/stewart.md, "Singular set"): max(a, b) / min(a, b)
    // with a = l0 / sqrt 2, b = b0 |sin phi3''|.
    const double a = g.l0 / std::sqrt(2.0), b = g.b0 * std::abs(std::sin(pp));
    if (pp != 0.0) CHECK(c_neutral == Approx(std::max(a, b) / std::min(a, b)).epsilon(1e-9));
    double w01 = 0, w025 = 0, w05 = 0, at2 = 0, at3 = 0, sig = INFINITY, smin = INFINITY, smax = 0;
    const GridFk fk = gridForwardKinematics(g);
    CHECK(fk.failures == 0);
    const int n = 50;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j) {
        const double p2 = 0.5 * i / n, p3 = 0.5 * j / n;
        const st::Legs L = st::computeLegs(g, p2, p3);
        const double c = st::conditionNumber(L.H);
        if (std::abs(p2) <= 0.1 + 1e-12 && std::abs(p3) <= 0.1 + 1e-12) w01 = std::max(w01, c);
        if (std::abs(p2) <= 0.25 + 1e-12 && std::abs(p3) <= 0.25 + 1e-12) w025 = std::max(w025, c);
        if (c > w05) w05 = c, at2 = p2, at3 = p3;
        sig = std::min(sig, st::detail::minSingularValue(st::legJacobian(g, L)) / g.d0);
        smin = std::min(smin, L.s.minCoeff());
        smax = std::max(smax, L.s.maxCoeff());
      }
    // The largest box |phi2|, |phi3| <= r (step 0.01 rad, up to 1.5 rad) with cond(H) <= 100.
    double r_ok = 1.5;
    for (int i = -150; i <= 150; ++i)
      for (int j = -150; j <= 150; ++j) {
        const double p2 = 0.01 * i, p3 = 0.01 * j, r = std::max(std::abs(p2), std::abs(p3));
        if (r < r_ok && st::conditionNumber(st::computeLegs(g, p2, p3).H) > 100) r_ok = r;
      }
    std::printf("| %.4f | %.1f | %.4g | %.4g | %.4g | %.4g (%.2f, %.2f) | %.3g | %d / %d / %d | "
                "%.1f - %.1f | %.2f |\n",
                pp, pp * 180 / kPi, c_neutral, w01, w025, w05, at2, at3, sig, fk.failures,
                fk.singular, fk.ambiguous, smin * 1e3, smax * 1e3, r_ok);
  }
}

namespace {
/// The rows of a CSV text (header first), split at commas; empty fields stay empty.
std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    rows.emplace_back(1);
    for (char c : line) {
      if (c == ',') rows.back().emplace_back();
      else rows.back().back() += c;
    }
  }
  return rows;
}
}  // namespace

TEST_CASE("CLI `acuav stewart --batch`: tilt -> lengths -> forward kinematics -> tilt is the identity "
          "on every row, and each row equals the C++ API (src/cli/cmd_stewart.cpp)",
          "[stewart][cli]") {
  if (!acuav::test::haveCli()) return;
  const std::filesystem::path dir = acuav::test::cliWorkDir("test_stewart");
  const std::string params = (dir / "batch_params.json").string();
  std::ofstream(params) << "{\"phi3pp\": 1.0471975511965976}";
  const st::Geometry g = geometry(kRecommendedPhi3pp);
  const double tilts[][2] = {{0.2, -0.1}, {-0.3, 0.4}, {0.05, 2.5}, {0.4, -2.0}, {-0.1, -0.5}, {0.25, 1.0}};
  {
    std::ofstream in(dir / "tilts.csv");
    in << "phi2,phi3,M1c1,M1c2,T1c3\n";
    for (const auto& t : tilts) in << t[0] << "," << t[1] << ",0.01,-0.02,0.003\n";
  }
  const acuav::test::CliRun ik = acuav::test::runCli(
      "stewart --batch '" + (dir / "tilts.csv").string() + "' --out '" + (dir / "legs.csv").string() +
          "' --params '" + params + "'", dir);
  INFO(ik.err);
  REQUIRE(ik.status == 0);
  const auto legs = csvRows(acuav::test::readText(dir / "legs.csv"));
  REQUIRE(legs.size() == 1 + std::size(tilts));
  CHECK(legs[0] == std::vector<std::string>{"phi2", "phi3", "M1c1", "M1c2", "T1c3", "s1", "s2", "s3", "cond",
                                            "f1", "f2", "f3"});
  std::string lengths = "s1,s2,s3\n";
  for (std::size_t i = 0; i < std::size(tilts); ++i) {
    const auto& row = legs[i + 1];
    REQUIRE(row.size() == 12);
    const st::Legs L = st::computeLegs(g, tilts[i][0], tilts[i][1]);
    const Vector3d f = st::legForces(g, L, Vector3d(0.01, -0.02, 0.003));
    for (int k = 0; k < 3; ++k) {
      CHECK(std::stod(row[5 + k]) == L.s(k));  // 17 digits read back to the same double
      CHECK(std::stod(row[9 + k]) == Approx(f(k)).epsilon(1e-15));
    }
    lengths += row[5] + "," + row[6] + "," + row[7] + "\n";
  }
  std::ofstream(dir / "lengths.csv") << lengths;
  const acuav::test::CliRun fk = acuav::test::runCli(
      "stewart --batch - --params '" + params + "' < '" + (dir / "lengths.csv").string() + "'", dir);
  INFO(fk.err);
  REQUIRE(fk.status == 0);
  const auto back = csvRows(fk.out);
  REQUIRE(back.size() == 1 + std::size(tilts));
  CHECK(back[0] == std::vector<std::string>{"s1", "s2", "s3", "phi2", "phi3", "iterations", "residual",
                                            "ambiguous", "alternative_phi2", "alternative_phi3"});
  for (std::size_t i = 0; i < std::size(tilts); ++i) {
    const auto& row = back[i + 1];
    REQUIRE(row.size() == 10);
    INFO("row " << i + 1);
    CHECK(std::abs(std::stod(row[3]) - tilts[i][0]) <= kRoundTripTol);
    CHECK(std::abs(std::stod(row[4]) - tilts[i][1]) <= kRoundTripTol);
    CHECK(row[7] == "0");  // off the pure-yaw line: unique
    CHECK(row[8].empty());
    CHECK(row[9].empty());
  }
}

TEST_CASE("CLI `acuav simulate --stewart` with phi3'' = 0: the legs of Eq. (5.39) in closed form at the "
          "hover pose, no forces (f_defined = 0, f = 0) and one note on stderr naming the rows",
          "[stewart][cli]") {
  if (!acuav::test::haveCli()) return;
  const std::filesystem::path dir = acuav::test::cliWorkDir("test_stewart");
  const std::filesystem::path out = dir / "hover_stewart.csv";
  const acuav::test::CliRun r = acuav::test::runCli(
      "simulate --scenario hover --t-end 0.05 --dt-out 0.01 --stewart --out '" + out.string() + "'", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto rows = csvRows(acuav::test::readText(out));
  REQUIRE(rows.size() == 1 + 6);  // t = 0, 0.01, ..., 0.05
  const std::vector<std::string>& h = rows[0];
  REQUIRE(h.size() >= 7);
  const std::size_t ns = h.size() - 7;
  CHECK(std::vector<std::string>(h.begin() + static_cast<long>(ns), h.end()) ==
        std::vector<std::string>{"s1", "s2", "s3", "f1", "f2", "f3", "f_defined"});
  // Hover with phi3'' = 0: s = sqrt(l0^2 + b0^2 + d0^2 - 2 b0 d0) for every leg (Eq. 5.39).
  const st::Geometry g = geometry(0.0);
  const double s0 = std::sqrt(g.l0 * g.l0 + g.b0 * g.b0 + g.d0 * g.d0 - 2 * g.b0 * g.d0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    INFO("row " << i);
    REQUIRE(rows[i].size() == h.size());
    for (int k = 0; k < 3; ++k) {
      CHECK(std::stod(rows[i][ns + k]) == Approx(s0).epsilon(1e-12));
      CHECK(rows[i][ns + 3 + k] == "0");
    }
    CHECK(rows[i][ns + 6] == "0");
  }
  CHECK_THAT(r.err, Catch::Contains("6 of 6 rows") && Catch::Contains("singular poses of the legs") &&
                        Catch::Contains("f_defined = 0"));
}
