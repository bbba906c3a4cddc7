/// \file scalar.hpp
/// \brief What every floor shares about scalars: pi, the double value of a scalar (double,
///        Eigen::AutoDiffScalar, acuav::Dual, and nestings of them), and the finiteness check of
///        the entry points.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include "acuav/state.hpp"

namespace acuav {

constexpr double kPi = 3.14159265358979323846;  ///< pi, the double nearest to it

namespace detail {
/// The double value of a scalar: the number itself, or the value of an AutoDiff / Dual scalar.
template <typename S> double value(const S& x) {
  if constexpr (std::is_arithmetic_v<S>) return static_cast<double>(x);
  else return value(x.value());
}

/// Throws InvalidInputError unless `v` is finite, naming it: a scalar as
/// "<name>: expected a finite number, got nan"; a vector by the first entry that is not, with
/// the component for the vectors of state.hpp (dim 10: q, qd; dim 4: Q):
/// "q[6] (phi2): expected a finite number, got nan".
template <typename T> void requireFinite(const T& v, const std::string& name) {
  if constexpr (std::is_arithmetic_v<T> || !std::is_base_of_v<Eigen::EigenBase<T>, T>) {
    if (!std::isfinite(value(v))) {
      std::ostringstream os;
      os << name << ": expected a finite number, got " << value(v);
      throw InvalidInputError(os.str());
    }
  } else {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(value(v[i]))) {
        std::ostringstream os;
        os << name << "[" << i << "]";
        if (v.size() == kNq) os << " (" << kCoordNames[static_cast<std::size_t>(i)] << ")";
        else if (v.size() == kNQ) os << " (" << kTorqueNames[static_cast<std::size_t>(i)] << ")";
        os << ": expected a finite number, got " << value(v[i]);
        throw InvalidInputError(os.str());
      }
  }
}
}  // namespace detail

}  // namespace acuav
