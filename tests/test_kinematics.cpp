// Influence coefficients and bias terms (include/acuav/kinematics) against an independent
// reference: body rotations and positions written from Eqs. (2.9)-(2.13), (2.61)-(2.72) and
// differentiated along q(t) = q + qd t + qdd t^2/2, exactly (Taylor scalar) and by central
// finite differences.
#include <catch2/catch.hpp>
#include <random>

#include "acuav/kinematics/influence_coefficients.hpp"
#include "taylor_reference.hpp"

namespace {
constexpr double kRelTol = 1e-7;    // required: relative error <= 1e-7
constexpr double kFdStep = 1e-6;    // central-difference step in q

using Vq = acuav::VecQ<double>;

double relErr(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  return (got - want).norm() / std::max(want.norm(), 1.0);
}

struct RandomState {
  Vq q, qd, qdd;
};
RandomState randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomState s;
  for (int i = 0; i < 10; ++i) {
    s.q[i] = u(rng) * (i < 3 ? 5.0 : 1.2);
    s.qd[i] = u(rng) * (i < 3 ? 3.0 : 2.0);
    s.qdd[i] = u(rng) * 10.0;
  }
  s.qd[8] = -600 + 100 * u(rng);  // rotor speeds as in hover, Eq. (6.2)
  s.qd[9] = 600 + 100 * u(rng);
  return s;
}

// Resolution frame of each body (B1 in F1, B2..B4 in F2) and its own body frame.
const ref::M3& resFrame(const ref::Frames& f, int b) { return b == 0 ? f.C01 : f.C02; }
const ref::M3& bodyFrame(const ref::Frames& f, int b) {
  return b == 0 ? f.C01 : b == 1 ? f.C02 : b == 2 ? f.C03 : f.C04;
}
}  // namespace

TEST_CASE("Omega_k and V'_k equal the exact derivative of the body rotations and mass-centre "
          "positions (Eqs. 2.14-2.39, 2.73-2.88)", "[kinematics]") {
  const acuav::Model m;
  std::mt19937 rng(7);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const RandomState s = randomState(rng);
    const auto k = acuav::computeKinematics(m, s.q, s.qd);
    for (int j = 0; j < 10; ++j) {
      const Vq e = Vq::Unit(j);
      const ref::Frames f = ref::frames(m, s.q, e, Vq::Zero());
      for (int b = 0; b < 4; ++b) {
        const Eigen::Matrix3d Cr = ref::value(resFrame(f, b));
        const Eigen::Vector3d w = Cr.transpose() * ref::omegaWorld(bodyFrame(f, b));
        const Eigen::Vector3d v = Cr.transpose() * ref::firstV(f.r[b]);
        const double ew = relErr(k.Omega[b].col(j), w), ev = relErr(k.V[b].col(j), v);
        worst = std::max({worst, ew, ev});
        INFO("body B" << b + 1 << " column " << j);
        REQUIRE(ew <= kRelTol);
        REQUIRE(ev <= kRelTol);
      }
    }
  }
  WARN("max relative error of Omega, V' vs exact derivatives: " << worst);
}

TEST_CASE("Omega_k and V'_k equal central finite differences of the rotations and positions",
          "[kinematics]") {
  const acuav::Model m;
  std::mt19937 rng(11);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const RandomState s = randomState(rng);
    const auto k = acuav::computeKinematics(m, s.q, s.qd);
    const ref::Frames f0 = ref::frames(m, s.q, Vq::Zero(), Vq::Zero());
    for (int j = 0; j < 10; ++j) {
      const Vq h = Vq::Unit(j) * kFdStep;
      const ref::Frames fp = ref::frames(m, s.q + h, Vq::Zero(), Vq::Zero());
      const ref::Frames fm = ref::frames(m, s.q - h, Vq::Zero(), Vq::Zero());
      for (int b = 0; b < 4; ++b) {
        const Eigen::Matrix3d Cb = ref::value(bodyFrame(f0, b));
        const Eigen::Matrix3d dC =
            (ref::value(bodyFrame(fp, b)) - ref::value(bodyFrame(fm, b))) / (2 * kFdStep);
        const Eigen::Matrix3d Cr = ref::value(resFrame(f0, b));
        // Eq. (2.14): omega~ = C^t C' in the body frame; here in F0 as C' C^t, then resolved.
        const Eigen::Vector3d w = Cr.transpose() * ref::axial(dC * Cb.transpose());
        const Eigen::Vector3d v =
            Cr.transpose() * (ref::valueV(fp.r[b]) - ref::valueV(fm.r[b])) / (2 * kFdStep);
        const double ew = relErr(k.Omega[b].col(j), w), ev = relErr(k.V[b].col(j), v);
        worst = std::max({worst, ew, ev});
        INFO("body B" << b + 1 << " column " << j);
        REQUIRE(ew <= kRelTol);
        REQUIRE(ev <= kRelTol);
      }
    }
  }
  WARN("max relative error of Omega, V' vs central differences: " << worst);
}

TEST_CASE("Bias terms alpha0_k, a0_k and the full accelerations equal the exact second time "
          "derivative (Eqs. 2.56, 2.106)", "[kinematics]") {
  const acuav::Model m;
  std::mt19937 rng(13);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const RandomState s = randomState(rng);
    const auto k = acuav::computeKinematics(m, s.q, s.qd);
    for (const bool with_qdd : {false, true}) {
      const Vq qdd = with_qdd ? s.qdd : Vq::Zero();
      const ref::Frames f = ref::frames(m, s.q, s.qd, qdd);
      for (int b = 0; b < 4; ++b) {
        const Eigen::Matrix3d Cr = ref::value(resFrame(f, b));
        const Eigen::Vector3d w = Cr.transpose() * ref::omegaWorld(bodyFrame(f, b));
        const Eigen::Vector3d alpha = Cr.transpose() * ref::alphaWorld(bodyFrame(f, b));
        const Eigen::Vector3d v = Cr.transpose() * ref::firstV(f.r[b]);
        const Eigen::Vector3d a = Cr.transpose() * ref::secondV(f.r[b]);
        const double e[4] = {relErr(k.omega[b], w), relErr(k.v[b], v),
                             relErr(k.Omega[b] * qdd + k.alpha0[b], alpha),
                             relErr(k.V[b] * qdd + k.a0[b], a)};
        INFO("body B" << b + 1 << (with_qdd ? " with qdd" : " qdd = 0 (bias terms alone)"));
        for (double ei : e) {
          worst = std::max(worst, ei);
          REQUIRE(ei <= kRelTol);
        }
      }
    }
  }
  WARN("max relative error of omega, v, alpha, a vs exact derivatives: " << worst);
}

TEST_CASE("Mass-centre positions equal Eqs. (2.63)-(2.71)", "[kinematics]") {
  const acuav::Model m;
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    const RandomState s = randomState(rng);
    const auto k = acuav::computeKinematics(m, s.q, s.qd);
    const ref::Frames f = ref::frames(m, s.q, Vq::Zero(), Vq::Zero());
    for (int b = 0; b < 4; ++b) REQUIRE(relErr(k.rC[b], ref::valueV(f.r[b])) <= 1e-14);
    REQUIRE(relErr(k.C02, ref::value(f.C02)) <= 1e-14);
  }
}
