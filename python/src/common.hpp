// What the binding sources share: array conversion and checks, the load switches, and the
// registration functions of each part (one source per concern, see python/CMakeLists.txt).
// This layer converts and checks Python values and calls the library; it has no physics.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>

#include "acuav/dynamics/aerodynamics.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/model.hpp"

namespace py = pybind11;

namespace acuav {
struct Scenario;
namespace io {
struct ScenarioSource;
}  // namespace io
}  // namespace acuav

namespace acuav::python {

/// A C-contiguous float64 array (pybind11 copies anything else into one).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `obj` as a C-contiguous float64 array. Accepts any array-like of real numbers (float, int,
/// unsigned; any memory order or stride, copied when needed).
/// \throws py::value_error naming `name` for anything else (bool, complex, object, str, ragged).
Array asRealArray(const py::handle& obj, const char* name);

/// The rows of a stack of length-`n` vectors: shape (n,) gives {1, false}, (N, n) gives
/// {N, true}. \throws py::value_error naming `name` and the shape otherwise.
std::pair<py::ssize_t, bool> vectorRows(const Array& a, py::ssize_t n, const char* name);

/// "(3, 10)": a shape for messages.
std::string shapeString(const py::array& a);

/// A new float64 array (n,) with the elements of an Eigen vector (or anything with size() and []).
template <typename V> py::array toArray(const V& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(v.size()); ++i) a.mutable_at(i) = v[i];
  return a;
}

/// The counters of an integrator run as a dict (acuav.Simulator.stats, SimulationResult.stats).
py::dict statsDict(const IntegratorStats& st);

/// The load switches of a `loads=` argument (None: every load on).
LoadOptions loadsOf(const py::handle& loads);
/// The model `model_obj` with the loads `loads` (acuav.Loads), or with its own when `loads` is None.
Model modelWithLoads(const py::handle& model_obj, const py::handle& loads);

/// `obj` as a Model (\throws py::type_error naming `name` otherwise).
const Model& modelOf(const py::handle& obj, const char* name = "model");

/// Python's os.fspath(obj) as a string (str, bytes or os.PathLike).
std::string fspath(const py::handle& obj);

/// os.fspath(obj), or "" for None.
std::string fspathOrEmpty(const py::handle& obj);

/// A scenario argument of acuav.simulate() and acuav.sweep(): a NAME (looked up like the CLI:
/// $ACUAV_SCENARIO_PATH, then the module's own places), a FILE path (str or os.PathLike) or a
/// dict in the JSON schema (relative "params" files against `base_dir`, default "."), with the
/// `overrides` (a dict PATH -> number, bool or str, the rule of `--set`; "__" in a key stands
/// for ".") written into its document (simulate.cpp). \throws py::value_error / ScenarioError.
io::ScenarioSource scenarioSourceOf(const py::handle& obj, const py::dict& overrides, const std::string& base_dir);

/// The scenario of `src`, its warnings issued as Python warnings, validated (validateScenario()).
Scenario loadScenario(const io::ScenarioSource& src);

/// Re-throws the active exception with `prefix` in front of its message, keeping its type
/// (so that the Python exception class stays the same). Call it in a catch block.
[[noreturn]] void rethrowWithContext(const std::string& prefix);

void registerErrors(py::module_& m);
void registerModel(py::module_& m);
void registerDynamics(py::module_& m);
void registerStewart(py::module_& m);
void registerRollout(py::module_& m);
void registerSimulator(py::module_& m);  // with ACUAV_PYTHON_SIMULATOR
void registerLinearize(py::module_& m);
void registerSimulate(py::module_& m);
void registerSweep(py::module_& m);

}  // namespace acuav::python
