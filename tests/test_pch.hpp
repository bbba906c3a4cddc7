/// \file test_pch.hpp
/// \brief The precompiled header of the test files when -DACUAV_TEST_PCH=ON (tests/CMakeLists.txt):
///        the heavy headers that most test files include. The dynamics' explicit
///        instantiations live in acuav::compiled, which the test files link. Nothing here may
///        depend on a macro that a test file defines before its includes.
#pragma once

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include "acuav/acuav.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"
#include "acuav/integration/rk4.hpp"
#include "acuav/io/trajectory_csv.hpp"
#if __has_include(<cvode/cvode.h>)
#include "acuav/integration/cvode.hpp"
#include "acuav/scenario/run.hpp"
#endif
#if __has_include(<nlohmann/json.hpp>)
#include <nlohmann/json.hpp>

#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#endif

// The dynamics that the test files instantiate (double; the AutoDiff scalars of the exact
// Jacobian, the controller and linearize()) are compiled once, in acuav::compiled, which every
// test file but test_allocation links (tests/CMakeLists.txt): with ACUAV_COMPILED the headers
// declare them `extern`, so that no test file instantiates and optimises them again.
