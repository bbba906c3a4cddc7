// The matrices the controller of control/computed_torque.hpp uses, against finite differences
// of the direct dynamics: B-hat and f-bar of Eq. (4.11) (central differences in Q), the rows
// (phi3'_dd, phi2_dd, phi3_dd) of the extended system (differences in Q), and the altitude
// jerk row z''' = L + M Q (differences of z'' along the flow at constant Q). The analysis of
// the printed scheme (erratum 13: B-hat singular everywhere), the conditioning of the extended
// 4x4 at hover, the azimuth map of the x-y cascade (closed forms), and the identity that the
// computed torques realise the commanded outputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "acuav/control/computed_torque.hpp"

namespace {
using Vq = acuav::VecQ<double>;
using Tau = acuav::VecTau<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kFdTol = 1e-6;  // relative, central differences

void hover(Vq& q, Vq& qd) {
  acuav::hoverState(acuav::hoverTrim(acuav::Model{}), q, qd);
}

void offHover(std::mt19937& rng, Vq& q, Vq& qd) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 10; ++i) {
    q[i] = 0.3 * u(rng);
    qd[i] = 0.5 * u(rng);
  }
  qd[acuav::kTheta3] = -627.8 + 50 * u(rng);
  qd[acuav::kTheta4] = 627.8 + 50 * u(rng);
}

/// qdd(q, qd, Q) of the plant.
Vq qddOf(const acuav::Model& m, const Vq& q, const Vq& qd, const Tau& Q) {
  return acuav::test::forwardDynamicsAt(m, q, qd, Q).qdd;
}
}  // namespace

TEST_CASE("B-hat and f-bar of the controller equal central differences of the direct dynamics in Q "
          "(Eq. 4.11)", "[control]") {
  const acuav::Model m;
  std::mt19937 rng(3);
  for (int k = 0; k < 6; ++k) {
    Vq q, qd;
    if (k == 0) hover(q, qd);
    else offHover(rng, q, qd);
    const acuav::ControlMatrixAnalysis a = acuav::analyseControlMatrix(m, q, qd);
    const int rows[4] = {acuav::kX, acuav::kY, acuav::kZ, acuav::kYaw};
    const Tau Q0(0.01, -0.002, -0.6, 0.62);
    const Vq base = qddOf(m, q, qd, Tau::Zero());
    for (int i = 0; i < 4; ++i) CHECK(std::abs(a.fbar[i] - base[rows[i]]) <= 1e-12 * std::max(1.0, std::abs(base[rows[i]])));
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-5;
      Tau p = Q0, n = Q0;
      p[j] += h;
      n[j] -= h;
      const Vq d = (qddOf(m, q, qd, p) - qddOf(m, q, qd, n)) / (2 * h);
      for (int i = 0; i < 4; ++i)
        CHECK(std::abs(a.Bhat(i, j) - d[rows[i]]) <= kFdTol * std::max(1.0, std::abs(d[rows[i]])));
    }
  }
}

TEST_CASE("The printed computed torque (4.13) is ill-posed: B-hat is singular at every state, "
          "its T233 and T243 columns are equal, rank 2 at hover (erratum 13)", "[control]") {
  const acuav::Model m;
  Vq q, qd;
  hover(q, qd);
  const acuav::ControlMatrixAnalysis h = acuav::analyseControlMatrix(m, q, qd);
  CHECK(h.rank == 2);
  CHECK(h.column_difference <= 1e-12);
  CHECK(h.Bhat.row(1).norm() <= 1e-12);  // y row
  CHECK(h.Bhat.row(2).norm() <= 1e-12);  // z row: thrust depends on rotor speed, not torque
  // Yaw row: T1c3 acts on B1 about u3^(1) with the reaction -T1c3, and at hover nothing else
  // couples to phi1'_dd: d(phi1'_dd)/dT1c3 = -1/J13 (= -322.58 1/(kg m^2), Table 6.1).
  CHECK(h.Bhat(3, acuav::kT1c3) == Approx(-1.0 / m.J13()).epsilon(1e-9));
  // Regression value, not a closed form: d(x_dd)/dTc22 at hover = 7.656 (printed by this check
  // with the dense 30x30 controller path, Table 6.1 model). The entry itself is verified against central
  // differences of the direct dynamics by the first test case (k = 0 is the hover state).
  CHECK(h.Bhat(0, acuav::kTc22) == Approx(7.656).epsilon(1e-3));
  CHECK(!std::isfinite(h.condition));
  std::mt19937 rng(5);
  for (int k = 0; k < 10; ++k) {
    offHover(rng, q, qd);
    const acuav::ControlMatrixAnalysis a = acuav::analyseControlMatrix(m, q, qd);
    INFO("state " << k << ": singular values " << a.singular_values.transpose());
    CHECK(a.rank == 3);
    CHECK(a.column_difference <= 1e-12 * a.singular_values[0]);
    CHECK(a.singular_values[3] <= 1e-12 * a.singular_values[0]);
  }
}

TEST_CASE("Extended system rows phi3'_dd, phi2_dd, phi3_dd equal differences in Q - the z''' row "
          "equals central differences of z'' along the flow at constant Q", "[control]") {
  const acuav::Model m;
  const acuav::ExtendedControlModel mad(m);
  std::mt19937 rng(11);
  for (int k = 0; k < 7; ++k) {
    Vq q, qd;
    if (k == 0) hover(q, qd);
    else if (k == 1) {  // symmetric: climbing and yawing with zero tilt (exact zeros in K, b)
      hover(q, qd);
      q[acuav::kYaw] = 0.3;
      q[acuav::kZ] = 0.2;
      qd[acuav::kZ] = 0.5;
      qd[acuav::kYaw] = 0.4;
      qd[acuav::kTheta3] = -640;
      qd[acuav::kTheta4] = 615;
    } else {
      offHover(rng, q, qd);
    }
    const acuav::ExtendedControlMatrices e = acuav::extendedControlMatrices(mad, q, qd);
    // [N -D] and A depend on q only: the dense path differentiates Gz along qd and finds 0.
    CHECK(acuav::extendedControlMatricesDense(mad, q, qd).gz_qd_dependence == 0.0);
    const Tau Q(0.003, -0.004, -0.61, 0.615);
    // Rows 1..3: linear in Q with the affine split.
    const int rows[3] = {acuav::kYaw, acuav::kPhi2, acuav::kPhi3};
    const Vq qdd = qddOf(m, q, qd, Q);
    for (int r = 0; r < 3; ++r)
      CHECK(std::abs(e.L[1 + r] + e.M.row(1 + r).dot(Q) - qdd[rows[r]]) <= 1e-10 * std::max(1.0, std::abs(qdd[rows[r]])));
    // z'' = hz + Gz Q.
    CHECK(std::abs(e.hz + e.Gz.dot(Q) - qdd[acuav::kZ]) <= 1e-10 * std::max(1.0, std::abs(qdd[acuav::kZ])));
    // Row 0: d/dt z''(x(t), Q) with Q held, x' = [qd; qdd].
    const double h = 1e-6;
    const Vq qp = q + h * qd, qn = q - h * qd, qdp = qd + h * qdd, qdn = qd - h * qdd;
    const double jerk_fd = (qddOf(m, qp, qdp, Q)[acuav::kZ] - qddOf(m, qn, qdn, Q)[acuav::kZ]) / (2 * h);
    const double jerk = e.L[0] + e.M.row(0).dot(Q);
    INFO("state " << k << ": z''' = " << jerk << ", differences " << jerk_fd);
    CHECK(std::abs(jerk - jerk_fd) <= 1e-5 * std::max(1.0, std::abs(jerk_fd)));
  }
}

TEST_CASE("Extended 4x4 at hover: the closed form of its structure and condition number 11.39 "
          "(regression value)",
          "[control]") {
  const acuav::Model m;
  Vq q, qd;
  hover(q, qd);
  const acuav::ExtendedControlMatrices e =
      acuav::extendedControlMatrices(acuav::ExtendedControlModel(m), q, qd);
  // z''': only the rotor-torque difference, 2 pF2 |w| / m_tot * (G_33 - G_34) per rotor.
  CHECK(std::abs(e.M(0, acuav::kT1c3)) <= 1e-9);
  CHECK(std::abs(e.M(0, acuav::kTc22)) <= 1e-9);
  CHECK(e.M(0, acuav::kT243) == Approx(-e.M(0, acuav::kT233)).epsilon(1e-12));
  // d(z''')/dT243 = (dF/domega) (domega4/dT243) / m_tot with F = pF2 w^2 + pF1 w (Eq. 3.48)
  // and domega4/dT243 = 1/J43: (2 pF2 w + pF1) / (m_tot J43) = 458.34 at the trim speed w, the
  // root of 2 (pF2 w^2 + pF1 w) = m_tot g (two rotors carry the weight).
  const double w = (-m.pF1() + std::sqrt(m.pF1() * m.pF1() + 2 * m.pF2() * m.totalMass() * m.g())) / (2 * m.pF2());
  CHECK(e.M(0, acuav::kT243) == Approx((2 * m.pF2() * w + m.pF1()) / (m.totalMass() * m.J43())).epsilon(1e-9));
  // At the trim the altitude jerk vanishes: L + M Q_trim = 0.
  const acuav::HoverTrim t = acuav::hoverTrim(m);
  CHECK(std::abs(e.L[0] + e.M.row(0).dot(Tau(0, 0, t.T233, t.T243))) <= 1e-9);
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(e.M);
  const double cond = svd.singularValues()[0] / svd.singularValues()[3];
  // Regression value: cond = 11.39 for Table 6.1, printed by this check with the dense
  // 30x30 controller path (the extended scheme is acuav's, docs/control.md; the thesis prints no such number).
  // Its entries are verified above against differences of the direct dynamics.
  CHECK(cond == Approx(11.39).epsilon(1e-3));
}

TEST_CASE("Azimuth map of the x-y cascade: u3^(2) = (c3 s2, s3 s2, c2) - signed tilt, the azimuth "
          "never swings by more than 90 deg and is held at zero tilt", "[control]") {
  const double thr = 0.5 * kPi / 180;
  auto dir = [](double tilt, double az) {
    return Eigen::Vector3d(std::cos(az) * std::sin(tilt), std::sin(az) * std::sin(tilt), std::cos(tilt));
  };
  // Zero tilt: phi2* = 0, phi3* = rest, whatever the current azimuth.
  auto r = acuav::tiltFromDirection(Eigen::Vector3d(0, 0, 1), 0.4, thr, 0.0);
  CHECK(r.phi2 == 0.0);
  CHECK(r.weight == 0.0);
  CHECK(r.phi3 == Approx(0.0).margin(1e-15));
  // The rest azimuth modulo pi (identity: (phi2, phi3) and (-phi2, phi3 + pi) give the same
  // u3^(2)): a platform wound to -3 pi + 0.002 holds the nearest rest + k pi, -3 pi, not
  // -2 pi (a 180 deg swing of the reference whenever the wanted tilt passes through zero).
  r = acuav::tiltFromDirection(Eigen::Vector3d(0, 0, 1), -3 * kPi + 0.002, thr, 0.0);
  CHECK(r.weight == 0.0);
  CHECK(r.phi3 == Approx(-3 * kPi).epsilon(1e-15));
  r = acuav::tiltFromDirection(Eigen::Vector3d(0, 0, 1), 0.5 * kPi + 0.1, thr, 0.0);
  CHECK(r.phi3 == Approx(kPi).epsilon(1e-15));  // 90 deg + 0.1 from rest 0: rest + pi is nearer
  // A large tilt at the current azimuth: exactly (tilt, azimuth).
  r = acuav::tiltFromDirection(dir(0.1, 0.3), 0.3, thr, 0.0);
  CHECK(r.phi2 == Approx(0.1).epsilon(1e-12));
  CHECK(r.phi3 == Approx(0.3 * r.weight).epsilon(1e-12));
  CHECK(r.weight > 0.97);
  // Wanted azimuth 150 deg with phi3 = 0: the nearest equivalent is -30 deg with a negative tilt.
  r = acuav::tiltFromDirection(dir(0.1, 150 * kPi / 180), 0.0, thr, 0.0);
  CHECK(r.phi3 == Approx(-30 * kPi / 180 * r.weight).epsilon(1e-12));
  CHECK(r.phi2 < 0);
  CHECK(r.phi2 == Approx(std::atan2(std::sin(0.1) * std::cos(150 * kPi / 180), std::cos(0.1))).epsilon(1e-12));
  // A reversal of the wanted direction (acceleration -> deceleration) keeps phi3* continuous
  // and flips the sign of phi2*.
  const auto a = acuav::tiltFromDirection(dir(0.05, 0.2), 0.2, thr, 0.0);
  const auto b = acuav::tiltFromDirection(dir(0.05, 0.2 + kPi), 0.2, thr, 0.0);
  CHECK(a.phi3 == Approx(b.phi3).epsilon(1e-12));
  CHECK(a.phi2 == Approx(-b.phi2).epsilon(1e-12));
  // Reconstruction: the shaft direction Rz(phi3) Ry(phi2) e3 equals the wanted direction when
  // phi3 is already at the azimuth (weight -> 1 for large tilts).
  const Eigen::Vector3d w = dir(0.3, -2.0);
  const auto c = acuav::tiltFromDirection(w, -2.0 + kPi, 1e-9, 0.0);
  const Eigen::Vector3d u = acuav::Rz(c.phi3) * acuav::Ry(c.phi2) * Eigen::Vector3d::UnitZ();
  CHECK((u - w).norm() <= 1e-9);
}

TEST_CASE("Azimuth map is continuous where the wanted azimuth is 90 deg from phi3 (the fold "
          "spread over the ramp, closed form) and its only other fixed point is unstable", "[control]") {
  const double thr = 1e-6, ramp = acuav::kAzimuthRampDefault;  // weight ~ 1 at the tilt used
  const double deg = kPi / 180, phi3 = 0.3;
  auto dir = [](double tilt, double az) {
    return Eigen::Vector3d(std::cos(az) * std::sin(tilt), std::sin(az) * std::sin(tilt), std::cos(tilt));
  };
  // s(delta) = phi3* - phi3 at weight 1 (up to the weight's 1e-10 departure from 1).
  auto s = [&](double delta, double width = acuav::kAzimuthRampDefault) {
    const auto r = acuav::tiltFromDirection(dir(0.1, phi3 + delta), phi3, thr, 0.0, width);
    return r.phi3 / r.weight - phi3;  // phi3* = w (phi3 + s) + (1 - w) (phi3 + s(0 - phi3)) = w (phi3 + s)
  };
  // Identity outside the ramp: the nearest equivalent azimuth.
  for (double d : {-60.0, -30.0, 0.0, 45.0, 89.0, 120.0, 150.0})
    CHECK(s(d * deg) == Approx(std::remainder(d * deg, kPi)).margin(1e-7));
  // Across +-90 deg: the straight line through (-90 deg, +90 deg) and (-90 deg + ramp,
  // -90 deg + ramp), by two-point interpolation (not the code's slope form), for the default
  // width and a 40 deg one.
  for (double width : {ramp, 40 * deg}) {
    const double x0 = -kPi / 2, y0 = kPi / 2, x1 = -kPi / 2 + width, y1 = -kPi / 2 + width;
    for (double f : {0.05, 0.25, 0.5, 0.75, 0.95}) {
      const double d = x0 + f * (x1 - x0);
      CHECK(s(d, width) == Approx(y0 + f * (y1 - y0)).margin(1e-7));
    }
    CHECK(s(x1 + 1e-3, width) == Approx(x1 + 1e-3).margin(1e-7));  // identity just past it
  }
  // Continuity: no jump at 90 deg (the old fold jumped by 180 deg there) nor at the ramp's end.
  const double e = 1e-7;
  CHECK(std::abs(s(kPi / 2 - e) - s(kPi / 2 + e)) < 1e-5);
  CHECK(std::abs(s(-kPi / 2 + ramp - e) - s(-kPi / 2 + ramp + e)) < 1e-5);
  // A wanted azimuth exactly 90 deg away still turns the platform (by +90 deg, no stall).
  CHECK(s(kPi / 2) == Approx(kPi / 2).margin(1e-7));
  // The zero inside the ramp, delta_z = -pi/2 + (pi/2) ramp / (pi - ramp), has a negative slope:
  // d delta/dt ~ -s(delta) pushes the platform away from it (unstable), towards delta = 0.
  const double dz = -kPi / 2 + (kPi / 2) * ramp / (kPi - ramp);
  CHECK(s(dz) == Approx(0.0).margin(1e-7));
  CHECK(s(dz - 1e-3) > 0);
  CHECK(s(dz + 1e-3) < 0);
  // The rest term takes the same map: at zero tilt a platform just below and just above 90 deg
  // from rest 0 (rest - phi3 at the ramp's start, and folded to just below +90 deg) both go to pi.
  const auto a = acuav::tiltFromDirection(Eigen::Vector3d(0, 0, 1), kPi / 2 - 1e-9, thr, 0.0);
  const auto b = acuav::tiltFromDirection(Eigen::Vector3d(0, 0, 1), kPi / 2 + 1e-9, thr, 0.0);
  CHECK(a.phi3 == Approx(kPi).epsilon(1e-8));
  CHECK(b.phi3 == Approx(kPi).epsilon(1e-8));
  // Bad widths are refused by the controller (zero: the jump again; 45 deg and more: the
  // unstable zero near the stable one).
  acuav::ComputedTorqueOptions o;
  o.azimuth_ramp = 0;
  CHECK_THROWS_WITH(acuav::ComputedTorqueController(acuav::Model{}, acuav::FlightReference{}, o),
                    Catch::Contains("azimuth_ramp"));
  o.azimuth_ramp = kPi / 4;  // the bound is open: at 45 deg the zeros are 60 deg apart
  CHECK_THROWS_WITH(acuav::ComputedTorqueController(acuav::Model{}, acuav::FlightReference{}, o),
                    Catch::Contains("(0, pi/4)"));
  o.azimuth_ramp = 44 * deg;
  CHECK_NOTHROW(acuav::ComputedTorqueController(acuav::Model{}, acuav::FlightReference{}, o));
  o = {};
  o.azimuth_tilt_threshold = 0;
  CHECK_THROWS_WITH(acuav::ComputedTorqueController(acuav::Model{}, acuav::FlightReference{}, o),
                    Catch::Contains("azimuth_tilt_threshold"));
}

TEST_CASE("Computed torque realises the commanded outputs exactly (identity: rows of the plant "
          "with the controller's Q equal v) - hover with a zero reference gives the trim torques",
          "[control]") {
  const acuav::Model m;
  acuav::FlightReference ref;
  ref.z.moveTo(0, 3, 1.0);
  ref.yaw.rotateTo(0.5, 4, 1.0);
  ref.x.moveTo(0, 6, 2.0);
  const acuav::ComputedTorqueController ctrl(m, ref);
  const acuav::ExtendedControlModel mad(m);
  std::mt19937 rng(17);
  for (int k = 0; k < 5; ++k) {
    Vq q, qd;
    offHover(rng, q, qd);
    const double t = 0.7 * k;
    const acuav::ControlOutput out = ctrl.evaluate(t, q, qd);
    const acuav::ExtendedControlMatrices e = acuav::extendedControlMatrices(mad, q, qd);
    const Eigen::Vector4d realised = e.L + e.M * out.Q;
    // Rows phi3'_dd, phi2_dd, phi3_dd: exact. Row 0: z''' + Kd (z'' - hz - Gz Q) bookkeeping.
    for (int r = 1; r < 4; ++r) CHECK(std::abs(realised[r] - out.v[r]) <= 1e-9 * std::max(1.0, std::abs(out.v[r])));
    const auto& A = ctrl.options().altitude;
    const double zdd = e.hz + e.Gz.dot(out.Q);
    const double want = out.z.jerk + A.kd * (out.z.acc - zdd) + A.kp * (out.z.vel - qd[acuav::kZ]) +
                        A.ki * (out.z.pos - q[acuav::kZ]);
    CHECK(std::abs(realised[0] - want) <= 1e-9 * std::max(1.0, std::abs(want)));
    CHECK(out.condition > 1);
    CHECK(out.condition < 1e3);
  }
  // Hover, a constant reference at the origin: the trim.
  const acuav::ComputedTorqueController still(m, acuav::FlightReference{});
  Vq q, qd;
  hover(q, qd);
  const acuav::HoverTrim t = acuav::hoverTrim(m);
  const Tau Q = still(0.0, q, qd);
  CHECK(std::abs(Q[0]) <= 1e-12);
  CHECK(std::abs(Q[1]) <= 1e-12);
  CHECK(Q[2] == Approx(t.T233).epsilon(1e-9));
  CHECK(Q[3] == Approx(t.T243).epsilon(1e-9));
}
