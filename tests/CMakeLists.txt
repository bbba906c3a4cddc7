find_package(Catch2 2 REQUIRED)
include(Catch)

# One executable per test file (tests/test_*.cpp), so that Eigen-heavy files compile in
# parallel and a failing file names itself. A file that needs CVODE or JSON says so in
# its name: test_cvode_*.cpp / test_sim_* link acuav::cvode, test_io_* link acuav::io.
add_library(acuav_catch_main OBJECT catch_main.cpp)
target_link_libraries(acuav_catch_main PUBLIC Catch2::Catch2 acuav_warnings)
if(ACUAV_SANITIZE)
  # Catch2's own main (its runner and reporters, no acuav code) is compiled without
  # optimization, still instrumented: at -O1 it was among the slowest files to compile under the
  # sanitizers (78 s against 13 s at -O0, 2 cores). The source's own options come after the
  # target's on the command line.
  set_source_files_properties(catch_main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS "-O0")
endif()

# The libraries and definitions of every test file (and of the precompiled header below,
# which must be built with exactly the same flags).
function(acuav_test_setup target)
  target_link_libraries(${target} PRIVATE Catch2::Catch2 acuav acuav_warnings)
  if(TARGET acuav_io)
    target_link_libraries(${target} PRIVATE acuav_io)
  endif()
  if(TARGET acuav_cvode)
    target_link_libraries(${target} PRIVATE acuav_cvode)
  endif()
  # The dynamics compiled once (explicit instantiations, ACUAV_COMPILED) and runScenario()
  # compiled once (acuav_runner, ACUAV_COMPILED_RUNNER), except for
  # test_allocation, which configures Eigen with macros before its includes: its solves must be
  # compiled under those macros.
  if(NOT target STREQUAL "test_allocation")
    target_link_libraries(${target} PRIVATE acuav_compiled acuav_runner)
  endif()
  target_compile_definitions(${target} PRIVATE
    ACUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ACUAV_CLI_PATH="$<$<TARGET_EXISTS:acuav_cli>:$<TARGET_FILE:acuav_cli>>"
    ACUAV_CLOSED_LOOP_PATH="$<$<TARGET_EXISTS:example_closed_loop>:$<TARGET_FILE:example_closed_loop>>")
endfunction()

# -DACUAV_TEST_PCH=ON (the CI's sanitizer build): Catch2, Eigen, nlohmann-json and the acuav
# headers are parsed once into one precompiled header that every test file reuses (the dynamics
# are compiled once, in acuav::compiled, for every build); on
# test_control_scenarios.cpp that took 88 s -> 71 s, and the whole sanitizer build 895 s ->
# 624 s together with Ninja and the unity CLI (scripts/run_tests.sh). Off by default, so that the normal build
# still proves that every test file includes what it uses. test_allocation.cpp configures Eigen
# with macros before its includes, so it never uses the shared header.
if(ACUAV_TEST_PCH)
  add_library(acuav_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/test_pch.cpp)
  acuav_test_setup(acuav_test_pch)
  target_precompile_headers(acuav_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test_pch.hpp)
endif()

file(GLOB ACUAV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM ACUAV_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_pch.cpp)
foreach(src IN LISTS ACUAV_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE acuav_catch_main)
  acuav_test_setup(${name})
  if(ACUAV_TEST_PCH AND NOT name STREQUAL "test_allocation")
    target_precompile_headers(${name} REUSE_FROM acuav_test_pch)
    target_link_libraries(${name} PRIVATE acuav_test_pch)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endforeach()

# With -DACUAV_TEST_PCH=ON the example programs reuse the tests' precompiled header as well:
# without it each parsed the acuav headers and instantiated their templates again (20-80 s each
# under the sanitizers). They then get the test files' flags and definitions, which the header
# requires; the programs' code is unchanged, and the normal build compiles them as a user does.
if(ACUAV_TEST_PCH)
  file(GLOB _acuav_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.cpp)
  foreach(src IN LISTS _acuav_examples)
    get_filename_component(ex ${src} NAME_WE)
    if(TARGET example_${ex})
      acuav_test_setup(example_${ex})
      target_precompile_headers(example_${ex} REUSE_FROM acuav_test_pch)
      target_link_libraries(example_${ex} PRIVATE acuav_test_pch)
    endif()
  endforeach()
endif()

# The soak test (examples/soak.cpp): 600 s of the closed-loop hover, about 25 s of
# wall time in Release; it fails on a NaN, a z error above its bounds or VmRSS growth above 10 %.
# `ctest -L soak` runs it alone, `ctest -LE soak` everything else. Not under the sanitizers
# (several times slower, and they change the memory picture it measures).
if(TARGET example_soak AND NOT ACUAV_SANITIZE)
  add_test(NAME soak_closed_loop_hover COMMAND example_soak)
  set_tests_properties(soak_closed_loop_hover PROPERTIES LABELS soak TIMEOUT 600)
endif()

# The example programs as a user runs them (examples/*.cpp): each must finish with exit 0. A
# smoke test of the programs; the numbers they print are checked by the test files.
set(_acuav_example_out ${CMAKE_CURRENT_BINARY_DIR}/example_output)
file(MAKE_DIRECTORY ${_acuav_example_out})
if(TARGET example_hover)
  add_test(NAME example_hover COMMAND example_hover ${_acuav_example_out}/hover.csv)
endif()
if(TARGET example_open_loop)
  add_test(NAME example_open_loop COMMAND example_open_loop
           ${PROJECT_SOURCE_DIR}/examples/scenarios/open_loop.json ${_acuav_example_out}/open_loop.csv)
endif()
if(TARGET example_custom_controller)
  add_test(NAME example_custom_controller COMMAND example_custom_controller)
endif()
if(TARGET example_stewart_demo)
  add_test(NAME example_stewart_demo COMMAND example_stewart_demo)
endif()
if(TARGET example_closed_loop)
  # --check: exit 3 when the scenario's own tracking targets (altitude, yaw) are missed.
  add_test(NAME example_closed_loop COMMAND example_closed_loop
           ${PROJECT_SOURCE_DIR}/examples/scenarios/altitude_yaw.json --out ${_acuav_example_out} --check)
endif()

# scripts/sweep_report.py (`acuav sweep-report`): its statistics against closed forms and its
# output, with Debian's Python (numpy, scipy, matplotlib); skipped without them.
execute_process(COMMAND /usr/bin/python3 -c "import numpy, scipy, matplotlib"
                RESULT_VARIABLE _acuav_py_modules OUTPUT_QUIET ERROR_QUIET)
if(_acuav_py_modules EQUAL 0)
  add_test(NAME sweep_report_py COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_report.py -v)
else()
  message(STATUS "sweep_report_py: /usr/bin/python3 lacks numpy, scipy or matplotlib; test skipped")
endif()

# src/arch_check.cpp, the start-up check of -DACUAV_ARCH builds: probes with the check for
# x86-64-v3 and -v4; under valgrind (AVX2, no AVX-512) v3 runs and v4 is refused, natively as
# /proc/cpuinfo says (tests/arch_check_test.sh). Compiled for the baseline like acuav_arch_check.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  foreach(_level 3 4)
    add_executable(acuav_arch_check_probe_v${_level} arch_check_probe.cpp ${PROJECT_SOURCE_DIR}/src/arch_check.cpp)
    target_compile_definitions(acuav_arch_check_probe_v${_level} PRIVATE ACUAV_ARCH_LEVEL=${_level})
    target_compile_options(acuav_arch_check_probe_v${_level} PRIVATE -march=x86-64)
  endforeach()
  add_test(NAME arch_check_probe COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/arch_check_test.sh
           $<TARGET_FILE:acuav_arch_check_probe_v3> $<TARGET_FILE:acuav_arch_check_probe_v4>)
  set_tests_properties(arch_check_probe PROPERTIES SKIP_RETURN_CODE 77)
endif()

# No TEST_CASE name may contain a ';': catch_discover_tests passes the names as a CMake list, so
# such a case would be split into pieces that run nothing and "pass" (scripts/check_test_names.py).
add_test(NAME test_case_names COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_test_names.py
         ${ACUAV_TEST_SOURCES})

# Docs, comments and tests describe the present: no numbered periods of work, issue numbers, dates
# of work or commit hashes of this repository in the tree (scripts/check_no_history.py).
add_test(NAME no_development_history COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_no_history.py
         ${PROJECT_SOURCE_DIR})
