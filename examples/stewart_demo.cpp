// Stewart mechanism of Chapter 5: a sweep of tilts with the leg lengths and the leg forces that
// hold the rotor assembly in hover.
//
// The hover moment. With B1 level and the rotors at the hover trim (Eqs. 6.1-6.2), the moment
// balance of B2 + B3 + B4 about Q, quasi-statically, gives the moment B1 must apply through the
// cross-link (or the legs):
//   M1c = g (m2 c2 + m3 h0 + m4 (h0 + h1)) u3^(2) x u3^(1) + (T233 + T243) u3^(2)
// Gravity tips the tilted assembly further; lift acts along the shaft through Q and has no moment
// about it; the rotor torques cancel at the trim (T233 = -T243).
//
//   ./stewart_demo [phi3pp]     (default pi/3, the value docs/stewart.md recommends)
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "acuav/acuav.hpp"
#include "acuav/mechanism/stewart.hpp"

namespace st = acuav::stewart;

int main(int argc, char** argv) {
  // Table 6.1 with the platform offset phi3'' of the command line (default pi / 3).
  const double phi3pp = argc > 1 ? std::atof(argv[1]) : 3.14159265358979323846 / 3;
  const acuav::Model model = acuav::Model().with([&](acuav::ModelParameters& p) { p.phi3pp = phi3pp; });
  const st::Geometry geom = st::Geometry::fromModel(model);
  const acuav::HoverTrim trim = acuav::hoverTrim(model);
  const double lever = model.m2() * model.c2() + model.m3() * model.h0() + model.m4() * (model.h0() + model.h1());

  std::printf("Stewart mechanism: b0 = %g m, d0 = %g m, l0 = %g m, gamma = %.4f rad, phi3'' = %.4f rad\n",
              geom.b0, geom.d0, geom.l0, geom.gamma, geom.phi3pp);
  std::printf("hover trim: T233 = %.5f N m, T243 = %.5f N m; gravity lever sum m_i l_i = %.6f kg m\n\n",
              trim.T233, trim.T243, lever);
  std::printf("%6s %6s | %8s %8s %8s | %9s %9s %9s | %8s %8s %8s | %7s | %s\n", "phi2", "phi3", "s1[mm]",
              "s2[mm]", "s3[mm]", "M1c1", "M1c2", "T1c3", "f1[N]", "f2[N]", "f3[N]", "cond", "FK iters");

  for (double phi2 : {-0.4, -0.2, 0.0, 0.2, 0.4})
    for (double phi3 : {-0.4, 0.0, 0.4}) {
      const st::Legs legs = st::computeLegs(geom, phi2, phi3);
      const Eigen::Vector3d u3_2 = legs.C12.col(2);  // shaft axis u3^(2) in F1
      const Eigen::Vector3d M1c =
          model.g() * lever * u3_2.cross(Eigen::Vector3d::UnitZ()) + (trim.T233 + trim.T243) * u3_2;
      std::printf("%6.2f %6.2f | %8.3f %8.3f %8.3f | %9.5f %9.5f %9.5f | ", phi2, phi3,
                  1e3 * legs.s(0), 1e3 * legs.s(1), 1e3 * legs.s(2), M1c(0), M1c(1), M1c(2));
      try {
        const Eigen::Vector3d f = st::legForces(geom, legs, M1c);
        const st::ForwardResult back = st::forwardKinematics(geom, legs.s);  // round trip
        std::printf("%8.4f %8.4f %8.4f | %7.3f | %d\n", f(0), f(1), f(2),
                    st::conditionNumber(legs.H), back.iterations);
      } catch (const std::exception& e) {
        std::printf("singular: %s\n", e.what());
      }
    }

  // The thesis default phi3'' = 0: the neutral pose, where the vehicle hovers, is singular.
  st::Geometry flat = geom;
  flat.phi3pp = 0;
  try {
    st::legForces(flat, 0.0, 0.0, Eigen::Vector3d(0, 0, 1e-3));
  } catch (const acuav::SingularConfigurationError& e) {
    std::printf("\nwith phi3'' = 0: %s\n", e.what());
  }
  return 0;
}
