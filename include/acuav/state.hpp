/// \file state.hpp
/// \brief Named indices into q (10), Q (4), R (20) and the integrators' stacked state
///        x = [q; qd] (20), and their external names (CSV, CLI).
#pragma once

#include <array>

#include "acuav/fwd.hpp"

namespace acuav {

/// Indices into q, qd, qdd, Eq. (2.5).
enum Coord : int {
  kX = 0, kY = 1, kZ = 2,
  kRoll = 3,   ///< phi1'
  kPitch = 4,  ///< phi2'
  kYaw = 5,    ///< phi3'
  kPhi2 = 6,   ///< tilt of B2 about u2^(c)
  kPhi3 = 7,   ///< azimuth of B2 about u3^(1)
  kTheta3 = 8, ///< lower propeller B3
  kTheta4 = 9  ///< upper propeller B4
};

/// Indices into the integrators' stacked state x = [q; qd] (dim 20, integration/common.hpp):
/// the coordinates at their Coord index, then their rates at kNq + Coord. For instance
/// x[kXPhi2] = q[kPhi2] and x[kXPhi2Dot] = qd[kPhi2]; xq(kPhi2) and xqd(kPhi2) give the same.
enum StateIndex : int {
  kXx = 0, kXy, kXz, kXRoll, kXPitch, kXYaw, kXPhi2, kXPhi3, kXTheta3, kXTheta4,
  kXxDot, kXyDot, kXzDot, kXRollDot, kXPitchDot, kXYawDot, kXPhi2Dot, kXPhi3Dot, kXTheta3Dot,
  kXTheta4Dot
};
/// The index of coordinate c in x = [q; qd].
constexpr int xq(Coord c) { return static_cast<int>(c); }
/// The index of the rate of coordinate c in x = [q; qd].
constexpr int xqd(Coord c) { return kNq + static_cast<int>(c); }
static_assert(kXTheta4Dot == 2 * kNq - 1 && xqd(kPhi2) == kXPhi2Dot && xq(kYaw) == kXYaw,
              "StateIndex follows x = [q; qd]");

/// Indices into Q, Eq. (3.84).
enum Torque : int { kT1c3 = 0, kTc22 = 1, kT233 = 2, kT243 = 3 };

/// Indices into R, list after Eq. (3.85).
enum Reaction : int {
  kF1c1 = 0, kF1c2, kF1c3, kFc21, kFc22, kFc23, kF231, kF232, kF233, kF241, kF242, kF243,
  kM1c1, kM1c2, kMc21, kMc23, kM231, kM232, kM241, kM242
};

inline constexpr std::array<const char*, kNq> kCoordNames = {
    "x", "y", "z", "phi1p", "phi2p", "phi3p", "phi2", "phi3", "theta3", "theta4"};
inline constexpr std::array<const char*, kNQ> kTorqueNames = {"T1c3", "Tc22", "T233", "T243"};
inline constexpr std::array<const char*, kNR> kReactionNames = {
    "F1c1", "F1c2", "F1c3", "Fc21", "Fc22", "Fc23", "F231", "F232", "F233", "F241",
    "F242", "F243", "M1c1", "M1c2", "Mc21", "Mc23", "M231", "M232", "M241", "M242"};

}  // namespace acuav
