// acuav.Simulator: the C++ Simulator (integration/simulator.hpp) stepped from Python, the
// interface for a controller written in Python (set the torques, step, read the state).
// Built when the library has acuav::Simulator (include/acuav/integration/simulator.hpp, which
// needs acuav::cvode): python/CMakeLists.txt then defines ACUAV_PYTHON_SIMULATOR.
#if defined(ACUAV_PYTHON_SIMULATOR)
#include <atomic>
#include <sstream>
#include <string>

#include "acuav/integration/simulator.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

py::array vecArray(const double* v, py::ssize_t n) {
  Array a(n);
  std::copy(v, v + n, a.mutable_data());
  return a;
}

template <int N> Eigen::Matrix<double, N, 1> vectorArg(const py::handle& obj, const char* name) {
  const Array a = asRealArray(obj, name);
  if (a.ndim() != 1 || a.shape(0) != N)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(N) + ",), got " +
                          shapeString(a));
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data());
}

/// The method of a name of the one table (integration/options.hpp), as scenario files and the CLI take it.
IntegratorMethod methodOf(const std::string& integrator) {
  if (const auto m = parseIntegratorMethod(integrator)) return *m;
  throw py::value_error("integrator: expected one of " + acuav::detail::optionChoices(kIntegratorMethodNames, false) +
                        ", got \"" + integrator + "\"");
}

/// The Simulator and a guard against two Python threads stepping it at once (the GIL is
/// released during a step).
struct PySimulator {
  Simulator sim;
  std::atomic<bool> busy{false};
  PySimulator(const Model& m, const VecQ<double>& q0, const VecQ<double>& qd0, const SimulatorOptions& o)
      : sim(m, q0, qd0, o) {}
};

struct BusyGuard {
  std::atomic<bool>& flag;
  explicit BusyGuard(std::atomic<bool>& f) : flag(f) {
    if (flag.exchange(true))
      throw std::runtime_error("Simulator: step() called from two threads at once");
  }
  ~BusyGuard() { flag = false; }
};

}  // namespace

void registerSimulator(py::module_& m) {
  py::class_<PySimulator>(m, "Simulator", R"(Simulator(model, q0, qd0, integrator="cvode-bdf", *, loads=None, t0=0.0, rk4_step=1e-3, rtol=1e-8, atol=1e-10, max_step=0.0)

A plant simulation stepped by the caller (acuav::Simulator), the shape of a gym-style
environment: sim.step(tau, dt) holds the torques tau (4,) [T1c3, Tc22, T233, T243] in N m over
[t, t + dt] and advances the state; sim.t [s], sim.q (10,), sim.qd (10,) (order of q, see
forward_dynamics), sim.x (20,) = [q, qd], sim.reactions (20,) and sim.qdd (10,) at the current
state with the held torques.
integrator: "cvode-bdf" (default; one CVODE run across steps, reinitialised when tau changes),
"cvode-adams", or "rk4" (fixed substeps of at most rk4_step seconds per step).
rtol, atol, max_step: CVODE's tolerances and largest step [s] (0: no limit).
Raises ValueError on bad input (naming it), InvalidParameterError on a bad model,
IntegrationError (NonFiniteStateError when the motion diverges, CvodeError with its flag) or
SingularConfigurationError (gimbal lock) when a step fails (the state stays at the last good
one).)")
      .def(py::init([](const py::handle& model, const py::handle& q0, const py::handle& qd0,
                       const std::string& integrator, const py::handle& loads, double t0,
                       double rk4_step, double rtol, double atol, double max_step) {
             SimulatorOptions o;
             o.integrator.method = methodOf(integrator);
             o.t0 = t0;
             o.integrator.rk4_step = rk4_step;
             o.integrator.rtol = rtol;
             o.integrator.atol = atol;
             o.integrator.max_step = max_step;
             return new PySimulator(modelWithLoads(model, loads), vectorArg<kNq>(q0, "q0"), vectorArg<kNq>(qd0, "qd0"), o);
           }),
           py::arg("model"), py::arg("q0"), py::arg("qd0"), py::arg("integrator") = integratorMethodName(IntegratorOptions{}.method),
           py::kw_only(), py::arg("loads") = py::none(), py::arg("t0") = 0.0,
           py::arg("rk4_step") = IntegratorOptions{}.rk4_step, py::arg("rtol") = IntegratorOptions{}.rtol,
           py::arg("atol") = IntegratorOptions{}.atol, py::arg("max_step") = IntegratorOptions{}.max_step)
      .def(
          "step",
          [](PySimulator& self, const py::handle& tau, double dt) {
            const VecTau<double> Q = vectorArg<kNQ>(tau, "tau");
            BusyGuard guard(self.busy);
            py::gil_scoped_release release;
            self.sim.setTorques(Q);
            self.sim.step(dt);
          },
          py::arg("tau"), py::arg("dt"),
          "step(tau, dt): holds tau (4,) [N m] over the next dt > 0 seconds and advances t, q, qd "
          "(GIL released).")
      .def(
          "set_state",
          [](PySimulator& self, const py::handle& q, const py::handle& qd) {
            self.sim.setState(vectorArg<kNq>(q, "q"), vectorArg<kNq>(qd, "qd"));
          },
          py::arg("q"), py::arg("qd"), "set_state(q, qd): replaces the state (t stays).")
      .def_property_readonly("t", [](const PySimulator& s) { return s.sim.t(); }, "time [s]")
      .def_property_readonly("q", [](const PySimulator& s) { return vecArray(s.sim.x().data(), kNq); },
                             "coordinates (10,), order of q")
      .def_property_readonly("qd", [](const PySimulator& s) { return vecArray(s.sim.x().data() + kNq, kNq); },
                             "rates (10,)")
      .def_property_readonly("x", [](const PySimulator& s) { return vecArray(s.sim.x().data(), kNx); },
                             "state [q, qd] (20,)")
      .def_property_readonly("tau", [](const PySimulator& s) { return vecArray(s.sim.torques().data(), kNQ); },
                             "the held torques (4,) [N m]")
      .def_property_readonly("reactions", [](const PySimulator& s) {
        const VecR<double> R = s.sim.reactions();
        return vecArray(R.data(), kNR);
      }, "structural reactions R (20,) at the current state with the held torques")
      .def_property_readonly("qdd", [](const PySimulator& s) {
        const VecQ<double> a = s.sim.qdd();
        return vecArray(a.data(), kNq);
      }, "accelerations (10,) at the current state with the held torques")
      .def_property_readonly("stats", [](const PySimulator& s) {
        return statsDict(s.sim.stats());
      }, "the integrator's counters (dict)")
      .def("__repr__", [](const PySimulator& s) {
        std::ostringstream os;
        os.precision(17);
        os << "acuav.Simulator(t=" << s.sim.t() << ", integrator="
           << integratorMethodName(s.sim.options().integrator.method) << ")";
        return os.str();
      });
}

}  // namespace acuav::python
#endif  // ACUAV_PYTHON_SIMULATOR
