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

Model modelWithLoads(const py::handle& model_obj, const py::handle& loads) {
  const Model& m = modelOf(model_obj);
  return loads.is_none() ? m : m.withLoads(loadsOf(loads));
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
  } catch (Error& e) {  // the same object: its type, reason and data stay
    e.setMessage(prefix + e.what());
    throw;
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

namespace {

/// The Python classes of the acuav exceptions (module attributes of acuav._core, alive as long
/// as the module).
struct ErrorClasses {
  py::handle error, invalid_input, invalid_parameter, singular, integration, non_finite_state,
      step_budget, cvode, forward_kinematics, io;
};

ErrorClasses& errorClasses() {
  static ErrorClasses classes;
  return classes;
}

/// A new exception class `name` of module `m` with the bases `bases` and the docstring `doc`.
py::handle newErrorClass(py::module_& m, const char* name, const py::tuple& bases, const char* doc) {
  const std::string full = m.attr("__name__").cast<std::string>() + "." + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
  if (!cls) throw py::error_already_set();
  m.attr(name) = py::handle(cls);  // the module holds a reference; so does `classes` (never freed)
  return cls;
}

/// Raises an instance of `cls` with the message and the attributes of `e`: reason (the
/// snake-case name of e.reason()), and the type's own data.
void raiseAs(py::handle cls, const Error& e) {
  py::object exc = cls(e.what());
  exc.attr("reason") = errorReasonName(e.reason());
  if (const auto* ie = dynamic_cast<const IntegrationError*>(&e)) exc.attr("time") = ie->time();
  if (const auto* ce = dynamic_cast<const CvodeError*>(&e)) {
    exc.attr("flag") = ce->flag();
    exc.attr("flag_name") = ce->flagName();
  }
  if (const auto* ne = dynamic_cast<const NonFiniteStateError*>(&e)) {
    exc.attr("component") = ne->component();
    exc.attr("component_name") = ne->componentName();
  }
  if (const auto* se = dynamic_cast<const StepBudgetError*>(&e)) exc.attr("budget") = se->budget();
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

/// The Python class of an acuav::Error: that of its most derived C++ type.
py::handle classOf(const Error& e) {
  const ErrorClasses& c = errorClasses();
  if (dynamic_cast<const CvodeError*>(&e)) return c.cvode;
  if (dynamic_cast<const NonFiniteStateError*>(&e)) return c.non_finite_state;
  if (dynamic_cast<const StepBudgetError*>(&e)) return c.step_budget;
  if (dynamic_cast<const IntegrationError*>(&e)) return c.integration;
  if (dynamic_cast<const InvalidParameterError*>(&e)) return c.invalid_parameter;
  if (dynamic_cast<const InvalidInputError*>(&e)) return c.invalid_input;
  if (dynamic_cast<const SingularConfigurationError*>(&e)) return c.singular;
  if (dynamic_cast<const stewart::ForwardKinematicsError*>(&e)) return c.forward_kinematics;
  if (dynamic_cast<const IoError*>(&e)) return c.io;
  return c.error;
}

}  // namespace

void registerErrors(py::module_& m) {
  ErrorClasses& c = errorClasses();
  c.error = newErrorClass(m, "Error", py::make_tuple(py::handle(PyExc_RuntimeError)),
                          "The base of every acuav exception (acuav::Error); a RuntimeError. "
                          "`reason` names why it was raised (snake case of acuav::ErrorReason, e.g. "
                          "'gimbal_lock', 'non_finite_state'); the message names the value.");
  c.invalid_input = newErrorClass(m, "InvalidInputError", py::make_tuple(c.error, py::handle(PyExc_ValueError)),
                                  "Bad input: an argument, an option, a file or a field the library "
                                  "does not accept; the message names it. A ValueError.");
  c.invalid_parameter = newErrorClass(
      m, "InvalidParameterError", py::make_tuple(c.invalid_input),
      "A parameter of the model (or of a geometry) is invalid; the message names the key. "
      "An InvalidInputError, so a ValueError.");
  c.singular = newErrorClass(
      m, "SingularConfigurationError", py::make_tuple(c.error, py::handle(PyExc_ArithmeticError)),
      "The configuration is singular (reason 'gimbal_lock': the base at pitch = +-pi/2; "
      "'singular_configuration': a mass matrix that is not positive definite, a singular Stewart "
      "pose; 'non_finite_result': a solve of finite input gave NaN or Inf). An ArithmeticError.");
  c.integration = newErrorClass(
      m, "IntegrationError", py::make_tuple(c.error),
      "An integration failed; `time` [s] is where, and the message names it. A RuntimeError.");
  c.non_finite_state = newErrorClass(
      m, "NonFiniteStateError", py::make_tuple(c.integration),
      "The state (or the rate the dynamics give at a finite state) became NaN or Inf: the motion "
      "diverged. `component` and `component_name` name it. An IntegrationError.");
  c.step_budget = newErrorClass(m, "StepBudgetError", py::make_tuple(c.integration),
                                "A run used up its step budget of `budget` steps. An IntegrationError.");
  c.cvode = newErrorClass(m, "CvodeError", py::make_tuple(c.integration),
                          "CVODE returned a failure flag: `flag` (e.g. -1) and `flag_name` (e.g. "
                          "'CV_TOO_MUCH_WORK'). An IntegrationError.");
  c.forward_kinematics = newErrorClass(
      m, "ForwardKinematicsError", py::make_tuple(c.error, py::handle(PyExc_ValueError)),
      "Stewart forward kinematics: leg lengths that no tilt produces (reason 'infeasible'), or no "
      "convergence ('no_convergence'). A ValueError.");
  c.io = newErrorClass(m, "IoError", py::make_tuple(c.error, py::handle(PyExc_OSError)),
                       "A file that cannot be opened, read or written. An OSError.");
  // One translator for every acuav::Error, by its dynamic type (no slicing into a base).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      raiseAs(classOf(e), e);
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
