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
    ACUAV_CLI_PATH="$<$<TARGET_EXISTS:acuav_cli>:$<TARGET_FILE:acuav_cli>>")
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endforeach()
