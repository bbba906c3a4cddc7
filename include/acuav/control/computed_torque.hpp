/// \file computed_torque.hpp
/// \brief The closed loop of Chapter 4 / Section 6.3 in a form that works: computed torque
///        (Eqs. 4.11-4.15) on the outputs xi = [z''' ; phi3'' ; phi2'' ; phi3(platform)''],
///        with a dynamic extension for the altitude and a tilt cascade for x and y.
///
/// The printed scheme, T = B-hat^-1 (u - f-bar) with xi = (x, y, z, phi3'), cannot be applied:
/// B-hat is singular at every state (its T233 and T243 columns are equal) and at hover its y and
/// z rows vanish (erratum 13; analyseControlMatrix() below measures it). The altitude reaches
/// the torques only through the rotor speeds, so it has relative degree 3 and the PID of (4.15)
/// gives the third-order error equation of erratum 6. This controller keeps the thesis' gains
/// and intent:
///
///   rows [z''', phi3'_dd, phi2_dd, phi3_dd] = L(x) + M(x) Q                       (ext)
///   z'''       <- z*''' + Kd (z*'' - z'') + Kp (z*' - z') + Ki (z* - z)           (6.3)
///   phi3'_dd   <- psi*'' + Kd (psi*' - psi') + Kp (psi* - psi)                    (6.4)
///   phi2_dd, phi3_dd <- tilt servo PD (200, 50) towards (phi2*, phi3*)            (6.5)
///   (phi2*, phi3*) <- the shaft direction that realises the horizontal acceleration
///                     a = r*'' + g [1.5 (r*' - r') + 0.1 (r* - r) + 0.2 (r*'' - r'')] (6.5)
///
/// and solves the 4x4 system (ext) for Q at every call. z'' = h_z + G_z Q and z''' come from
/// the core's affine split and its exact derivative along the motion (forward-mode autodiff
/// through the Newton-Euler assembly, implicit differentiation of the solve); only the term
/// G_z Q' (G_z = 0 at hover) is neglected.
/// The controller is a pure function of (t, q, qd), as the integrators require. See
/// docs/control.md for the analysis, the torque split and every departure from the thesis.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/control/pid.hpp"
#include "acuav/control/trajectory.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace acuav {

// ---- analysis of the printed scheme (4.11)-(4.13) ---------------------------------------------

/// Singular values, numerical rank and condition of B-hat of Eq. (4.11).
struct ControlMatrixAnalysis {
  Eigen::Matrix4d Bhat;           ///< rows x, y, z, phi3'; columns T1c3, Tc22, T233, T243
  Eigen::Vector4d fbar;           ///< drift of (4.11)
  Eigen::Vector4d singular_values;  ///< descending
  int rank = 0;                   ///< number of singular values above rank_tolerance * sigma_max
  double condition = 0;           ///< sigma_max / sigma_min (inf when sigma_min == 0)
  double column_difference = 0;   ///< max |Bhat(:, T233) - Bhat(:, T243)| (0: erratum 13)
};

/// Relative tolerance that decides the numerical rank of B-hat.
constexpr double kRankTolerance = 1e-9;

/// Measures B-hat at (q, qd). It is singular at every state: the T233 and T243 columns are equal.
inline ControlMatrixAnalysis analyseControlMatrix(const Model& model, const VecQ<double>& q,
                                                  const VecQ<double>& qd,
                                                  const LoadOptions& opt = {}) {
  const ControlMatricesTpl<double> cm = controlMatrices(model, q, qd, opt);
  ControlMatrixAnalysis a;
  a.Bhat = cm.Bhat;
  a.fbar = cm.fbar;
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(a.Bhat);
  a.singular_values = svd.singularValues();
  const double smax = a.singular_values[0];
  a.rank = 0;
  for (int i = 0; i < 4; ++i)
    if (a.singular_values[i] > kRankTolerance * smax) ++a.rank;
  a.condition = a.singular_values[3] > 0 ? smax / a.singular_values[3]
                                         : std::numeric_limits<double>::infinity();
  a.column_difference = (a.Bhat.col(kT233) - a.Bhat.col(kT243)).cwiseAbs().maxCoeff();
  return a;
}

// ---- the extended control matrices -----------------------------------------------------------

/// Rows of the controlled outputs in the extended system (ext).
enum ControlledRow : int {
  kRowJerkZ = 0,      ///< z''' (dynamic extension of the altitude)
  kRowYawAcc = 1,     ///< phi3'_dd (base yaw)
  kRowTiltAcc = 2,    ///< phi2_dd (platform tilt)
  kRowAzimuthAcc = 3  ///< phi3_dd (platform azimuth)
};

/// Everything the controller needs from the dynamics at one (q, qd).
struct ExtendedControlMatrices {
  AffineSplitTpl<double> split;     ///< qdd = G Q + h (the core's affine split)
  Eigen::Matrix<double, 1, 4> Gz;   ///< z'' = hz + Gz Q (row kZ of G; zero at hover)
  double hz = 0;
  Eigen::Matrix4d M;                ///< (ext): rows z''', phi3'_dd, phi2_dd, phi3_dd
  Eigen::Vector4d L;                ///< (ext) drift; z''' = L[0] + M.row(0) Q + Gz Q'
  /// d Gz / d qd . (G e_j): exactly zero because [N -D] and A depend on q only; kept as a check.
  double gz_qd_dependence = 0;
};

/// Forward-mode scalar with five directions: d/dt along (qd, h) and along (0, G e_j), j = 0..3.
using ExtendedAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 5, 1>>;

/// Computes (ext) at (q, qd) with the exact derivative of z'' along the motion:
///   z''' = dz''/dq qd + dz''/dqd qdd + Gz Q',  qdd = G Q + h,
/// i.e. L = D0[hz], M(0, j) = D0[Gz_j] + Dj[hz] with D0 the derivative along (qd, h) and Dj
/// along (0, G e_j). Rows 1..3 are rows kYaw, kPhi2, kPhi3 of G and h.
///
/// Method (as in integration/jacobian.hpp): kinematics -> loads -> assembly run in AutoDiff, the
/// solve does not. From K X = b, dX = K^-1 (db - dK X), and only the z row is needed, so
/// D[hz] = w^T (df - dK x_f) and D[Gz] = w^T (dA - dK X_A) with w = K^-T e_z (one transposed
/// solve with the double LU). Running Eigen's triangular solves in AutoDiff instead would drop
/// the derivatives of right-hand-side entries whose value is exactly zero (symmetric states).
/// \param[in] model_ad the same model cast to ExtendedAD (cast once by the caller)
inline ExtendedControlMatrices extendedControlMatrices(const Model& model,
                                                       const ModelTpl<ExtendedAD>& model_ad,
                                                       const VecQ<double>& q, const VecQ<double>& qd,
                                                       const LoadOptions& opt = {}) {
  using D5 = Eigen::Matrix<double, 5, 1>;
  ExtendedControlMatrices e;
  DynamicsWorkspaceTpl<double> ws;
  prepareDynamics(model, q, qd, opt, ws);
  const Mat30x4<double> XA = ws.lu.solve(ws.sys.A);
  const Vec30<double> xf = ws.lu.solve(ws.sys.f);
  e.split.G = XA.topRows<kNq>();
  e.split.GR = XA.bottomRows<kNR>();
  e.split.h = xf.head<kNq>();
  e.split.hR = xf.tail<kNR>();
  const auto& G = e.split.G;
  const auto& h = e.split.h;

  VecQ<ExtendedAD> qa, qda;
  for (int i = 0; i < kNq; ++i) {
    D5 dq = D5::Zero(), dqd = D5::Zero();
    dq[0] = qd[i];
    dqd[0] = h[i];
    for (int j = 0; j < kNQ; ++j) dqd[1 + j] = G(i, j);
    qa[i] = ExtendedAD(q[i], dq);
    qda[i] = ExtendedAD(qd[i], dqd);
  }
  KinematicsTpl<ExtendedAD> kin;
  LoadsTpl<ExtendedAD> loads;
  auto sys = std::make_unique<AugmentedSystemTpl<ExtendedAD>>();  // 50 kB: keep it off the stack
  computeKinematics(model_ad, qa, qda, kin);
  computeLoads(model_ad, qda, kin, opt, loads);
  assembleAugmentedMatrix(model_ad, kin, loads, *sys);

  Vec30<double> ez = Vec30<double>::Zero();
  ez[kZ] = 1;
  const Vec30<double> w = ws.lu.transpose().solve(ez);  // row z of K^-1
  D5 dhz = D5::Zero();
  Eigen::Matrix<double, 5, kNQ> dgz = Eigen::Matrix<double, 5, kNQ>::Zero();
  for (int i = 0; i < kNeq; ++i) {
    if (w[i] == 0.0) continue;  // exact zeros of K^-T e_z contribute nothing
    D5 rf = sys->f[i].derivatives();
    Eigen::Matrix<double, 5, kNQ> rA;
    for (int j = 0; j < kNQ; ++j) rA.col(j) = sys->A(i, j).derivatives();
    for (int c = 0; c < kNeq; ++c) {
      const D5& dK = sys->K(i, c).derivatives();
      rf -= dK * xf[c];
      rA -= dK * XA.row(c);
    }
    dhz += w[i] * rf;
    dgz += w[i] * rA;
  }
  e.hz = h[kZ];
  e.Gz = G.row(kZ);
  e.L[0] = dhz[0];
  for (int j = 0; j < kNQ; ++j) {
    e.M(0, j) = dgz(0, j) + dhz[1 + j];
    for (int k = 1; k < 5; ++k) e.gz_qd_dependence = std::max(e.gz_qd_dependence, std::abs(dgz(k, j)));
  }
  const int rows[3] = {kYaw, kPhi2, kPhi3};
  for (int r = 0; r < 3; ++r) {
    e.M.row(1 + r) = G.row(rows[r]);
    e.L[1 + r] = h[rows[r]];
  }
  return e;
}

// ---- references ------------------------------------------------------------------------------

/// The reference of the base platform (Section 6.3: "tracked by the frame of the base
/// platform"): position of B and yaw phi3'. Each a schedule of rest-to-rest quintics with holds.
struct FlightReference {
  PiecewiseTrajectory x{0.0}, y{0.0}, z{0.0};
  YawTrajectory yaw{0.0};

  /// Every segment boundary (the jerk of the reference jumps there).
  std::vector<double> breakpoints() const {
    std::vector<double> b;
    for (const auto* p : {&x, &y, &z}) {
      const auto v = p->breakpoints();
      b.insert(b.end(), v.begin(), v.end());
    }
    const auto v = yaw.breakpoints();
    b.insert(b.end(), v.begin(), v.end());
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    return b;
  }
};

// ---- the controller ---------------------------------------------------------------------------

/// How the tilt reference phi2* becomes Tc22.
enum class TiltServoMode {
  /// phi2_dd <- Kp (phi2* - phi2) - Kd phi2_dot, one row of the computed-torque solve
  /// (poles of s^2 + 50 s + 200: -4.4 and -45.6). Default.
  kAcceleration,
  /// The thesis' literal PD on the torque, Tc22 = Kp (phi2* - phi2) - Kd phi2_dot (Section
  /// 6.3.3: "final output is required torque Tc22"). With phi2_dd ~ 1002 Tc22 this places a pole
  /// near -5e4 1/s: the loop is stiff (docs/control.md measures the step counts).
  kTorque
};

/// Gains and options. Defaults: Eqs. (6.3)-(6.5).
struct ComputedTorqueOptions {
  PidGains altitude = thesisAltitudeGains();  ///< third-order error e''' + Kd e'' + Kp e' + Ki e
  PdGains yaw = thesisYawGains();             ///< base yaw phi3'
  PidGains velocity = thesisVelocityGains();  ///< x and y: PID on the velocity error -> tilt [rad]
  PdGains tilt = thesisTiltGains();           ///< platform tilt phi2 servo
  PdGains azimuth = thesisTiltGains();        ///< platform azimuth phi3 servo
  TiltServoMode tilt_mode = TiltServoMode::kAcceleration;
  /// Add the reference acceleration r*'' to the horizontal command (the thesis has none).
  bool acceleration_feedforward = true;
  /// Resolve the desired shaft direction in the base frame F1 with the measured roll and pitch
  /// (true), or treat the base as level (false: the thesis' phi2* = PID output).
  bool compensate_base_tilt = true;
  /// Cancel the translational drag (4.24) and the fin loads with the thrust direction (the
  /// computed-torque idea applied to the horizontal loop; the thesis leaves them to the PID).
  bool compensate_drag = true;
  /// Tilt size below which the azimuth is not steered: phi3* blends from `azimuth_rest` (tilt 0)
  /// to the commanded azimuth with weight tilt^2 / (tilt^2 + threshold^2) [rad]. Holding a
  /// position leaves an x-y limit cycle whose size scales with it (hover from a 5 mm offset,
  /// 300 s: 27 mm at 0.5 deg, 2.8 mm at 0.05 deg, 0.28 mm at 0.005 deg; docs/control.md).
  double azimuth_tilt_threshold = 0.005 * 3.14159265358979323846 / 180.0;
  double azimuth_rest = 0;  ///< phi3 held at zero tilt [rad]
  LoadOptions loads{};      ///< loads of the controller's internal model
};

/// Diagnostics of one controller evaluation (one CSV row).
struct ControlOutput {
  VecTau<double> Q = VecTau<double>::Zero();  ///< [T1c3, Tc22, T233, T243]
  Eigen::Vector4d v = Eigen::Vector4d::Zero(); ///< commanded [z''', phi3'_dd, phi2_dd, phi3_dd]
  double phi2_ref = 0, phi3_ref = 0;           ///< tilt servo references [rad]
  double azimuth_weight = 0;                   ///< the blend weight of phi3* (0..1)
  Eigen::Vector2d a_horizontal = Eigen::Vector2d::Zero();  ///< commanded horizontal acc. [m/s^2]
  double condition = 0;                        ///< condition number of the solved matrix (2-norm)
  TrajectorySample x, y, z, yaw;               ///< the reference at t
};

/// Shaft tilt references from a desired thrust direction d1 resolved in F1.
struct TiltReference {
  double phi2 = 0;    ///< signed tilt [rad]: the component of the wanted tilt along the current azimuth
  double phi3 = 0;    ///< azimuth reference [rad], within 90 deg of the current phi3
  double weight = 0;  ///< azimuth steering weight (0 at zero tilt, -> 1 above the threshold)
};

/// u3^(2) = (c3 s2, s3 s2, c2) in F1 (C12 = Rz(phi3) Ry(phi2)): phi3 is the azimuth of the
/// shaft tilt and phi2 its size. With a signed phi2 the azimuth is defined modulo pi, so the
/// reference azimuth is the one nearest to the current phi3 (it never swings by more than 90
/// deg); phi2* is the projection of the wanted tilt on the current azimuth (so a wrong azimuth
/// tilts less, never the wrong way), and the azimuth is held at `rest` while the tilt is tiny.
inline TiltReference tiltFromDirection(const Eigen::Vector3d& d1, double phi3, double threshold,
                                       double rest) {
  constexpr double kHalfPi = 1.57079632679489661923;
  TiltReference r;
  const double horizontal = std::hypot(d1[0], d1[1]);
  const double tilt = std::atan2(horizontal, d1[2]);  // 0..pi
  const double along = d1[0] * std::cos(phi3) + d1[1] * std::sin(phi3);
  r.phi2 = std::atan2(along, d1[2]);
  double delta = 0;
  if (horizontal > 0) {
    delta = wrapToPi(std::atan2(d1[1], d1[0]) - phi3);
    if (delta > kHalfPi) delta -= 2 * kHalfPi;
    if (delta < -kHalfPi) delta += 2 * kHalfPi;
  }
  r.weight = tilt * tilt / (tilt * tilt + threshold * threshold);
  r.phi3 = r.weight * (phi3 + delta) + (1 - r.weight) * (phi3 + wrapToPi(rest - phi3));
  return r;
}

/// The computed-torque controller: a pure function Q(t, q, qd) (plug it into CvodeIntegrator or
/// Rk4Integrator as the actuation). Its internal model may differ from the plant's (robustness).
class ComputedTorqueController {
 public:
  /// \param[in] model the controller's internal model (validated by the caller)
  ComputedTorqueController(const Model& model, FlightReference reference,
                           const ComputedTorqueOptions& options = {})
      : model_(model), model_ad_(std::make_shared<ModelTpl<ExtendedAD>>(model.cast<ExtendedAD>())),
        ref_(std::move(reference)), opt_(options) {}

  /// The actuation for the integrators.
  VecTau<double> operator()(double t, const VecQ<double>& q, const VecQ<double>& qd) const {
    return evaluate(t, q, qd).Q;
  }
  /// Not differentiable by AutoDiff (it solves with the values of the dynamics): it declares no
  /// kDifferentiable, so the exact CVODE Jacobian takes dQ/dx by central differences of the
  /// double call. The deleted template stops VecQ<AD> from converting implicitly to
  /// VecQ<double> (Eigen's converting constructor), which would make it look callable with AD.
  template <typename S>
  VecTau<S> operator()(double, const VecQ<S>&, const VecQ<S>&) const = delete;

  /// Q and the diagnostics at (t, q, qd).
  /// \throws SingularConfigurationError if the torques are not finite (singular 4x4 system or a
  ///         diverged state), and what the dynamics throw.
  ControlOutput evaluate(double t, const VecQ<double>& q, const VecQ<double>& qd) const {
    using std::cos;
    using std::sin;
    ControlOutput out;
    out.x = ref_.x.evaluate(t);
    out.y = ref_.y.evaluate(t);
    out.z = ref_.z.evaluate(t);
    out.yaw = ref_.yaw.evaluate(t);
    const ExtendedControlMatrices e = extendedControlMatrices(model_, *model_ad_, q, qd, opt_.loads);
    const double g = model_.g;

    // Yaw, Eq. (6.4): second-order error, PD with acceleration feedforward.
    const double v_yaw = out.yaw.acc + opt_.yaw.kd * (out.yaw.vel - qd[kYaw]) +
                         opt_.yaw.kp * wrapToPi(out.yaw.pos - q[kYaw]);

    // x-y cascade, Eq. (6.5): PID on the velocity error (its integral is the position error),
    // output a tilt [rad], times g an acceleration; the D part uses the mass-centre acceleration.
    Eigen::Vector3d f_other;  // external force besides lift and gravity, per unit mass
    const Eigen::Vector2d a_c = horizontalAcceleration(q, qd, &f_other);
    auto channel = [&](const TrajectorySample& r, double pos, double vel, double acc) {
      const double tilt = opt_.velocity.kp * (r.vel - vel) + opt_.velocity.ki * (r.pos - pos) +
                          opt_.velocity.kd * (r.acc - acc);
      return (opt_.acceleration_feedforward ? r.acc : 0.0) + g * tilt;
    };
    out.a_horizontal[0] = channel(out.x, q[kX], qd[kX], a_c[0]);
    out.a_horizontal[1] = channel(out.y, q[kY], qd[kY], a_c[1]);
    Eigen::Vector3d d0(out.a_horizontal[0], out.a_horizontal[1], g + out.z.acc);
    if (opt_.compensate_drag) d0 -= f_other;  // the thrust must also cancel drag and fin loads
    Eigen::Vector3d d1;
    if (opt_.compensate_base_tilt) {
      d1 = rotationZYX(q[kRoll], q[kPitch], q[kYaw]).transpose() * d0;
    } else {
      d1 = Rz(q[kYaw]).transpose() * d0;
    }
    const TiltReference tr =
        tiltFromDirection(d1, q[kPhi3], opt_.azimuth_tilt_threshold, opt_.azimuth_rest);
    out.phi2_ref = tr.phi2;
    out.phi3_ref = tr.phi3;
    out.azimuth_weight = tr.weight;
    const double v_tilt = opt_.tilt.kp * (tr.phi2 - q[kPhi2]) - opt_.tilt.kd * qd[kPhi2];
    const double v_azimuth = opt_.azimuth.kp * (tr.phi3 - q[kPhi3]) - opt_.azimuth.kd * qd[kPhi3];

    // Altitude, Eq. (6.3) on the third-order error (erratum 6), z'' = hz + Gz Q in the solve.
    const auto& A = opt_.altitude;
    Eigen::Matrix4d Msys = e.M;
    Eigen::Vector4d rhs;
    Msys.row(kRowJerkZ) += A.kd * e.Gz;
    rhs[kRowJerkZ] = out.z.jerk + A.kd * (out.z.acc - e.hz) + A.kp * (out.z.vel - qd[kZ]) +
                     A.ki * (out.z.pos - q[kZ]) - e.L[0];
    rhs[kRowYawAcc] = v_yaw - e.L[kRowYawAcc];
    rhs[kRowTiltAcc] = v_tilt - e.L[kRowTiltAcc];
    rhs[kRowAzimuthAcc] = v_azimuth - e.L[kRowAzimuthAcc];
    out.v << rhs[0] + e.L[0], v_yaw, v_tilt, v_azimuth;

    if (opt_.tilt_mode == TiltServoMode::kAcceleration) {
      Eigen::PartialPivLU<Eigen::Matrix4d> lu(Msys);
      out.Q = lu.solve(rhs);
      out.condition = conditionNumber(Msys);
    } else {
      // Tc22 from the literal torque PD; the other three rows solve for T1c3, T233, T243.
      const double tc22 = opt_.tilt.kp * (tr.phi2 - q[kPhi2]) - opt_.tilt.kd * qd[kPhi2];
      const int rows[3] = {kRowJerkZ, kRowYawAcc, kRowAzimuthAcc};
      const int cols[3] = {kT1c3, kT233, kT243};
      Eigen::Matrix3d M3;
      Eigen::Vector3d b3;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) M3(i, j) = Msys(rows[i], cols[j]);
        b3[i] = rhs[rows[i]] - Msys(rows[i], kTc22) * tc22;
      }
      const Eigen::Vector3d s = M3.partialPivLu().solve(b3);
      out.Q << s[0], tc22, s[1], s[2];
      out.v[kRowTiltAcc] = e.L[kRowTiltAcc] + Msys.row(kRowTiltAcc) * out.Q;
      out.condition = conditionNumber(M3);
    }
    if (!out.Q.allFinite()) {
      std::ostringstream os;
      os.precision(17);
      os << "computed torque: non-finite torques at t = " << t << " s (condition number "
         << out.condition << " of the controlled-output matrix): it is singular there, or the "
         << "state has diverged (e.g. an explicit step too large for the stiff torque servo)";
      throw SingularConfigurationError(os.str());
    }
    return out;
  }

  /// Horizontal acceleration of the system's mass centre from the external loads (lift, fins,
  /// drag; gravity is vertical): a pure function of the state, unlike z'' of the base, which
  /// depends on the internal torques through G.
  /// \param[out] other if given: the external force other than lift (translational drag and
  ///             the fin loads), world frame, divided by the total mass [m/s^2]
  Eigen::Vector2d horizontalAcceleration(const VecQ<double>& q, const VecQ<double>& qd,
                                         Eigen::Vector3d* other = nullptr) const {
    KinematicsTpl<double> k;
    LoadsTpl<double> l;
    computeKinematics(model_, q, qd, k);
    computeLoads(model_, qd, k, opt_.loads, l);
    const Eigen::Vector3d F1 = k.C01 * l.force[kB1];  // fins and drag act on B1 only
    Eigen::Vector3d F = F1;
    for (int b = 1; b < 4; ++b) F += k.C02 * l.force[b];
    const double m = model_.totalMass();
    if (other) *other = F1 / m;
    return F.head<2>() / m;
  }

  const FlightReference& reference() const { return ref_; }
  const ComputedTorqueOptions& options() const { return opt_; }
  const Model& model() const { return model_; }

 private:
  /// 2-norm condition number sqrt(lambda_max / lambda_min) of m^T m (adequate for the values
  /// around 10 met here; reported, not used for the solve).
  template <typename Mat> static double conditionNumber(const Mat& m) {
    const Eigen::SelfAdjointEigenSolver<Mat> es(m.transpose() * m, Eigen::EigenvaluesOnly);
    const auto& ev = es.eigenvalues();  // ascending
    return ev[0] > 0 ? std::sqrt(ev[ev.size() - 1] / ev[0]) : std::numeric_limits<double>::infinity();
  }

  Model model_;
  std::shared_ptr<const ModelTpl<ExtendedAD>> model_ad_;  ///< immutable, shared by copies
  FlightReference ref_;
  ComputedTorqueOptions opt_;
};

}  // namespace acuav
