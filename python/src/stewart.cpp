// acuav.stewart: the Stewart mechanism of Chapter 5 (acuav/mechanism/stewart.hpp).
#include <sstream>

#include "acuav/mechanism/stewart.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

using stewart::Geometry;

/// geometry=None (Table 6.1, phi3'' = 0), a stewart.Geometry, or an acuav.Model (its b0, d0,
/// l0, gamma, phi3pp, as `acuav stewart --params`).
Geometry geometryOf(const py::handle& g) {
  if (g.is_none()) return Geometry{};
  if (py::isinstance<Geometry>(g)) return g.cast<Geometry>();
  if (py::isinstance<Model>(g)) return Geometry::fromModel(g.cast<const Model&>());
  throw py::type_error("geometry: expected acuav.stewart.Geometry, acuav.Model or None, got " +
                       std::string(py::str(py::type::of(g).attr("__name__"))));
}

template <int N> Eigen::Matrix<double, N, 1> fixedVector(const py::handle& obj, const char* name) {
  const Array a = asRealArray(obj, name);
  if (a.ndim() != 1 || a.shape(0) != N)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(N) + ",), got " +
                          shapeString(a));
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

py::array vec(const Eigen::Vector3d& v) {
  Array a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::array mat(const Eigen::Matrix3d& M) {
  Array a({3, 3});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.mutable_at(i, j) = M(i, j);
  return a;
}

}  // namespace

void registerStewart(py::module_& top) {
  py::module_ m = top.def_submodule(
      "stewart",
      "The Stewart mechanism of Chapter 5 (docs/stewart.md): three legs between the base B1 "
      "and the upper platform B2. Lengths in m, angles in rad, moments in N m, forces in N. "
      "Vectors are resolved in F1; matrices hold one leg per column (column k = leg k + 1).");

  py::class_<Geometry>(m, "Geometry",
                       "Geometry(*, b0=0.11, d0=0.075, l0=0.12, gamma=2 pi/3, phi3pp=0.0): base "
                       "joint radius b0, platform joint radius d0, B -> Q distance l0 [m], leg "
                       "spacing gamma and platform offset phi3'' [rad] (Eqs. 5.36-5.38). "
                       "Raises InvalidParameterError naming the key.")
      .def(py::init([](double b0, double d0, double l0, double gamma, double phi3pp) {
             Geometry g;
             g.b0 = b0, g.d0 = d0, g.l0 = l0, g.gamma = gamma, g.phi3pp = phi3pp;
             g.validate();
             return g;
           }),
           py::kw_only(), py::arg("b0") = Geometry{}.b0, py::arg("d0") = Geometry{}.d0,
           py::arg("l0") = Geometry{}.l0, py::arg("gamma") = Geometry{}.gamma,
           py::arg("phi3pp") = Geometry{}.phi3pp,
           "Geometry(*, b0=0.11, d0=0.075, l0=0.12, gamma=2 pi/3, phi3pp=0.0)")
      .def_static("from_model", &Geometry::fromModel<Model>, py::arg("model"),
                  "from_model(model) -> Geometry: the geometry of a model (its b0, d0, l0, gamma, phi3pp).")
      .def_readonly("b0", &Geometry::b0)
      .def_readonly("d0", &Geometry::d0)
      .def_readonly("l0", &Geometry::l0)
      .def_readonly("gamma", &Geometry::gamma)
      .def_readonly("phi3pp", &Geometry::phi3pp)
      .def_property_readonly(
          "length_range",
          [](const Geometry& g) { return py::make_tuple(g.lengthRange()(0), g.lengthRange()(1)); },
          "(s_min, s_max): the reachable range of a leg length [m]")
      .def("__repr__", [](const Geometry& g) {
        std::ostringstream os;
        os.precision(17);
        os << "acuav.stewart.Geometry(b0=" << g.b0 << ", d0=" << g.d0 << ", l0=" << g.l0
           << ", gamma=" << g.gamma << ", phi3pp=" << g.phi3pp << ")";
        return os.str();
      });

  py::class_<stewart::Legs>(m, "Legs", "Inverse kinematics of one tilt, Eqs. (5.36)-(5.40), (5.48)-(5.51).")
      .def_readonly("phi2", &stewart::Legs::phi2)
      .def_readonly("phi3", &stewart::Legs::phi3)
      .def_property_readonly("s", [](const stewart::Legs& L) { return vec(L.s); },
                             "leg lengths s_k (3,) [m], Eq. (5.39)")
      .def_property_readonly("mu", [](const stewart::Legs& L) { return mat(L.mu); },
                             "leg unit vectors mu_k, one per column (3, 3), Eq. (5.40)")
      .def_property_readonly("lambda_", [](const stewart::Legs& L) { return mat(L.lambda); },
                             "leg vectors lambda_k = E_k - D_k, one per column (3, 3) [m]")
      .def_property_readonly("m", [](const stewart::Legs& L) { return mat(L.m); },
                             "base joint directions m_k (3, 3)")
      .def_property_readonly("n", [](const stewart::Legs& L) { return mat(L.n); },
                             "platform joint directions n_k in F1 (3, 3)")
      .def_property_readonly("H", [](const stewart::Legs& L) { return mat(L.H); },
                             "H = [eta_1 eta_2 eta_3], eta_k = n_k x mu_k (3, 3), Eq. (5.51)")
      .def_property_readonly("C12", [](const stewart::Legs& L) { return mat(L.C12); },
                             "Rz(phi3) Ry(phi2) (3, 3), Eq. (5.1)")
      .def_property_readonly("cond", [](const stewart::Legs& L) { return stewart::conditionNumber(L.H); },
                             "cond(H), the 2-norm condition number (inf when singular)");

  m.def(
      "legs",
      [](double phi2, double phi3, const py::handle& geometry) {
        return stewart::computeLegs(geometryOf(geometry), phi2, phi3);
      },
      py::arg("phi2"), py::arg("phi3"), py::arg("geometry") = py::none(),
      "legs(phi2, phi3, geometry=None) -> Legs: inverse kinematics for the tilt phi2 and "
      "azimuth phi3 of B2 [rad] (`acuav stewart --tilt`). geometry: stewart.Geometry, "
      "acuav.Model or None (Table 6.1). Raises ValueError on NaN, "
      "SingularConfigurationError when a leg length vanishes.");
  m.def(
      "forces",
      [](double phi2, double phi3, const py::handle& M1c, const py::handle& geometry,
         double max_condition) {
        stewart::ForceOptions opt;
        opt.max_condition = max_condition;
        const Geometry g = geometryOf(geometry);
        return vec(stewart::legForces(g, stewart::computeLegs(g, phi2, phi3),
                                      Eigen::Vector3d(fixedVector<3>(M1c, "M1c")), opt));
      },
      py::arg("phi2"), py::arg("phi3"), py::arg("M1c"), py::arg("geometry") = py::none(),
      py::arg("max_condition") = stewart::kDefaultMaxCondition,
      "forces(phi2, phi3, M1c, geometry=None, max_condition=1e6) -> ndarray (3,): leg forces "
      "f = H^-1 M1c / d0 [N], Eqs. (5.47)-(5.52), on the platform along +mu_k (f > 0 pushes "
      "it away from the base). M1c = (M1c1, M1c2, T1c3) in F1 [N m] (`acuav stewart --tilt "
      "--moment`). Raises SingularConfigurationError when cond(H) > max_condition.");
  py::class_<stewart::ForwardResult>(m, "ForwardResult", "The tilt found by forward_kinematics().")
      .def_readonly("phi2", &stewart::ForwardResult::phi2, "tilt [rad]")
      .def_readonly("phi3", &stewart::ForwardResult::phi3, "azimuth [rad]")
      .def_readonly("iterations", &stewart::ForwardResult::iterations, "Gauss-Newton steps")
      .def_readonly("residual", &stewart::ForwardResult::residual, "max |s_k(phi) - s_k| [m]")
      .def("__repr__", [](const stewart::ForwardResult& r) {
        std::ostringstream os;
        os.precision(17);
        os << "acuav.stewart.ForwardResult(phi2=" << r.phi2 << ", phi3=" << r.phi3
           << ", iterations=" << r.iterations << ", residual=" << r.residual << ")";
        return os.str();
      });
  m.def(
      "forward_kinematics",
      [](const py::handle& lengths, const py::handle& geometry, const py::handle& initial,
         double feasibility_tolerance, int max_iterations) {
        stewart::ForwardOptions opt;
        opt.feasibility_tolerance = feasibility_tolerance;
        opt.max_iterations = max_iterations;
        const Eigen::Vector2d x0 = fixedVector<2>(initial, "initial");
        opt.initial_phi2 = x0(0);
        opt.initial_phi3 = x0(1);
        return stewart::forwardKinematics(geometryOf(geometry),
                                          Eigen::Vector3d(fixedVector<3>(lengths, "lengths")), opt);
      },
      py::arg("lengths"), py::arg("geometry") = py::none(),
      py::arg("initial") = py::make_tuple(0.0, 0.0),
      py::arg("feasibility_tolerance") = stewart::ForwardOptions{}.feasibility_tolerance,
      py::arg("max_iterations") = stewart::ForwardOptions{}.max_iterations,
      "forward_kinematics(lengths, geometry=None, initial=(0, 0), feasibility_tolerance=1e-9, "
      "max_iterations=50) -> ForwardResult: the tilt (phi2, phi3) with leg lengths (3,) [m], "
      "by Gauss-Newton from `initial` (`acuav stewart --lengths`). Raises "
      "acuav.ForwardKinematicsError (a ValueError) for infeasible lengths or no convergence, "
      "SingularConfigurationError when the lengths do not determine the tilt.");
}

}  // namespace acuav::python
