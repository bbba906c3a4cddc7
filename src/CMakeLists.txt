find_package(CLI11 REQUIRED)
# The acuav command-line program: one file per subcommand under src/cli/ (cmd_*.cpp), each
# registering itself with the registry of src/cli/command.hpp.
file(GLOB ACUAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(acuav_cli ${ACUAV_CLI_SOURCES})
set_target_properties(acuav_cli PROPERTIES OUTPUT_NAME acuav RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The CLI's sources compiled four to a unity source: each parses Eigen, CLI11, nlohmann-json and the
# acuav headers once per batch instead of once per file, and three batches still keep two cores
# busy. A build that asks for unity builds itself (-DCMAKE_UNITY_BUILD=ON) keeps its own batches.
if(NOT CMAKE_UNITY_BUILD)
  set_target_properties(acuav_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
endif()
target_link_libraries(acuav_cli PRIVATE acuav acuav_compiled acuav_runner acuav_io CLI11::CLI11 acuav_warnings
                      acuav_arch_check)
if(NOT ACUAV_ARCH STREQUAL "")
  target_compile_definitions(acuav_cli PRIVATE ACUAV_BUILD_ARCH="${ACUAV_ARCH}")  # `acuav --version`
endif()
if(TARGET acuav_cvode)
  target_link_libraries(acuav_cli PRIVATE acuav_cvode)
endif()
install(TARGETS acuav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `acuav sweep-report` runs this script (src/cli/cmd_sweep_report.cpp looks for it here).
install(FILES ${PROJECT_SOURCE_DIR}/scripts/sweep_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/acuav)
