// acuav_runner: runScenario()'s run (detail::runScenarioErased, scenario/run.hpp) compiled once,
// with the integrators, the computed-torque controller and the metrics it instantiates. The
// programs of this repository link it (it defines ACUAV_COMPILED_RUNNER for them, so that the
// header declares the function instead of defining it inline); header-only users are unchanged.
#define ACUAV_RUNNER_SOURCE
#include "acuav/scenario/run.hpp"
