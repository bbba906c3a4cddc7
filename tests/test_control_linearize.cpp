// control/linearize_closed_loop.hpp: the computed-torque loop linearized about its initial hover.
// References: an independent Jacobian of the same closed-loop right-hand side, StateJacobian of
// integration/jacobian.hpp (two AutoDiff passes of 10 directions through forwardDynamics, the
// path CVODE's exact Jacobian uses), and the controller's design: it regulates x, y, z and the
// heading, so about hover no mode may grow.
#include <catch2/catch.hpp>

#include "acuav/control/linearize_closed_loop.hpp"
#include "acuav/scenario/builtin.hpp"
#include "acuav/dynamics/trim.hpp"

namespace {
using namespace acuav;
}  // namespace

TEST_CASE("closed-loop linearization: A + B dQ/dx equals StateJacobian of the loop, no mode grows",
          "[linearize][control]") {
  const Model plant;
  const LoadOptions L = LoadOptions::all();
  const Scenario s = xyScenario(plant);
  ComputedTorqueController ctrl(controllerModel(s), s.controller->reference, s.controller->options);
  const VecX x0 = s.x0();
  const VecQ<double> q = x0.head<kNq>(), qd = x0.tail<kNq>();
  LinearizeOptions opt;
  opt.loads = L;
  const LinearModel lm = linearizeClosedLoop(plant, ctrl, s.t0, x0, opt);
  StateJacobian<ComputedTorqueController> sj(plant, L);
  const MatX J = sj(ctrl, s.t0, x0);
  for (int i = 0; i < kNx; ++i) {
    INFO("row " << stateNames()[static_cast<std::size_t>(i)]);
    const double scale = std::max(1.0, J.row(i).cwiseAbs().maxCoeff());
    CHECK((lm.A.row(i) - J.row(i)).cwiseAbs().maxCoeff() <= 1e-9 * scale);
  }
  CHECK((lm.u0 - ctrl(s.t0, q, qd)).cwiseAbs().maxCoeff() == 0.0);
  for (const Mode& m : lm.modal.modes) {
    INFO("lambda = " << m.re << " + " << m.im << "i");
    CHECK(m.re <= 1e-6);
  }
  opt.tilt_servo = TiltServoGains{1, 1};
  CHECK_THROWS_AS(linearizeClosedLoop(plant, ctrl, s.t0, x0, opt), std::invalid_argument);
}
