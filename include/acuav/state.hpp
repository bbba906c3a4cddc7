/// \file state.hpp
/// \brief Named indices into q (10), Q (4) and R (20), and their external names (CSV, CLI).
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
