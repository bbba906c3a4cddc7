# acuav_bench: Google Benchmark suite (docs/performance.md). Configure with
#   -DCMAKE_BUILD_TYPE=Release -DACUAV_BUILD_BENCHMARKS=ON
# MuJoCo (Debian libmujoco-dev) is optional: with it, BM_MujocoForward and the MuJoCo agreement
# check are built in.
find_package(benchmark REQUIRED)
find_package(mujoco CONFIG QUIET)

add_executable(acuav_bench bench_main.cpp)
target_link_libraries(acuav_bench PRIVATE acuav acuav_warnings benchmark::benchmark acuav_arch_check)

# A plain driver (no timing loop of its own) for valgrind --tool=callgrind instruction counts.
add_executable(acuav_callgrind_driver callgrind_driver.cpp)
target_link_libraries(acuav_callgrind_driver PRIVATE acuav acuav_warnings)

# The CVODE benchmarks of the open-loop scenario need acuav::cvode (SUNDIALS) and acuav::io
# (nlohmann-json, for io::loadScenario of examples/scenarios/open_loop.json).
if(TARGET acuav_cvode AND TARGET acuav_io)
  message(STATUS "acuav benchmarks: CVODE found, BM_CvodeOpenLoop5s/10s enabled")
  foreach(t acuav_bench acuav_callgrind_driver)
    target_link_libraries(${t} PRIVATE acuav_cvode acuav_io)
    target_compile_definitions(${t} PRIVATE ACUAV_BENCH_HAVE_CVODE=1
                               ACUAV_BENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
  endforeach()
else()
  message(STATUS "acuav benchmarks: SUNDIALS or nlohmann-json missing, BM_CvodeOpenLoop disabled")
endif()

if(mujoco_FOUND)
  # Debian 12's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r/ in the target's include
  # directories without depending on libqhull-dev; CMake refuses a missing path. MuJoCo's public
  # headers do not include qhull, so drop include directories that do not exist.
  get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_mj_keep "")
  foreach(_d IN LISTS _mj_inc)
    if(EXISTS "${_d}")
      list(APPEND _mj_keep "${_d}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_keep}")
  message(STATUS "acuav benchmarks: MuJoCo ${mujoco_VERSION} found, BM_MujocoForward enabled")
  foreach(t acuav_bench acuav_callgrind_driver)
    target_link_libraries(${t} PRIVATE mujoco::mujoco)
    target_compile_definitions(${t} PRIVATE ACUAV_BENCH_HAVE_MUJOCO=1)
  endforeach()
else()
  message(STATUS "acuav benchmarks: MuJoCo not found, BM_MujocoForward disabled")
endif()
