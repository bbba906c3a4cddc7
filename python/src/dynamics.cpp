// acuav.forward_dynamics, acuav.reduced_dynamics (single or batched, the batch in C++ with the
// GIL released), acuav.hover_trim and acuav.hover_state.
#include <sstream>
#include <string>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"
#include "acuav/dynamics/trim.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

/// The result of forward_dynamics(): .qdd (10,) or (N, 10) and .R (20,) or (N, 20).
struct PyDynamicsResult {
  py::array qdd, R;
};

/// q, qd, tau checked and converted: all single vectors or all stacks of the same N.
struct StateBatch {
  Array q, qd, tau;
  py::ssize_t n = 1;
  bool batched = false;
};

StateBatch stateBatch(const py::handle& q, const py::handle& qd, const py::handle& tau) {
  StateBatch b{asRealArray(q, "q"), asRealArray(qd, "qd"), asRealArray(tau, "tau")};
  const auto rq = vectorRows(b.q, kNq, "q"), rqd = vectorRows(b.qd, kNq, "qd"),
             rt = vectorRows(b.tau, kNQ, "tau");
  if (rq != rqd || rq != rt)
    throw py::value_error("q, qd, tau: expected shapes (10,), (10,), (4,) or (N, 10), (N, 10), "
                          "(N, 4) with one N, got " + shapeString(b.q) + ", " +
                          shapeString(b.qd) + ", " + shapeString(b.tau));
  b.n = rq.first;
  b.batched = rq.second;
  return b;
}

py::array outputArray(const StateBatch& b, py::ssize_t width) {
  if (b.batched) return Array({b.n, width});
  return Array(width);
}

/// Calls kernel(i, q, qd, Q) for every row with the GIL released; an exception of row i is
/// re-thrown with "row i: " in front (batched calls only).
template <typename Kernel>
void forEachRow(const StateBatch& b, Kernel&& kernel) {
  const double* pq = b.q.data();
  const double* pqd = b.qd.data();
  const double* pt = b.tau.data();
  py::gil_scoped_release release;
  py::ssize_t i = 0;
  try {
    for (; i < b.n; ++i) {
      const VecQ<double> q = Eigen::Map<const VecQ<double>>(pq + i * kNq);
      const VecQ<double> qd = Eigen::Map<const VecQ<double>>(pqd + i * kNq);
      const VecTau<double> Q = Eigen::Map<const VecTau<double>>(pt + i * kNQ);
      kernel(i, q, qd, Q);
    }
  } catch (...) {
    if (!b.batched) throw;
    rethrowWithContext("row " + std::to_string(i) + ": ");
  }
}

PyDynamicsResult forwardDynamicsPy(const py::handle& model_obj, const py::handle& q,
                                   const py::handle& qd, const py::handle& tau,
                                   const py::handle& loads) {
  const Model model = modelWithLoads(model_obj, loads);
  const StateBatch b = stateBatch(q, qd, tau);
  py::array qdd = outputArray(b, kNq), R = outputArray(b, kNR);
  double* pqdd = static_cast<double*>(qdd.mutable_data());
  double* pR = static_cast<double*>(R.mutable_data());
  Data data;
  forEachRow(b, [&](py::ssize_t i, const VecQ<double>& qi, const VecQ<double>& qdi,
                    const VecTau<double>& Qi) {
    const DynamicsResult res = forwardDynamics(model, data, qi, qdi, Qi);
    Eigen::Map<VecQ<double>>(pqdd + i * kNq) = res.qdd;
    Eigen::Map<VecR<double>>(pR + i * kNR) = res.R;
  });
  return {qdd, R};
}

py::array reducedDynamicsPy(const py::handle& model_obj, const py::handle& q, const py::handle& qd,
                            const py::handle& tau, const py::handle& loads) {
  const Model model = modelWithLoads(model_obj, loads);
  const StateBatch b = stateBatch(q, qd, tau);
  py::array qdd = outputArray(b, kNq);
  double* pqdd = static_cast<double*>(qdd.mutable_data());
  Data data;
  forEachRow(b, [&](py::ssize_t i, const VecQ<double>& qi, const VecQ<double>& qdi,
                    const VecTau<double>& Qi) {
    Eigen::Map<VecQ<double>>(pqdd + i * kNq) = reducedDynamics(model, data, qi, qdi, Qi);
  });
  return qdd;
}

constexpr const char* kStateDoc = R"(
Units SI (m, kg, s, N, N m; angles in rad, rates in rad/s).
q (10), Eq. (2.5), in this order:
  x y z        position of B [m] (world frame, z up)
  phi1p phi2p phi3p  roll, pitch, yaw of the base B1 (RFB-321 angles) [rad]
  phi2 phi3    tilt and azimuth of the upper platform B2 [rad]
  theta3 theta4  spin angles of the lower (B3) and upper (B4) propeller [rad]
qd (10): the time derivatives, same order (qd[8], qd[9] = rotor speeds omega3, omega4).
tau (4), Eq. (3.84): T1c3 Tc22 T233 T243 [N m] (universal-joint torques about u3^(1) and
  u2^(2); motor torques on the lower and the upper rotor).
R (20), Eq. (3.85): F1c1 F1c2 F1c3 Fc21 Fc22 Fc23 F231 F232 F233 F241 F242 F243 [N]
  M1c1 M1c2 Mc21 Mc23 M231 M232 M241 M242 [N m] (F1c, M1c in F1, the others in F2).

Shapes: q and qd (10,) and tau (4,) for one state, or (N, 10), (N, 10), (N, 4) for a batch of
N states (any dtype of real numbers, any memory order). A batch runs in C++ with the GIL
released. Raises ValueError on a wrong shape or dtype or a NaN/Inf input (the message names
the array, the row and the element), acuav.SingularConfigurationError at gimbal lock
(phi2p = +-pi/2) or on a non-finite result.)";

}  // namespace

void registerDynamics(py::module_& m) {
  py::class_<PyDynamicsResult>(m, "DynamicsResult",
                               "The result of forward_dynamics(): .qdd (10,) or (N, 10) "
                               "[m/s^2, rad/s^2] and .R (20,) or (N, 20) [N, N m].")
      .def_readonly("qdd", &PyDynamicsResult::qdd, "generalized accelerations, order of q")
      .def_readonly("R", &PyDynamicsResult::R, "structural reactions, order of Eq. (3.85)")
      .def("__iter__", [](const PyDynamicsResult& r) {
        return py::iter(py::make_tuple(r.qdd, r.R));
      }, "qdd, R = forward_dynamics(...)")
      .def("__repr__", [](const PyDynamicsResult& r) {
        return "acuav.DynamicsResult(qdd shape " + shapeString(r.qdd) + ", R shape " +
               shapeString(r.R) + ")";
      });

  m.def("forward_dynamics", &forwardDynamicsPy, py::arg("model"), py::arg("q"), py::arg("qd"),
        py::arg("tau"), py::arg("loads") = py::none(),
        (std::string("forward_dynamics(model, q, qd, tau, loads=None) -> DynamicsResult\n\n"
                     "Direct dynamics, Eq. (3.86): the generalized accelerations qdd (10) and the "
                     "structural reactions R (20) of the state (q, qd) under the torques tau, by "
                     "the structured solve of the library (acuav::forwardDynamics); the same "
                     "numbers as `acuav dynamics`. loads: acuav.Loads (None: all loads on).\n") +
         kStateDoc)
            .c_str());
  m.def("reduced_dynamics", &reducedDynamicsPy, py::arg("model"), py::arg("q"), py::arg("qd"),
        py::arg("tau"), py::arg("loads") = py::none(),
        (std::string("reduced_dynamics(model, q, qd, tau, loads=None) -> ndarray (10,) or (N, 10)\n\n"
                     "qdd only, from Kane's reduced form M qdd = h + S tau "
                     "(acuav::reducedDynamics, the right-hand side of the integrators); equal "
                     "to forward_dynamics().qdd to rounding.\n") +
         kStateDoc)
            .c_str());

  py::class_<HoverTrim>(m, "HoverTrim",
                        "Hover trim, Section 6.2: rotor speeds and torques with qdd = 0 at rest.")
      .def_readonly("omega3", &HoverTrim::omega3, "lower rotor speed theta3_dot [rad/s] (< 0)")
      .def_readonly("omega4", &HoverTrim::omega4, "upper rotor speed theta4_dot [rad/s] (> 0)")
      .def_readonly("T233", &HoverTrim::T233, "motor torque on the lower rotor [N m]")
      .def_readonly("T243", &HoverTrim::T243, "motor torque on the upper rotor [N m]")
      .def_readonly("residual", &HoverTrim::residual, "max |qdd| at the trim [SI]")
      .def_readonly("iterations", &HoverTrim::iterations, "Newton iterations used")
      .def_property_readonly(
          "tau",
          [](const HoverTrim& t) { return toArray(VecTau<double>(0, 0, t.T233, t.T243)); },
          "the trim torques [T1c3, Tc22, T233, T243] = [0, 0, T233, T243] [N m]")
      .def("__repr__", [](const HoverTrim& t) {
        std::ostringstream os;
        os.precision(17);
        os << "acuav.HoverTrim(omega3=" << t.omega3 << ", omega4=" << t.omega4 << ", T233=" << t.T233
           << ", T243=" << t.T243 << ", residual=" << t.residual << ", iterations=" << t.iterations
           << ")";
        return os.str();
      });
  m.def(
      "hover_trim",
      [](const py::handle& model, const py::handle& loads) {
        return hoverTrim(modelWithLoads(model, loads));
      },
      py::arg("model"), py::arg("loads") = py::none(),
      "hover_trim(model, loads=None) -> HoverTrim: solves z_dd = 0 and theta4_dd = 0 at rest "
      "for omega3 = -omega4 and T233 = -T243 (acuav::hoverTrim, the numbers of `acuav trim`). "
      "Raises ValueError when lift is off, RuntimeError when Newton's method does not converge.");
  m.def(
      "hover_state",
      [](const HoverTrim& t) {
        VecQ<double> q, qd;
        hoverState(t, q, qd);
        return py::make_tuple(toArray(q), toArray(qd));
      },
      py::arg("trim"),
      "hover_state(trim) -> (q, qd): the hover state at the origin, q = 0 (10,) and qd (10,) "
      "zero but for the rotor speeds qd[8] = omega3, qd[9] = omega4 [rad/s].");
}

}  // namespace acuav::python
