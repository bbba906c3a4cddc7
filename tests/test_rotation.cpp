// Rotation helpers (include/acuav/math/rotation.hpp) against identities and Eigen::AngleAxis.
#include <catch2/catch.hpp>
#include <random>

#include "acuav/math/rotation.hpp"

namespace {
constexpr double kTol = 1e-14;
Eigen::Vector3d randomVector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2, 2);
  return {u(rng), u(rng), u(rng)};
}
}  // namespace

TEST_CASE("ssm(a) b equals the cross product a x b, colm inverts ssm (Eqs. 2.7, 2.15)", "[rotation]") {
  std::mt19937 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a = randomVector(rng), b = randomVector(rng);
    REQUIRE((acuav::ssm(a) * b - a.cross(b)).norm() <= kTol);
    REQUIRE((acuav::ssm(a) + acuav::ssm(a).transpose()).norm() == 0.0);
    REQUIRE((acuav::colm(acuav::ssm(a)) - a).norm() <= kTol);
  }
}

TEST_CASE("Rodrigues' formula (Eq. 2.6) equals Eigen::AngleAxis", "[rotation]") {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d n = randomVector(rng).normalized();
    const double th = ang(rng);
    const Eigen::Matrix3d R = acuav::rodrigues(n, th);
    REQUIRE((R - Eigen::AngleAxisd(th, n).toRotationMatrix()).norm() <= 1e-13);
  }
}

TEST_CASE("Elementary rotations equal AngleAxis about u1, u2, u3, every C is orthonormal with "
          "det +1 (Eqs. 2.9-2.13, 3.17)", "[rotation]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  for (int i = 0; i < 100; ++i) {
    const double a = ang(rng), b = ang(rng), c = ang(rng);
    REQUIRE((acuav::Rx(a) - Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix()).norm() <= kTol);
    REQUIRE((acuav::Ry(a) - Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix()).norm() <= kTol);
    REQUIRE((acuav::Rz(a) - Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm() <= kTol);
    const Eigen::Matrix3d C01 = acuav::rotationZYX(a, b, c), C12 = acuav::rotationZY(b, a);
    for (const Eigen::Matrix3d& C : {C01, C12, Eigen::Matrix3d(C01 * C12), Eigen::Matrix3d(C01 * C12 * acuav::Rz(c))}) {
      REQUIRE((C.transpose() * C - Eigen::Matrix3d::Identity()).norm() <= 1e-14);
      REQUIRE(std::abs(C.determinant() - 1.0) <= 1e-14);
    }
    // RFB-321: successive rotations about the rotated axes (Eq. 2.9).
    const Eigen::Matrix3d eig = (Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())).toRotationMatrix();
    REQUIRE((C01 - eig).norm() <= 1e-14);
  }
}
