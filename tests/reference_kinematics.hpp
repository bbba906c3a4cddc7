/// \file reference_kinematics.hpp
/// \brief An independent reference model of the vehicle for the tests: kinematics written from
///        scratch, exact Jacobians by Eigen's AutoDiff, and Lagrange's equations.
///
/// Nothing here includes or calls the library. The parameters are read from any object that has
/// the field names of `acuav::Model` (m1 .. omega_switch), and the load switches from any object
/// with the fields of `acuav::LoadOptions` (lift, drag_moment, downwash, damping,
/// translational_drag), so that the header stays independent of the code under test.
///
/// Bodies and frames (docs/model.md, "Conventions and reference figures"):
///   B1 base,       C01 = Rz(phi3') Ry(phi2') Rx(phi1'),   mass centre C1 = B + c1 u3^(1)
///   Bc cross-link, C0c = C01 Rz(phi3)                      (massless, used for virtual power only)
///   B2 platform,   C02 = C01 Rz(phi3) Ry(phi2),            C2 = Q + c2 u3^(2), Q = B + l0 u3^(1)
///   B3 lower prop, C03 = C02 Rz(theta3) (spinning frame),   C3 = P1 = Q + h0 u3^(2)
///   B4 upper prop, C04 = C02 Rz(theta4) (spinning frame),   C4 = P2 = P1 + h1 u3^(2)
/// Each body's inertia is diagonal in its own body-fixed frame (B3, B4: the spinning frames), so
/// the axisymmetry that the library relies on (resolution in F2) is not assumed here.
#pragma once

#include <Eigen/Core>
#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <array>
#include <cmath>

namespace ref {

constexpr int kN = 10;  // generalized coordinates

template <class S> using V3 = Eigen::Matrix<S, 3, 1>;
template <class S> using M3 = Eigen::Matrix<S, 3, 3>;
template <class S> using V10 = Eigen::Matrix<S, kN, 1>;
template <class S> using M10 = Eigen::Matrix<S, kN, kN>;
template <class S> using J3x10 = Eigen::Matrix<S, 3, kN>;
using V3d = V3<double>;
using M3d = M3<double>;
using V10d = V10<double>;
using M10d = M10<double>;
using V4d = Eigen::Matrix<double, 4, 1>;

// Coordinates, Eq. (2.5): q = [x, y, z, phi1', phi2', phi3', phi2, phi3, theta3, theta4].
enum : int { iX = 0, iY, iZ, iRoll, iPitch, iYaw, iPhi2, iPhi3, iTheta3, iTheta4 };

// Frames. The first four carry mass; Bc is the massless cross-link of the universal joint.
enum : int { kB1 = 0, kB2 = 1, kB3 = 2, kB4 = 3, kBc = 4 };
constexpr int kNumMassive = 4;
constexpr int kNumFrames = 5;

template <class S> M3<S> rotX(const S& a) {
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a), o(0), l(1);
  M3<S> r;
  r << l, o, o, o, c, -s, o, s, c;
  return r;
}
template <class S> M3<S> rotY(const S& a) {
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a), o(0), l(1);
  M3<S> r;
  r << c, o, s, o, l, o, -s, o, c;
  return r;
}
template <class S> M3<S> rotZ(const S& a) {
  using std::cos;
  using std::sin;
  const S c = cos(a), s = sin(a), o(0), l(1);
  M3<S> r;
  r << c, -s, o, s, c, o, o, o, l;
  return r;
}

/// Axial vector of a skew-symmetric matrix W (W b = w x b).
template <class S> V3<S> axial(const M3<S>& W) {
  return V3<S>(W(2, 1), W(0, 2), W(1, 0));
}

/// Positions and orientations of everything the dynamics needs, as functions of q only.
template <class S> struct Pose {
  std::array<M3<S>, kNumFrames> C;  // body-fixed frame of each body, resolved in F0
  std::array<V3<S>, kNumMassive> p; // mass centres in F0
  std::array<V3<S>, 4> fin;         // fin centres B_fk in F0, Eq. (3.45)
  std::array<V3<S>, 4> n_fin;       // fin normals n_fk = C01 Rz((k-1) pi/2) u1, Eq. (3.38)
};

template <class S, class P> Pose<S> pose(const P& m, const V10<S>& q) {
  const double kPi = 3.14159265358979323846;
  const S l0(m.l0()), h0(m.h0()), h1(m.h1()), c1(m.c1()), c2(m.c2()), b0(m.b0());
  const S fin_drop(m.c1() + 0.5 * (m.tp() + m.hf()));
  const M3<S> C01 = rotZ<S>(q(iYaw)) * rotY<S>(q(iPitch)) * rotX<S>(q(iRoll));
  const M3<S> C0c = C01 * rotZ<S>(q(iPhi3));
  const M3<S> C02 = C0c * rotY<S>(q(iPhi2));
  Pose<S> out;
  out.C[kB1] = C01;
  out.C[kBc] = C0c;
  out.C[kB2] = C02;
  out.C[kB3] = C02 * rotZ<S>(q(iTheta3));
  out.C[kB4] = C02 * rotZ<S>(q(iTheta4));
  const V3<S> B(q(iX), q(iY), q(iZ));
  const V3<S> u13 = C01.col(2), u23 = C02.col(2);
  const V3<S> Qp = B + l0 * u13;
  const V3<S> P1 = Qp + h0 * u23;
  const V3<S> P2 = P1 + h1 * u23;
  out.p[kB1] = B + c1 * u13;
  out.p[kB2] = Qp + c2 * u23;
  out.p[kB3] = P1;
  out.p[kB4] = P2;
  for (int k = 0; k < 4; ++k) {
    const M3<S> C1f = rotZ<S>(S(k * kPi / 2));
    const V3<S> n = C01 * C1f.col(0);
    out.n_fin[k] = n;
    out.fin[k] = out.p[kB1] - fin_drop * u13 + b0 * n;
  }
  return out;
}

/// Values and exact first derivatives (forward-mode AutoDiff) of the pose.
template <class S> struct Kinematics {
  Pose<S> pose;
  std::array<J3x10<S>, kNumMassive> Jv;   // d p_b / d q (F0): v_b = Jv qd
  std::array<J3x10<S>, kNumFrames> Jw;    // body-frame angular velocity: w_b^(b) = Jw qd
  std::array<J3x10<S>, kNumFrames> Jw0;   // F0 angular velocity: w_b^(0) = C_b Jw qd
  std::array<J3x10<S>, 4> Jfin;           // d fin_k / d q (F0)
};

/// Jacobians from the pose: Jv = dp/dq; the k-th column of Jw is colm(C^T dC/dq_k).
template <class S, class P> Kinematics<S> kinematics(const P& m, const V10<S>& q) {
  using AD = Eigen::AutoDiffScalar<V10<S>>;
  V10<AD> qa;
  for (int i = 0; i < kN; ++i) qa(i) = AD(q(i), V10<S>::Unit(i));
  const Pose<AD> pa = ref::pose<AD>(m, qa);
  Kinematics<S> out;
  auto value3 = [](const V3<AD>& v) {
    V3<S> r;
    for (int i = 0; i < 3; ++i) r(i) = v(i).value();
    return r;
  };
  auto jac3 = [](const V3<AD>& v) {
    J3x10<S> r;
    for (int i = 0; i < 3; ++i) r.row(i) = v(i).derivatives().transpose();
    return r;
  };
  for (int b = 0; b < kNumFrames; ++b) {
    M3<S> C;
    std::array<M3<S>, kN> dC;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        C(r, c) = pa.C[b](r, c).value();
        for (int k = 0; k < kN; ++k) dC[k](r, c) = pa.C[b](r, c).derivatives()(k);
      }
    out.pose.C[b] = C;
    for (int k = 0; k < kN; ++k) {
      const M3<S> W = C.transpose() * dC[k];  // skew-symmetric (exactly, up to rounding)
      const M3<S> Wskew = S(0.5) * (W - W.transpose());
      out.Jw[b].col(k) = axial<S>(Wskew);
    }
    out.Jw0[b] = C * out.Jw[b];
  }
  for (int b = 0; b < kNumMassive; ++b) {
    out.pose.p[b] = value3(pa.p[b]);
    out.Jv[b] = jac3(pa.p[b]);
  }
  for (int k = 0; k < 4; ++k) {
    out.pose.fin[k] = value3(pa.fin[k]);
    out.pose.n_fin[k] = value3(pa.n_fin[k]);
    out.Jfin[k] = jac3(pa.fin[k]);
  }
  return out;
}

template <class S, class P> std::array<S, kNumMassive> masses(const P& m) {
  return {S(m.m1()), S(m.m2()), S(m.m3()), S(m.m4())};
}
/// Principal inertia of each massive body in its own body-fixed frame (B3, B4 spinning).
template <class S, class P> std::array<M3<S>, kNumMassive> inertias(const P& m) {
  std::array<M3<S>, kNumMassive> J;
  J[kB1] = V3<S>(S(m.J11()), S(m.J12()), S(m.J13())).asDiagonal();
  J[kB2] = V3<S>(S(m.J21()), S(m.J22()), S(m.J23())).asDiagonal();
  J[kB3] = V3<S>(S(m.J31()), S(m.J32()), S(m.J33())).asDiagonal();
  J[kB4] = V3<S>(S(m.J41()), S(m.J42()), S(m.J43())).asDiagonal();
  return J;
}

/// M(q) = sum_b m_b Jv_b^T Jv_b + Jw_b^T J_b Jw_b (T = 1/2 qd^T M qd).
template <class S, class P> M10<S> massMatrix(const P& m, const Kinematics<S>& K) {
  const auto mass = ref::masses<S>(m);
  const auto J = ref::inertias<S>(m);
  M10<S> M = M10<S>::Zero();
  for (int b = 0; b < kNumMassive; ++b)
    M += mass[b] * K.Jv[b].transpose() * K.Jv[b] + K.Jw[b].transpose() * J[b] * K.Jw[b];
  return M;
}

/// dM/dq_k for k = 0..9, exact: the whole mass matrix evaluated with an AutoDiff scalar on q
/// (nested over the AutoDiff of the kinematics).
template <class P> std::array<M10d, kN> massMatrixGradient(const P& m, const V10d& q) {
  using O = Eigen::AutoDiffScalar<V10d>;
  V10<O> qo;
  for (int i = 0; i < kN; ++i) qo(i) = O(q(i), V10d::Unit(i));
  const Kinematics<O> K = ref::kinematics<O>(m, qo);
  const M10<O> Mo = ref::massMatrix<O>(m, K);
  std::array<M10d, kN> dM;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k) dM[k](i, j) = Mo(i, j).derivatives()(k);
  return dM;
}

/// Velocity terms of Lagrange's equations, c = Mdot qd - dT/dq:
///   c_i = sum_jk dM_ij/dq_k qd_j qd_k - 1/2 sum_jl dM_jl/dq_i qd_j qd_l.
inline V10d velocityTerms(const std::array<M10d, kN>& dM, const V10d& qd) {
  V10d c = V10d::Zero();
  for (int k = 0; k < kN; ++k) c += qd(k) * (dM[k] * qd);
  for (int i = 0; i < kN; ++i) c(i) -= 0.5 * qd.dot(dM[i] * qd);
  return c;
}

/// dV/dq with V = sum_b m_b g z_b (gravity -g u3^(0)).
template <class P> V10d gravityGradient(const P& m, const Kinematics<double>& K) {
  const auto mass = ref::masses<double>(m);
  V10d gq = V10d::Zero();
  for (int b = 0; b < kNumMassive; ++b) gq += mass[b] * m.g() * K.Jv[b].row(2).transpose();
  return gq;
}

/// Generalized forces of the four internal torques, from their virtual power. Each is a pair of
/// equal and opposite moments on two neighbouring bodies, so it does work on their relative rate:
///   T1c3 u3^(1) . (w_c - w_1),  Tc22 u2^(2) . (w_2 - w_c),  T233 u3^(2) . (w_3 - w_2),
///   T243 u3^(2) . (w_4 - w_2).
inline V10d actuationForces(const Kinematics<double>& K, const V4d& tau) {
  const V3d u13 = K.pose.C[kB1].col(2);
  const V3d u22 = K.pose.C[kB2].col(1);
  const V3d u23 = K.pose.C[kB2].col(2);
  V10d Q = tau(0) * ((K.Jw0[kBc] - K.Jw0[kB1]).transpose() * u13) +
           tau(1) * ((K.Jw0[kB2] - K.Jw0[kBc]).transpose() * u22) +
           tau(2) * ((K.Jw0[kB3] - K.Jw0[kB2]).transpose() * u23) +
           tau(3) * ((K.Jw0[kB4] - K.Jw0[kB2]).transpose() * u23);
  return Q;
}

/// Lift magnitude F_L(w) = pF2 w^2 + pF1 |w|, Eq. (3.48).
template <class P> double liftMagnitude(const P& m, double w) {
  return m.pF2() * w * w + m.pF1() * std::abs(w);
}
/// Drag-moment magnitude M_D(|w|): low-speed fit up to omega_switch, high-speed fit above.
template <class P> double dragMagnitude(const P& m, double w) {
  const double a = std::abs(w);
  if (a <= m.omega_switch()) return m.pM2() * a * a + m.pM1() * a;
  return m.pM2h() * a * a + m.pM1h() * a + m.pM0h();
}

/// Generalized forces of the external loads, Q_k = sum F . dr/dq_k + M . dw/dqd_k (virtual
/// power). `O` has the fields lift, drag_moment, downwash, damping, translational_drag.
template <class P, class O>
V10d loadForces(const P& m, const Kinematics<double>& K, const V10d& qd, const O& opts) {
  const double kPi = 3.14159265358979323846;
  V10d Q = V10d::Zero();
  const V3d u11 = K.pose.C[kB1].col(0), u12 = K.pose.C[kB1].col(1);
  const V3d u23 = K.pose.C[kB2].col(2);
  const double w3 = qd(iTheta3), w4 = qd(iTheta4);
  const double FL3 = ref::liftMagnitude(m, w3), FL4 = ref::liftMagnitude(m, w4);
  auto sgn = [](double x) { return double((x > 0) - (x < 0)); };
  if (opts.lift) {
    Q += K.Jv[kB3].transpose() * (FL3 * u23);  // at P1 = C3
    Q += K.Jv[kB4].transpose() * (FL4 * u23);  // at P2 = C4
  }
  if (opts.drag_moment) {
    Q += K.Jw0[kB3].transpose() * (-sgn(w3) * ref::dragMagnitude(m, w3) * u23);
    Q += K.Jw0[kB4].transpose() * (-sgn(w4) * ref::dragMagnitude(m, w4) * u23);
  }
  if (opts.downwash) {
    const double hz = m.h1() / 2 + m.h0() + m.l0() + (m.tp() + m.hf()) / 2;
    const double f_dw = 50.0 * m.CD() * m.lf() * m.hf() * (FL3 + FL4) / (kPi * hz * hz);
    const V3d n_dw = -u23;
    for (int k = 0; k < 4; ++k) {
      const double d = n_dw.dot(K.pose.n_fin[k]);
      if (d < 0) Q += K.Jfin[k].transpose() * (f_dw * d * K.pose.n_fin[k]);
    }
  }
  if (opts.damping) {
    const V3d M1d = -m.Kd() * (qd(iRoll) * u11 + qd(iPitch) * u12);
    Q += K.Jw0[kB1].transpose() * M1d;
  }
  if (opts.translational_drag) {
    const V3d v = K.Jv[kB1] * qd;
    Q += K.Jv[kB1].transpose() * (-m.cDrag() * v.norm() * v);
  }
  return Q;
}

/// Lagrange's equations M qdd = tau_q - c - dV/dq + Q_loads, solved for qdd.
template <class P, class O>
V10d forwardDynamicsLagrange(const P& m, const V10d& q, const V10d& qd, const V4d& tau,
                             const O& opts) {
  const Kinematics<double> K = ref::kinematics<double>(m, q);
  const M10d M = ref::massMatrix<double>(m, K);
  const V10d c = ref::velocityTerms(ref::massMatrixGradient(m, q), qd);
  const V10d rhs = ref::actuationForces(K, tau) - c - ref::gravityGradient(m, K) +
                   ref::loadForces(m, K, qd, opts);
  return M.ldlt().solve(rhs);
}

/// Mechanical energy T + V = sum_b 1/2 m |v|^2 + 1/2 w^T J w + m g z.
template <class P> double energy(const P& m, const V10d& q, const V10d& qd) {
  const Kinematics<double> K = ref::kinematics<double>(m, q);
  const auto mass = ref::masses<double>(m);
  const auto J = ref::inertias<double>(m);
  double E = 0;
  for (int b = 0; b < kNumMassive; ++b) {
    const V3d v = K.Jv[b] * qd, w = K.Jw[b] * qd;
    E += 0.5 * mass[b] * v.squaredNorm() + 0.5 * w.dot(J[b] * w) + mass[b] * m.g() * K.pose.p[b](2);
  }
  return E;
}

/// Linear momentum and angular momentum about the system mass centre, both in F0.
struct Momenta {
  V3d linear;
  V3d angular;
  double mass;            // total mass
  V3d centre;             // system mass centre
  double linear_scale;    // sum_b |m_b v_b|: the size of the terms that cancel in `linear`
  double angular_scale;   // sum_b |m_b r_b x v_b| + |C_b J_b w_b|: the same for `angular`
};
template <class P> Momenta momenta(const P& m, const V10d& q, const V10d& qd) {
  const Kinematics<double> K = ref::kinematics<double>(m, q);
  const auto mass = ref::masses<double>(m);
  const auto J = ref::inertias<double>(m);
  Momenta out;
  out.mass = 0;
  out.centre.setZero();
  out.linear.setZero();
  out.linear_scale = 0;
  out.angular_scale = 0;
  for (int b = 0; b < kNumMassive; ++b) {
    out.mass += mass[b];
    out.centre += mass[b] * K.pose.p[b];
    out.linear += mass[b] * (K.Jv[b] * qd);
    out.linear_scale += mass[b] * (K.Jv[b] * qd).norm();
  }
  out.centre /= out.mass;
  const V3d vc = out.linear / out.mass;
  out.angular.setZero();
  for (int b = 0; b < kNumMassive; ++b) {
    const V3d r = K.pose.p[b] - out.centre, v = K.Jv[b] * qd - vc;
    const V3d orbital = mass[b] * r.cross(v);
    const V3d spin = K.pose.C[b] * (J[b] * (K.Jw[b] * qd));
    out.angular += orbital + spin;
    out.angular_scale += orbital.norm() + spin.norm();
  }
  return out;
}

}  // namespace ref
