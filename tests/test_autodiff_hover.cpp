// Scalar genericity (Eigen::AutoDiffScalar through the whole dynamics), the affine split against
// autodiff and central differences, hover trim against Eqs. (6.1)-(6.2), and singular
// configurations.
#include <catch2/catch.hpp>
#include <random>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include <unsupported/Eigen/AutoDiff>

namespace {
using Vq = acuav::VecQ<double>;
using Tau = acuav::VecTau<double>;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;

void randomState(std::mt19937& rng, Vq& q, Vq& qd, Tau& Q) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 10; ++i) {
    q[i] = u(rng);
    qd[i] = u(rng);
  }
  qd[8] = -627.8 + 100 * u(rng);
  qd[9] = 627.8 + 100 * u(rng);
  Q << 0.05 * u(rng), 0.05 * u(rng), -0.61 + 0.05 * u(rng), 0.61 + 0.05 * u(rng);
}
}  // namespace

TEST_CASE("Autodiff d qdd / d Q through the whole dynamics equals G of the affine split", "[autodiff]") {
  const acuav::Model m;
  const acuav::ModelTpl<AD> mad = m.cast<AD>();
  std::mt19937 rng(41);
  double worst = 0;
  for (int t = 0; t < 20; ++t) {
    Vq q, qd;
    Tau Q;
    randomState(rng, q, qd, Q);
    acuav::VecQ<AD> qa = q.cast<AD>(), qda = qd.cast<AD>();
    acuav::VecTau<AD> Qa;
    for (int i = 0; i < 4; ++i) Qa[i] = AD(Q[i], 4, i);
    const auto res = acuav::test::forwardDynamicsAt(mad, qa, qda, Qa);
    const auto split = acuav::affineSplit(m, q, qd);
    const auto dbl = acuav::test::forwardDynamicsAt(m, q, qd, Q);
    for (int i = 0; i < 10; ++i) {
      const double err = (res.qdd[i].derivatives().transpose() - split.G.row(i)).cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      REQUIRE(err <= 1e-10);
      REQUIRE(std::abs(res.qdd[i].value() - dbl.qdd[i]) <= 1e-12 * std::max(1.0, std::abs(dbl.qdd[i])));
    }
    // The split is affine: G Q + h reproduces qdd (and R).
    REQUIRE((split.G * Q + split.h - dbl.qdd).norm() <= 1e-10 * std::max(1.0, dbl.qdd.norm()));
    REQUIRE((split.GR * Q + split.hR - dbl.R).norm() <= 1e-10 * std::max(1.0, dbl.R.norm()));
  }
  WARN("max |d qdd/dQ (autodiff) - G| = " << worst);
}

TEST_CASE("B-hat and f-bar of Eq. (4.11) equal central differences of the direct dynamics in Q, "
          "the T233 and T243 columns are equal (erratum 13)", "[autodiff][control]") {
  const acuav::Model m;
  std::mt19937 rng(42);
  for (int t = 0; t < 10; ++t) {
    Vq q, qd;
    Tau Q;
    randomState(rng, q, qd, Q);
    const auto cm = acuav::controlMatrices(m, q, qd);
    const int rows[4] = {acuav::kX, acuav::kY, acuav::kZ, acuav::kYaw};
    const double h = 1e-3;  // qdd is affine in Q: central differences are exact up to rounding
    for (int j = 0; j < 4; ++j) {
      Tau Qp = Q, Qm = Q;
      Qp[j] += h;
      Qm[j] -= h;
      const auto rp = acuav::test::forwardDynamicsAt(m, q, qd, Qp), rm = acuav::test::forwardDynamicsAt(m, q, qd, Qm);
      for (int i = 0; i < 4; ++i)
        REQUIRE(std::abs((rp.qdd[rows[i]] - rm.qdd[rows[i]]) / (2 * h) - cm.Bhat(i, j)) <= 1e-8);
    }
    const auto r0 = acuav::test::forwardDynamicsAt(m, q, qd, Tau(Tau::Zero()));
    for (int i = 0; i < 4; ++i) REQUIRE(std::abs(r0.qdd[rows[i]] - cm.fbar[i]) <= 1e-10);
    const double colscale = cm.Bhat.col(2).norm();
    REQUIRE((cm.Bhat.col(2) - cm.Bhat.col(3)).norm() <= 1e-12 * std::max(1.0, colscale));
  }
}

TEST_CASE("Hover trim reproduces Eqs. (6.1)-(6.2) to 4 significant figures, from the dynamics",
          "[hover]") {
  const acuav::Model m;
  const acuav::HoverTrim t = acuav::hoverTrim(m);
  // Eq. (6.2): omega_h = -627.8005 (lower), +627.8005 (upper); Eq. (6.1): T = -+0.6101 N m.
  REQUIRE(t.omega3 == Approx(-627.8).epsilon(5e-5));
  REQUIRE(t.omega4 == Approx(627.8).epsilon(5e-5));
  REQUIRE(t.T233 == Approx(-0.6101).epsilon(5e-5));
  REQUIRE(t.T243 == Approx(0.6101).epsilon(5e-5));
  REQUIRE(t.residual <= 1e-9);
  // Closed form: at zero tilt the thrust carries the weight, 2 F_L = (m1+m2+m3+m4) g.
  REQUIRE(2 * acuav::liftMagnitude(m, t.omega4) == Approx(m.totalMass() * m.g()).epsilon(1e-10));
  WARN("trim: omega = " << t.omega4 << " rad/s, T = " << t.T243 << " N m, residual " << t.residual);
}

TEST_CASE("The thesis' printed hover torques and speeds (Eqs. 6.1-6.2) give |qdd| <= 1e-3 for the "
          "base and tilt, the rotors' qdd is bounded by the print's rounding", "[hover]") {
  const acuav::Model m;
  Vq q = Vq::Zero(), qd = Vq::Zero();
  qd[acuav::kTheta3] = -627.8005;
  qd[acuav::kTheta4] = 627.8005;
  const auto res = acuav::test::forwardDynamicsAt(m, q, qd, Tau(0, 0, -0.6101, 0.6101));
  INFO("qdd = " << res.qdd.transpose());
  REQUIRE(res.qdd.head<8>().cwiseAbs().maxCoeff() <= 1e-3);
  // 0.6101 is rounded to 4 figures (exact trim 0.610090); with J33 = 3.4093e-5 kg m^2 half a unit
  // of the last printed digit, 5e-5 N m, moves a rotor by up to 5e-5 / J33 = 1.47 rad/s^2. The
  // measured 0.32 rad/s^2 is the rounding 1.03e-5 N m / J33 (docs/errata.md).
  REQUIRE(res.qdd.tail<2>().cwiseAbs().maxCoeff() <= 5e-5 / m.J33());
  WARN("printed trim: |qdd| base/tilt " << res.qdd.head<8>().cwiseAbs().maxCoeff() << ", rotors "
                                      << res.qdd.tail<2>().cwiseAbs().maxCoeff());
}

TEST_CASE("Gimbal lock of the base (pitch = +-90 deg) and NaN input throw, never NaN", "[singular]") {
  const acuav::Model m;
  Vq q = Vq::Zero(), qd = Vq::Zero();
  for (double pitch : {M_PI / 2, -M_PI / 2, M_PI / 2 + 1e-9}) {
    q[acuav::kPitch] = pitch;
    REQUIRE_THROWS_AS(acuav::test::forwardDynamicsAt(m, q, qd, Tau(Tau::Zero())), acuav::SingularConfigurationError);
    REQUIRE_THROWS_WITH(acuav::test::forwardDynamicsAt(m, q, qd, Tau(Tau::Zero())), Catch::Contains("gimbal lock"));
  }
  q[acuav::kPitch] = 0;
  qd[3] = std::nan("");
  REQUIRE_THROWS_WITH(acuav::test::forwardDynamicsAt(m, q, qd, Tau(Tau::Zero())), Catch::Contains("qd[3]"));
  qd[3] = 0;
  REQUIRE_THROWS_WITH(acuav::test::forwardDynamicsAt(m, q, qd, Tau(0, 0, INFINITY, 0)), Catch::Contains("Q[2]"));
}

namespace {
using AD10 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 10, 1>>;

/// d qdd / d q (wrt = 0) or d qdd / d qd (wrt = 1) by forward-mode autodiff through `solve`.
template <typename Solve>
Eigen::Matrix<double, 10, 10> autodiffJacobian(const acuav::ModelTpl<AD10>& mad, const Vq& q,
                                               const Vq& qd, const Tau& Q, int wrt, Solve solve) {
  acuav::VecQ<AD10> qa, qda;
  for (int i = 0; i < 10; ++i) {
    qa[i] = wrt == 0 ? AD10(q[i], 10, i) : AD10(q[i]);
    qda[i] = wrt == 1 ? AD10(qd[i], 10, i) : AD10(qd[i]);
  }
  const acuav::VecTau<AD10> Qa = Q.cast<AD10>();
  const auto r = solve(mad, qa, qda, Qa);
  Eigen::Matrix<double, 10, 10> J;
  for (int i = 0; i < 10; ++i) J.row(i) = r.qdd[i].derivatives().transpose();
  return J;
}

Eigen::Matrix<double, 10, 10> centralJacobian(const acuav::Model& m, const Vq& q, const Vq& qd,
                                              const Tau& Q, int wrt) {
  Eigen::Matrix<double, 10, 10> J;
  for (int j = 0; j < 10; ++j) {
    Vq qp = q, qm = q, qdp = qd, qdm = qd;
    const double h = 1e-5 * (wrt == 1 ? std::max(1.0, std::abs(qd[j])) : 1.0);
    (wrt == 0 ? qp : qdp)[j] += h;
    (wrt == 0 ? qm : qdm)[j] -= h;
    J.col(j) = (acuav::test::forwardDynamicsAt(m, qp, qdp, Q).qdd - acuav::test::forwardDynamicsAt(m, qm, qdm, Q).qdd) / (2 * h);
  }
  return J;
}
}  // namespace

TEST_CASE("Autodiff d qdd / d(q, qd) of the structured and the dense solve equal central "
          "differences, at hover (every fin on the edge of the flow, many exact zeros) and at "
          "random states", "[autodiff]") {
  const acuav::Model m;
  const acuav::ModelTpl<AD10> mad = m.cast<AD10>();
  const acuav::HoverTrim trim = acuav::hoverTrim(m);
  std::vector<std::array<Vq, 2>> states;
  std::vector<Tau> torques;
  {
    Vq q, qd;
    acuav::hoverState(trim, q, qd);
    states.push_back({q, qd});
    Tau Q;
    Q << 0, 0, trim.T233, trim.T243;
    torques.push_back(Q);
  }
  std::mt19937 rng(43);
  for (int t = 0; t < 4; ++t) {
    Vq q, qd;
    Tau Q;
    randomState(rng, q, qd, Q);
    states.push_back({q, qd});
    torques.push_back(Q);
  }
  auto structured = [](const auto& mm, const auto& q, const auto& qd, const auto& Q) {
    return acuav::test::forwardDynamicsAt(mm, q, qd, Q);
  };
  auto dense = [](const auto& mm, const auto& q, const auto& qd, const auto& Q) {
    return acuav::forwardDynamicsDense(mm, q, qd, Q);
  };
  double worst = 0;
  for (std::size_t s = 0; s < states.size(); ++s) {
    for (int wrt = 0; wrt < 2; ++wrt) {
      const auto Jfd = centralJacobian(m, states[s][0], states[s][1], torques[s], wrt);
      const double scale = std::max(1.0, Jfd.cwiseAbs().maxCoeff());
      const auto Js = autodiffJacobian(mad, states[s][0], states[s][1], torques[s], wrt, structured);
      const auto Jd = autodiffJacobian(mad, states[s][0], states[s][1], torques[s], wrt, dense);
      INFO("state " << s << (wrt ? " d/dqd" : " d/dq"));
      const double es = (Js - Jfd).cwiseAbs().maxCoeff() / scale;
      const double ed = (Jd - Jfd).cwiseAbs().maxCoeff() / scale;
      worst = std::max({worst, es, ed});
      CHECK(es <= 1e-6);
      CHECK(ed <= 1e-6);
      CHECK((Js - Jd).cwiseAbs().maxCoeff() <= 1e-9 * scale);
    }
  }
  WARN("max relative |autodiff - central differences| of d qdd/d(q, qd): " << worst);
}
