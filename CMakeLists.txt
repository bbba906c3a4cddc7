cmake_minimum_required(VERSION 3.16)
project(acuav VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Multibody dynamics of an articulated coaxial-rotor UAV")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(ACUAV_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(ACUAV_BUILD_CLI "Build the acuav command-line program" ${PROJECT_IS_TOP_LEVEL})
option(ACUAV_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(ACUAV_BUILD_BENCHMARKS "Build the Google Benchmark suite (acuav_bench)" OFF)
option(ACUAV_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ACUAV_WERROR "Treat warnings as errors for the project's own code" OFF)
option(ACUAV_BUILD_REPLAY "Build the page template of `acuav replay` from web/replay (needs node and npm)" ${PROJECT_IS_TOP_LEVEL})
option(ACUAV_TEST_PCH "Compile the tests with one shared precompiled header (tests/test_pch.hpp)" OFF)
# ACUAV_BUILD_PYTHON (the pybind11 module, python/) is declared below, once it is known whether
# Python 3, NumPy and pybind11 are present.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---- ACUAV_ARCH: the instruction set of the project's own binaries --------------------------
# Empty (the default): the compiler's portable x86-64 baseline, which runs on any x86-64 CPU.
# x86-64-v2, x86-64-v3 or x86-64-v4 (the psABI levels; v3 = AVX2, FMA, BMI2): every target of
# this build gets -march=<level> (the CLI, the Python module, the tests, the benchmarks and the
# installed acuav::compiled), and the CLI and the module refuse to start on a CPU without it
# (src/arch_check.cpp) instead of dying of SIGILL. For a cluster whose nodes share one level;
# FMA contraction rounds differently, so the outputs of two builds differ in the last digits
# (docs/cluster.md, docs/performance.md "ACUAV_ARCH"). acuav::compiled passes the flag on to
# its consumers: Eigen aligns its fixed-size types to 32 bytes under AVX and to 16 without, so a
# consumer compiled for the baseline would not agree on the layout of the types it exchanges
# with the compiled instantiations. The header-only targets carry no flag.
set(ACUAV_ARCH "" CACHE STRING
    "Instruction set of the project's binaries: empty (portable default), x86-64-v2, x86-64-v3 or x86-64-v4")
if(NOT ACUAV_ARCH STREQUAL "")
  if(NOT ACUAV_ARCH MATCHES "^x86-64-v[234]$")
    message(FATAL_ERROR "ACUAV_ARCH=${ACUAV_ARCH}: expected empty, x86-64-v2, x86-64-v3 or x86-64-v4 "
                        "(the x86-64 levels that the binaries can check at start-up)")
  endif()
  include(CheckCXXCompilerFlag)
  string(REGEX REPLACE "^x86-64-v" "" _acuav_arch_level "${ACUAV_ARCH}")
  check_cxx_compiler_flag(-march=${ACUAV_ARCH} ACUAV_HAVE_MARCH_V${_acuav_arch_level})
  if(NOT ACUAV_HAVE_MARCH_V${_acuav_arch_level})
    message(FATAL_ERROR "ACUAV_ARCH=${ACUAV_ARCH}: the compiler rejects -march=${ACUAV_ARCH} "
                        "(GCC >= 11 or Clang >= 12 on x86-64 accept it)")
  endif()
  add_compile_options(-march=${ACUAV_ARCH})
  message(STATUS "acuav: binaries built for ${ACUAV_ARCH} (-march=${ACUAV_ARCH})")
endif()
# The start-up check of that level, compiled for the baseline so that it runs on any x86-64 CPU
# (an OBJECT library: its constructor is linked even though nothing calls it).
add_library(acuav_arch_check OBJECT src/arch_check.cpp)
set_target_properties(acuav_arch_check PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(NOT ACUAV_ARCH STREQUAL "")
  target_compile_options(acuav_arch_check PRIVATE -march=x86-64)
  target_compile_definitions(acuav_arch_check PRIVATE ACUAV_ARCH_LEVEL=${_acuav_arch_level})
endif()

# ---- acuav::acuav : header-only core, needs Eigen only -------------------------------------
add_library(acuav INTERFACE)
add_library(acuav::acuav ALIAS acuav)
target_include_directories(acuav INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(acuav INTERFACE cxx_std_17)
target_link_libraries(acuav INTERFACE Eigen3::Eigen)
target_compile_definitions(acuav INTERFACE ACUAV_VERSION="${PROJECT_VERSION}")

# ---- acuav::compiled : the dynamics compiled once (explicit instantiations) ----------------
# A static library with the instantiations for double and for the AutoDiff scalars of the exact
# Jacobian, the controller and the linearization, and the one out-of-line definition of the
# controller's evaluation, linearize() and the modal analysis: one source per group under
# src/compiled/ (dynamics_double, solve_jacobian, controller, linearize), compiled side by side.
# Linking it defines ACUAV_COMPILED, so that the headers declare those instantiations `extern` and
# a program does not compile them again (docs/performance.md: compile times). Header-only use
# (acuav::acuav) is unchanged. Never a unity build: each source sets the macros of fwd.hpp before
# its first include.
add_library(acuav_compiled STATIC src/compiled/dynamics_double.cpp src/compiled/solve_jacobian.cpp
            src/compiled/controller.cpp src/compiled/linearize.cpp)
add_library(acuav::compiled ALIAS acuav_compiled)
set_target_properties(acuav_compiled PROPERTIES EXPORT_NAME compiled POSITION_INDEPENDENT_CODE ON
                      UNITY_BUILD OFF)
target_link_libraries(acuav_compiled PUBLIC acuav PRIVATE $<BUILD_INTERFACE:acuav_warnings>)
target_compile_definitions(acuav_compiled INTERFACE ACUAV_COMPILED)
if(NOT ACUAV_ARCH STREQUAL "")
  target_compile_options(acuav_compiled INTERFACE -march=${ACUAV_ARCH})  # the layout (ACUAV_ARCH above)
endif()

# ---- acuav::cvode : the CVODE integrator (SUNDIALS 6.4) ------------------------------------
find_package(SUNDIALS 6.4 QUIET COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
if(SUNDIALS_FOUND)
  add_library(acuav_cvode INTERFACE)
  add_library(acuav::cvode ALIAS acuav_cvode)
  set_target_properties(acuav_cvode PROPERTIES EXPORT_NAME cvode)
  target_link_libraries(acuav_cvode INTERFACE acuav SUNDIALS::cvode SUNDIALS::nvecserial
                        SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
  # scenario/run.hpp runs CVODE scenarios only where this target is linked.
  target_compile_definitions(acuav_cvode INTERFACE ACUAV_HAVE_CVODE=1)
endif()

# ---- acuav::io : JSON parameter and scenario files (nlohmann-json) -------------------------
find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND)
  add_library(acuav_io INTERFACE)
  add_library(acuav::io ALIAS acuav_io)
  set_target_properties(acuav_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(acuav_io INTERFACE acuav nlohmann_json::nlohmann_json)
endif()

# ---- acuav_runner : runScenario() compiled once (internal, not installed) -------------------
# The run of scenario/run.hpp, with the integrators and the controller it instantiates, in one
# static library (src/compiled/runner.cpp), so that the CLI, the tests, the examples, the
# benchmarks and the Python module do not each compile it again (docs/performance.md: compile
# times). Linking it defines ACUAV_COMPILED_RUNNER; with SUNDIALS it runs CVODE too.
add_library(acuav_runner STATIC src/compiled/runner.cpp)
set_target_properties(acuav_runner PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(acuav_runner PUBLIC acuav acuav_compiled PRIVATE acuav_warnings)
if(TARGET acuav_cvode)
  target_link_libraries(acuav_runner PUBLIC acuav_cvode)
endif()
target_compile_definitions(acuav_runner INTERFACE ACUAV_COMPILED_RUNNER)

# ---- project-internal warning flags --------------------------------------------------------
add_library(acuav_warnings INTERFACE)
target_compile_options(acuav_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${ACUAV_WERROR}>:-Werror>)
if(ACUAV_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized in libstdc++ (std::function, std::regex) once the
  # sanitizers instrument it; that warning stays on in the normal -Werror build.
  target_compile_options(acuav_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(acuav_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(ACUAV_BUILD_CLI)
  add_subdirectory(src)
  if(ACUAV_BUILD_REPLAY)
    add_subdirectory(web)
  endif()
endif()

# ---- Python bindings (python/): on when Python 3 development files, NumPy and pybind11 are
# found (Debian: python3-dev python3-numpy pybind11-dev). Debian's /usr/bin/python3 is the
# default interpreter: the python3 first on PATH may be a build without NumPy. Never together
# with the sanitizers (an instrumented module does not load into an uninstrumented python3).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter of the bindings")
endif()
set(_acuav_python_default OFF)
if(NOT ACUAV_SANITIZE AND nlohmann_json_FOUND)
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(_acuav_python_default ON)
    endif()
  endif()
endif()
option(ACUAV_BUILD_PYTHON "Build the Python package acuav (pybind11), target acuav_python"
       ${_acuav_python_default})
if(ACUAV_BUILD_PYTHON)
  if(ACUAV_SANITIZE)
    message(FATAL_ERROR "ACUAV_BUILD_PYTHON and ACUAV_SANITIZE exclude each other: a sanitized "
                        "module does not import into python3")
  endif()
  add_subdirectory(python)
endif()
if(ACUAV_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ACUAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ACUAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# ---- install + acuavConfig.cmake -----------------------------------------------------------
set(_acuav_targets acuav acuav_compiled)
if(TARGET acuav_cvode)
  list(APPEND _acuav_targets acuav_cvode)
endif()
if(TARGET acuav_io)
  list(APPEND _acuav_targets acuav_io)
endif()
install(TARGETS ${_acuav_targets} EXPORT acuavTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT acuavTargets NAMESPACE acuav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/acuav)
configure_package_config_file(cmake/acuavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/acuavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/acuav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/acuavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/acuavConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/acuavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/acuav)
