// The thesis' printed open-form coefficients, where the print survived intact (docs/errata.md,
// entry 11): the Omega rows of Eqs. (2.57)-(2.59) and the qdd coefficients of Eqs. (2.107) and
// (2.111)-(2.114), typed from the text, against include/acuav/kinematics.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "acuav/kinematics/influence_coefficients.hpp"

namespace {
constexpr double kTol = 1e-13;
struct Angles {
  double s1, c1, s2, c2, s3, c3;  // phi1', phi2', phi3' (primed: base)
  double sp2, cp2, sp3, cp3;      // phi2, phi3
};
Angles angles(const acuav::VecQ<double>& q) {
  return {std::sin(q[3]), std::cos(q[3]), std::sin(q[4]), std::cos(q[4]), std::sin(q[5]),
          std::cos(q[5]), std::sin(q[6]), std::cos(q[6]), std::sin(q[7]), std::cos(q[7])};
}
acuav::VecQ<double> randomQ(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  acuav::VecQ<double> q;
  for (int i = 0; i < 10; ++i) q[i] = u(rng);
  return q;
}
}  // namespace

TEST_CASE("Omega rows of B1 equal the printed Eq. (2.57)", "[thesis]") {
  const acuav::Model m;
  std::mt19937 rng(21);
  for (int t = 0; t < 50; ++t) {
    const auto q = randomQ(rng);
    const auto k = acuav::computeKinematics(m, q, acuav::VecQ<double>(acuav::VecQ<double>::Zero()));
    const Angles a = angles(q);
    Eigen::Matrix<double, 3, 10> W = Eigen::Matrix<double, 3, 10>::Zero();
    // alpha11 = phi1'dd - phi3'dd s(phi2'); alpha12 = phi2'dd c(phi1') + phi3'dd c(phi2') s(phi1');
    // alpha13 = -phi2'dd s(phi1') + phi3'dd c(phi1') c(phi2').
    W(0, 3) = 1;
    W(0, 5) = -a.s2;
    W(1, 4) = a.c1;
    W(1, 5) = a.c2 * a.s1;
    W(2, 4) = -a.s1;
    W(2, 5) = a.c1 * a.c2;
    REQUIRE((k.Omega[acuav::kB1] - W).norm() <= kTol);
  }
}

TEST_CASE("Omega rows of B2, B3, B4 equal the printed Eqs. (2.58)-(2.60)", "[thesis]") {
  const acuav::Model m;
  std::mt19937 rng(22);
  for (int t = 0; t < 50; ++t) {
    const auto q = randomQ(rng);
    const auto k = acuav::computeKinematics(m, q, acuav::VecQ<double>(acuav::VecQ<double>::Zero()));
    const Angles a = angles(q);
    const double O216 = a.cp2 * a.c2 * a.sp3 * a.s1 - a.c1 * a.c2 * a.sp2 - a.cp2 * a.cp3 * a.s2;
    const double O236 = a.cp2 * a.c1 * a.c2 - a.cp3 * a.sp2 * a.s2 + a.c2 * a.sp2 * a.sp3 * a.s1;
    Eigen::Matrix<double, 3, 10> W = Eigen::Matrix<double, 3, 10>::Zero();
    W(0, 3) = a.cp2 * a.cp3;
    W(0, 4) = a.sp2 * a.s1 + a.cp2 * a.c1 * a.sp3;
    W(0, 5) = O216;
    W(0, 7) = -a.sp2;
    W(1, 3) = -a.sp3;
    W(1, 4) = a.cp3 * a.c1;
    W(1, 5) = a.sp3 * a.s2 + a.cp3 * a.c2 * a.s1;
    W(1, 6) = 1;
    W(2, 3) = a.cp3 * a.sp2;
    W(2, 4) = a.c1 * a.sp2 * a.sp3 - a.cp2 * a.s1;
    W(2, 5) = O236;
    W(2, 7) = a.cp2;
    REQUIRE((k.Omega[acuav::kB2] - W).norm() <= kTol);
    Eigen::Matrix<double, 3, 10> W3 = W, W4 = W;
    W3(2, 8) = 1;  // + theta3dd in alpha33, Eq. (2.59)
    W4(2, 9) = 1;  // + theta4dd in alpha43, Eq. (2.60)
    REQUIRE((k.Omega[acuav::kB3] - W3).norm() <= kTol);
    REQUIRE((k.Omega[acuav::kB4] - W4).norm() <= kTol);
  }
}

TEST_CASE("qdd coefficients of a1 equal the printed Eq. (2.107), x/y parts vanishing "
          "(erratum 11)", "[thesis]") {
  const acuav::Model m;
  std::mt19937 rng(23);
  for (int t = 0; t < 50; ++t) {
    const auto q = randomQ(rng);
    const auto k = acuav::computeKinematics(m, q, acuav::VecQ<double>(acuav::VecQ<double>::Zero()));
    const Angles a = angles(q);
    const double c1 = m.c1();
    Eigen::Matrix<double, 3, 10> V = Eigen::Matrix<double, 3, 10>::Zero();
    V(0, 0) = a.c2 * a.c3;
    V(0, 1) = a.c2 * a.s3;
    V(0, 2) = -a.s2;
    V(0, 4) = a.c1 * c1;          // V_{1,15} without its (vanishing) x, y parts
    V(0, 5) = a.c2 * a.s1 * c1;   // V_{1,16}
    V(1, 0) = a.c3 * a.s1 * a.s2 - a.c1 * a.s3;
    V(1, 1) = a.c1 * a.c3 + a.s1 * a.s2 * a.s3;
    V(1, 2) = a.c2 * a.s1;
    V(1, 3) = -c1;
    V(1, 4) = 0;                  // V_{1,25} = C_{1,25x} x + C_{1,25y} y = 0 identically
    V(1, 5) = a.s2 * c1;          // V_{1,26}
    V(2, 0) = a.s1 * a.s3 + a.c1 * a.c3 * a.s2;
    V(2, 1) = a.c1 * a.s2 * a.s3 - a.c3 * a.s1;
    V(2, 2) = a.c1 * a.c2;
    V(2, 5) = 0;                  // V_{1,36}
    REQUIRE((k.V[acuav::kB1] - V).norm() <= kTol);
  }
}

TEST_CASE("qdd coefficients of a2 equal the printed Eqs. (2.111)-(2.114)", "[thesis]") {
  const acuav::Model m;
  std::mt19937 rng(24);
  for (int t = 0; t < 50; ++t) {
    const auto q = randomQ(rng);
    const auto k = acuav::computeKinematics(m, q, acuav::VecQ<double>(acuav::VecQ<double>::Zero()));
    const Angles a = angles(q);
    const double l0 = m.l0(), c2 = m.c2();
    Eigen::Matrix<double, 3, 10> V = Eigen::Matrix<double, 3, 10>::Zero();
    V(0, 0) = a.cp2 * a.cp3 * a.c2 * a.c3 - a.cp2 * a.sp3 * (a.c1 * a.s3 - a.c3 * a.s1 * a.s2) -
              a.sp2 * (a.s1 * a.s3 + a.c1 * a.c3 * a.s2);
    V(0, 1) = a.cp2 * a.cp3 * a.c2 * a.s3 + a.cp2 * a.sp3 * (a.c1 * a.c3 + a.s1 * a.s2 * a.s3) +
              a.sp2 * (a.c3 * a.s1 - a.c1 * a.s2 * a.s3);
    V(0, 2) = a.cp2 * (a.c2 * a.sp3 * a.s1 - a.cp3 * a.s2) - a.c1 * a.c2 * a.sp2;
    V(0, 3) = -a.sp3 * (c2 + l0 * a.cp2);
    V(0, 4) = a.cp3 * a.c1 * (c2 + l0 * a.cp2);
    V(0, 5) = c2 * (a.sp3 * a.s2 + a.cp3 * a.c2 * a.s1) + l0 * a.cp2 * (a.sp3 * a.s2 + a.cp3 * a.c2 * a.s1);
    V(0, 6) = c2;
    V(1, 0) = -a.cp3 * (a.c1 * a.s3 - a.c3 * a.s1 * a.s2) - a.sp3 * a.c2 * a.c3;
    V(1, 1) = a.cp3 * (a.c1 * a.c3 + a.s1 * a.s2 * a.s3) - a.sp3 * a.c2 * a.s3;
    V(1, 2) = a.sp3 * a.s2 + a.cp3 * a.c2 * a.s1;
    V(1, 3) = -a.cp3 * (l0 + c2 * a.cp2);
    V(1, 4) = -l0 * a.c1 * a.sp3 - c2 * (a.sp2 * a.s1 + a.cp2 * a.sp3 * a.c1);
    V(1, 5) = l0 * (a.cp3 * a.s2 - a.c2 * a.sp3 * a.s1) +
              c2 * (a.cp2 * a.cp3 * a.s2 + a.c1 * a.c2 * a.sp2 - a.cp2 * a.c2 * a.sp3 * a.s1);
    V(1, 7) = c2 * a.sp2;
    V(2, 0) = a.cp2 * (a.s1 * a.s3 + a.c1 * a.c3 * a.s2) - a.sp2 * a.sp3 * (a.c1 * a.s3 - a.c3 * a.s1 * a.s2) +
              a.sp2 * a.cp3 * a.c2 * a.c3;
    V(2, 1) = -a.cp2 * (a.c3 * a.s1 - a.c1 * a.s2 * a.s3) + a.sp2 * a.sp3 * (a.c1 * a.c3 + a.s1 * a.s2 * a.s3) +
              a.sp2 * a.cp3 * a.c2 * a.s3;
    V(2, 2) = a.cp2 * a.c1 * a.c2 - a.sp2 * a.cp3 * a.s2 + a.sp2 * a.sp3 * a.c2 * a.s1;
    V(2, 3) = -l0 * a.sp2 * a.sp3;
    V(2, 4) = l0 * a.sp2 * a.cp3 * a.c1;
    V(2, 5) = l0 * (a.sp2 * (a.sp3 * a.s2 + a.cp3 * a.c2 * a.s1));
    REQUIRE((k.V[acuav::kB2] - V).norm() <= kTol);
  }
}
