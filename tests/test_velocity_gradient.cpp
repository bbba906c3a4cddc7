// bodyLoadsVelocityGradient() (dynamics/velocity_gradient.hpp, reverse mode written by hand)
// against two independent references, on random states and for every combination of the loads:
//  - forward mode: the core's own templates (computeVelocityTerms, computeLoadsFrom,
//    computeBodyLoadsFrom) run in acuav::Dual<10> over the double positions, one direction per
//    component of qd;
//  - central finite differences of the same sum evaluated in double through computeKinematics,
//    computeLoads and computeBodyLoads at qd +- h e_i (the whole plant path, q fixed).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "acuav/dynamics/velocity_gradient.hpp"
#include "acuav/math/dual.hpp"
#include "random_states.hpp"

namespace {

using acuav::Vec3;
using acuav::VecQ;
using Weights = std::array<Vec3<double>, 4>;

/// phi = sum_k lf_k . f_k + ln_k . n_k in double, through the plant's path.
double phi(const acuav::Model& m, const VecQ<double>& q, const VecQ<double>& qd,
           const acuav::LoadOptions& opt, const Weights& lf, const Weights& ln) {
  acuav::KinematicsTpl<double> k;
  acuav::LoadsTpl<double> L;
  std::array<Vec3<double>, 4> f, n;
  acuav::computeKinematics(m, q, qd, k);
  acuav::computeLoads(m.withLoads(opt), qd, k, L);
  acuav::computeBodyLoads(m, k, L, f, n);
  double s = 0;
  for (int b = 0; b < 4; ++b) s += lf[b].dot(f[b]) + ln[b].dot(n[b]);
  return s;
}

/// The gradient of phi in forward mode: Dual<10> velocities over the double position part.
VecQ<double> forwardGradient(const acuav::Model& m, const acuav::KinematicsTpl<double>& k,
                             const VecQ<double>& qd, const acuav::LoadOptions& opt,
                             const Weights& lf, const Weights& ln) {
  using D = acuav::Dual<acuav::kNq>;
  VecQ<D> qdv;
  for (int i = 0; i < acuav::kNq; ++i) {
    qdv[i] = D(qd[i]);
    qdv[i].d[i] = 1.0;
  }
  std::array<Vec3<D>, 4> omega, alpha0, a0, f, n;
  acuav::computeVelocityTerms(m, k, qdv, omega, alpha0, a0);
  Vec3<D> v1;
  v1.noalias() = k.V[acuav::kB1].leftCols<6>() * qdv.head<6>();
  acuav::LoadsTpl<D> L;
  acuav::computeLoadsFrom(m.withLoads(opt), qdv, k.C12, v1, L);
  acuav::computeBodyLoadsFrom(m, k, omega, alpha0, a0, L, f, n);
  VecQ<double> g = VecQ<double>::Zero();
  for (int b = 0; b < 4; ++b)
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < acuav::kNq; ++i) g[i] += lf[b][c] * f[b][c].d[i] + ln[b][c] * n[b][c].d[i];
  return g;
}

/// Weights lf_k, ln_k with standard normal entries.
void randomWeights(std::mt19937& rng, Weights& lf, Weights& ln) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (int b = 0; b < 4; ++b)
    for (int c = 0; c < 3; ++c) {
      lf[b][c] = g(rng);
      ln[b][c] = g(rng);
    }
}

acuav::LoadOptions loadsFromBits(int bits) {
  acuav::LoadOptions o = acuav::LoadOptions::none();
  o.lift = bits & 1;
  o.drag_moment = bits & 2;
  o.downwash = bits & 4;
  o.damping = bits & 8;
  o.translational_drag = bits & 16;
  return o;
}

}  // namespace

TEST_CASE("bodyLoadsVelocityGradient equals forward mode (the core's templates in Dual<10>, an "
          "independent implementation) and central differences, for every combination of the loads",
          "[dynamics][velocity-gradient]") {
  acuav::Model m;
  // Both branches of the drag-moment fit: omega_switch between the two rotor speeds of some states.
  std::mt19937 rng(2025);
  double worst_fwd = 0, worst_fd = 0;
  for (int n = 0; n < 64; ++n) {
    const acuav::test::RandomState s = acuav::test::randomState(rng);
    const acuav::LoadOptions opt = loadsFromBits(n % 32);
    Weights lf, ln;
    randomWeights(rng, lf, ln);
    acuav::KinematicsTpl<double> k;
    acuav::computeKinematics(m, s.q, s.qd, k);
    const VecQ<double> rev = acuav::bodyLoadsVelocityGradient(m.withLoads(opt), k, s.qd, lf, ln);
    const VecQ<double> fwd = forwardGradient(m, k, s.qd, opt, lf, ln);
    const double scale = std::max(fwd.cwiseAbs().maxCoeff(), 1.0);
    const double e_fwd = (rev - fwd).cwiseAbs().maxCoeff() / scale;
    worst_fwd = std::max(worst_fwd, e_fwd);
    INFO("state " << n << ", loads " << (n % 32) << ": reverse " << rev.transpose() << "\nforward "
                  << fwd.transpose());
    REQUIRE(e_fwd <= 1e-12);
    // Central differences, step relative to each component (the rotor speeds are ~600 rad/s).
    for (int i = 0; i < acuav::kNq; ++i) {
      const double h = 1e-5 * std::max(1.0, std::abs(s.qd[i]));
      VecQ<double> up = s.qd, dn = s.qd;
      up[i] += h;
      dn[i] -= h;
      const double fd = (phi(m, s.q, up, opt, lf, ln) - phi(m, s.q, dn, opt, lf, ln)) / (2 * h);
      const double e_fd = std::abs(fd - rev[i]) / scale;
      worst_fd = std::max(worst_fd, e_fd);
      INFO("component " << i << ": central difference " << fd << ", reverse " << rev[i]);
      CHECK(e_fd <= 1e-6);
    }
  }
  WARN("velocity gradient: worst rel. difference to forward mode " << worst_fwd
       << ", to central differences " << worst_fd);
}

TEST_CASE("bodyLoadsVelocityGradient equals forward mode on both branches of the drag-moment fit, "
          "at its hand-over, at zero rotor speed (both signed zeros) and at rest",
          "[dynamics][velocity-gradient]") {
  acuav::Model m;
  std::mt19937 rng(2026);
  Weights lf, ln;
  randomWeights(rng, lf, ln);
  VecQ<double> q;
  q << 0.1, -0.2, 0.3, 0.05, -0.1, 0.4, 0.2, -0.3, 0, 0;
  // Rotor speeds below and above omega_switch (both signs), and a base at rest (|v| = 0: no
  // translational drag and its gradient).
  // At the kinks (|w| = omega_switch, w = 0) only the one-sided slope that both modes take is
  // compared: central differences do not apply there.
  const double w_lo = 0.5 * m.omega_switch(), w_hi = 2.0 * m.omega_switch(), w_sw = m.omega_switch();
  for (const auto& w : {std::array<double, 2>{w_lo, -w_hi}, std::array<double, 2>{-w_lo, w_hi},
                        std::array<double, 2>{w_sw, -w_sw}, std::array<double, 2>{0.0, -0.0}}) {
    for (const bool at_rest : {false, true}) {
      VecQ<double> qd;
      qd << 0.3, -0.2, 0.1, 0.4, -0.3, 0.2, 0.5, -0.4, w[0], w[1];
      if (at_rest) qd.head<8>().setZero();
      acuav::KinematicsTpl<double> k;
      acuav::computeKinematics(m, q, qd, k);
      const VecQ<double> rev = acuav::bodyLoadsVelocityGradient(m, k, qd, lf, ln);
      const VecQ<double> fwd = forwardGradient(m, k, qd, acuav::LoadOptions::all(), lf, ln);
      INFO("rotor speeds " << w[0] << ", " << w[1] << (at_rest ? ", base at rest" : ""));
      CHECK((rev - fwd).cwiseAbs().maxCoeff() <= 1e-12 * std::max(fwd.cwiseAbs().maxCoeff(), 1.0));
    }
  }
}
