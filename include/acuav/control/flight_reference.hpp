/// \file flight_reference.hpp
/// \brief The reference of the computed-torque controller: position of the base point B and
///        the base yaw phi3', each a schedule of rest-to-rest quintics with holds.
#pragma once

#include <algorithm>
#include <vector>

#include "acuav/control/trajectory.hpp"

namespace acuav {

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

}  // namespace acuav
