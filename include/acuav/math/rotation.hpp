/// \file rotation.hpp
/// \brief Rotation helpers of Chapter 2: ssm / colm (Eqs. 2.7, 2.15), Rodrigues (2.6), and the
///        elementary rotations used by the RFB sequences (2.9)-(2.12), (3.17).
///
/// Everything is templated on the scalar so that `Eigen::AutoDiffScalar` passes through.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>

namespace acuav {

template <typename S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S> using Mat3 = Eigen::Matrix<S, 3, 3>;

/// Skew-symmetric matrix operator, Eq. (2.7): ssm(n) * b == n x b.
template <typename Derived>
Mat3<typename Derived::Scalar> ssm(const Eigen::MatrixBase<Derived>& n) {
  using S = typename Derived::Scalar;
  Mat3<S> m;
  m << S(0), -n(2), n(1),
       n(2), S(0), -n(0),
      -n(1), n(0), S(0);
  return m;
}

/// Column operator, Eq. (2.15): the inverse of ssm() on skew-symmetric matrices.
/// For a general matrix it returns the axial vector of its skew part.
template <typename Derived>
Vec3<typename Derived::Scalar> colm(const Eigen::MatrixBase<Derived>& m) {
  using S = typename Derived::Scalar;
  const S half(0.5);
  return Vec3<S>(half * (m(2, 1) - m(1, 2)), half * (m(0, 2) - m(2, 0)), half * (m(1, 0) - m(0, 1)));
}

/// Rodrigues' formula, Eq. (2.6): R(n, theta) = I + n~ sin(theta) + n~^2 (1 - cos(theta)).
/// \param[in] n unit axis (not normalised here).
template <typename Derived, typename S>
Mat3<S> rodrigues(const Eigen::MatrixBase<Derived>& n, const S& theta) {
  using std::cos;
  using std::sin;
  const Mat3<S> nt = ssm(n);
  return Mat3<S>::Identity() + nt * sin(theta) + nt * nt * (S(1) - cos(theta));
}

/// Elementary rotation exp(u1~ a) about the first axis.
template <typename S> Mat3<S> Rx(const S& a) {
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> m;
  m << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
  return m;
}

/// Elementary rotation exp(u2~ a) about the second axis.
template <typename S> Mat3<S> Ry(const S& a) {
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> m;
  m << c, S(0), s, S(0), S(1), S(0), -s, S(0), c;
  return m;
}

/// Elementary rotation exp(u3~ a) about the third axis.
template <typename S> Mat3<S> Rz(const S& a) {
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> m;
  m << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  return m;
}

/// RFB-321 sequence, Eq. (2.9): C = Rz(yaw) Ry(pitch) Rx(roll).
template <typename S> Mat3<S> rotationZYX(const S& roll, const S& pitch, const S& yaw) {
  return Rz(yaw) * Ry(pitch) * Rx(roll);
}

/// RFB-32 sequence, Eq. (2.10): C12 = Rz(phi3) Ry(phi2).
template <typename S> Mat3<S> rotationZY(const S& phi2, const S& phi3) { return Rz(phi3) * Ry(phi2); }

}  // namespace acuav
