# Small programs as a user would write them. Each examples/*.cpp becomes one executable;
# those that need CVODE are built only when SUNDIALS was found.
file(GLOB ACUAV_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# soak.cpp is a 600 s endurance run (tests/CMakeLists.txt) that is never run under the
# sanitizers, so a sanitizer build does not compile it.
foreach(src IN LISTS ACUAV_EXAMPLE_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  if(ACUAV_SANITIZE AND name STREQUAL "soak")
    continue()
  endif()
  add_executable(example_${name} ${src})
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name})
  # acuav::compiled: the dynamics' explicit instantiations, compiled once (docs/performance.md);
  # acuav_runner: runScenario() compiled once (an internal target; a user's own program may
  # leave it out and compile the run from the headers)
  target_link_libraries(example_${name} PRIVATE acuav acuav_compiled acuav_runner acuav_warnings)
  if(TARGET acuav_cvode)
    target_link_libraries(example_${name} PRIVATE acuav_cvode)
  endif()
  if(TARGET acuav_io)
    target_link_libraries(example_${name} PRIVATE acuav_io)
  endif()
  target_compile_definitions(example_${name} PRIVATE ACUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
