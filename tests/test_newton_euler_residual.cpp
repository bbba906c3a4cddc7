// The solved (qdd, R) of forwardDynamics fed into each body's force and moment equations,
// written independently in vector form in the world frame F0 (Eqs. 3.3-3.16 with errata 1-3),
// with accelerations from the exact Taylor-mode reference (tests/taylor_reference.hpp) and the
// loads of Sections 3.3 and 4.2 re-written in F0.
#include <catch2/catch.hpp>
#include <random>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "taylor_reference.hpp"

namespace {
constexpr double kResidualTol = 1e-10;  // required: residual <= 1e-10
using Vq = acuav::VecQ<double>;
using V3d = Eigen::Vector3d;
using M3d = Eigen::Matrix3d;

double dragFit(const acuav::Model& m, double w) {
  const double a = std::abs(w);
  return a <= m.omega_switch() ? m.pM2() * a * a + m.pM1() * a : m.pM2h() * a * a + m.pM1h() * a + m.pM0h();
}

struct Residuals {
  double force = 0, moment = 0;
};

Residuals worldResiduals(const acuav::Model& m, const Vq& q, const Vq& qd, const Vq& qdd,
                         const acuav::VecTau<double>& Q, const acuav::VecR<double>& R,
                         const acuav::LoadOptions& opt) {
  const ref::Frames f = ref::frames(m, q, qd, qdd);
  const M3d C01 = ref::value(f.C01), C02 = ref::value(f.C02);
  const V3d e3 = V3d::UnitZ();
  const V3d u31 = C01.col(2), u32 = C02.col(2);
  // Interaction forces and moments in F0 (Eqs. 3.18-3.27).
  const V3d F1c = C01 * R.segment<3>(0), Fc2 = C02 * R.segment<3>(3);
  const V3d F23 = C02 * R.segment<3>(6), F24 = C02 * R.segment<3>(9);
  const V3d M1c = C01 * V3d(R[12], R[13], Q[0]), Mc2 = C02 * V3d(R[14], Q[1], R[15]);
  const V3d M23 = C02 * V3d(R[16], R[17], Q[2]), M24 = C02 * V3d(R[18], R[19], Q[3]);
  const V3d rC1 = ref::valueV(f.r[0]), rC2 = ref::valueV(f.r[1]);
  const V3d rQ = ref::valueV(f.rQ), rP1 = ref::valueV(f.rP1), rP2 = ref::valueV(f.rP2);

  // Loads in F0.
  const double w3 = qd[8], w4 = qd[9];
  const double L3 = m.pF2() * w3 * w3 + m.pF1() * std::abs(w3), L4 = m.pF2() * w4 * w4 + m.pF1() * std::abs(w4);
  const V3d FL3 = opt.lift ? V3d(L3 * u32) : V3d::Zero();
  const V3d FL4 = opt.lift ? V3d(L4 * u32) : V3d::Zero();
  const auto sgn = [](double x) { return double((x > 0) - (x < 0)); };
  const V3d MD3 = opt.drag_moment ? V3d(-sgn(w3) * dragFit(m, w3) * u32) : V3d::Zero();
  const V3d MD4 = opt.drag_moment ? V3d(-sgn(w4) * dragFit(m, w4) * u32) : V3d::Zero();
  V3d F1 = V3d::Zero(), M1 = V3d::Zero();
  if (opt.downwash) {
    const double hz = m.h1() / 2 + m.h0() + m.l0() + (m.tp() + m.hf()) / 2;
    const double fdw = 50 * m.CD() * m.lf() * m.hf() * (L3 + L4) / (M_PI * hz * hz);
    for (int k = 0; k < 4; ++k) {
      const V3d n = C01 * acuav::Rz(k * M_PI / 2) * V3d::UnitX();
      const double proj = (-u32).dot(n);
      if (proj >= 0) continue;
      const V3d F = fdw * proj * n;
      const V3d p = rC1 - (m.c1() + (m.tp() + m.hf()) / 2) * u31 + m.b0() * n;
      F1 += F;
      M1 += (p - rC1).cross(F);
    }
  }
  if (opt.damping) M1 -= m.Kd() * (qd[3] * C01.col(0) + qd[4] * C01.col(1));
  if (opt.translational_drag) {
    const V3d v = ref::firstV(f.r[0]);
    F1 -= m.cDrag() * v.norm() * v;
  }

  const std::array<double, 4> mass = {m.m1(), m.m2(), m.m3(), m.m4()};
  const std::array<M3d, 4> Jb = {m.J1(), m.J2(), m.J3(), m.J4()};
  const std::array<const ref::M3*, 4> C = {&f.C01, &f.C02, &f.C03, &f.C04};
  std::array<V3d, 4> a, dH;
  for (int b = 0; b < 4; ++b) {
    a[b] = ref::secondV(f.r[b]);
    const M3d Cb = ref::value(*C[b]);
    const M3d Jw = Cb * Jb[b] * Cb.transpose();
    const V3d w = ref::omegaWorld(*C[b]), al = ref::alphaWorld(*C[b]);
    dH[b] = Jw * al + w.cross(Jw * w);  // Euler's equation about the mass centre, in F0
  }
  const V3d g = -m.g() * e3;
  std::array<V3d, 5> fr = {
      mass[0] * a[0] - (-F1c + mass[0] * g + F1),            // (3.3)
      F1c - Fc2,                                             // (3.4) cross-link
      mass[1] * a[1] - (Fc2 - F23 - F24 + mass[1] * g),      // (3.5)
      mass[2] * a[2] - (F23 + mass[2] * g + FL3),            // (3.6)
      mass[3] * a[3] - (F24 + mass[3] * g + FL4)};           // (3.7), erratum 2
  std::array<V3d, 5> mr = {
      dH[0] - (-M1c + M1 - (rQ - rC1).cross(F1c)),                                      // (3.8)
      M1c - Mc2,                                                                        // (3.10)
      dH[1] - (Mc2 - M23 - M24 + (rQ - rC2).cross(Fc2) - (rP1 - rC2).cross(F23) -
               (rP2 - rC2).cross(F24)),                                                 // (3.11)
      dH[2] - (M23 + MD3),                                                              // (3.14)
      dH[3] - (M24 + MD4)};                                                             // (3.16)
  Residuals out;
  for (int b = 0; b < 5; ++b) {
    out.force = std::max(out.force, fr[b].cwiseAbs().maxCoeff());
    out.moment = std::max(out.moment, mr[b].cwiseAbs().maxCoeff());
  }
  return out;
}

void randomState(std::mt19937& rng, Vq& q, Vq& qd, acuav::VecTau<double>& Q) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 10; ++i) {
    q[i] = u(rng) * (i < 3 ? 3.0 : 1.0);
    qd[i] = u(rng) * 2.0;
  }
  qd[8] = -627.8 + 300 * u(rng);
  qd[9] = 627.8 + 500 * u(rng);  // crosses omega_switch (1046 rad/s) sometimes
  Q << 0.05 * u(rng), 0.05 * u(rng), -0.61 + 0.1 * u(rng), 0.61 + 0.1 * u(rng);
}
}  // namespace

TEST_CASE("Newton-Euler residual in F0 with the solved qdd and R is zero, loads on and off "
          "(independent vector form of Eqs. 3.3-3.16)", "[newton-euler]") {
  const acuav::Model m;
  std::mt19937 rng(31);
  double worst_f = 0, worst_m = 0;
  for (int t = 0; t < 200; ++t) {
    Vq q, qd;
    acuav::VecTau<double> Q;
    randomState(rng, q, qd, Q);
    const acuav::LoadOptions opt = (t % 2) ? acuav::LoadOptions{} : acuav::LoadOptions::none();
    const auto res = acuav::test::forwardDynamicsAt(m.withLoads(opt), q, qd, Q);
    const Residuals r = worldResiduals(m, q, qd, res.qdd, Q, res.R, opt);
    worst_f = std::max(worst_f, r.force);
    worst_m = std::max(worst_m, r.moment);
    INFO("trial " << t << (t % 2 ? " loads on" : " loads off"));
    REQUIRE(r.force <= kResidualTol);
    REQUIRE(r.moment <= kResidualTol);
  }
  WARN("max force residual " << worst_f << " N, max moment residual " << worst_m << " N m");
}

TEST_CASE("Each load switch changes the dynamics, and the residual holds for it alone",
          "[newton-euler][loads]") {
  const acuav::Model m;
  std::mt19937 rng(32);
  Vq q, qd;
  acuav::VecTau<double> Q;
  randomState(rng, q, qd, Q);
  const auto base = acuav::test::forwardDynamicsAt(m.withLoads(acuav::LoadOptions::none()), q, qd, Q);
  for (int which = 0; which < 5; ++which) {
    acuav::LoadOptions opt = acuav::LoadOptions::none();
    bool* flags[5] = {&opt.lift, &opt.drag_moment, &opt.downwash, &opt.damping, &opt.translational_drag};
    *flags[which] = true;
    const auto res = acuav::test::forwardDynamicsAt(m.withLoads(opt), q, qd, Q);
    INFO("load switch " << which);
    REQUIRE((res.qdd - base.qdd).norm() > 1e-6);
    const Residuals r = worldResiduals(m, q, qd, res.qdd, Q, res.R, opt);
    REQUIRE(r.force <= kResidualTol);
    REQUIRE(r.moment <= kResidualTol);
  }
}
