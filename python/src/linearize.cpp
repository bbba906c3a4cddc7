// acuav.linearize: the exact A, B, dR/dx, dR/du of x' = f(x, u) at one state
// (acuav::linearize, include/acuav/analysis/linearize.hpp) and its modal analysis (modal.hpp);
// the numbers of `acuav linearize`.
#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/complex.h>

#include "acuav/analysis/linearize.hpp"
#include "acuav/io/linear_model_json.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

py::array matrixArray(const Eigen::MatrixXd& M) {
  Array a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) a.mutable_at(i, j) = M(i, j);
  return a;
}

py::array complexMatrix(const Eigen::MatrixXcd& M) {
  py::array_t<std::complex<double>> a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) a.mutable_at(i, j) = M(i, j);
  return a;
}

py::array complexArray(const Eigen::VectorXcd& v) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

/// One finite vector of length n (shape (n,) only). \throws py::value_error naming `name`.
template <int N>
Eigen::Matrix<double, N, 1> singleVector(const py::handle& obj, const char* name) {
  const Array a = asRealArray(obj, name);
  if (vectorRows(a, N, name).second)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(N) + ",) (one state; "
                          "linearize takes no batch), got " + shapeString(a));
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

/// remove=: None, a sequence of state names, or one string of comma-separated names (no empty
/// name: "x,,y" is refused).
std::vector<std::string> removedStates(const py::handle& obj) {
  std::vector<std::string> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::str>(obj)) {
    const std::string text = obj.cast<std::string>();
    if (text.empty()) return out;
    std::size_t begin = 0;
    for (;;) {
      const std::size_t end = text.find(',', begin);
      out.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
      if (out.back().empty())
        throw py::value_error("remove: empty name at position " + std::to_string(out.size()) + " in '" + text +
                              "' (expected comma-separated state names)");
      if (end == std::string::npos) return out;
      begin = end + 1;
    }
  }
  for (const py::handle item : py::iter(obj)) {
    if (!py::isinstance<py::str>(item))
      throw py::value_error("remove: expected state names (str), got " +
                            std::string(py::str(py::type::of(item).attr("__name__"))));
    out.push_back(item.cast<std::string>());
  }
  return out;
}

LinearModel linearizePy(const py::handle& model_obj, const py::handle& q_obj, const py::handle& qd_obj,
                        const py::handle& tau_obj, const py::handle& loads, const py::handle& remove,
                        const py::handle& tilt_servo, bool modal, double dominant_fraction, int max_dominant,
                        double zero_tolerance, double cluster_tolerance, double geometric_tolerance,
                        double pbh_tolerance, double rank_tolerance) {
  const Model model = modelWithLoads(model_obj, loads);
  LinearizeOptions opt;
  const VecQ<double> q = singleVector<kNq>(q_obj, "q"), qd = singleVector<kNq>(qd_obj, "qd");
  const VecTau<double> tau = singleVector<kNQ>(tau_obj, "tau");
  opt.remove = removedStates(remove);
  try {
    keptStates(opt.remove);
  } catch (const InvalidInputError& e) {
    throw py::value_error(std::string("remove: ") + e.what());
  }
  if (!tilt_servo.is_none()) {
    const Array g = asRealArray(tilt_servo, "tilt_servo");
    if (g.ndim() != 1 || g.shape(0) != 2)
      throw py::value_error("tilt_servo: expected (KP, KD), two numbers, got shape " + shapeString(g));
    if (!std::isfinite(g.at(0)) || !std::isfinite(g.at(1)))
      throw py::value_error("tilt_servo: expected finite gains (KP, KD)");
    opt.tilt_servo = TiltServoGains{g.at(0), g.at(1)};
  }
  opt.modal = modal;
  ModalOptions& mo = opt.modal_options;
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || !(v > 0))
      throw py::value_error(std::string(name) + ": expected a positive finite number, got " + std::to_string(v));
    return v;
  };
  mo.dominant_fraction = positive("dominant_fraction", dominant_fraction);
  if (max_dominant < 1) throw py::value_error("max_dominant: expected >= 1, got " + std::to_string(max_dominant));
  mo.max_dominant = max_dominant;
  mo.zero_tolerance = positive("zero_tolerance", zero_tolerance);
  mo.cluster_tolerance = positive("cluster_tolerance", cluster_tolerance);
  if (mo.cluster_tolerance < 2 * mo.zero_tolerance)
    throw py::value_error("cluster_tolerance: expected >= 2 zero_tolerance (the zero eigenvalues form one cluster), "
                          "got " + std::to_string(cluster_tolerance));
  mo.geometric_tolerance = positive("geometric_tolerance", geometric_tolerance);
  mo.pbh_tolerance = positive("pbh_tolerance", pbh_tolerance);
  mo.rank_tolerance = positive("rank_tolerance", rank_tolerance);
  const VecX x = stackState(q, qd);
  py::gil_scoped_release release;
  return linearize(model, x, tau, opt);
}

std::string modeRepr(const Mode& m) {
  std::ostringstream os;
  os.precision(6);
  os << "acuav.Mode(re=" << m.re << ", im=" << m.im << ", wn=" << m.wn << ", zeta=" << m.zeta;
  if (m.zero) os << ", zero";
  if (m.algebraic > 1) os << ", algebraic=" << m.algebraic << ", geometric=" << m.geometric;
  if (!m.controllable) os << ", uncontrollable_directions=" << m.uncontrollable_directions;
  os << ", dominant=[";
  for (std::size_t i = 0; i < m.dominant.size(); ++i) os << (i ? ", " : "") << "'" << m.dominant[i] << "'";
  os << "])";
  return os.str();
}

constexpr const char* kLinearizeDoc = R"(linearize(model, q, qd, tau, loads=None, remove=None, tilt_servo=None, modal=True,
          dominant_fraction=0.3, max_dominant=4, zero_tolerance=1e-7, cluster_tolerance=1e-4,
          geometric_tolerance=1e-9, pbh_tolerance=1e-9, rank_tolerance=1e-9) -> LinearModel

The exact linearization of x' = f(x, u) at one state (acuav::linearize,
include/acuav/analysis/linearize.hpp; docs/linearization.md): A = df/dx and B = df/du by
forward-mode automatic differentiation through the structured solve (not finite
differences), the Jacobians of the reactions dR/dx, dR/du, and the modal analysis of (A, B).
The same numbers as `acuav linearize --state ... --torques ...` (JSON, 17 digits).

x = [q; qd] (20): x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4, then the same names with
  _dot (acuav.STATE_NAMES, the CSV header) [m, rad, m/s, rad/s]; u = tau (4): T1c3 Tc22 T233
  T243 [N m]. q, qd of shape (10,), tau (4,): one state (no batch).
loads: acuav.Loads (None: every load on).
remove: state names dropped from A, B, dR/dx (rows and columns), a list or one comma-separated
  string, e.g. ["x", "y", "phi3p", "theta3", "theta4"]: the coordinates that do not enter f at
  hover. Removing a state that does enter f drops its coupling.
tilt_servo: (KP, KD) closes the tilt-servo PD T1c3 = tau[0] - KP phi3 - KD phi3',
  Tc22 = tau[1] - KP phi2 - KD phi2' [N m/rad, N m s/rad]: A + B K, dR/dx + dR/du K.
modal: run the modal analysis (.modes, one per distinct eigenvalue with its multiplicities,
  .verdict, .controllable_rank, .uncontrollable); the tolerances are those of
  acuav::ModalOptions (modal.hpp).

Raises ValueError for a wrong shape or dtype, a non-finite input, an unknown or repeated name
in remove, bad options; acuav.SingularConfigurationError at gimbal lock (phi2p = +-pi/2).)";

}  // namespace

void registerLinearize(py::module_& m) {
  py::class_<Mode>(m, "Mode",
                   "One distinct eigenvalue of A (modal.hpp): a real one, or a complex pair listed once with "
                   "im > 0, with its algebraic and geometric multiplicity.")
      .def_readonly("re", &Mode::re, "real part of the eigenvalue [1/s]")
      .def_readonly("im", &Mode::im, "imaginary part [1/s] (>= 0)")
      .def_readonly("wn", &Mode::wn, "natural frequency |lambda| [rad/s]")
      .def_readonly("zeta", &Mode::zeta, "damping ratio -re / wn (1 for a zero mode)")
      .def_readonly("time_constant", &Mode::time_constant, "-1 / re for re < 0 [s], else 0")
      .def_readonly("doubling_time", &Mode::doubling_time, "ln 2 / re for re > 0 [s], else 0")
      .def_readonly("period", &Mode::period, "damped period 2 pi / im for im > 0 [s], else 0")
      .def_readonly("zero", &Mode::zero, "a zero eigenvalue (a free coordinate); re = im = wn = 0 then")
      .def_readonly("algebraic", &Mode::algebraic,
                    "algebraic multiplicity (of each of lambda and its conjugate for a pair)")
      .def_readonly("geometric", &Mode::geometric, "geometric multiplicity n - rank(A - lambda I)")
      .def_property_readonly("count", &Mode::count,
                             "the eigenvalues this mode stands for (2 x algebraic for a pair, else algebraic)")
      .def_property_readonly("stability", [](const Mode& md) { return io::stabilityName(md.stability); },
                             "'unstable', 'marginal' (zero or on the imaginary axis) or 'stable'")
      .def_property_readonly("vector", [](const Mode& md) { return complexArray(md.vector); },
                             "an eigenvector (n,) complex, unit 2-norm, largest component real > 0 (the "
                             "eigenspace's first column); order of LinearModel.x_names")
      .def_property_readonly("eigenspace", [](const Mode& md) { return complexMatrix(md.eigenspace); },
                             "orthonormal basis of the eigenspace (n, geometric) complex")
      .def_readonly("dominant", &Mode::dominant, "names of the states with the largest rows of the eigenspace")
      .def_readonly("pbh_sigma", &Mode::pbh_sigma,
                    "PBH: sigma_min([A - lambda I, B]) / max(1, ||[A B]||_max)")
      .def_readonly("uncontrollable_directions", &Mode::uncontrollable_directions,
                    "PBH: n - rank([A - lambda I, B]), the directions at lambda that no input moves")
      .def_readonly("controllable", &Mode::controllable, "PBH: no uncontrollable direction at this eigenvalue")
      .def_property_readonly("eigenvalue", [](const Mode& md) { return std::complex<double>(md.re, md.im); },
                             "re + 1j im [1/s]")
      .def("__repr__", &modeRepr);
  py::class_<UncontrollableDirection>(m, "UncontrollableDirection",
                                      "PBH: w^H x evolves as exp(lambda t) whatever the input.")
      .def_readonly("re", &UncontrollableDirection::re, "its eigenvalue's real part [1/s]")
      .def_readonly("im", &UncontrollableDirection::im, "its eigenvalue's imaginary part [1/s]")
      .def_property_readonly("w", [](const UncontrollableDirection& u) { return complexArray(u.w); },
                             "left null vector of [A - lambda I, B] (n,) complex, unit norm")
      .def_readonly("dominant", &UncontrollableDirection::dominant, "names of w's largest components");
  py::class_<LinearModel>(m, "LinearModel",
                          "The result of linearize(): x' = A x + B u about (x0, u0), with n kept states.")
      .def_property_readonly("A", [](const LinearModel& l) { return matrixArray(l.A); },
                             "df/dx (n, n), order of x_names (closed loop: A + B K)")
      .def_property_readonly("B", [](const LinearModel& l) { return matrixArray(l.B); },
                             "df/du (n, 4), rows x_names, columns u_names")
      .def_property_readonly("dR_dx", [](const LinearModel& l) { return matrixArray(l.dRdx); },
                             "dR/dx (20, n): rows r_names (Eq. 3.85) [N, N m per unit of x]")
      .def_property_readonly("dR_du", [](const LinearModel& l) { return matrixArray(l.dRdu); },
                             "dR/du (20, 4)")
      .def_property_readonly("K", [](const LinearModel& l) -> py::object {
        if (l.K.size() == 0) return py::none();
        return matrixArray(l.K);
      }, "the state feedback u = u0 + K x (4, n) of tilt_servo; None for the open plant")
      .def_readonly("x_names", &LinearModel::x_names, "the kept states, in order (names of acuav.STATE_NAMES)")
      .def_readonly("u_names", &LinearModel::u_names, "T1c3 Tc22 T233 T243")
      .def_readonly("r_names", &LinearModel::r_names, "F1c1 ... M242 (acuav.REACTION_NAMES)")
      .def_readonly("kept", &LinearModel::kept, "indices of the kept states into the full 20")
      .def_property_readonly("x0", [](const LinearModel& l) { return toArray(l.x0); },
                             "the point, full state (20,)")
      .def_property_readonly("u0", [](const LinearModel& l) { return toArray(l.u0); },
                             "the torques at the point (4,) [N m] (with the tilt servo: tau + K x0)")
      .def_property_readonly("xdot", [](const LinearModel& l) { return toArray(l.xdot); },
                             "f(x0, u0), full (20,) (zero at a trim)")
      .def_property_readonly("modes", [](const LinearModel& l) { return l.modal.modes; },
                             "list of Mode, one per distinct eigenvalue, sorted by decreasing real part "
                             "(empty with modal=False)")
      .def_property_readonly("verdict", [](const LinearModel& l) {
        py::dict d;
        d["unstable"] = l.modal.unstable;
        d["marginal"] = l.modal.marginal;
        d["stable"] = l.modal.stable;
        return d;
      }, "eigenvalues counted with multiplicity: {'unstable', 'marginal', 'stable'} (sum n)")
      .def_property_readonly("controllable_rank", [](const LinearModel& l) { return l.modal.controllable_rank; },
                             "dimension of the controllable subspace of (A, B) (staircase reduction)")
      .def_property_readonly("uncontrollable", [](const LinearModel& l) { return l.modal.uncontrollable; },
                             "list of UncontrollableDirection (PBH)")
      .def("to_json", [](const LinearModel& l) { return io::linearModelJson(l); },
           "to_json() -> str: the JSON text `acuav linearize` prints (x, u, A, B, modes, verdict, "
           "controllable_rank; 17 significant digits, so json.loads gives A and B to the last bit)")
      .def("__repr__", [](const LinearModel& l) {
        return "acuav.LinearModel(" + std::to_string(l.x_names.size()) + " states, " +
               std::to_string(l.modal.modes.size()) + " modes, controllable rank " +
               std::to_string(l.modal.controllable_rank) + ")";
      });
  const ModalOptions d{};
  m.def("linearize", &linearizePy, py::arg("model"), py::arg("q"), py::arg("qd"), py::arg("tau"),
        py::arg("loads") = py::none(), py::arg("remove") = py::none(), py::arg("tilt_servo") = py::none(),
        py::arg("modal") = true, py::arg("dominant_fraction") = d.dominant_fraction,
        py::arg("max_dominant") = d.max_dominant, py::arg("zero_tolerance") = d.zero_tolerance,
        py::arg("cluster_tolerance") = d.cluster_tolerance, py::arg("geometric_tolerance") = d.geometric_tolerance,
        py::arg("pbh_tolerance") = d.pbh_tolerance, py::arg("rank_tolerance") = d.rank_tolerance, kLinearizeDoc);
}

}  // namespace acuav::python
