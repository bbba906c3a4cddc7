// Links acuav::compiled from an installed prefix: the dynamics come from the library (the
// headers declare them extern under ACUAV_COMPILED), so this links only if the library exports
// the instantiations. Checks the hover trim (Eqs. 6.1-6.2) and one forwardDynamics call.
#include <acuav/acuav.hpp>
#include <cmath>
#include <cstdio>

#if !defined(ACUAV_COMPILED)
#error "acuav::compiled must define ACUAV_COMPILED for its users"
#endif

int main() {
  const acuav::Model model;
  const acuav::HoverTrim t = acuav::hoverTrim(model);
  acuav::VecQ<double> q, qd;
  acuav::hoverState(t, q, qd);
  acuav::Data data;
  const auto r = acuav::forwardDynamics(model, data, q, qd, acuav::VecTau<double>(0, 0, t.T233, t.T243));
  std::printf("acuav::compiled linked: hover omega4 = %.4f rad/s, |qdd| = %.2g\n", t.omega4, r.qdd.norm());
  return std::abs(t.omega4 - 627.79) < 0.01 && r.qdd.norm() < 1e-9 ? 0 : 1;
}
