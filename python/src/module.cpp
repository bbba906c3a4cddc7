// acuav._core: the extension module; the shared helpers and the exception classes.
#include <exception>
#include <sstream>
#include <stdexcept>

#include "acuav/integration/common.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "common.hpp"

namespace acuav::python {

Array asRealArray(const py::handle& obj, const char* name) {
  py::array a = py::array::ensure(obj);
  if (!a) {
    throw py::value_error(std::string(name) + ": expected an array of real numbers, got " +
                          std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::value_error(std::string(name) + ": expected an array of real numbers, got dtype " +
                          std::string(py::str(a.dtype())));
  }
  return Array::ensure(a);
}

std::string shapeString(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

std::pair<py::ssize_t, bool> vectorRows(const Array& a, py::ssize_t n, const char* name) {
  if (a.ndim() == 1 && a.shape(0) == n) return {1, false};
  if (a.ndim() == 2 && a.shape(1) == n) return {a.shape(0), true};
  throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",) or (N, " +
                        std::to_string(n) + "), got " + shapeString(a));
}

LoadOptions loadsOf(const py::handle& loads) {
  if (loads.is_none()) return LoadOptions{};
  if (!py::isinstance<LoadOptions>(loads))
    throw py::type_error("loads: expected acuav.Loads or None, got " +
                         std::string(py::str(py::type::of(loads).attr("__name__"))));
  return loads.cast<LoadOptions>();
}

const Model& modelOf(const py::handle& obj, const char* name) {
  if (!py::isinstance<Model>(obj))
    throw py::type_error(std::string(name) + ": expected acuav.Model, got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))));
  return obj.cast<const Model&>();
}

std::string fspath(const py::handle& obj) {
  py::object p = py::module_::import("os").attr("fspath")(obj);
  if (py::isinstance<py::bytes>(p)) return p.cast<std::string>();
  return p.cast<std::string>();
}

void rethrowWithContext(const std::string& prefix) {
  try {
    throw;
  } catch (const InvalidParameterError& e) {
    throw InvalidParameterError(prefix + e.what());
  } catch (const SingularConfigurationError& e) {
    throw SingularConfigurationError(prefix + e.what());
  } catch (const IntegrationError& e) {
    throw IntegrationError(prefix + e.what(), e.time());
  } catch (const NonFiniteStateError& e) {
    throw IntegrationError(prefix + e.what(), e.time());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(prefix + e.what());
  }
}

py::dict statsDict(const IntegratorStats& st) {
  py::dict d;
  d["steps"] = st.steps;
  d["rhs_evals"] = st.rhs_evals;
  d["rhs_evals_jacobian"] = st.rhs_evals_jacobian;
  d["error_test_failures"] = st.error_test_failures;
  d["jacobian_evals"] = st.jacobian_evals;
  d["nonlinear_iterations"] = st.nonlinear_iterations;
  d["nonlinear_conv_failures"] = st.nonlinear_conv_failures;
  d["root_evals"] = st.root_evals;
  d["restarts"] = st.restarts;
  d["last_step"] = st.last_step;
  d["t_reached"] = st.t_reached;
  d["wall_seconds"] = st.wall_seconds;
  return d;
}

void registerErrors(py::module_& m) {
  // Static storage: the translator below outlives this call (pybind11's documented pattern).
  static py::exception<InvalidParameterError> invalid_parameter(m, "InvalidParameterError",
                                                               PyExc_ValueError);
  static py::exception<SingularConfigurationError> singular(m, "SingularConfigurationError",
                                                            PyExc_ArithmeticError);
  static py::exception<IntegrationError> integration(m, "IntegrationError", PyExc_RuntimeError);
  static py::exception<stewart::ForwardKinematicsError> forward_kinematics(
      m, "ForwardKinematicsError", PyExc_ValueError);
  invalid_parameter.doc() =
      "A parameter of the model (or of a geometry) is invalid; the message names the key. "
      "A ValueError.";
  singular.doc() =
      "The configuration is singular (gimbal lock of the base at pitch = +-pi/2, a mass matrix "
      "that is not positive definite, a singular Stewart pose). An ArithmeticError.";
  integration.doc() =
      "An integration failed (a non-finite state, a CVODE error); the message names the time. "
      "A RuntimeError.";
  forward_kinematics.doc() =
      "Stewart forward kinematics: leg lengths that no tilt produces, or no convergence. "
      "A ValueError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidParameterError& e) {
      invalid_parameter(e.what());
    } catch (const SingularConfigurationError& e) {
      singular(e.what());
    } catch (const IntegrationError& e) {
      integration(e.what());
    } catch (const NonFiniteStateError& e) {
      integration(e.what());
    } catch (const stewart::ForwardKinematicsError& e) {
      forward_kinematics(e.what());
    }
    // Everything else falls through to pybind11's own translation (std::invalid_argument and
    // std::domain_error -> ValueError, std::runtime_error -> RuntimeError, ...).
  });
}

}  // namespace acuav::python

PYBIND11_MODULE(_core, m) {
  using namespace acuav::python;
  m.doc() = "acuav._core: the compiled part of the acuav package (see acuav.__doc__).";
  m.attr("__version__") = ACUAV_VERSION;
  // Every docstring starts with its own signature line (with the shapes), so pybind11's
  // generated one (argument types "handle") is left out.
  py::options options;
  options.disable_function_signatures();
  registerErrors(m);
  registerModel(m);
  registerDynamics(m);
  registerStewart(m);
  registerRollout(m);
  registerLinearize(m);
  registerSimulate(m);
  registerSweep(m);
#if defined(ACUAV_PYTHON_SIMULATOR)
  registerSimulator(m);
#endif
}
