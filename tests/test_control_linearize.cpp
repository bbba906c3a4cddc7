// control/linearize_closed_loop.hpp: the computed-torque loop linearized about its initial hover.
// References: an independent Jacobian of the same closed-loop right-hand side, StateJacobian of
// integration/jacobian.hpp (two AutoDiff passes of 10 directions through forwardDynamics, the
// path CVODE's exact Jacobian uses), and the controller's design: it regulates x, y, z and the
// heading, so about hover no mode may grow.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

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
  const LinearModel lm = linearizeClosedLoop(plant, ctrl, s.t0, x0, opt);
  StateJacobian<ComputedTorqueController> sj(plant.withLoads(L));
  const MatX J = sj(ctrl, s.t0, x0);
  for (int i = 0; i < kNx; ++i) {
    INFO("row " << stateNames()[static_cast<std::size_t>(i)]);
    const double scale = std::max(1.0, J.row(i).cwiseAbs().maxCoeff());
    CHECK((lm.A.row(i) - J.row(i)).cwiseAbs().maxCoeff() <= 1e-9 * scale);
  }
  CHECK((lm.u0 - ctrl(s.t0, q, qd)).cwiseAbs().maxCoeff() == 0.0);
  // No mode grows. About hover the azimuth is held (the blend weight is 0 at zero tilt), so the
  // tilt acts along x only and y is not controlled to first order: y and y_dot, with the free
  // rotor angles, form a defective (Jordan) zero eigenvalue. A perturbation e of A moves a
  // block of size k by about e^(1/k) (k = 3 here); the y and y_dot rows of A are known to
  // 1e-9 relative (the check above), so the cluster at 0 may spread to cbrt(e), e = 1e-9 times
  // the size of those rows, with either sign of re (measured: 2e-5). A bound from the
  // perturbation theory of a Jordan block, not a fit: outside that radius every mode must
  // decay, inside it every mode must be the uncontrollable free cluster (PBH).
  const double e = 1e-9 * std::max({1.0, J.row(xq(kY)).cwiseAbs().maxCoeff(), J.row(xqd(kY)).cwiseAbs().maxCoeff()});
  const double radius = std::cbrt(e);
  int cluster = 0;
  for (const Mode& m : lm.modal.modes) {
    INFO("lambda = " << m.re << " + " << m.im << "i, radius " << radius);
    if (std::hypot(m.re, m.im) <= radius) {
      ++cluster;
      CHECK_FALSE(m.controllable);
    } else {
      CHECK(m.re < 0);
    }
  }
  CHECK(cluster >= 1);
  CHECK(radius < 0.0676 / 2);  // the slowest decaying mode (x drag, -0.0676 1/s) stays outside
  opt.tilt_servo = TiltServoGains{1, 1};
  CHECK_THROWS_AS(linearizeClosedLoop(plant, ctrl, s.t0, x0, opt), acuav::InvalidInputError);
}
