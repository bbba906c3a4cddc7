/// \file pid.hpp
/// \brief Gains of the loops of Section 6.3 (Eqs. 6.3-6.5) and the pole placement behind them:
///        the roots of the error polynomials s^2 + Kd s + Kp (PD, Eq. 4.16 for the yaw) and
///        s^3 + Kd s^2 + Kp s + Ki (PID with qdd = u, erratum 6; its roots: pid_poles.hpp).
///        Needs Eigen only.
///
/// The laws themselves are stateless: every "integral" the thesis' loops need is a coordinate
/// error that the state already holds (docs/control.md, "No integrator states"), so the
/// controllers of computed_torque.hpp are pure functions of (t, q, qd).
#pragma once

#include <Eigen/Core>

#include <complex>

namespace acuav {

/// PD gains of e'' + Kd e' + Kp e = 0.
struct PdGains {
  double kp = 0;  ///< on the error
  double kd = 0;  ///< on its rate
};

/// PID gains in the thesis' sense (Eq. 4.15): u = r'' + Kd e' + Kp e + Ki int(e).
struct PidGains {
  double kp = 0;
  double ki = 0;
  double kd = 0;
};

/// Eq. (6.3): altitude. The error polynomial s^3 + Kd s^2 + Kp s + Ki has roots about
/// -37.0 (double) and -24.4 (erratum 6).
inline PidGains thesisAltitudeGains() { return {3178.4268, 33457.1247, 98.4643}; }
/// Eq. (6.4): yaw. s^2 + Kd s + Kp has the double root -5.88 (Kp = (Kd/2)^2).
inline PdGains thesisYawGains() { return {34.6021, 11.7647}; }
/// Eq. (6.5), outer loop: PID on the x-velocity error, output the tilt reference phi2* [rad].
inline PidGains thesisVelocityGains() { return {1.5, 0.1, 0.2}; }
/// Eq. (6.5), inner loop: PD on phi2 (K_p,phi2 = 200, K_p,phi2_dot = 50).
inline PdGains thesisTiltGains() { return {200.0, 50.0}; }

/// Roots of s^2 + Kd s + Kp.
inline Eigen::Vector2cd pdPoles(const PdGains& g) {
  const std::complex<double> d = std::sqrt(std::complex<double>(g.kd * g.kd - 4 * g.kp, 0));
  return {(-g.kd + d) / 2.0, (-g.kd - d) / 2.0};
}

}  // namespace acuav
