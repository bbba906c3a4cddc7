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
#define ACUAV_PY_DICT(name, def, kind) d[#name] = m.name();
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_DICT)
#undef ACUAV_PY_DICT
  if (!m.omegaSwitchGiven()) PyDict_DelItemString(d.ptr(), "omega_switch");  // derived: Model(**d) derives it
  return d;
}

bool sameModel(const Model& a, const Model& b) {
  bool same = a.loads() == b.loads();
#define ACUAV_PY_EQ(name, def, kind) same = same && a.name() == b.name();
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_EQ)
#undef ACUAV_PY_EQ
  return same;
}

std::string loadsRepr(const LoadOptions& o) {
  auto b = [](bool v) { return v ? "True" : "False"; };
  return std::string("acuav.Loads(lift=") + b(o.lift) + ", drag_moment=" + b(o.drag_moment) +
         ", downwash=" + b(o.downwash) + ", damping=" + b(o.damping) +
         ", translational_drag=" + b(o.translational_drag) + ")";
}

std::string modelRepr(const Model& m) {
  // Python's repr of a float: the shortest string that reads back to the same double.
  const Model ref;
  std::string out = "acuav.Model(";
  bool first = true;
#define ACUAV_PY_REPR(name, def, kind)                                               \
  if (m.name() != ref.name() && (std::string(#name) != "omega_switch" || m.omegaSwitchGiven())) { \
    out += std::string(first ? "" : ", ") + #name "=" + std::string(py::repr(py::float_(m.name()))); \
    first = false;                                                                   \
  }
  ACUAV_MODEL_PARAMETERS(ACUAV_PY_REPR)
#undef ACUAV_PY_REPR
  if (m.loads() != LoadOptions::all()) out += std::string(first ? "" : ", ") + "loads=" + loadsRepr(m.loads());
  return out + ")";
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
number, or one that the model's validation rejects raises acuav.InvalidParameterError (a
ValueError) whose message names the key. A model is immutable: the parameters are read-only
attributes (model.m1(), ...), and model.replace(**changes) builds a changed copy, checked again, with
omega_switch derived again from the fits unless it was given.)";

/// The unit and meaning of each parameter (the docstrings of the attributes; docs/model.md).
const char* parameterDoc(const std::string& name) {
  static const std::pair<const char*, const char*> docs[] = {
      {"m1", "mass of the base platform B1 [kg] (Table 6.1)"},
      {"m2", "mass of the upper platform B2 [kg] (Table 6.1)"},
      {"m3", "mass of the lower propeller B3 [kg] (Table 6.1)"},
      {"m4", "mass of the upper propeller B4 [kg] (Table 6.1)"},
      {"J11", "principal inertia of B1 about u1^(1) [kg m^2]"},
      {"J12", "principal inertia of B1 about u2^(1) [kg m^2]"},
      {"J13", "principal inertia of B1 about u3^(1) [kg m^2]"},
      {"J21", "principal inertia of B2 about u1^(2) [kg m^2]"},
      {"J22", "principal inertia of B2 about u2^(2) [kg m^2]"},
      {"J23", "principal inertia of B2 about u3^(2) [kg m^2]"},
      {"J31", "transverse inertia of the rotor B3 in F2 [kg m^2] (equal to J32)"},
      {"J32", "transverse inertia of the rotor B3 in F2 [kg m^2] (equal to J31)"},
      {"J33", "axial inertia of the rotor B3 [kg m^2]"},
      {"J41", "transverse inertia of the rotor B4 in F2 [kg m^2] (equal to J42)"},
      {"J42", "transverse inertia of the rotor B4 in F2 [kg m^2] (equal to J41)"},
      {"J43", "axial inertia of the rotor B4 [kg m^2]"},
      {"c1", "offset B -> C1 along u3^(1) [m], Eq. (2.62)"},
      {"c2", "offset Q -> C2 along u3^(2) [m]"},
      {"b0", "base radius [m], Eq. (3.45)"},
      {"l0", "B -> Q along u3^(1) [m], Eq. (2.61)"},
      {"d0", "upper platform radius (Stewart) [m]"},
      {"h0", "Q -> P1 along u3^(2) [m]"},
      {"h1", "P1 -> P2 along u3^(2) [m]"},
      {"h_hub", "propeller hub height [m] (geometry only)"},
      {"r_shaft", "shaft radius [m] (geometry only)"},
      {"tp", "platform plate thickness [m], Eq. (3.32)"},
      {"hf", "fin height [m], Eq. (3.29)"},
      {"lf", "fin length [m], Eq. (3.29)"},
      {"CD", "fin drag coefficient [-], Eq. (3.33)"},
      {"g", "gravity [m/s^2]"},
      {"pF1", "lift fit, Eq. (3.48) [N s]"},
      {"pF2", "lift fit, Eq. (3.48) [N s^2]"},
      {"pM1", "low-speed drag-moment fit, Eq. (3.53) [N m s]"},
      {"pM2", "low-speed drag-moment fit, Eq. (3.53) [N m s^2]"},
      {"pM0h", "high-speed drag-moment fit, Eq. (3.53) [N m]"},
      {"pM1h", "high-speed drag-moment fit, Eq. (3.53) [N m s]"},
      {"pM2h", "high-speed drag-moment fit, Eq. (3.53) [N m s^2]"},
      {"Kd", "passive roll/pitch damping, Eq. (4.23) [N m s]"},
      {"cDrag", "translational drag, Eq. (4.24) [kg/m]"},
      {"omega_switch", "rotor speed where the drag fits hand over [rad/s]; derived from the fits unless given"},
      {"gamma", "Stewart leg spacing [rad] (Chapter 5)"},
      {"phi3pp", "Stewart platform offset phi3'' [rad] (Chapter 5)"},
  };
  for (const auto& [key, doc] : docs)
    if (name == key) return doc;
  return "";
}

}  // namespace

void registerModel(py::module_& m) {
  py::class_<Model> model(m, "Model", kModelDoc);
  model.def(py::init([](const py::kwargs& kw) {
              py::dict params;
              LoadOptions loads{};
              for (auto item : kw) {
                if (std::string(py::str(item.first)) == "loads") loads = loadsOf(item.second);
                else params[item.first] = item.second;
              }
              return modelFromDict(params).withLoads(loads);
            }),
            "Model(**overrides, loads=None): Table 6.1, with the given parameters replaced, and the "
            "given loads (acuav.Loads; default all) switched on.")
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
      .def(
          "replace",
          [](const Model& self, const py::kwargs& changes) {
            py::dict d = toDict(self);
            LoadOptions loads = self.loads();
            for (auto item : changes) {
              if (std::string(py::str(item.first)) == "loads") loads = loadsOf(item.second);
              else d[item.first] = item.second;
            }
            return modelFromDict(d).withLoads(loads);
          },
          "replace(**changes) -> Model: a copy with the given parameters (and loads=acuav.Loads) "
          "replaced, checked as Model(**overrides) checks them; omega_switch is derived again from "
          "the fits unless this model's was given or `changes` gives it. The model itself does not "
          "change.")
      .def("validate", [](const Model& self) { return self.warnings(); },
           "validate() -> list[str]: the warnings of the model's validation (the Table 6.1 rotor "
           "inertia violates the triangle inequality, erratum 5). Every parameter was checked "
           "when the model was built: an invalid one raised InvalidParameterError then.")
      .def_property_readonly("total_mass", &Model::totalMass, "m1 + m2 + m3 + m4 [kg]")
      .def_property_readonly("loads", &Model::loads,
                             "the aerodynamic loads this model switches on (acuav.Loads; default all); "
                             "functions with a loads= argument use it in place of these")
      .def("__eq__", [](const Model& a, const py::object& b) {
        return py::isinstance<Model>(b) && sameModel(a, b.cast<const Model&>());
      })
      .def("__repr__", &modelRepr)
      .def(py::pickle(
          [](const Model& self) {
            const LoadOptions& l = self.loads();
            return py::make_tuple(toDict(self),
                                  py::make_tuple(l.lift, l.drag_moment, l.downwash, l.damping, l.translational_drag));
          },
          [](const py::tuple& t) {
            const py::tuple l = t[1].cast<py::tuple>();
            const LoadOptions loads{l[0].cast<bool>(), l[1].cast<bool>(), l[2].cast<bool>(), l[3].cast<bool>(),
                                    l[4].cast<bool>()};
            return modelFromDict(t[0].cast<py::dict>()).withLoads(loads);
          }));
  model.attr("__hash__") = py::none();
#define ACUAV_PY_FIELD(name, def, kind) \
  model.def_property_readonly(#name, [](const Model& self) { return self.name(); }, parameterDoc(#name));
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
