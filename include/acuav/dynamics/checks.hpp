/// \file checks.hpp
/// \brief Input checks shared by every direct-dynamics path, and the result type.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "acuav/dynamics/aerodynamics.hpp"

namespace acuav {

/// The result of forwardDynamics().
template <typename S>
struct DynamicsResultTpl {
  VecQ<S> qdd;  ///< generalized accelerations (dim 10)
  VecR<S> R;    ///< structural reactions (dim 20), order of state.hpp
};
using DynamicsResult = DynamicsResultTpl<double>;

/// Smallest |cos(pitch)| accepted; the RFB-321 base angles are singular at pitch = +-90 deg.
constexpr double kGimbalLockTolerance = 1e-6;
/// Smallest reciprocal condition estimate of [N -D] accepted.
constexpr double kMinReciprocalCondition = 1e-14;

namespace detail {
/// Throws std::invalid_argument if any entry is NaN or Inf, naming the vector and the index.
template <typename Vec> void requireFinite(const Vec& v, const char* name) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(value(v[i]))) {
      std::ostringstream os;
      os << name << "[" << i << "]: expected a finite number, got " << value(v[i]);
      throw std::invalid_argument(os.str());
    }
}

template <typename S> void requireNoGimbalLock(const VecQ<S>& q) {
  using std::cos;
  const double cp = std::cos(value(q[kPitch]));
  if (std::abs(cp) < kGimbalLockTolerance) {
    std::ostringstream os;
    os.precision(17);
    os << "singular configuration: gimbal lock of the base, pitch phi2' = " << value(q[kPitch])
       << " rad (|cos| = " << std::abs(cp) << " < 1e-6); the RFB-321 angles of Eq. (2.9) "
       << "cannot represent this attitude";
    throw SingularConfigurationError(os.str());
  }
}

}  // namespace detail

}  // namespace acuav
