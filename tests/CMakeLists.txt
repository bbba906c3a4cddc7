find_package(Catch2 2 REQUIRED)
include(Catch)

# One executable per test file (tests/test_*.cpp), so that Eigen-heavy files compile in
# parallel and a failing file names itself. A file that needs CVODE or JSON says so in
# its name: test_cvode_*.cpp / test_sim_* link acuav::cvode, test_io_* link acuav::io.
add_library(acuav_catch_main OBJECT catch_main.cpp)
target_link_libraries(acuav_catch_main PUBLIC Catch2::Catch2 acuav_warnings)

file(GLOB ACUAV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src IN LISTS ACUAV_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE acuav_catch_main acuav acuav_warnings)
  if(TARGET acuav_io)
    target_link_libraries(${name} PRIVATE acuav_io)
  endif()
  if(TARGET acuav_cvode)
    target_link_libraries(${name} PRIVATE acuav_cvode)
  endif()
  target_compile_definitions(${name} PRIVATE
    ACUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ACUAV_CLI_PATH="$<$<TARGET_EXISTS:acuav_cli>:$<TARGET_FILE:acuav_cli>>"
    ACUAV_CLOSED_LOOP_PATH="$<$<TARGET_EXISTS:example_closed_loop>:$<TARGET_FILE:example_closed_loop>>")
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endforeach()

# The soak test of issue #7 (examples/soak.cpp): 600 s of the closed-loop hover, about 25 s of
# wall time in Release; it fails on a NaN, a z error above its bounds or VmRSS growth above 10 %.
# `ctest -L soak` runs it alone, `ctest -LE soak` everything else. Not under the sanitizers
# (several times slower, and they change the memory picture it measures).
if(TARGET example_soak AND NOT ACUAV_SANITIZE)
  add_test(NAME soak_closed_loop_hover COMMAND example_soak)
  set_tests_properties(soak_closed_loop_hover PROPERTIES LABELS soak TIMEOUT 600)
endif()
