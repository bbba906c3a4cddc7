/// \file computed_torque.hpp
/// \brief The closed loop of Chapter 4 / Section 6.3 in a form that works: computed torque
///        (Eqs. 4.11-4.15) on the outputs xi = [z''' ; phi3'' ; phi2'' ; phi3(platform)''],
///        with a dynamic extension for the altitude and a tilt cascade for x and y.
///
/// The printed scheme, T = B-hat^-1 (u - f-bar) with xi = (x, y, z, phi3'), cannot be applied:
/// B-hat is singular at every state (its T233 and T243 columns are equal) and at hover its y and
/// z rows vanish (erratum 13; analyseControlMatrix() in control_matrix_analysis.hpp measures it). The altitude reaches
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
/// and solves the 4x4 system (ext) for Q at every call. L and M come from
/// extended_control_matrices.hpp: the reduced (Kane) form's affine split qdd = G Q + h and its
/// exact derivative along the motion (one forward-mode pass of the structured solve along the
/// position direction and one reverse sweep of the velocity terms, bodyLoadsVelocityGradient();
/// no 30x30 matrix, no heap allocation; the dense 30x30 path is
/// kept as evaluateDense() for the tests); only the term G_z Q' (G_z = 0 at hover) is neglected.
/// The controller is a pure function of (t, q, qd), as the integrators require. See
/// docs/control.md for the analysis, the torque split and every departure from the thesis.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "acuav/math/scalar.hpp"
#include "acuav/control/control_matrix_analysis.hpp"
#include "acuav/control/extended_control_matrices.hpp"
#include "acuav/control/flight_reference.hpp"
#include "acuav/control/pid.hpp"
#include "acuav/control/trajectory.hpp"

namespace acuav {

// ---- the controller ---------------------------------------------------------------------------

/// Width of the ramp that makes the azimuth map of tiltFromDirection() continuous [rad]
/// (20 deg; our choice, docs/control.md).
constexpr double kAzimuthRampDefault = 20 * kPi / 180;
/// The widest ramp accepted (exclusive) [rad]: 45 deg (ComputedTorqueController::checked() says why).
constexpr double kAzimuthRampMax = 45 * kPi / 180;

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
  double azimuth_tilt_threshold = 0.005 * kPi / 180.0;
  double azimuth_rest = 0;  ///< phi3 held at zero tilt [rad], modulo pi (the nearest of rest + k pi)
  /// Width of the ramp that keeps the azimuth reference continuous where the wanted azimuth is
  /// 90 deg from phi3 (tiltFromDirection()), in (0, pi/4) [rad].
  double azimuth_ramp = kAzimuthRampDefault;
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
/// tilts less, never the wrong way), and the azimuth is held at `rest` (modulo pi, the same
/// rule) while the tilt is tiny.
///
/// "Nearest" alone jumps by 180 deg where the wanted azimuth passes 90 deg from phi3. The step
/// s(delta) taken towards a wanted azimuth delta away (delta folded into [-90, 90] deg) is
/// therefore delta itself except on [-90, -90 + ramp) deg, where it falls linearly from +90 deg
/// to -90 deg + ramp: continuous modulo pi (s(-90) = s(+90) = +90 deg), a wanted azimuth exactly
/// 90 deg away still turns the platform (by +90 deg), and the one other zero of s, inside the
/// ramp, is unstable, so the platform never settles there. Both the wanted azimuth and the rest
/// use it.
inline TiltReference tiltFromDirection(const Eigen::Vector3d& d1, double phi3, double threshold,
                                       double rest, double ramp = kAzimuthRampDefault) {
  constexpr double kHalfPi = 1.57079632679489661923;
  TiltReference r;
  const double horizontal = std::hypot(d1[0], d1[1]);
  const double tilt = std::atan2(horizontal, d1[2]);  // 0..pi
  const double along = d1[0] * std::cos(phi3) + d1[1] * std::sin(phi3);
  r.phi2 = std::atan2(along, d1[2]);
  // An angle difference folded into [-pi/2, pi/2]: phi3 and phi3 + pi are the same shaft
  // direction (with -phi2), so the nearest equivalent is at most 90 deg away.
  auto fold = [](double angle) {
    double d = wrapToPi(angle);
    if (d > kHalfPi) d -= 2 * kHalfPi;
    if (d < -kHalfPi) d += 2 * kHalfPi;
    return d;
  };
  // The step s(delta) of the comment above: the fold with its jump at -90 deg spread over the ramp.
  auto step = [&](double angle) {
    const double d = fold(angle);
    if (d >= -kHalfPi + ramp) return d;
    return kHalfPi - (d + kHalfPi) * (2 * kHalfPi - ramp) / ramp;
  };
  const double delta = horizontal > 0 ? step(std::atan2(d1[1], d1[0]) - phi3) : 0.0;
  r.weight = tilt * tilt / (tilt * tilt + threshold * threshold);
  // The rest azimuth modulo pi too: taken modulo 2 pi, a platform that has turned to
  // rest + pi (which the signed tilt allows) swung by 180 deg each time the wanted tilt passed
  // through zero, and that step made CVODE fail (docs/robustness.md).
  r.phi3 = r.weight * (phi3 + delta) + (1 - r.weight) * (phi3 + step(rest - phi3));
  return r;
}

/// The computed-torque controller: a pure function Q(t, q, qd) (plug it into CvodeIntegrator or
/// Rk4Integrator as the actuation). Its internal model may differ from the plant's (robustness).
class ComputedTorqueController {
 public:
  /// \param[in] model the controller's internal model (validated by the caller)
  ComputedTorqueController(const Model& model, FlightReference reference,
                           const ComputedTorqueOptions& options = {})
      : model_(model), model_ext_(std::make_shared<ExtendedControlModel>(model)),
        ref_(std::move(reference)), opt_(checked(options)), ws_(std::make_unique<Scratch>()) {}
  ComputedTorqueController(const ComputedTorqueController& o)
      : model_(o.model_), model_ext_(o.model_ext_), ref_(o.ref_), opt_(o.opt_),
        ws_(std::make_unique<Scratch>()) {}
  ComputedTorqueController(ComputedTorqueController&&) noexcept = default;
  ComputedTorqueController& operator=(const ComputedTorqueController& o) {
    if (this != &o) *this = ComputedTorqueController(o);
    return *this;
  }
  ComputedTorqueController& operator=(ComputedTorqueController&&) noexcept = default;
  ~ComputedTorqueController() = default;

  /// The actuation for the integrators: evaluate() without the condition number (a diagnostic).
  /// Allocation-free.
  VecTau<double> operator()(double t, const VecQ<double>& q, const VecQ<double>& qd) const {
    ControlOutput out;
    evaluateStructured(t, q, qd, out, false);
    return out.Q;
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
    ControlOutput out;
    evaluateStructured(t, q, qd, out, true);
    return out;
  }

  /// evaluate() on the dense reference: extendedControlMatricesDense() (30x30 LU) and a separate
  /// kinematics pass for horizontalAcceleration(), an independent formulation. For
  /// tests (tests/test_control_structured.cpp); allocates.
  ControlOutput evaluateDense(double t, const VecQ<double>& q, const VecQ<double>& qd) const;

  /// Horizontal acceleration of the system's mass centre from the external loads (lift, fins,
  /// drag; gravity is vertical): a pure function of the state, unlike z'' of the base, which
  /// depends on the internal torques through G.
  /// \param[out] other if given: the external force other than lift (translational drag and
  ///             the fin loads), world frame, divided by the total mass [m/s^2]
  Eigen::Vector2d horizontalAcceleration(const VecQ<double>& q, const VecQ<double>& qd,
                                         Eigen::Vector3d* other = nullptr) const;

  /// The actuation for the integrators with what its pass found: the torques of operator() and
  /// the affine split qdd = G Q + h (ExtendedControlMatrices::split) of the controller's model at
  /// (q, qd). When that model is the plant (its parameters and its loads; the integrators compare
  /// them, about 30 instructions), the plant's qdd there is G Q + h (to rounding), and the
  /// right-hand side uses it instead of a second pass of the same dynamics
  /// (detail::evaluateRhs()). The split points into this controller's scratch: valid until its
  /// next evaluation. Allocation-free.
  ActuationStep step(double t, const VecQ<double>& q, const VecQ<double>& qd) {
    ControlOutput out;
    evaluateStructured(t, q, qd, out, false);
    return ActuationStep{out.Q, &model_, &ws_->e.split};
  }

  const FlightReference& reference() const { return ref_; }
  const ComputedTorqueOptions& options() const { return opt_; }
  const Model& model() const { return model_; }

 private:
  /// `o` if its azimuth settings are usable: a zero threshold makes the blend weight 0/0 (NaN
  /// torques) at zero tilt; a ramp of zero width brings back the jump, and a wide one brings
  /// the unstable zero of the map near the stable one (60 deg apart at a 45 deg ramp, together
  /// at 90 deg, where a small error of one sign turns the platform the long way round).
  /// \throws InvalidInputError naming the option and the value
  static const ComputedTorqueOptions& checked(const ComputedTorqueOptions& o) {
    auto fail = [](const char* what, double v) {
      std::ostringstream os;
      os.precision(17);
      os << "ComputedTorqueOptions::" << what << v;
      throw InvalidInputError(os.str());
    };
    if (!(o.azimuth_tilt_threshold > 0) || !std::isfinite(o.azimuth_tilt_threshold))
      fail("azimuth_tilt_threshold: expected a positive angle [rad], got ", o.azimuth_tilt_threshold);
    if (!(o.azimuth_ramp > 0 && o.azimuth_ramp < kAzimuthRampMax))
      fail("azimuth_ramp: expected a width in (0, pi/4) [rad], got ", o.azimuth_ramp);
    return o;
  }

  /// The scratch of one evaluation (fixed size, tens of kB): each copy of the controller gets its own, so
  /// copies may run in parallel threads; one object must not be evaluated from two threads.
  struct Scratch {
    ExtendedWorkspace ext;      ///< extendedControlMatrices()
    ExtendedControlMatrices e;  ///< its result
  };

  /// horizontalAcceleration() from a kinematics and loads pass already done.
  Eigen::Vector2d horizontalFromLoads(const Mat3<double>& C01, const Mat3<double>& C02,
                                      const std::array<Vec3<double>, 4>& force,
                                      Eigen::Vector3d* other) const {
    const Eigen::Vector3d F1 = C01 * force[kB1];  // fins and drag act on B1 only
    Eigen::Vector3d F = F1;
    for (int b = 1; b < 4; ++b) F += C02 * force[b];
    const double m = model_.totalMass();
    if (other) *other = F1 / m;
    return F.head<2>() / m;
  }

  /// evaluate() on the structured path (extendedControlMatrices()); the values of its one
  /// kinematics pass (rotations, loads) also give the horizontal acceleration.
  /// Allocation-free.
  void evaluateStructured(double t, const VecQ<double>& q, const VecQ<double>& qd,
                          ControlOutput& out, bool with_condition) const;

  /// The control law of the file comment from the extended system e and the horizontal
  /// acceleration a_c (with f_other) at (t, q, qd); C01 = rotationZYX(roll, pitch, yaw), from
  /// the caller's kinematics pass.
  void controlLaw(double t, const VecQ<double>& q, const VecQ<double>& qd,
                  const ExtendedControlMatrices& e, const Mat3<double>& C01, const Eigen::Vector2d& a_c,
                  const Eigen::Vector3d& f_other, ControlOutput& out, bool with_condition) const;

  /// 2-norm condition number sqrt(lambda_max / lambda_min) of m^T m (adequate for the values
  /// around 10 met here; reported, not used for the solve).
  template <typename Mat> static double conditionNumber(const Mat& m) {
    const Eigen::SelfAdjointEigenSolver<Mat> es(m.transpose() * m, Eigen::EigenvaluesOnly);
    const auto& ev = es.eigenvalues();  // ascending
    return ev[0] > 0 ? std::sqrt(ev[ev.size() - 1] / ev[0]) : std::numeric_limits<double>::infinity();
  }

  Model model_;
  std::shared_ptr<const ExtendedControlModel> model_ext_;  ///< immutable, shared by copies
  FlightReference ref_;
  ComputedTorqueOptions opt_;
  std::unique_ptr<Scratch> ws_;  ///< allocated once per object (never during an evaluation)
};

// The members that evaluate the controller (ACUAV_COMPILED_BODY: fwd.hpp).
#if ACUAV_COMPILED_BODY
ACUAV_COMPILED_INLINE ControlOutput ComputedTorqueController::evaluateDense(double t, const VecQ<double>& q,
                                                                           const VecQ<double>& qd) const {
  ControlOutput out;
  const ExtendedControlMatrices e =
      extendedControlMatricesDense(*model_ext_, q, qd);
  Eigen::Vector3d f_other;
  const Eigen::Vector2d a_c = horizontalAcceleration(q, qd, &f_other);
  controlLaw(t, q, qd, e, rotationZYX(q[kRoll], q[kPitch], q[kYaw]), a_c, f_other, out, true);
  return out;
}

ACUAV_COMPILED_INLINE Eigen::Vector2d ComputedTorqueController::horizontalAcceleration(const VecQ<double>& q,
                                                                                     const VecQ<double>& qd,
                                                                                     Eigen::Vector3d* other) const {
  KinematicsTpl<double> k;
  LoadsTpl<double> l;
  computeKinematics(model_, q, qd, k);
  computeLoads(model_, qd, k, l);
  return horizontalFromLoads(k.C01, k.C02, l.force, other);
}

ACUAV_COMPILED_INLINE void ComputedTorqueController::evaluateStructured(double t, const VecQ<double>& q,
                                                                       const VecQ<double>& qd, ControlOutput& out,
                                                                       bool with_condition) const {
  Scratch& s = *ws_;
  extendedControlMatrices(*model_ext_, q, qd, s.ext, s.e);
  const KinematicsTpl<double>& k = s.ext.value.kin;
  Eigen::Vector3d f_other;
  const Eigen::Vector2d a_c = horizontalFromLoads(k.C01, k.C02, s.ext.value.loads.force, &f_other);
  controlLaw(t, q, qd, s.e, k.C01, a_c, f_other, out, with_condition);
}

ACUAV_COMPILED_INLINE void ComputedTorqueController::controlLaw(double t, const VecQ<double>& q, const VecQ<double>& qd,
                                                               const ExtendedControlMatrices& e,
                                                               const Mat3<double>& C01,
                                                               const Eigen::Vector2d& a_c,
                                                               const Eigen::Vector3d& f_other, ControlOutput& out,
                                                               bool with_condition) const {
  out.x = ref_.x.evaluate(t);
  out.y = ref_.y.evaluate(t);
  out.z = ref_.z.evaluate(t);
  out.yaw = ref_.yaw.evaluate(t);
  const double g = model_.g();

  // Yaw, Eq. (6.4): second-order error, PD with acceleration feedforward.
  const double v_yaw = out.yaw.acc + opt_.yaw.kd * (out.yaw.vel - qd[kYaw]) +
                       opt_.yaw.kp * wrapToPi(out.yaw.pos - q[kYaw]);

  // x-y cascade, Eq. (6.5): PID on the velocity error (its integral is the position error),
  // output a tilt [rad], times g an acceleration; the D part uses the mass-centre acceleration.
  // a_c: the mass-centre acceleration; f_other: external force besides lift and gravity, per
  // unit mass (horizontalAcceleration()).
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
    d1.noalias() = C01.transpose() * d0;
  } else {
    d1 = Rz(q[kYaw]).transpose() * d0;
  }
  const TiltReference tr =
      tiltFromDirection(d1, q[kPhi3], opt_.azimuth_tilt_threshold, opt_.azimuth_rest, opt_.azimuth_ramp);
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
    // Eigen's closed-form 4x4 inverse (cofactors, vectorized): 0.23 k instructions against
    // 1.07 k for PartialPivLU (compute and solve), callgrind. Its error is cond * eps as the
    // LU's at the condition numbers here (about 10, metric condition_max); a singular matrix
    // gives non-finite torques, caught below.
    out.Q.noalias() = Msys.inverse() * rhs;
    if (with_condition || !out.Q.allFinite()) out.condition = conditionNumber(Msys);
  } else {
    // Tc22 from the literal torque PD; the other three rows solve for T1c3, T233, T243.
    const double tc22 = opt_.tilt.kp * (tr.phi2 - q[kPhi2]) - opt_.tilt.kd * qd[kPhi2];
    const int rows[3] = {kRowJerkZ, kRowYawAcc, kRowAzimuthAcc};
    const int cols[3] = {kT1c3, kT233, kT243};
    Eigen::Matrix3d M3;
    Eigen::Vector3d b3;
    for (int i = 0; i < 3; ++i) {  // coeff(): constant in-range indices, no range assertion
      for (int j = 0; j < 3; ++j) M3(i, j) = Msys.coeff(rows[i], cols[j]);
      b3[i] = rhs.coeff(rows[i]) - Msys.coeff(rows[i], kTc22) * tc22;
    }
    const Eigen::Vector3d s = M3.inverse() * b3;  // closed form, as the 4x4 above
    out.Q << s[0], tc22, s[1], s[2];
    out.v[kRowTiltAcc] = e.L[kRowTiltAcc] + Msys.row(kRowTiltAcc) * out.Q;
    if (with_condition || !out.Q.allFinite()) out.condition = conditionNumber(M3);
  }
  if (!out.Q.allFinite()) {
    std::ostringstream os;
    os.precision(17);
    os << "computed torque: non-finite torques at t = " << t << " s (condition number "
       << out.condition << " of the controlled-output matrix): it is singular there, or the "
       << "state has diverged (e.g. an explicit step too large for the stiff torque servo)";
    throw SingularConfigurationError(ErrorReason::kNonFiniteResult, os.str());
  }
}

#endif  // ACUAV_COMPILED_BODY

}  // namespace acuav
