# The Python package `acuav`: a thin pybind11 layer over the C++ library (docs/python.md).
#
# Target acuav_python builds the extension module acuav/_core into <build>/python/acuav/ and
# copies the pure-Python files next to it, so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import acuav"
# works. `cmake --install` puts the package into ACUAV_PYTHON_INSTALL_DIR under the prefix.
# The module is split into one source per concern (src/*.cpp) so that the Eigen-heavy
# instantiations compile in parallel and a change recompiles only its part.
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG REQUIRED)
if(NOT TARGET acuav_io)
  message(FATAL_ERROR "ACUAV_BUILD_PYTHON needs nlohmann-json (acuav::io) for Model.from_json")
endif()

if(NOT DEFINED ACUAV_PYTHON_INSTALL_DIR)
  # The prefix's site directory: lib/python3.X/dist-packages on Debian (what its python3 puts
  # on sys.path for /usr/local), lib/python3.X/site-packages elsewhere.
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig as s, os; v='%d.%d' % tuple(map(int, s.get_python_version().split('.')));\
print('lib/python%s/dist-packages' % v if 'deb_system' in s.get_scheme_names() else \
os.path.relpath(s.get_path('platlib', 'posix_prefix', vars={'platbase': '/', 'base': '/'}), '/'))"
    OUTPUT_VARIABLE _acuav_pydir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ACUAV_PYTHON_INSTALL_DIR ${_acuav_pydir} CACHE STRING
      "Install directory of the Python package, relative to the prefix")
endif()

file(GLOB ACUAV_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no -flto (a link-time re-compilation of every Eigen instantiation on 2 cores) and
# no strip; the hidden visibility that pybind11 needs is set below.
pybind11_add_module(acuav_python MODULE NO_EXTRAS ${ACUAV_PYTHON_SOURCES})
set(_acuav_pkg ${PROJECT_BINARY_DIR}/python/acuav)
set_target_properties(acuav_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${_acuav_pkg}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# The project's warning flags, but not acuav_warnings itself: that target carries the sanitizer
# flags, and an instrumented module does not import.
target_compile_options(acuav_python PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${ACUAV_WERROR}>:-Werror>)
target_link_libraries(acuav_python PRIVATE acuav acuav_io Python3::NumPy acuav_arch_check)
target_include_directories(acuav_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# acuav.simulate("mission") finds the scenario NAMEs of this source tree (and of $ACUAV_SCENARIO_PATH).
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/simulate.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             ACUAV_PYTHON_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
if(TARGET acuav_cvode)
  target_link_libraries(acuav_python PRIVATE acuav_cvode)
  target_compile_definitions(acuav_python PRIVATE ACUAV_HAVE_CVODE=1)
  # acuav.Simulator binds acuav::Simulator (integration/simulator.hpp, needs CVODE).
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/acuav/integration/simulator.hpp)
    target_compile_definitions(acuav_python PRIVATE ACUAV_PYTHON_SIMULATOR=1)
  endif()
endif()
find_package(Threads REQUIRED)
target_link_libraries(acuav_python PRIVATE Threads::Threads)

file(GLOB ACUAV_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/acuav/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/acuav/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/acuav/py.typed)
set(_acuav_copied)
foreach(f IN LISTS ACUAV_PYTHON_FILES)
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${_acuav_pkg}/${n} DEPENDS ${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${f} ${_acuav_pkg}/${n} VERBATIM)
  list(APPEND _acuav_copied ${_acuav_pkg}/${n})
endforeach()
add_custom_target(acuav_python_files DEPENDS ${_acuav_copied})
add_dependencies(acuav_python acuav_python_files)

install(TARGETS acuav_python LIBRARY DESTINATION ${ACUAV_PYTHON_INSTALL_DIR}/acuav COMPONENT python)
install(FILES ${ACUAV_PYTHON_FILES} DESTINATION ${ACUAV_PYTHON_INSTALL_DIR}/acuav COMPONENT python)

# The C++ loops that benchmarks/bench_python.py compares the Python calls with (not built by
# default: `cmake --build <build> --target acuav_python_reference`).
add_executable(acuav_python_reference EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/benchmarks/python_reference.cpp)
set_target_properties(acuav_python_reference PROPERTIES OUTPUT_NAME python_reference
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(acuav_python_reference PRIVATE acuav acuav_warnings)
