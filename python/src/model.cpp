// acuav.Model (the parameters, Table 6.1) and acuav.Loads (the load switches).
#include <cmath>
#include <sstream>

#include "acuav/io/params_json.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

/// A Python value as a JSON value for io::modelFromJson, which then does every check of a
/// parameter file (unknown key with a suggestion, not a number, not finite, Model::validate()).
nlohmann::json jsonValue(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();  // rejected by modelFromJson, named
  const bool number = PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr()) ||
                      (!py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) &&
                       py::hasattr(v, "__float__") && !py::isinstance<py::array>(v));
  if (!number)
    throw InvalidParameterError("parameter '" + key + "': expected a number, got " +
                                std::string(py::str(py::type::of(v).attr("__name__"))) + " " +
                                std::string(py::repr(v)).substr(0, 40));
  double d;
  try {
    d = py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
  } catch (const py::error_already_set&) {
    throw InvalidParameterError("parameter '" + key + "': expected a number that fits a double, got " +
                                std::string(py::repr(v)).substr(0, 40));
  }
  return d;
}

Model modelFromDict(const py::dict& kw) {
  nlohmann::json j = nlohmann::json::object();
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    j[key] = jsonValue(key, item.second);
  }
  return io::modelFromJson(j);
}

py::dict toDict(const Model& m) {
  py::dict d;
#define ACUAV_PY_DICT(name, def, kind) d[#name] = m.name;
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_DICT)
#undef ACUAV_PY_DICT
  if (!m.omega_switch_given) PyDict_DelItemString(d.ptr(), "omega_switch");  // derived: Model(**d) derives it
  return d;
}

bool sameModel(const Model& a, const Model& b) {
  bool same = true;
#define ACUAV_PY_EQ(name, def, kind) same = same && a.name == b.name;
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_EQ)
#undef ACUAV_PY_EQ
  return same;
}

std::string modelRepr(const Model& m) {
  // Python's repr of a float: the shortest string that reads back to the same double.
  const Model ref;
  std::string out = "acuav.Model(";
  bool first = true;
#define ACUAV_PY_REPR(name, def, kind)                                               \
  if (m.name != ref.name && (std::string(#name) != "omega_switch" || m.omega_switch_given)) { \
    out += std::string(first ? "" : ", ") + #name "=" + std::string(py::repr(py::float_(m.name))); \
    first = false;                                                                   \
  }
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_REPR)
#undef ACUAV_PY_REPR
  return out + ")";
}

std::string loadsRepr(const LoadOptions& o) {
  auto b = [](bool v) { return v ? "True" : "False"; };
  return std::string("acuav.Loads(lift=") + b(o.lift) + ", drag_moment=" + b(o.drag_moment) +
         ", downwash=" + b(o.downwash) + ", damping=" + b(o.damping) +
         ", translational_drag=" + b(o.translational_drag) + ")";
}

constexpr const char* kModelDoc = R"(The vehicle's parameters (immutable).

Model()             Table 6.1 of the thesis with the aerodynamic fits (docs/model.md).
Model(**overrides)  Table 6.1 with some parameters replaced, by the names of the parameter file
                    (docs/cli.md): m1 m2 m3 m4 [kg], J11 ... J43 [kg m^2], c1 c2 b0 l0 d0 h0 h1
                    h_hub r_shaft tp hf lf [m], CD, g [m/s^2], pF1 pF2 pM1 pM2 pM0h pM1h pM2h,
                    Kd [N m s], cDrag [kg/m], omega_switch [rad/s], gamma phi3pp [rad].
                    omega_switch is derived from the drag fits unless it is given; a
                    derived one stays derived: to_dict() leaves it out, so
                    Model(**{**m.to_dict(), "pM1": x}) derives it from the new fit.

Every value is checked as in a parameter file: an unknown name, a value that is not a finite
number, or one that Model.validate() rejects raises acuav.InvalidParameterError (a ValueError)
whose message names the key. The parameters are read-only attributes (model.m1, ...).)";

}  // namespace

void registerModel(py::module_& m) {
  py::class_<Model> model(m, "Model", kModelDoc);
  model.def(py::init([](const py::kwargs& kw) { return modelFromDict(kw); }),
            "Model(**overrides): Table 6.1, with the given parameters replaced.")
      .def_static(
          "from_json",
          [](const py::object& path) {
            std::vector<std::string> warnings;
            Model out = io::loadModel(fspath(path), &warnings);
            if (!warnings.empty()) {
              py::object warn = py::module_::import("warnings").attr("warn");
              for (const auto& w : warnings) warn(fspath(path) + ": " + w, py::arg("stacklevel") = 2);
            }
            return out;
          },
          py::arg("path"),
          "Model.from_json(path) -> Model: reads a JSON parameter file (the format of `acuav "
          "--params`, docs/cli.md). Missing keys keep Table 6.1. Raises InvalidParameterError "
          "naming the file and the key. Model.validate()'s warnings become UserWarnings.")
      .def("to_dict", &toDict,
           "to_dict() -> dict: every parameter by its name (the keys of the parameter file); "
           "omega_switch only when it was given (a derived one is derived again by Model(**d)); "
           "Model(**model.to_dict()) == model.")
      .def("validate", [](const Model& self) { return self.validate(); },
           "validate() -> list[str]: checks every parameter again (raises InvalidParameterError) "
           "and returns the warnings (the Table 6.1 rotor inertia violates the triangle "
           "inequality, erratum 5).")
      .def_property_readonly("total_mass", &Model::totalMass, "m1 + m2 + m3 + m4 [kg]")
      .def("__eq__", [](const Model& a, const py::object& b) {
        return py::isinstance<Model>(b) && sameModel(a, b.cast<const Model&>());
      })
      .def("__repr__", &modelRepr)
      .def(py::pickle([](const Model& self) { return toDict(self); },
                      [](const py::dict& d) { return modelFromDict(d); }));
  model.attr("__hash__") = py::none();
#define ACUAV_PY_FIELD(name, def, kind) \
  model.def_property_readonly(#name, [](const Model& self) { return self.name; });
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_FIELD)
#undef ACUAV_PY_FIELD
  m.attr("PARAMETER_NAMES") = py::tuple(py::cast(io::detail::parameterNames()));

  py::class_<LoadOptions>(m, "Loads",
                          "Which aerodynamic loads are on (docs/model.md). Gravity and the "
                          "actuation are always on. Pass as loads= to the dynamics.")
      .def(py::init([](bool lift, bool drag_moment, bool downwash, bool damping,
                       bool translational_drag) {
             return LoadOptions{lift, drag_moment, downwash, damping, translational_drag};
           }),
           py::kw_only(), py::arg("lift") = true, py::arg("drag_moment") = true,
           py::arg("downwash") = true, py::arg("damping") = true,
           py::arg("translational_drag") = true,
           "Loads(*, lift=True, drag_moment=True, downwash=True, damping=True, "
           "translational_drag=True): lift Eqs. (3.47)-(3.50), drag moment (3.51)-(3.55), "
           "downwash on the fins (3.28)-(3.46), passive damping (4.23), translational drag (4.24).")
      .def_static("none", &LoadOptions::none, "Every aerodynamic load off (gravity and actuation only).")
      .def_readwrite("lift", &LoadOptions::lift)
      .def_readwrite("drag_moment", &LoadOptions::drag_moment)
      .def_readwrite("downwash", &LoadOptions::downwash)
      .def_readwrite("damping", &LoadOptions::damping)
      .def_readwrite("translational_drag", &LoadOptions::translational_drag)
      .def("__eq__", [](const LoadOptions& a, const py::object& b) {
        if (!py::isinstance<LoadOptions>(b)) return false;
        const auto& o = b.cast<const LoadOptions&>();
        return a.lift == o.lift && a.drag_moment == o.drag_moment && a.downwash == o.downwash &&
               a.damping == o.damping && a.translational_drag == o.translational_drag;
      })
      .def("__repr__", &loadsRepr)
      .attr("__hash__") = py::none();
}

}  // namespace acuav::python
