/// \file taylor_reference.hpp
/// \brief Test-only reference kinematics, independent of include/acuav/kinematics.
///
/// A second-order Taylor scalar (value, d/dt, d2/dt2) carries a trajectory
/// q(t) = q + qd t + qdd t^2 / 2 through the *positions* and *rotation matrices* of the bodies
/// written from docs/model.md, "Conventions" (Eqs. 2.9-2.13, 2.61-2.72) with Eigen::AngleAxis. Velocities and
/// accelerations then come out exactly (no finite-difference error, even at rotor speeds of
/// 600 rad/s): v = r', a = r'', omega~ = C' C^t, alpha~ = C'' C^t + C' C'^t (world frame).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "acuav/model.hpp"

namespace ref {

struct Taylor2 {
  double v = 0, d = 0, dd = 0;
  Taylor2() = default;
  Taylor2(double x) : v(x) {}  // NOLINT: implicit from constants
  Taylor2(double x, double dx, double ddx) : v(x), d(dx), dd(ddx) {}
};
inline Taylor2 operator+(Taylor2 a, Taylor2 b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
inline Taylor2 operator-(Taylor2 a, Taylor2 b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
inline Taylor2 operator-(Taylor2 a) { return {-a.v, -a.d, -a.dd}; }
inline Taylor2 operator*(Taylor2 a, Taylor2 b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2 * a.d * b.d + a.v * b.dd};
}
inline Taylor2 operator/(Taylor2 a, Taylor2 b) {
  const double iv = 1.0 / b.v;
  const Taylor2 inv{iv, -b.d * iv * iv, 2 * b.d * b.d * iv * iv * iv - b.dd * iv * iv};
  return a * inv;
}
inline Taylor2& operator+=(Taylor2& a, Taylor2 b) { return a = a + b; }
inline Taylor2& operator-=(Taylor2& a, Taylor2 b) { return a = a - b; }
inline Taylor2& operator*=(Taylor2& a, Taylor2 b) { return a = a * b; }
inline Taylor2& operator/=(Taylor2& a, Taylor2 b) { return a = a / b; }
inline bool operator<(Taylor2 a, Taylor2 b) { return a.v < b.v; }
inline bool operator>(Taylor2 a, Taylor2 b) { return a.v > b.v; }
inline bool operator==(Taylor2 a, Taylor2 b) { return a.v == b.v && a.d == b.d && a.dd == b.dd; }
inline bool operator!=(Taylor2 a, Taylor2 b) { return !(a == b); }
inline Taylor2 sin(Taylor2 a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {s, c * a.d, -s * a.d * a.d + c * a.dd};
}
inline Taylor2 cos(Taylor2 a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {c, -s * a.d, -c * a.d * a.d - s * a.dd};
}
inline Taylor2 sqrt(Taylor2 a) {
  const double r = std::sqrt(a.v);
  const double d1 = 0.5 / r, d2 = -0.25 / (r * a.v);
  return {r, d1 * a.d, d2 * a.d * a.d + d1 * a.dd};
}
inline Taylor2 abs(Taylor2 a) { return a.v < 0 ? -a : a; }

}  // namespace ref

namespace Eigen {
template <> struct NumTraits<ref::Taylor2> : NumTraits<double> {
  using Real = ref::Taylor2;
  using NonInteger = ref::Taylor2;
  using Nested = ref::Taylor2;
  using Literal = ref::Taylor2;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
         ReadCost = 3, AddCost = 3, MulCost = 9 };
};
}  // namespace Eigen

namespace ref {

using T2 = Taylor2;
using V3 = Eigen::Matrix<T2, 3, 1>;
using M3 = Eigen::Matrix<T2, 3, 3>;
using Vq = Eigen::Matrix<double, 10, 1>;

inline M3 axisRotation(int axis, const T2& angle) {
  // Rodrigues about a coordinate axis written with AngleAxis' convention on doubles,
  // re-evaluated with the Taylor scalar: R = I + sin(a) n~ + (1 - cos(a)) n~^2.
  M3 n = M3::Zero();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  n(j, i) = T2(1.0);
  n(i, j) = T2(-1.0);
  return M3::Identity() + n * sin(angle) + n * n * (T2(1.0) - cos(angle));
}

/// Rotations and mass-centre positions along q(t) = q + qd t + qdd t^2/2, at t = 0.
struct Frames {
  M3 C01, C02, C03, C04;        ///< body frames (B3, B4 spinning frames, Eq. 2.13)
  std::array<V3, 4> r;          ///< mass centres C1..C4 in F0 (Eqs. 2.63-2.71)
  V3 rB, rQ, rP1, rP2;          ///< points B, Q, P1, P2
};

inline Frames frames(const acuav::Model& m, const Vq& q, const Vq& qd, const Vq& qdd) {
  Eigen::Matrix<T2, 10, 1> s;
  for (int i = 0; i < 10; ++i) s[i] = T2(q[i], qd[i], qdd[i]);
  Frames f;
  // Eq. (2.9): exp(u3~ phi3') exp(u2~ phi2') exp(u1~ phi1'); Eq. (2.10): exp(u3~ phi3) exp(u2~ phi2).
  f.C01 = axisRotation(2, s[5]) * axisRotation(1, s[4]) * axisRotation(0, s[3]);
  const M3 C12 = axisRotation(2, s[7]) * axisRotation(1, s[6]);
  f.C02 = f.C01 * C12;
  f.C03 = f.C02 * axisRotation(2, s[8]);
  f.C04 = f.C02 * axisRotation(2, s[9]);
  f.rB = V3(s[0], s[1], s[2]);
  const V3 u31 = f.C01.col(2), u32 = f.C02.col(2);
  f.rQ = f.rB + u31 * T2(m.l0());
  f.rP1 = f.rQ + u32 * T2(m.h0());
  f.rP2 = f.rP1 + u32 * T2(m.h1());
  f.r[0] = f.rB + u31 * T2(m.c1());
  f.r[1] = f.rQ + u32 * T2(m.c2());
  f.r[2] = f.rP1;
  f.r[3] = f.rP2;
  return f;
}

inline Eigen::Matrix3d value(const M3& a) {
  Eigen::Matrix3d o;
  for (int i = 0; i < 9; ++i) o(i) = a(i).v;
  return o;
}
inline Eigen::Matrix3d first(const M3& a) {
  Eigen::Matrix3d o;
  for (int i = 0; i < 9; ++i) o(i) = a(i).d;
  return o;
}
inline Eigen::Matrix3d second(const M3& a) {
  Eigen::Matrix3d o;
  for (int i = 0; i < 9; ++i) o(i) = a(i).dd;
  return o;
}
inline Eigen::Vector3d valueV(const V3& a) { return {a[0].v, a[1].v, a[2].v}; }
inline Eigen::Vector3d firstV(const V3& a) { return {a[0].d, a[1].d, a[2].d}; }
inline Eigen::Vector3d secondV(const V3& a) { return {a[0].dd, a[1].dd, a[2].dd}; }

inline Eigen::Vector3d axial(const Eigen::Matrix3d& w) {
  return 0.5 * Eigen::Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1));
}
/// World angular velocity: omega~ = C' C^t.
inline Eigen::Vector3d omegaWorld(const M3& C) { return axial(first(C) * value(C).transpose()); }
/// World angular acceleration: alpha~ = C'' C^t + C' C'^t.
inline Eigen::Vector3d alphaWorld(const M3& C) {
  return axial(second(C) * value(C).transpose() + first(C) * first(C).transpose());
}

}  // namespace ref
