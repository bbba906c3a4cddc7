/// \file aerodynamics.hpp
/// \brief The external loads of Sections 3.3 and 4.2, each switchable on its own:
///        lift (3.47)-(3.50), drag moment (3.51)-(3.55), downwash on the fins (3.28)-(3.46),
///        rotational damping (4.23) and translational drag (4.24). Gravity and actuation are
///        not loads here: they are always on and enter the Newton-Euler equations directly.
#pragma once

#include <array>

#include "acuav/kinematics/influence_coefficients.hpp"
#include "acuav/math/scalar.hpp"

namespace acuav {

/// The resultant external loads (without gravity) on each body, at its mass centre and in its
/// resolution frame (B1 in F1, B2..B4 in F2). Filled by computeLoads().
template <typename S>
struct LoadsTpl {
  std::array<Vec3<S>, 4> force;   ///< resultant force on B_k (at C_k)
  std::array<Vec3<S>, 4> moment;  ///< resultant moment on B_k about C_k
  S lift3, lift4;                 ///< F_L3, F_L4 magnitudes [N], Eq. (3.47) (0 when lift is off)
  S drag3, drag4;                 ///< M_D3, M_D4 magnitudes [N m], Eqs. (3.51)-(3.52)
  S f_dw;                         ///< downwash force magnitude [N], Eq. (3.33)
};

/// Lift magnitude of one propeller, Eq. (3.47): pF2 w^2 + pF1 |w|. (SV: the scalar of the
/// speed, which may carry derivatives that the parameters' SP does not; computeLoadsFrom().)
template <typename SP, typename SV> SV liftMagnitude(const ModelTpl<SP>& m, const SV& w) {
  using std::abs;
  return m.pF2() * w * w + m.pF1() * abs(w);
}

/// Drag moment magnitude, Eqs. (3.51)-(3.52): the low-speed fit up to omega_switch, the
/// high-speed fit above (docs/model.md, "Readings of the loads": continuous and positive at the upper crossing).
template <typename SP, typename SV> SV dragMagnitude(const ModelTpl<SP>& m, const SV& w) {
  using std::abs;
  const SV a = abs(w);
  if (detail::value(a) <= detail::value(m.omega_switch())) return m.pM2() * a * a + m.pM1() * a;
  return m.pM2h() * a * a + m.pM1h() * a + m.pM0h();
}

/// sgn(w) of Eq. (3.54), evaluated on the value so that autodiff sees a constant.
template <typename S> S signOf(const S& w) {
  const double v = detail::value(w);
  return S(v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
}

/// Distance h_z from mid-rotor to the fin centres, Eq. (3.32).
template <typename S> S downwashDistance(const ModelTpl<S>& m) {
  return m.h1() / S(2) + m.h0() + m.l0() + (m.tp() + m.hf()) / S(2);
}

/// computeLoads() from the two kinematic quantities it reads, C12 and the velocity v1 of C1, in
/// the scalar SV of the velocities (SV = SP, or a dual number over SP = double for derivatives
/// along velocities at a fixed q: control/extended_control_matrices.hpp).
template <typename SP, typename SV>
void computeLoadsFrom(const ModelTpl<SP>& m, const VecQ<SV>& qd, const Mat3<SP>& C12,
                      const Vec3<SV>& v1, LoadsTpl<SV>& L) {
  const LoadOptions& opt = m.loads();
  using std::sqrt;
  using S = SV;
  const S zero(0);
  for (int b = 0; b < 4; ++b) {
    L.force[b].setZero();
    L.moment[b].setZero();
  }
  const S &w3 = qd[kTheta3], &w4 = qd[kTheta4];
  L.lift3 = opt.lift ? liftMagnitude(m, w3) : zero;
  L.lift4 = opt.lift ? liftMagnitude(m, w4) : zero;
  L.drag3 = opt.drag_moment ? dragMagnitude(m, w3) : zero;
  L.drag4 = opt.drag_moment ? dragMagnitude(m, w4) : zero;
  L.f_dw = zero;

  // Lift along +u3^(2) at P1, P2 (Eq. 3.50); drag moment -sgn(w) M_D u3^(2) (Eq. 3.55).
  L.force[kB3][2] = L.lift3;
  L.force[kB4][2] = L.lift4;
  L.moment[kB3][2] = -signOf(w3) * L.drag3;
  L.moment[kB4][2] = -signOf(w4) * L.drag4;

  // Downwash on the four fins of B1, in F1 (Eqs. 3.33-3.46 with errata 3 and 12).
  if (opt.downwash) {
    // The thrust T_r is the lift of Eq. (3.34), whether or not the lift load itself is on.
    const S thrust = liftMagnitude(m, w3) + liftMagnitude(m, w4);
    const SP hz = downwashDistance(m);
    const SP pi = SP(kPi);
    L.f_dw = SP(50) * m.CD() * m.lf() * m.hf() * thrust / (pi * hz * hz);
    const Vec3<SP> n_dw = -C12.col(2);  // -u3^(2) in F1, Eq. (3.37)
    const SP depth = -(m.c1() + (m.tp() + m.hf()) / SP(2));
    // Fins n_fk = Rz((k-1) pi/2) u1^(1) = +u1, +u2, -u1, -u2 (Eqs. 3.35, 3.38); only a fin that
    // faces the flow (p_k = n_dw . n_fk < 0) is loaded, F_k = f_dw p_k n_fk at
    // r_k = depth u3 + b0 n_fk (Eqs. 3.39, 3.42, 3.44, 3.45). The two fins of an opposite pair
    // (n, -n) have p = +-(n_dw . n), so exactly one of them counts and their sum is
    //   F = f_dw (min(p, 0) - min(-p, 0)) n = f_dw p n,   M = (depth u3) x F
    // (the b0 n x n terms vanish). The pair form is the same load without the branch: smooth
    // at zero tilt, where the per-fin test p < 0 would drop every fin and, with it, the
    // derivative of the load for autodiff (docs/model.md, downwash).
    for (int axis = 0; axis < 2; ++axis) {
      Vec3<S> F = Vec3<S>::Zero();
      F[axis] = L.f_dw * n_dw[axis];  // f_dw (n_dw . u_axis) u_axis
      const Vec3<SP> r(SP(0), SP(0), depth);
      L.force[kB1] += F;
      L.moment[kB1] += r.cross(F);
    }
  }
  // Passive damping of roll and pitch, Eq. (4.23).
  if (opt.damping) {
    L.moment[kB1][0] -= m.Kd() * qd[kRoll];
    L.moment[kB1][1] -= m.Kd() * qd[kPitch];
  }
  // Translational drag -cDrag |v| v on the world velocity of C1, applied at C1 (Eq. 4.24).
  if (opt.translational_drag) {
    const Vec3<S>& v = v1;
    const S n2 = v.squaredNorm();
    if (detail::value(n2) > 0.0) L.force[kB1] -= m.cDrag() * sqrt(n2) * v;
  }
}

/// Computes the aerodynamic loads that the model switches on (ModelTpl::loads()) for the
/// current kinematics.
/// \param[in] qd generalized velocities (rotor speeds theta3d, theta4d; Euler rates for damping)
template <typename S>
void computeLoads(const ModelTpl<S>& m, const VecQ<S>& qd, const KinematicsTpl<S>& k, LoadsTpl<S>& L) {
  computeLoadsFrom(m, qd, k.C12, k.v[kB1], L);
}

}  // namespace acuav
