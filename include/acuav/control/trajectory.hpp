/// \file trajectory.hpp
/// \brief Reference trajectories for the closed loop of Section 6.3: quintic polynomial
///        segments (the Simulink "Polynomial Trajectory" block), piecewise schedules with holds
///        between the segments, and rotation trajectories (the "Rotation Trajectory" block):
///        a yaw angle schedule and a rotation about a fixed axis with quintic time scaling.
///
/// Every sample carries position, velocity, acceleration, jerk and snap: the altitude loop is
/// third order (dynamic extension, docs/control.md) and needs the jerk as feedforward.
/// Needs Eigen only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "acuav/math/scalar.hpp"
#include "acuav/errors.hpp"

namespace acuav {

/// One sample of a scalar reference: value and its first four time derivatives.
struct TrajectorySample {
  double pos = 0;   ///< r(t)
  double vel = 0;   ///< r'(t)
  double acc = 0;   ///< r''(t)
  double jerk = 0;  ///< r'''(t)
  double snap = 0;  ///< r''''(t)
};

namespace detail {
inline void requireFiniteArg(double v, const char* name) {
  if (!std::isfinite(v)) {
    std::ostringstream os;
    os.precision(17);
    os << name << ": expected a finite number, got " << v;
    throw InvalidInputError(os.str());
  }
}
}  // namespace detail

/// A quintic polynomial r(t) = sum_k c_k (t - t0)^k on [t0, t1] with prescribed position,
/// velocity and acceleration at both ends (six conditions, six coefficients). evaluate()
/// clamps t into [t0, t1]; holds between segments are PiecewiseTrajectory's job.
class QuinticSegment {
 public:
  /// Boundary state at one end of a segment.
  struct Boundary {
    double pos = 0, vel = 0, acc = 0;
  };

  QuinticSegment() = default;

  /// General boundary conditions. \throws InvalidInputError unless t1 > t0 and all finite.
  QuinticSegment(double t0, double t1, Boundary b0, Boundary b1) : t0_(t0), t1_(t1) {
    detail::requireFiniteArg(t0, "quintic t0");
    detail::requireFiniteArg(t1, "quintic t1");
    for (double v : {b0.pos, b0.vel, b0.acc, b1.pos, b1.vel, b1.acc})
      detail::requireFiniteArg(v, "quintic boundary value");
    if (!(t1 > t0)) {
      std::ostringstream os;
      os.precision(17);
      os << "quintic segment: expected t1 > t0, got t0 = " << t0 << ", t1 = " << t1;
      throw InvalidInputError(os.str());
    }
    const double T = t1 - t0, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    c_[0] = b0.pos;
    c_[1] = b0.vel;
    c_[2] = 0.5 * b0.acc;
    // The remaining three from the end conditions (closed form of the 3x3 solve).
    const double d0 = b1.pos - (c_[0] + c_[1] * T + c_[2] * T2);
    const double d1 = b1.vel - (c_[1] + 2 * c_[2] * T);
    const double d2 = b1.acc - 2 * c_[2];
    c_[3] = (10 * d0 - 4 * d1 * T + 0.5 * d2 * T2) / T3;
    c_[4] = (-15 * d0 + 7 * d1 * T - d2 * T2) / T4;
    c_[5] = (6 * d0 - 3 * d1 * T + 0.5 * d2 * T2) / T5;
  }

  /// Rest-to-rest: p0 -> p1 with zero velocity and acceleration at both ends,
  /// r = p0 + (p1 - p0) (10 s^3 - 15 s^4 + 6 s^5), s = (t - t0) / (t1 - t0).
  static QuinticSegment restToRest(double t0, double t1, double p0, double p1) {
    return QuinticSegment(t0, t1, {p0, 0, 0}, {p1, 0, 0});
  }

  double t0() const { return t0_; }
  double t1() const { return t1_; }

  /// The sample at t, with t clamped into [t0, t1] (the derivatives are those of the boundary).
  TrajectorySample evaluate(double t) const {
    const double tau = std::clamp(t, t0_, t1_) - t0_;
    TrajectorySample s;
    // Horner for r and its derivatives.
    const double* c = c_;
    s.pos = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
    s.vel = c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])));
    s.acc = 2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]));
    s.jerk = 6 * c[3] + tau * (24 * c[4] + tau * 60 * c[5]);
    s.snap = 24 * c[4] + tau * 120 * c[5];
    return s;
  }

  /// Coefficient c_k of (t - t0)^k, k = 0..5.
  double coefficient(int k) const { return c_[k]; }

 private:
  double t0_ = 0, t1_ = 1;
  double c_[6] = {0, 0, 0, 0, 0, 0};
};

/// A scalar schedule made of quintic segments in time order, holding the value between them:
/// before the first segment the initial value, between two segments the end value of the
/// earlier one (velocity and acceleration zero: the segments are meant to be rest-to-rest),
/// after the last the final value. With rest-to-rest segments that chain (each starts where
/// the previous one ended) position, velocity and acceleration are continuous; the jerk jumps
/// at the segment ends (a rest-to-rest quintic starts and ends with jerk 60 d / T^3 != 0).
class PiecewiseTrajectory {
 public:
  /// A constant hold at `initial` (no segments).
  explicit PiecewiseTrajectory(double initial = 0) : initial_(initial) {
    detail::requireFiniteArg(initial, "trajectory initial value");
  }

  /// Appends a rest-to-rest segment from the current end value to `target` over [t0, t1].
  /// \throws InvalidInputError if t0 is before the end of the previous segment.
  PiecewiseTrajectory& moveTo(double t0, double t1, double target) {
    if (!segments_.empty() && t0 < segments_.back().t1()) {
      std::ostringstream os;
      os.precision(17);
      os << "trajectory segment: expected t0 >= " << segments_.back().t1()
         << " (the end of the previous segment), got " << t0;
      throw InvalidInputError(os.str());
    }
    segments_.push_back(QuinticSegment::restToRest(t0, t1, finalValue(), target));
    return *this;
  }

  /// The sample at t (holds outside the segments).
  TrajectorySample evaluate(double t) const {
    TrajectorySample s;
    s.pos = initial_;
    for (const QuinticSegment& seg : segments_) {
      if (t < seg.t0()) return s;  // hold before this segment
      if (t <= seg.t1()) return seg.evaluate(t);
      s = TrajectorySample{};
      s.pos = seg.evaluate(seg.t1()).pos;  // hold after it (exactly at rest)
    }
    return s;
  }

  double initialValue() const { return initial_; }
  double finalValue() const { return segments_.empty() ? initial_ : segments_.back().evaluate(segments_.back().t1()).pos; }
  const std::vector<QuinticSegment>& segments() const { return segments_; }
  /// The segment boundaries (where the jerk jumps): integrator breakpoints.
  std::vector<double> breakpoints() const {
    std::vector<double> b;
    for (const QuinticSegment& s : segments_) {
      b.push_back(s.t0());
      b.push_back(s.t1());
    }
    return b;
  }

 private:
  double initial_ = 0;
  std::vector<QuinticSegment> segments_;
};

/// Wraps an angle into (-pi, pi].
inline double wrapToPi(double a) {
  a = std::remainder(a, 2 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2 * kPi : a;
}

/// A yaw (heading) schedule: a PiecewiseTrajectory on the unwrapped angle [rad]. `rotateTo`
/// with `shortest = true` goes the short way round (the target is taken modulo 2 pi); the
/// sample's angle is unwrapped (continuous), so compare it with the yaw through wrapToPi of the
/// difference.
class YawTrajectory {
 public:
  explicit YawTrajectory(double initial = 0) : traj_(initial) {}
  YawTrajectory& rotateTo(double t0, double t1, double target, bool shortest = false) {
    const double from = traj_.finalValue();
    const double to = shortest ? from + wrapToPi(target - from) : target;
    traj_.moveTo(t0, t1, to);
    return *this;
  }
  TrajectorySample evaluate(double t) const { return traj_.evaluate(t); }
  const PiecewiseTrajectory& angle() const { return traj_; }
  std::vector<double> breakpoints() const { return traj_.breakpoints(); }

 private:
  PiecewiseTrajectory traj_;
};

/// A rotation R0 -> R1 about the fixed axis of R0^T R1 with a rest-to-rest quintic time
/// scaling s(t) (the Simulink "Rotation Trajectory" block with polynomial time scaling):
/// R(t) = R0 Exp(s(t) theta n). Angular velocity and acceleration are resolved in the world
/// frame: omega = s' theta R0 n, alpha = s'' theta R0 n (fixed axis, so no cross term).
class RotationSegment {
 public:
  struct Sample {
    Eigen::Matrix3d R;      ///< attitude
    Eigen::Vector3d omega;  ///< angular velocity (world frame)
    Eigen::Vector3d alpha;  ///< angular acceleration (world frame)
  };

  RotationSegment(double t0, double t1, const Eigen::Matrix3d& R0, const Eigen::Matrix3d& R1)
      : R0_(R0), s_(QuinticSegment::restToRest(t0, t1, 0.0, 1.0)) {
    const Eigen::AngleAxisd aa(R0.transpose() * R1);
    theta_ = aa.angle();  // in [0, pi]: the short way
    axis_ = aa.axis();
  }

  Sample evaluate(double t) const {
    const TrajectorySample s = s_.evaluate(t);
    Sample out;
    out.R = R0_ * Eigen::AngleAxisd(s.pos * theta_, axis_).toRotationMatrix();
    const Eigen::Vector3d w_axis = R0_ * axis_ * theta_;
    out.omega = s.vel * w_axis;
    out.alpha = s.acc * w_axis;
    return out;
  }
  double angle() const { return theta_; }
  const Eigen::Vector3d& axis() const { return axis_; }

 private:
  Eigen::Matrix3d R0_;
  QuinticSegment s_;
  double theta_ = 0;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
};

}  // namespace acuav
