/// \file test_pch.hpp
/// \brief The precompiled header of the test files when -DACUAV_TEST_PCH=ON (tests/CMakeLists.txt):
///        the heavy headers that most test files include, and explicit instantiation
///        declarations of the dynamics that tests/test_pch.cpp compiles once. Nothing here may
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

// The dynamics that nearly every test file instantiates, in double and in the AutoDiff scalar
// of the integrators' exact Jacobian (integration/jacobian.hpp), are compiled once, in
// tests/test_pch.cpp; here they are only declared (explicit instantiation declarations), so
// that no test file instantiates and optimises them again.
namespace acuav::test_pch {
using AD10 = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNq, 1>>;
}  // namespace acuav::test_pch

#define ACUAV_TEST_PCH_INSTANTIATE(EXTERN, S)                                                      \
  EXTERN template ::acuav::VecQ<S> acuav::reducedDynamics<S>(                                     \
      const ModelTpl<S>&, const VecQ<S>&, const VecQ<S>&, const VecTau<S>&, const LoadOptions&,   \
      ReducedWorkspaceTpl<S>&);                                                                   \
  EXTERN template ::acuav::DynamicsResultTpl<S> acuav::forwardDynamicsStructured<S>(              \
      const ModelTpl<S>&, const VecQ<S>&, const VecQ<S>&, const VecTau<S>&, const LoadOptions&,   \
      ReducedWorkspaceTpl<S>&);

ACUAV_TEST_PCH_INSTANTIATE(extern, double)
ACUAV_TEST_PCH_INSTANTIATE(extern, ::acuav::test_pch::AD10)
