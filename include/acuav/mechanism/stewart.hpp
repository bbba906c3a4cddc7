/// \file stewart.hpp
/// \brief The 3-DoF Stewart (parallel) mechanism of Chapter 5 that realises the tilt C12 of the
///        universal joint: inverse kinematics (5.36)-(5.40), leg velocities, leg forces
///        (5.47)-(5.52), the moment M1c from the actuation torques (5.28)-(5.31) or from the
///        reactions R of the core, and forward kinematics by Gauss-Newton.
///
/// Geometry (docs/stewart.md has the figure). In F1, with B the origin and k = 1, 2, 3 (code index
/// k = 0, 1, 2), the leg angles are a_k = 0, +gamma, -gamma and
///   D_k = B + b0 m_k,          m_k = Rz(a_k) u1                      (base joints, fixed in F1)
///   Q   = B + l0 u3^(1)                                              (centre spherical joint)
///   E_k = Q + d0 n_k,          n_k = C12 Rz(phi3'' + a_k) u1         (platform joints, fixed in F2)
///   lambda_k = E_k - D_k = s_k mu_k                                  (loop closure, Eq. 5.34)
/// with C12 = Rz(phi3) Ry(phi2) (Eq. 5.1). Eq. (5.34) prints s1 for all three legs (erratum 9).
///
/// Sign convention of the leg forces: f_k is the force the k-th leg exerts on the platform at E_k
/// along +mu_k (from D_k to E_k), so f_k > 0 pushes the platform away from the base (leg in
/// compression) and f_k sdot_k is the power the k-th actuator delivers. The moment about Q of the
/// leg forces is M1c, the moment that B1 applies on the cross-link Bc in the serial model
/// (= Mc2, because Bc is massless): d0 sum_k f_k n_k x mu_k = M1c (Eq. 5.46). Hence the virtual
/// power identity sum_k f_k sdot_k = M1c . omega_{2/1}.
///
/// Depends on math/, fwd.hpp and state.hpp only; GeometryTpl::fromModel() needs acuav/model.hpp
/// included by the caller. Tests: tests/test_stewart.cpp; background: docs/stewart.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "acuav/fwd.hpp"
#include "acuav/math/rotation.hpp"
#include "acuav/math/scalar.hpp"
#include "acuav/state.hpp"

namespace acuav {
namespace stewart {

template <typename S> using Vec2 = Eigen::Matrix<S, 2, 1>;
template <typename S> using Mat32 = Eigen::Matrix<S, 3, 2>;

/// Default bound on cond(H) above which legForces() reports a singular pose (docs/stewart.md).
constexpr double kDefaultMaxCondition = 1e6;
/// Default bound on |sin(phi2)| below which m1cFromActuation() reports a singular pose.
constexpr double kDefaultMinSinPhi2 = 1e-6;

namespace detail {
using acuav::detail::value;

/// The shortest of 15 or 17 significant digits that reads back to the same double.
inline std::string fmt(double v) {
  for (int digits : {15, 17}) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    if (digits == 17 || std::strtod(os.str().c_str(), nullptr) == v) return os.str();
  }
  return {};
}

/// acuav::detail::requireFinite() with the "Stewart: " prefix of this file's messages.
template <typename T> void requireFinite(const T& v, const char* what) {
  acuav::detail::requireFinite(v, std::string("Stewart: ") + what);
}

/// Smallest singular value of a 3 x 2 matrix, from the 2 x 2 Gram matrix in closed form.
template <typename S> double minSingularValue(const Mat32<S>& J) {
  const Eigen::Matrix<double, 3, 2> Jd = J.unaryExpr([](const S& v) { return value(v); });
  const Eigen::Matrix2d G = Jd.transpose() * Jd;
  const double half_tr = 0.5 * (G(0, 0) + G(1, 1));
  const double det = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
  const double lmax = half_tr + std::sqrt(std::max(0.0, half_tr * half_tr - det));
  return lmax > 0 ? std::sqrt(std::max(0.0, det / lmax)) : 0.0;
}

inline std::string pose(double phi2, double phi3, double phi3pp) {
  return "phi2 = " + fmt(phi2) + " rad, phi3 = " + fmt(phi3) + " rad (phi3'' = " + fmt(phi3pp) +
         " rad)";
}
}  // namespace detail

/// The geometry of the mechanism: b0, d0, l0 (Table 6.1), leg spacing gamma and platform offset
/// phi3'' (Eqs. 5.36-5.38). Defaults are the thesis values.
template <typename S>
struct GeometryTpl {
  S b0 = S(0.11);                    ///< radius of the base joints D_k about B [m]
  S d0 = S(0.075);                   ///< radius of the platform joints E_k about Q [m]
  S l0 = S(0.12);                    ///< B -> Q along u3^(1) [m]
  S gamma = S(2.0943951023931953);   ///< angle of legs 2 and 3 from leg 1 [rad] (2 pi / 3)
  S phi3pp = S(0);                   ///< platform offset phi3'' of the E_k against the D_k [rad]

  /// The geometry of a model (keys b0, d0, l0, gamma, phi3pp of the parameter file).
  /// Requires acuav/model.hpp. Validates the result.
  template <typename ModelT = ModelTpl<S>>
  static GeometryTpl fromModel(const ModelT& m) {
    GeometryTpl g;
    g.b0 = m.b0();
    g.d0 = m.d0();
    g.l0 = m.l0();
    g.gamma = m.gamma();
    g.phi3pp = m.phi3pp();
    g.validate();
    return g;
  }

  /// \throws InvalidParameterError naming the key unless b0, d0, l0 > 0 and finite,
  ///         0 < gamma < pi and phi3'' finite.
  void validate() const {
    auto fail = [](const char* key, const char* expected, double got) {
      throw InvalidParameterError(std::string("parameter '") + key + "': expected " + expected +
                                  ", got " + detail::fmt(got));
    };
    const double pi = kPi;
    for (auto [key, v] : {std::pair<const char*, double>{"b0", detail::value(b0)},
                          {"d0", detail::value(d0)}, {"l0", detail::value(l0)}})
      if (!std::isfinite(v) || !(v > 0)) fail(key, "a positive finite length", v);
    const double gm = detail::value(gamma);
    if (!std::isfinite(gm) || !(gm > 0) || !(gm < pi)) fail("gamma", "an angle in (0, pi)", gm);
    if (!std::isfinite(detail::value(phi3pp))) fail("phi3pp", "a finite angle", detail::value(phi3pp));
  }

  /// Leg angle a_k of leg k (0-based): 0, +gamma, -gamma.
  S legAngle(int k) const { return k == 0 ? S(0) : (k == 1 ? gamma : S(-gamma)); }

  /// m_k in F1: direction of D_k from B (Eqs. 5.36-5.38, right-hand side).
  Vec3<S> baseDirection(int k) const {
    using std::cos;
    using std::sin;
    const S a = legAngle(k);
    return Vec3<S>(cos(a), sin(a), S(0));
  }

  /// n_k in F2: direction of E_k from Q, Rz(phi3'' + a_k) u1.
  Vec3<S> platformDirection(int k) const {
    using std::cos;
    using std::sin;
    const S a = phi3pp + legAngle(k);
    return Vec3<S>(cos(a), sin(a), S(0));
  }

  /// The reachable range of a leg length for any platform orientation:
  /// [sqrt(l0^2 + b0^2) - d0, sqrt(l0^2 + b0^2) + d0].
  Vec2<S> lengthRange() const {
    using std::sqrt;
    const S r = sqrt(l0 * l0 + b0 * b0);
    return Vec2<S>(r - d0, r + d0);
  }

  template <typename T> GeometryTpl<T> cast() const {
    GeometryTpl<T> g;
    g.b0 = T(b0);
    g.d0 = T(d0);
    g.l0 = T(l0);
    g.gamma = T(gamma);
    g.phi3pp = T(phi3pp);
    return g;
  }
};
using Geometry = GeometryTpl<double>;

/// Everything the inverse kinematics gives for one tilt; all vectors resolved in F1, one leg per
/// column (column k = leg k + 1).
template <typename S>
struct LegsTpl {
  S phi2 = S(0), phi3 = S(0);  ///< the tilt these legs belong to
  Mat3<S> C12;                 ///< Rz(phi3) Ry(phi2), Eq. (5.1)
  Mat3<S> m;                   ///< m_k (unit): D_k = B + b0 m_k
  Mat3<S> n;                   ///< n_k = C12 n_k^(2) (unit): E_k = Q + d0 n_k
  Mat3<S> lambda;              ///< lambda_k = E_k - D_k, Eqs. (5.36)-(5.38)
  Vec3<S> s;                   ///< leg lengths s_k = |lambda_k|, Eq. (5.39)
  Mat3<S> mu;                  ///< leg unit vectors mu_k = lambda_k / s_k, Eq. (5.40)
  Mat3<S> H;                   ///< H = [eta_1 eta_2 eta_3], eta_k = n_k x mu_k, Eqs. (5.48)-(5.51)
};
using Legs = LegsTpl<double>;

/// Inverse kinematics, Eqs. (5.36)-(5.40): legs for the tilt (phi2, phi3).
/// \throws InvalidInputError on a non-finite angle;
///         SingularConfigurationError if a leg length vanishes (E_k = D_k).
template <typename S>
LegsTpl<S> computeLegs(const GeometryTpl<S>& g, const S& phi2, const S& phi3) {
  using std::sqrt;
  detail::requireFinite(phi2, "phi2");
  detail::requireFinite(phi3, "phi3");
  LegsTpl<S> L;
  L.phi2 = phi2;
  L.phi3 = phi3;
  L.C12 = rotationZY(phi2, phi3);
  const Vec3<S> u3(S(0), S(0), S(1));
  for (int k = 0; k < 3; ++k) {
    L.m.col(k) = g.baseDirection(k);
    L.n.col(k) = L.C12 * g.platformDirection(k);
    L.lambda.col(k) = g.l0 * u3 + g.d0 * L.n.col(k) - g.b0 * L.m.col(k);
    L.s(k) = sqrt(L.lambda.col(k).squaredNorm());
    if (!(detail::value(L.s(k)) > 1e-12 * detail::value(g.l0)))
      throw SingularConfigurationError("Stewart: leg " + std::to_string(k + 1) +
                                       " has zero length at " +
                                       detail::pose(detail::value(phi2), detail::value(phi3),
                                                    detail::value(g.phi3pp)));
    L.mu.col(k) = L.lambda.col(k) / L.s(k);
    L.H.col(k) = L.n.col(k).cross(L.mu.col(k));
  }
  return L;
}

/// omega_{2/1} resolved in F1 for the tilt rates: phi2dot Rz(phi3) u2 + phi3dot u3
/// (from dC12/dt C12^T = ssm(omega)).
template <typename S>
Vec3<S> platformAngularVelocity(const S& /*phi2*/, const S& phi3, const S& phi2dot, const S& phi3dot) {
  using std::cos;
  using std::sin;
  return Vec3<S>(-sin(phi3) * phi2dot, cos(phi3) * phi2dot, phi3dot);
}

/// The matrix W(phi3) with omega_{2/1}^(1) = W [phi2dot, phi3dot]^T.
template <typename S> Mat32<S> tiltRateMatrix(const S& phi3) {
  using std::cos;
  using std::sin;
  Mat32<S> W;
  W << -sin(phi3), S(0), cos(phi3), S(0), S(0), S(1);
  return W;
}

/// Analytic Jacobian ds/d(phi2, phi3) (3 x 2). From sdot_k = mu_k . (omega x d0 n_k)
/// = d0 eta_k . omega: J = d0 H^T W(phi3).
template <typename S> Mat32<S> legJacobian(const GeometryTpl<S>& g, const LegsTpl<S>& L) {
  return g.d0 * L.H.transpose() * tiltRateMatrix(L.phi3);
}

template <typename S> Mat32<S> legJacobian(const GeometryTpl<S>& g, const S& phi2, const S& phi3) {
  return legJacobian(g, computeLegs(g, phi2, phi3));
}

/// Leg velocities sdot_k for the tilt rates (phi2dot, phi3dot), from the analytic Jacobian.
template <typename S>
Vec3<S> legVelocities(const GeometryTpl<S>& g, const S& phi2, const S& phi3, const S& phi2dot,
                      const S& phi3dot) {
  detail::requireFinite(phi2dot, "phi2dot");
  detail::requireFinite(phi3dot, "phi3dot");
  return legJacobian(g, phi2, phi3) * Vec2<S>(phi2dot, phi3dot);
}

/// 2-norm condition number sigma_max / sigma_min of H (infinity if H is exactly singular).
template <typename S> double conditionNumber(const Mat3<S>& H) {
  const Eigen::Matrix3d Hd = H.unaryExpr([](const S& x) { return detail::value(x); });
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(Hd).singularValues();
  if (!(sv(2) > 0)) return std::numeric_limits<double>::infinity();
  return sv(0) / sv(2);
}

/// Options of legForces().
struct ForceOptions {
  double max_condition = kDefaultMaxCondition;  ///< cond(H) above this is a singular pose
};

/// Leg forces f = H^-1 M1c / d0, Eqs. (5.47)-(5.52).
/// \param[in] M1c (M1c1, M1c2, T1c3): the moment B1 applies on Bc, resolved in F1 [N m].
/// \return f_k along +mu_k on the platform (see the file comment for the sign) [N].
/// \throws SingularConfigurationError naming the pose and cond(H) when cond(H) > max_condition
///         (the legs cannot carry every moment there; the forces would be huge or undefined);
///         InvalidInputError on a non-finite moment.
template <typename S>
Vec3<S> legForces(const GeometryTpl<S>& g, const LegsTpl<S>& L, const Vec3<S>& M1c,
                  ForceOptions opt = {}) {
  for (int i = 0; i < 3; ++i) detail::requireFinite(M1c(i), "M1c");
  const double c = conditionNumber(L.H);
  if (!(c <= opt.max_condition))
    throw SingularConfigurationError(
        "Stewart: singular pose at " +
        detail::pose(detail::value(L.phi2), detail::value(L.phi3), detail::value(g.phi3pp)) +
        ": cond(H) = " + detail::fmt(c) + " exceeds " + detail::fmt(opt.max_condition) +
        "; the legs cannot carry every moment M1c here (see docs/stewart.md, singular set)");
  return L.H.partialPivLu().solve(M1c / g.d0);
}

template <typename S>
Vec3<S> legForces(const GeometryTpl<S>& g, const S& phi2, const S& phi3, const Vec3<S>& M1c,
                  ForceOptions opt = {}) {
  return legForces(g, computeLegs(g, phi2, phi3), M1c, opt);
}

/// M1c = (M1c1, M1c2, T1c3) in F1 from the actuation torques Q = [T1c3, Tc22, T233, T243],
/// Eqs. (5.28)-(5.31) re-derived (erratum 8: the Tc22 term of (5.30) is +Tc22 c3 s2):
///   Mc21 = [(T233 + T243) c2 - T1c3] / s2                                   (5.28)
///   M1c1 = [(T233 + T243) c3 - T1c3 c3 c2 - Tc22 s3 s2] / s2                 (5.29)
///   M1c2 = [(T233 + T243) s3 - T1c3 s3 c2 + Tc22 c3 s2] / s2                 (5.30, corrected)
///   M1c3 = T1c3                                                              (5.31)
/// Valid when Mc23 = T233 + T243 (5.19), i.e. when the platform inertia J2 is neglected.
/// \throws SingularConfigurationError when |sin(phi2)| < min_sin_phi2 (the zero-tilt pose):
///         take M1c from the reactions R there (m1cFromReactions).
template <typename S>
Vec3<S> m1cFromActuation(const S& phi2, const S& phi3, const VecTau<S>& Q,
                         double min_sin_phi2 = kDefaultMinSinPhi2) {
  using std::cos;
  using std::sin;
  detail::requireFinite(phi2, "phi2");
  detail::requireFinite(phi3, "phi3");
  for (int i = 0; i < kNQ; ++i) detail::requireFinite(Q(i), "Q");
  const S s2 = sin(phi2), c2 = cos(phi2), s3 = sin(phi3), c3 = cos(phi3);
  if (!(std::abs(detail::value(s2)) >= min_sin_phi2))
    throw SingularConfigurationError(
        "Stewart: M1c from the actuation torques (Eq. 5.28) divides by sin(phi2) = " +
        detail::fmt(detail::value(s2)) + " at phi2 = " + detail::fmt(detail::value(phi2)) +
        " rad, phi3 = " + detail::fmt(detail::value(phi3)) +
        " rad; take M1c from the reactions R (m1cFromReactions) at zero tilt");
  const S T1c3 = Q(kT1c3), Tc22 = Q(kTc22), Tp = Q(kT233) + Q(kT243);
  const S Mc21 = (Tp * c2 - T1c3) / s2;                  // (5.28)
  return Vec3<S>(c3 * c2 * Mc21 - s3 * Tc22 + c3 * s2 * Tp,  // (5.20) with Mc22 = Tc22
                 s3 * c2 * Mc21 + c3 * Tc22 + s3 * s2 * Tp,  // (5.21) with Mc22 = Tc22
                 T1c3);                                     // (5.31)
}

/// M1c = (M1c1, M1c2, T1c3) in F1 from the full solution of the core: R(kM1c1), R(kM1c2) and
/// Q(kT1c3). No singularity; equal to m1cFromActuation() when J2 = 0 (Mc23 = T233 + T243).
template <typename S> Vec3<S> m1cFromReactions(const VecR<S>& R, const VecTau<S>& Q) {
  return Vec3<S>(R(kM1c1), R(kM1c2), Q(kT1c3));
}

/// Thrown by forwardKinematics() when the lengths are not reachable by a tilt or the iteration
/// does not converge. reason() tells which: ErrorReason::kInfeasible or kNoConvergence.
class ForwardKinematicsError : public Error {
 public:
  using Reason = ErrorReason;
  ForwardKinematicsError(Reason r, const std::string& what) : Error(r, what) {}
};

/// Options of forwardKinematics().
struct ForwardOptions {
  int max_iterations = 50;             ///< Gauss-Newton iterations per start before kNoConvergence
  double feasibility_tolerance = 1e-9; ///< max |s(phi) - s| accepted at the solution [m]
  double step_tolerance = 1e-14;       ///< converged when the step is below this [rad]
  double max_step = 0.25;              ///< largest step per iteration [rad] (keeps to one branch)
  double min_singular_value = 1e-9;    ///< sigma_min(J) / d0 below this is a singular pose
  double initial_phi2 = 0.0;           ///< the first start of the iteration (default: neutral)
  double initial_phi3 = 0.0;
  /// Two solutions whose angles differ by more than this are two poses (an ambiguity) [rad].
  double ambiguity_tolerance = 1e-6;
  /// Also start on both sides of the fold phi3 = -phi3'' (and from the mirror images). false:
  /// only initial_phi2/3, which misses about half of all poses when phi3'' != 0 (a diagnostic).
  bool both_sides = true;
  /// Also singular: a solution within rounding of a double root of the lengths, the pure yaws
  /// (0, -phi3'') and (0, pi - phi3'') (with phi3'' = 0 the neutral pose). Lengths rounded by
  /// `noise` (64 eps |s|) are fitted anywhere within |delta| <= r = sqrt(noise / c) of such a
  /// root (c = b0 d0 / (2 s_bar)), where sigma_min(J) = 2 sqrt(3) c |delta| is small but not zero.
  /// A solution within this factor times r of a root, whose sigma_min is at most this factor
  /// times 2 sqrt(3 c noise), is refused (forwardKinematics()). 0: only min_singular_value
  /// decides. Must be finite and >= 0.
  double double_root_margin = 2.0;
};

/// Result of forwardKinematics().
template <typename S>
struct ForwardResultTpl {
  S phi2 = S(0), phi3 = S(0);  ///< the tilt [rad]; phi3 in (-pi, pi]
  int iterations = 0;          ///< Gauss-Newton steps of the run that found (phi2, phi3)
  double residual = 0;         ///< max_k |s_k(phi) - s_k| at the solution [m]
  /// True when a second, different tilt fits the lengths within feasibility_tolerance too: the
  /// lengths do not determine the pose (near phi2 = 0 every phi3 has its mirror image
  /// -2 phi3'' - phi3). (phi2, phi3) is the closer fit (of two fits to rounding, the one from the
  /// earlier start, initial_phi2/3 first); the other is alternative_phi2/3.
  bool ambiguous = false;
  double alternative_phi2 = std::numeric_limits<double>::quiet_NaN();  ///< only if ambiguous
  double alternative_phi3 = std::numeric_limits<double>::quiet_NaN();  ///< only if ambiguous
};
using ForwardResult = ForwardResultTpl<double>;

namespace detail {
/// phi wrapped into (-pi, pi] (value and derivatives shift by a multiple of 2 pi).
template <typename S> S wrapAngle(const S& phi) {
  const double pi = kPi;
  const double v = value(phi);
  const double w = std::remainder(v, 2 * pi);  // in [-pi, pi]
  const double shifted = (w == -pi) ? pi : w;
  return phi + S(shifted - v);
}

/// The two starts on either side of the fold phi3 = -phi3'' of the length map (docs/stewart.md,
/// "Forward kinematics"). For gamma = 2 pi / 3 the discrete Fourier coefficients of s_k^2 over the
/// legs are, with K = l0^2 + b0^2 + d0^2 and x = phi3 + phi3'',
///   mean_k s_k^2                   = K - b0 d0 (1 + cos phi2) cos x,
///   Re(e^{-i phi3''} sum_k s_k^2 e^{-i a_k}) / (3 d0) = -l0 sin phi2 + O(phi2^2),
/// so sin(phi2) follows from the first harmonic and cos x from the mean; x = +-acos(...) are the
/// two sides of the fold. For other gamma these are only starts; Gauss-Newton does the rest.
template <typename S>
void foldStarts(const GeometryTpl<S>& g, const Vec3<S>& s, double out[2][2]) {
  const double b0 = value(g.b0), d0 = value(g.d0), l0 = value(g.l0), pp = value(g.phi3pp);
  double mean = 0, re = 0;
  for (int k = 0; k < 3; ++k) {
    const double s2 = value(s(k)) * value(s(k)), a = value(g.legAngle(k));
    mean += s2 / 3;
    re += s2 * std::cos(a + pp);  // Re(e^{-i phi3''} s_k^2 e^{-i a_k})
  }
  const double sin_phi2 = std::clamp(-re / (3 * l0 * d0), -1.0, 1.0);
  const double phi2 = std::asin(sin_phi2);
  const double K = l0 * l0 + b0 * b0 + d0 * d0;
  const double cos_x = std::clamp((K - mean) / (b0 * d0 * (1 + std::cos(phi2))), -1.0, 1.0);
  const double x = std::acos(cos_x);
  out[0][0] = out[1][0] = phi2;
  out[0][1] = x - pp;
  out[1][1] = -x - pp;
}

/// One Gauss-Newton run of forwardKinematics() from x0.
template <typename S>
struct GaussNewtonRun {
  Vec2<S> x;
  LegsTpl<S> L;
  int iterations = 0;
  bool converged = false;     ///< stopped at a stationary point or with a vanishing step
  bool met_singular = false;  ///< passed a rank-deficient iterate
  double residual = 0;        ///< max_k |s_k(x) - s_k| [m]
};

template <typename S>
GaussNewtonRun<S> gaussNewton(const GeometryTpl<S>& g, const Vec3<S>& s, double phi2_0,
                              double phi3_0, const ForwardOptions& opt) {
  auto cost = [&](const LegsTpl<S>& L) { return value((L.s - s).squaredNorm()); };
  GaussNewtonRun<S> run;
  Vec2<S>& x = run.x;
  x = Vec2<S>(S(phi2_0), S(phi3_0));
  LegsTpl<S>& L = run.L;
  L = computeLegs(g, x(0), x(1));
  const double d0 = value(g.d0);
  const double sigma_singular = opt.min_singular_value * d0;
  int& it = run.iterations;
  bool& converged = run.converged;
  double last_step = std::numeric_limits<double>::infinity();
  while (it < opt.max_iterations) {
    const Vec3<S> r = L.s - s;
    const Mat32<S> J = legJacobian(g, L);
    const double sigma_min = minSingularValue(J);
    bool singular = !(sigma_min >= sigma_singular) || !(sigma_min > 0);
    Eigen::Matrix<S, 2, 2> A = J.transpose() * J;  // Gauss-Newton: 2 x 2 normal equations
    Vec2<S> dx;
    // A rank-deficient iterate (the neutral pose with phi3'' = 0) is left by a damped
    // (Levenberg-Marquardt) step; a singular solution is rejected by forwardKinematics().
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (singular) A += Eigen::Matrix<S, 2, 2>::Identity() * S(1e-4 * d0 * d0);
      dx = -A.inverse() * (J.transpose() * r);
      last_step = value(dx.template lpNorm<Eigen::Infinity>());
      if (std::isfinite(last_step) || singular) break;
      singular = true;  // A too ill-conditioned to invert: damp it
    }
    run.met_singular = run.met_singular || singular;
    if (last_step > opt.max_step) dx *= S(opt.max_step / last_step);
    ++it;
    if (singular && last_step == 0) {  // at a singular point with zero gradient
      converged = true;
      break;
    }
    // Rounding of s (about eps |s|) moves the solution by about eps |s| / sigma_min: no step
    // can be trusted below that floor.
    const double noise_floor =
        singular ? 0.0
                 : 8 * std::numeric_limits<double>::epsilon() *
                       value(s.template lpNorm<Eigen::Infinity>()) / sigma_min;
    if (!singular && last_step <= 1e-8) {  // the quadratic phase: take the full step
      x += dx;
      L = computeLegs(g, x(0), x(1));
      if (last_step <= opt.step_tolerance || last_step <= noise_floor) {
        converged = true;
        break;
      }
      continue;
    }
    const double c0 = cost(L);
    S t(1);
    LegsTpl<S> Lt = computeLegs(g, S(x(0) + dx(0)), S(x(1) + dx(1)));
    while (cost(Lt) > c0 && value(t) > 1.0 / 1024) {
      t = t / S(2);
      Lt = computeLegs(g, S(x(0) + t * dx(0)), S(x(1) + t * dx(1)));
    }
    if (cost(Lt) > c0) {  // no descent along the Gauss-Newton direction: a stationary point
      converged = true;
      break;
    }
    x += t * dx;
    L = Lt;
  }
  run.residual = value((L.s - s).template lpNorm<Eigen::Infinity>());
  // A nonzero-residual least-squares point converges only linearly: a settled iteration that
  // misses the lengths counts as converged (to an infeasible point), not as a failure.
  if (!converged && last_step <= 1e-6 && run.residual > opt.feasibility_tolerance) converged = true;
  return run;
}
}  // namespace detail

/// Forward kinematics: the tilt (phi2, phi3) with leg lengths s. Three lengths for two angles
/// (one leg is redundant, Section 2.2), so this is Gauss-Newton on the least-squares problem
/// min |s(phi) - s|^2 with the analytic Jacobian (legJacobian), a step limit and backtracking;
/// for consistent lengths the residual is zero and the convergence is quadratic.
///
/// The mean of s_k^2 depends on phi3 only through cos(phi3 + phi3''), so the length map folds
/// along phi3 = -phi3'' and Gauss-Newton stays on its start's side of the fold, where the mirror
/// pose is a local minimum with a small nonzero residual (docs/stewart.md). Hence three starts:
/// (initial_phi2, initial_phi3), then the closed-form starts on both sides of the fold
/// (cos(phi3 + phi3'') from the mean of s_k^2, sin(phi2) from its first harmonic); then the
/// mirror images (phi2, -2 phi3'' - phi3) of the points where a start settled without fitting.
/// The result is the closest fit (of equally close fits, the earliest start); a second,
/// different pose that fits within feasibility_tolerance too is reported as an ambiguity
/// (ForwardResult::ambiguous, alternative_phi2/3), never dropped silently.
/// \throws InvalidInputError if a length is not finite or not positive;
///         ForwardKinematicsError(kInfeasible) if a length is outside lengthRange() or every
///         start settles with a least-squares residual above feasibility_tolerance (lengths no
///         tilt produces);
///         ForwardKinematicsError(kNoConvergence) if no start fits and some start did not
///         settle within max_iterations;
///         SingularConfigurationError if the Jacobian is rank-deficient at the solution (the
///         lengths do not determine the tilt there; with phi3'' = 0 the neutral pose). A
///         rank-deficient iterate on the way (the neutral start with phi3'' = 0) is left by a
///         damped (Levenberg-Marquardt) step.
template <typename S>
ForwardResultTpl<S> forwardKinematics(const GeometryTpl<S>& g, const Vec3<S>& s,
                                      ForwardOptions opt = {}) {
  if (!(opt.double_root_margin >= 0) || !std::isfinite(opt.double_root_margin))
    throw InvalidInputError("Stewart: ForwardOptions::double_root_margin: expected a finite number >= 0 "
                                "(0: off), got " + detail::fmt(opt.double_root_margin));
  const Vec2<S> range = g.lengthRange();
  for (int k = 0; k < 3; ++k) {
    const double sk = detail::value(s(k));
    if (!std::isfinite(sk) || !(sk > 0))
      throw InvalidInputError("Stewart: leg length s" + std::to_string(k + 1) +
                                  ": expected a positive finite length, got " + detail::fmt(sk));
    if (sk < detail::value(range(0)) || sk > detail::value(range(1)))
      throw ForwardKinematicsError(
          ForwardKinematicsError::Reason::kInfeasible,
          "Stewart: leg length s" + std::to_string(k + 1) + " = " + detail::fmt(sk) +
              " m is infeasible: every leg lies in [" + detail::fmt(detail::value(range(0))) + ", " +
              detail::fmt(detail::value(range(1))) + "] m");
  }
  const double pi = kPi;
  const double pp = detail::value(g.phi3pp);
  double fold[2][2];
  detail::foldStarts(g, s, fold);
  const int n_first = opt.both_sides ? 3 : 1;
  // Starts: the user's (or the neutral pose), both sides of the fold, then (appended below) the
  // mirror images of the points where a start settled without fitting the lengths.
  // Last resort (gamma != 2 pi / 3, where the closed form is only approximate): a ring of
  // eight starts around phi3 = -phi3''.
  constexpr int kMaxStarts = 6 + 8 + 1;
  double starts[kMaxStarts][2] = {{opt.initial_phi2, opt.initial_phi3}, {fold[0][0], fold[0][1]},
                                  {fold[1][0], fold[1][1]}};
  int n_starts = n_first;
  bool have_solution = false, any_unconverged = false, met_singular = false;
  detail::GaussNewtonRun<S> best, settled;  // the solution; the best non-fitting settled point
  settled.residual = std::numeric_limits<double>::infinity();
  ForwardResultTpl<S> res;
  // Two fits within this of each other are equally good: the rounding of s, about eps |s|.
  const double noise =
      64 * std::numeric_limits<double>::epsilon() * detail::value(s.template lpNorm<Eigen::Infinity>());
  const auto same_pose = [&](double a2, double a3, double b2, double b3) {
    return std::abs(a2 - b2) <= opt.ambiguity_tolerance &&
           std::abs(std::remainder(a3 - b3, 2 * pi)) <= opt.ambiguity_tolerance;
  };
  const auto try_start = [&](int i) {
    const detail::GaussNewtonRun<S> run = detail::gaussNewton(g, s, starts[i][0], starts[i][1], opt);
    met_singular = met_singular || run.met_singular;
    const double x2 = detail::value(run.x(0)), x3 = detail::value(run.x(1));
    if (run.converged && run.residual <= opt.feasibility_tolerance) {
      if (!have_solution) {
        best = run;
        have_solution = true;
        return;
      }
      const double b2 = detail::value(best.x(0)), b3 = detail::value(best.x(1));
      if (same_pose(x2, x3, b2, b3)) return;
      // Two poses fit. The primary one is the closer fit, unless both fit to rounding (a true
      // ambiguity such as the pure yaw and its mirror image): then the earlier start.
      const bool swap = run.residual < best.residual && best.residual > noise;
      if (!res.ambiguous || swap) {
        res.ambiguous = true;
        res.alternative_phi2 = swap ? b2 : x2;
        res.alternative_phi3 = std::remainder(swap ? b3 : x3, 2 * pi);
      }
      if (swap) best = run;
      return;
    }
    if (!run.converged) {
      any_unconverged = true;
      return;
    }
    if (run.residual < settled.residual) settled = run;
    if (opt.both_sides && i < 3 && !have_solution) {  // the other side of the fold from here
      starts[n_starts][0] = x2;
      starts[n_starts][1] = -2 * pp - x3;
      ++n_starts;
    }
  };
  int i = 0;
  for (; i < n_starts; ++i) try_start(i);
  if (!have_solution && opt.both_sides) {
    for (int k = 0; k < 8; ++k) {
      starts[n_starts][0] = fold[0][0];
      starts[n_starts][1] = -pp + k * pi / 4;
      ++n_starts;
    }
    for (; i < n_starts; ++i) try_start(i);
  }
  if (opt.both_sides && have_solution && best.residual > noise && n_starts < kMaxStarts) {
    // A fit that is not exact may be the mirror image of the pose (near phi2 = 0 both fit
    // within the tolerance): try the other side of the fold from it.
    starts[n_starts][0] = detail::value(best.x(0));
    starts[n_starts][1] = -2 * pp - detail::value(best.x(1));
    ++n_starts;
    try_start(i);
  }
  if (!have_solution) {
    if (any_unconverged)
      throw ForwardKinematicsError(
          ForwardKinematicsError::Reason::kNoConvergence,
          "Stewart: forward kinematics did not converge in " + std::to_string(opt.max_iterations) +
              " iterations from phi2 = " + detail::fmt(opt.initial_phi2) + ", phi3 = " +
              detail::fmt(opt.initial_phi3) + " nor from the starts on both sides of the fold " +
              "phi3 = -phi3'' (leg lengths " + detail::fmt(detail::value(s(0))) + ", " +
              detail::fmt(detail::value(s(1))) + ", " + detail::fmt(detail::value(s(2))) + " m)");
    throw ForwardKinematicsError(
        ForwardKinematicsError::Reason::kInfeasible,
        "Stewart: leg lengths (" + detail::fmt(detail::value(s(0))) + ", " +
            detail::fmt(detail::value(s(1))) + ", " + detail::fmt(detail::value(s(2))) +
            ") m are not reachable by a tilt: from every start (both sides of the fold) the "
            "iteration settled, at best at " +
            detail::pose(detail::value(settled.x(0)), detail::value(settled.x(1)), pp) +
            ", which misses them by " + detail::fmt(settled.residual) + " m (tolerance " +
            detail::fmt(opt.feasibility_tolerance) + " m)" +
            (met_singular ? "; it passed a singular pose, so another start may find a tilt" : ""));
  }
  const double sigma_end = detail::minSingularValue(legJacobian(g, best.L));
  // The double root at the fold of the pure-yaw line (0, -phi3''): on phi2 = 0 every leg has
  // s^2 = K - 2 b0 d0 cos(phi3 + phi3''), so s = s_bar + c delta^2 with c = b0 d0 / (2 s_bar) in
  // delta = phi3 + phi3''. Lengths that carry `noise` are fitted for c delta^2 <= noise, where the
  // phi3 column of J has norm 2 sqrt(3) c |delta|: up to 2 sqrt(3 c noise), which exceeds
  // min_singular_value d0 (here 2.7e-8 m against 7.5e-11 m), so the rounding of s decided
  // whether such lengths were called singular (tests/test_stewart.cpp; docs/stewart.md).
  // The same holds at (0, pi - phi3''), the other extremum of the mean length. The test is local:
  // along the fold line phi3 = -phi3'' sigma_min grows like phi2^2, so a floor on sigma_min alone
  // would refuse well-determined tilts up to about 2e-3 rad there.
  const double s_bar = detail::value(s.mean());
  const double c_fold = detail::value(g.b0) * detail::value(g.d0) / (2 * s_bar);
  const double margin = opt.double_root_margin;
  const double r_root = margin * std::sqrt(noise / c_fold);
  const double sigma_root = margin * 2 * std::sqrt(3 * c_fold * noise);
  const double x2 = detail::value(best.x(0)), x3 = detail::value(best.x(1));
  const bool near_root = std::abs(x2) <= r_root && std::abs(std::remainder(x3 + pp, pi)) <= r_root;
  if (!(sigma_end >= opt.min_singular_value * detail::value(g.d0)))
    throw SingularConfigurationError(
        "Stewart: forward kinematics: ds/d(phi2, phi3) is rank-deficient at the solution " +
        detail::pose(x2, x3, pp) + " (sigma_min = " + detail::fmt(sigma_end) + " m, below " +
        detail::fmt(opt.min_singular_value * detail::value(g.d0)) +
        " m): the lengths do not determine the tilt there (with phi3'' = 0: the neutral pose, "
        "and phi3 -> -phi3 at phi2 = 0 gives the same lengths; use phi3'' != 0)");
  if (margin > 0 && near_root && !(sigma_end > sigma_root))
    throw SingularConfigurationError(
        "Stewart: forward kinematics: the solution " + detail::pose(x2, x3, pp) +
        " lies within rounding of the double root of the lengths at the pure yaw (0, " +
        detail::fmt(std::abs(std::remainder(x3 + pp, 2 * pi)) <= r_root ? 0.0 - pp : pi - pp) +
        ") (sigma_min = " + detail::fmt(sigma_end) + " m, at or below " + detail::fmt(sigma_root) +
        " m; double_root_margin " + detail::fmt(margin) +
        "): lengths this close to it do not determine the tilt (its mirror image "
        "phi3 -> -2 phi3'' - phi3 fits them as well)");
  res.phi2 = best.x(0);
  res.phi3 = detail::wrapAngle(best.x(1));
  res.iterations = best.iterations;
  res.residual = best.residual;
  return res;
}

}  // namespace stewart
}  // namespace acuav
