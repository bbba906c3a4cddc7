// acuav.rollout: B trajectories of T fixed RK4 steps (acuav::Rk4Integrator::step) with
// piecewise-constant torques, in a C++ thread pool with the GIL released.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "acuav/integration/rk4.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

/// The actuation of one step: the torques the rollout loop set for it (zero-order hold).
struct HeldTorque {
  const VecTau<double>* current;
  VecTau<double> operator()(double /*t*/, const VecQ<double>& /*q*/, const VecQ<double>& /*qd*/) const {
    return *current;
  }
};

py::array rollout(const py::handle& model_obj, const py::handle& q0_obj, const py::handle& qd0_obj,
                  const py::handle& tau_obj, double dt, const std::string& integrator, int jobs,
                  const py::handle& loads_obj) {
  const Model model = modelWithLoads(model_obj, loads_obj);
  if (integrator != "rk4")
    throw py::value_error("integrator: expected \"rk4\" (fixed-step RK4), got \"" + integrator + "\"");
  if (!std::isfinite(dt) || !(dt > 0))
    throw py::value_error("dt: expected a positive finite step [s], got " + std::to_string(dt));
  if (jobs < 0) throw py::value_error("jobs: expected >= 0 (0: one per core), got " + std::to_string(jobs));
  const Array q0 = asRealArray(q0_obj, "q0"), qd0 = asRealArray(qd0_obj, "qd0"),
              tau = asRealArray(tau_obj, "tau");
  if (q0.ndim() != 2 || q0.shape(1) != kNq)
    throw py::value_error("q0: expected shape (B, 10), got " + shapeString(q0));
  const py::ssize_t B = q0.shape(0);
  if (qd0.ndim() != 2 || qd0.shape(0) != B || qd0.shape(1) != kNq)
    throw py::value_error("qd0: expected shape (" + std::to_string(B) + ", 10) like q0, got " +
                          shapeString(qd0));
  if (tau.ndim() != 3 || tau.shape(0) != B || tau.shape(2) != kNQ)
    throw py::value_error("tau: expected shape (" + std::to_string(B) + ", T, 4), got " +
                          shapeString(tau));
  const py::ssize_t T = tau.shape(1);
  Array out({B, T, static_cast<py::ssize_t>(kNx)});
  const double* pq = q0.data();
  const double* pqd = qd0.data();
  const double* pt = tau.data();
  double* px = out.mutable_data();
  if (jobs == 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = static_cast<int>(std::min<py::ssize_t>(jobs, std::max<py::ssize_t>(B, 1)));

  std::atomic<py::ssize_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  py::ssize_t error_row = B;
  std::exception_ptr error;
  auto work = [&] {
    VecTau<double> current = VecTau<double>::Zero();
    Rk4Options opts;
    opts.step = dt;
    Rk4Integrator<HeldTorque> rk4(model, HeldTorque{&current}, opts);
    for (py::ssize_t b = next++; b < B && !failed; b = next++) {
      try {
        VecX x;
        x << Eigen::Map<const VecQ<double>>(pq + b * kNq), Eigen::Map<const VecQ<double>>(pqd + b * kNq);
        detail::requireFiniteState(0.0, x, "initial state q0, qd0");
        for (py::ssize_t k = 0; k < T; ++k) {
          current = Eigen::Map<const VecTau<double>>(pt + (b * T + k) * kNQ);
          rk4.step(static_cast<double>(k) * dt, x, dt);
          Eigen::Map<VecX>(px + (b * T + k) * kNx) = x;
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        failed = true;
        if (b < error_row) {  // report the first failing trajectory, whatever the scheduling
          error_row = b;
          try {
            rethrowWithContext("rollout trajectory " + std::to_string(b) + ": ");
          } catch (...) {
            error = std::current_exception();
          }
        }
      }
    }
  };
  {
    py::gil_scoped_release release;
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace

void registerRollout(py::module_& m) {
  m.def("rollout", &rollout, py::arg("model"), py::arg("q0"), py::arg("qd0"), py::arg("tau"),
        py::arg("dt"), py::kw_only(), py::arg("integrator") = "rk4", py::arg("jobs") = 1,
        py::arg("loads") = py::none(),
        R"(rollout(model, q0, qd0, tau, dt, *, integrator="rk4", jobs=1, loads=None) -> ndarray (B, T, 20)

B independent trajectories of T fixed steps of size dt [s] each (the shape of mujoco.rollout).
q0, qd0: (B, 10) initial states (order of q, see forward_dynamics); tau: (B, T, 4) torques
[T1c3, Tc22, T233, T243] in N m, held constant over each step. Returns x = [q, qd] after every
step: out[b, k] is the state at t = (k + 1) dt of trajectory b (columns: the 10 coordinates,
then their 10 rates). Each step is acuav::Rk4Integrator::step (classical RK4 on the reduced
dynamics, four evaluations). The trajectories run in `jobs` C++ threads (0: one per core)
with the GIL released; the result does not depend on jobs.
Raises ValueError on wrong shapes or dtypes, NaN input or a bad dt; acuav.NonFiniteStateError
(an acuav.IntegrationError) naming the trajectory and the time when the motion diverges (a
state, or the acceleration at a finite state, becomes non-finite);
acuav.SingularConfigurationError at gimbal lock.)");
}

}  // namespace acuav::python
