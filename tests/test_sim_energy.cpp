// Conservation law: with every aerodynamic load off and zero torques, only gravity does work,
// so E = sum 1/2 m |v|^2 + 1/2 w^T J w + m g z is constant. Its drift through CVODE (BDF) must
// be small and shrink as the tolerance is tightened.
#include <catch2/catch.hpp>

#include <cmath>

#include "acuav/integration/cvode.hpp"
#include "sim_helpers.hpp"

using namespace acuav;

namespace {
constexpr double kDriftTol = 1e-9;  ///< relative energy drift at rtol 1e-10 over 10 s

/// Max over the output rows of |E(t) - E(0)|, relative to the energy scale of the run: the
/// largest kinetic energy reached (the vehicle falls ~500 m in 10 s, so kinetic and potential
/// energy grow to ~4 kJ while E itself stays at its initial value).
double relativeEnergyDrift(const Model& m, double rtol, const VecX& x0) {
  CvodeOptions opt;
  opt.rtol = rtol;
  opt.atol = rtol * 1e-2;
  CvodeIntegrator<ConstantTorque> sim(m.withLoads(LoadOptions::none()), ConstantTorque{}, opt);
  Trajectory tr;
  sim.integrate(0.0, x0, outputTimes(0.0, 10.0, 0.05), tr);
  const double e0 = test::mechanicalEnergy(m, x0).total();
  double drift = 0, scale = 0;
  for (const VecX& x : tr.x) {
    const test::Energy e = test::mechanicalEnergy(m, x);
    drift = std::max(drift, std::abs(e.total() - e0));
    scale = std::max(scale, e.kinetic);
  }
  return drift / scale;
}
}  // namespace

TEST_CASE("Energy is conserved with loads off and zero torque: CVODE BDF at rtol 1e-10 drifts <= 1e-9 over 10 s (conservation law)",
          "[sim][energy]") {
  const Model m;
  const VecX x0 = test::randomState(424242u);
  const double d = relativeEnergyDrift(m, 1e-10, x0);
  INFO("relative drift " << d);
  CHECK(d <= kDriftTol);
}

TEST_CASE("Energy drift shrinks as rtol is tightened: 1e-6 > 1e-8 > 1e-10 (conservation law, convergence)",
          "[sim][energy]") {
  const Model m;
  const VecX x0 = test::randomState(424242u);
  const double d6 = relativeEnergyDrift(m, 1e-6, x0);
  const double d8 = relativeEnergyDrift(m, 1e-8, x0);
  const double d10 = relativeEnergyDrift(m, 1e-10, x0);
  INFO("drift at rtol 1e-6: " << d6 << ", 1e-8: " << d8 << ", 1e-10: " << d10);
  CHECK(d8 < d6);
  CHECK(d10 < d8);
  CHECK(d10 < 1e-2 * d6);
}
