/// \file trim.hpp
/// \brief Hover trim, Section 6.2: rotor speeds and torques with qdd = 0 at rest (Eqs. 6.1-6.2).
#pragma once

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "acuav/dynamics/direct_dynamics.hpp"

namespace acuav {

/// Hover trim: omega3 = -omega4 (lower rotor negative), T233 = -T243.
struct HoverTrim {
  double omega3, omega4;  ///< rotor speeds theta3d, theta4d [rad/s]
  double T233, T243;      ///< rotor torques [N m]
  double residual;        ///< max |qdd| at the trim [SI]
  int iterations;         ///< Newton iterations used
};

/// The state (q, qd) of hover at the origin for a given trim.
inline void hoverState(const HoverTrim& t, VecQ<double>& q, VecQ<double>& qd) {
  q.setZero();
  qd.setZero();
  qd[kTheta3] = t.omega3;
  qd[kTheta4] = t.omega4;
}

/// Solves z_dd = 0 and theta4_dd = 0 at rest for (omega, T) with omega3 = -omega, omega4 = omega,
/// T233 = -T, T243 = T, by Newton's method on the direct dynamics (central differences). The
/// symmetric ansatz makes every other qdd vanish at zero tilt; the residual reports max |qdd|.
/// The loads are the model's (ModelTpl::loads()); lift must be on.
/// \throws InvalidInputError naming 'g' when g = 0 (no
///         hover without gravity), or 'pF2' when the lift fit gives no thrust (pF2 <= 0) or
///         m g / (2 pF2) overflows; Error (kNoConvergence) if it does not converge (e.g. the lift
///         cannot carry the weight).
inline HoverTrim hoverTrim(const Model& model) {
  using std::sqrt;
  const LoadOptions& opt = model.loads();
  if (!opt.lift) throw InvalidInputError("hoverTrim: lift is switched off; there is no hover");
  std::ostringstream os;
  os.precision(17);
  if (!(model.g() > 0)) {  // the lift balances m g: with g = 0 the rotors stand still, no hover
    os << "hoverTrim: parameter 'g' = " << model.g() << ": no hover trim exists without gravity "
       << "(expected g > 0: the trim balances the weight m g with the lift)";
    throw InvalidInputError(os.str());
  }
  // The weight m g is finite (validated), so omega^2 = m g / (2 pF2) fails only through pF2.
  const double omega2 = model.totalMass() * model.g() / (2 * model.pF2());
  if (!(omega2 >= 0) || !std::isfinite(omega2)) {
    os << "hoverTrim: parameter 'pF2' = " << model.pF2() << " gives no lift that can carry the weight ";
    if (model.pF2() > 0)
      os << "(the first guess omega^2 = m g / (2 pF2) overflows; expected a larger pF2)";
    else
      os << "(expected pF2 > 0 with g = " << model.g() << ")";
    throw InvalidInputError(os.str());
  }
  Data data;
  auto residual = [&](const Eigen::Vector2d& x, VecQ<double>* qdd_out) {
    HoverTrim t{-x[0], x[0], -x[1], x[1], 0, 0};
    VecQ<double> q, qd;
    hoverState(t, q, qd);
    const VecTau<double> Q(0, 0, t.T233, t.T243);
    const auto res = forwardDynamics(model, data, q, qd, Q);
    if (qdd_out) *qdd_out = res.qdd;
    return Eigen::Vector2d(res.qdd[kZ], res.qdd[kTheta4]);
  };
  // Initial guess: the weight shared by two rotors, and the drag at that speed.
  Eigen::Vector2d x(sqrt(omega2), 0.0);
  x[1] = opt.drag_moment ? dragMagnitude(model, x[0]) : 0.0;
  HoverTrim out{};
  for (int it = 1; it <= 50; ++it) {
    const Eigen::Vector2d r = residual(x, nullptr);
    Eigen::Matrix2d Jac;
    const Eigen::Vector2d step(1e-6 * std::max(1.0, x[0]), 1e-6 * std::max(1e-3, std::abs(x[1])));
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d xp = x, xm = x;
      xp[j] += step[j];
      xm[j] -= step[j];
      Jac.col(j) = (residual(xp, nullptr) - residual(xm, nullptr)) / (2 * step[j]);
    }
    const Eigen::Vector2d dx = Jac.fullPivLu().solve(-r);
    x += dx;
    if (!x.allFinite() || !(std::abs(x[0]) < 1e6)) break;  // diverging: no hover speed
    if (std::abs(dx[0]) < 1e-12 * std::abs(x[0]) && std::abs(dx[1]) <= 1e-12 * std::max(1e-3, std::abs(x[1]))) {
      VecQ<double> qdd;
      residual(x, &qdd);
      out = {-x[0], x[0], -x[1], x[1], qdd.cwiseAbs().maxCoeff(), it};
      return out;
    }
  }
  throw Error(ErrorReason::kNoConvergence,
      "hoverTrim: Newton's method did not converge in 50 iterations (does the lift pF2 w^2 + pF1 w "
      "reach m g / 2?)");
}

}  // namespace acuav
