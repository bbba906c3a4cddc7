// Reference trajectories of control/trajectory.hpp against closed forms (boundary conditions,
// the rest-to-rest polynomial 10 s^3 - 15 s^4 + 6 s^5), central differences (each derivative is
// the derivative of the one before), continuity at the segment joints; and the pole placement of
// control/pid.hpp and pid_poles.hpp against the roots quoted in erratum 6.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "acuav/control/pid.hpp"
#include "acuav/control/pid_poles.hpp"
#include "acuav/control/trajectory.hpp"

namespace {
constexpr double kTight = 1e-12;   // closed forms, relative to the move
constexpr double kDiff = 1e-6;     // central differences, relative
constexpr double kPi = 3.14159265358979323846;

double rel(double a, double b, double scale) { return std::abs(a - b) / std::max(1.0, std::abs(scale)); }
}  // namespace

TEST_CASE("Quintic segment meets six boundary conditions (position, velocity, acceleration at both ends)",
          "[control][trajectory]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 50; ++k) {
    const double t0 = u(rng), T = 0.5 + std::abs(u(rng));
    const acuav::QuinticSegment::Boundary b0{u(rng), u(rng), u(rng)}, b1{u(rng), u(rng), u(rng)};
    const acuav::QuinticSegment s(t0, t0 + T, b0, b1);
    const auto a = s.evaluate(t0), b = s.evaluate(t0 + T);
    REQUIRE(std::abs(a.pos - b0.pos) <= kTight * 10);
    REQUIRE(std::abs(a.vel - b0.vel) <= kTight * 10);
    REQUIRE(std::abs(a.acc - b0.acc) <= kTight * 10);
    REQUIRE(std::abs(b.pos - b1.pos) <= 1e-10);
    REQUIRE(std::abs(b.vel - b1.vel) <= 1e-10);
    REQUIRE(std::abs(b.acc - b1.acc) <= 1e-10);
  }
}

TEST_CASE("Rest-to-rest quintic equals the closed form p0 + d (10 s^3 - 15 s^4 + 6 s^5) and its "
          "derivatives", "[control][trajectory]") {
  const double t0 = 2, t1 = 6, p0 = 0.3, p1 = 1.9, d = p1 - p0, T = t1 - t0;
  const auto seg = acuav::QuinticSegment::restToRest(t0, t1, p0, p1);
  for (int i = 0; i <= 100; ++i) {
    const double t = t0 + T * i / 100.0, s = (t - t0) / T;
    const auto r = seg.evaluate(t);
    CHECK(rel(r.pos, p0 + d * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5)), d) <= kTight);
    CHECK(rel(r.vel, d / T * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4)), d) <= kTight);
    CHECK(rel(r.acc, d / (T * T) * (60 * s - 180 * s * s + 120 * std::pow(s, 3)), d) <= kTight);
    CHECK(rel(r.jerk, d / std::pow(T, 3) * (60 - 360 * s + 360 * s * s), d) <= kTight);
    CHECK(rel(r.snap, d / std::pow(T, 4) * (-360 + 720 * s), d) <= kTight);
  }
  // Peak velocity 15 d / (8 T) at the middle; peak acceleration 10 d / (sqrt(3) T^2).
  CHECK(rel(seg.evaluate(4).vel, 15 * d / (8 * T), d) <= kTight);
  const double s_acc = 0.5 - std::sqrt(3.0) / 6;
  CHECK(rel(seg.evaluate(t0 + s_acc * T).acc, 10 * d / (std::sqrt(3.0) * T * T), d) <= 1e-10);
}

TEST_CASE("Quintic derivatives equal central differences of the lower derivative", "[control][trajectory]") {
  const acuav::QuinticSegment s(0, 3, {0.1, -0.2, 0.5}, {1.0, 0.3, -0.4});
  const double h = 1e-5;
  for (double t = 0.1; t < 2.95; t += 0.37) {
    const auto m = s.evaluate(t - h), p = s.evaluate(t + h), c = s.evaluate(t);
    CHECK(rel((p.pos - m.pos) / (2 * h), c.vel, c.vel) <= kDiff);
    CHECK(rel((p.vel - m.vel) / (2 * h), c.acc, c.acc) <= kDiff);
    CHECK(rel((p.acc - m.acc) / (2 * h), c.jerk, c.jerk) <= kDiff);
    CHECK(rel((p.jerk - m.jerk) / (2 * h), c.snap, c.snap) <= kDiff);
  }
}

TEST_CASE("Piecewise schedule: holds between rest-to-rest segments, position velocity and "
          "acceleration continuous at every joint, jerk jumps", "[control][trajectory]") {
  acuav::PiecewiseTrajectory p(0.5);
  p.moveTo(1, 3, 2.0).moveTo(5, 6, -1.0).moveTo(6, 8, 0.0);
  CHECK(p.finalValue() == Approx(0.0).margin(1e-15));
  CHECK(p.evaluate(-1).pos == 0.5);
  CHECK(p.evaluate(4).pos == Approx(2.0).epsilon(1e-14));
  CHECK(p.evaluate(4).vel == 0.0);
  CHECK(p.evaluate(100).pos == Approx(0.0).margin(1e-14));
  const double eps = 1e-9;
  for (double tj : {1.0, 3.0, 5.0, 6.0, 8.0}) {
    const auto a = p.evaluate(tj - eps), b = p.evaluate(tj + eps);
    INFO("joint at t = " << tj);
    CHECK(std::abs(a.pos - b.pos) <= 1e-8);
    CHECK(std::abs(a.vel - b.vel) <= 1e-7);
    CHECK(std::abs(a.acc - b.acc) <= 1e-6);
  }
  // The jerk of a rest-to-rest quintic starts at 60 d / T^3: a jump at t = 1.
  CHECK(p.evaluate(1 + eps).jerk == Approx(60 * 1.5 / 8.0).epsilon(1e-6));
  const auto bp = p.breakpoints();
  REQUIRE(bp.size() == 6);
  CHECK(bp.front() == 1.0);
  CHECK(bp.back() == 8.0);
  CHECK_THROWS_AS(p.moveTo(7, 9, 1.0), acuav::InvalidInputError);  // overlaps the last segment
  CHECK_THROWS_AS(acuav::QuinticSegment::restToRest(2, 2, 0, 1), acuav::InvalidInputError);
}

TEST_CASE("Yaw schedule: unwrapped angle, shortest way round, wrapToPi into (-pi, pi)", "[control][trajectory]") {
  CHECK(acuav::wrapToPi(3 * kPi / 2) == Approx(-kPi / 2).epsilon(1e-15));
  CHECK(acuav::wrapToPi(-kPi) == Approx(kPi).epsilon(1e-15));
  CHECK(acuav::wrapToPi(kPi) == Approx(kPi).epsilon(1e-15));
  acuav::YawTrajectory y(170 * kPi / 180);
  y.rotateTo(0, 2, -170 * kPi / 180, /*shortest=*/true);  // +20 deg through 180, not -340 deg
  CHECK(y.evaluate(2).pos == Approx(190 * kPi / 180).epsilon(1e-14));
  acuav::YawTrajectory z(0);
  z.rotateTo(2, 6, kPi / 2);
  CHECK(z.evaluate(4).pos == Approx(kPi / 4).epsilon(1e-14));
  CHECK(z.evaluate(4).vel == Approx(15 * (kPi / 2) / 32).epsilon(1e-14));
}

TEST_CASE("Rotation segment: R0 -> R1 about a fixed axis, omega and alpha equal differences of R",
          "[control][trajectory]") {
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(1.1, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  const acuav::RotationSegment seg(1, 4, R0, R1);
  CHECK((seg.evaluate(1).R - R0).norm() <= 1e-14);
  CHECK((seg.evaluate(4).R - R1).norm() <= 1e-13);
  CHECK(seg.evaluate(1).omega.norm() == 0.0);
  CHECK(seg.evaluate(4).omega.norm() <= 1e-14);
  const double h = 1e-6;
  for (double t = 1.2; t < 3.9; t += 0.5) {
    const auto c = seg.evaluate(t);
    // omega~ = R' R^T (world frame).
    const Eigen::Matrix3d W = (seg.evaluate(t + h).R - seg.evaluate(t - h).R) / (2 * h) * c.R.transpose();
    const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
    CHECK((w - c.omega).norm() <= 1e-8);
    const Eigen::Vector3d a = (seg.evaluate(t + h).omega - seg.evaluate(t - h).omega) / (2 * h);
    CHECK((a - c.alpha).norm() <= 1e-7);
  }
}

TEST_CASE("Pole placement (erratum 6): altitude gains (6.3) give roots -37.0 (double) and -24.4, "
          "yaw gains (6.4) the double root -5.88", "[control][pid]") {
  const Eigen::Vector3cd z = acuav::pidPoles(acuav::thesisAltitudeGains());
  std::vector<double> re;
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(z[i].imag()) <= 0.05);  // a double root splits slightly under rounding
    re.push_back(z[i].real());
  }
  std::sort(re.begin(), re.end());
  CHECK(re[0] == Approx(-37.04).margin(0.01));
  CHECK(re[1] == Approx(-37.04).margin(0.01));
  CHECK(re[2] == Approx(-24.39).margin(0.01));
  const Eigen::Vector2cd y = acuav::pdPoles(acuav::thesisYawGains());
  CHECK(y[0].real() == Approx(-5.88235).epsilon(1e-4));
  CHECK(y[1].real() == Approx(-5.88235).epsilon(1e-4));
  // Tilt servo PD (200, 50) as an acceleration law: -4.38 and -45.6.
  const Eigen::Vector2cd s = acuav::pdPoles(acuav::thesisTiltGains());
  CHECK(std::max(s[0].real(), s[1].real()) == Approx(-25 + std::sqrt(425.0)).epsilon(1e-12));
}
