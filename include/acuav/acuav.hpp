/// \file acuav.hpp
/// \brief Umbrella header: everything of acuav that needs only Eigen.
#pragma once

#include "acuav/fwd.hpp"
#include "acuav/math/rotation.hpp"
#include "acuav/model.hpp"
#include "acuav/state.hpp"
#include "acuav/kinematics/influence_coefficients.hpp"
#include "acuav/dynamics/aerodynamics.hpp"
#include "acuav/dynamics/newton_euler.hpp"
#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/mechanism/stewart.hpp"
