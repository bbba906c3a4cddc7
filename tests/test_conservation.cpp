// Conservation laws, loads off and no actuation: integrate qdd = acuav::forwardDynamics(...) with
// a fixed-step RK4 written here, and measure the invariants with the independent kinematics of
// tests/reference_kinematics.hpp (not with the library's):
//   - gravity on: mechanical energy T + V is constant;
//   - gravity off: linear momentum and angular momentum about the system mass centre are constant;
//   - gravity off, an internal torque T233 alone: the angular momentum stays constant while the
//     lower rotor spins up.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "reference_kinematics.hpp"

namespace {

constexpr double kEnergyRelTol = 1e-8;    // |E(t) - E(0)| / T(0) over 2 s
constexpr double kMomentumRelTol = 1e-9;  // |P(t) - P(0)| / scale, |H(t) - H(0)| / scale
constexpr double kDt = 2.5e-4;            // RK4 step [s]

struct State {
  ref::V10d q, qd;
};

// Every rate nonzero, moderate rotor speeds of opposite sign, base pitch well away from +-90 deg.
State initialState() {
  State s;
  s.q << 0.1, -0.2, 1.0, 0.3, -0.25, 0.5, 0.2, -0.4, 0.1, 0.2;
  s.qd << 0.4, -0.3, 0.5, 0.6, 0.3, 0.7, -0.4, 0.8, 150.0, -120.0;
  return s;
}

ref::V10d qdd(const acuav::Model& model, const ref::V10d& q, const ref::V10d& qd,
              const ref::V4d& tau) {
  return acuav::test::forwardDynamicsAt(model.withLoads(acuav::LoadOptions::none()), acuav::VecQ<double>(q), acuav::VecQ<double>(qd), acuav::VecTau<double>(tau))
      .qdd;
}

// One classical RK4 step of the first-order system d/dt [q; qd] = [qd; qdd(q, qd)].
State rk4Step(const acuav::Model& model, const State& s, const ref::V4d& tau, double dt) {
  const ref::V10d k1q = s.qd, k1v = qdd(model, s.q, s.qd, tau);
  const ref::V10d q2 = s.q + 0.5 * dt * k1q, v2 = s.qd + 0.5 * dt * k1v;
  const ref::V10d k2q = v2, k2v = qdd(model, q2, v2, tau);
  const ref::V10d q3 = s.q + 0.5 * dt * k2q, v3 = s.qd + 0.5 * dt * k2v;
  const ref::V10d k3q = v3, k3v = qdd(model, q3, v3, tau);
  const ref::V10d q4 = s.q + dt * k3q, v4 = s.qd + dt * k3v;
  const ref::V10d k4q = v4, k4v = qdd(model, q4, v4, tau);
  State out;
  out.q = s.q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  out.qd = s.qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  return out;
}

// Integrates for `duration` and calls `observe(state)` at t = 0 and every `every` steps.
template <class Observer>
State integrate(const acuav::Model& model, State s, const ref::V4d& tau, double duration,
                double dt, int every, Observer&& observe) {
  const int steps = static_cast<int>(std::lround(duration / dt));
  observe(s);
  for (int i = 1; i <= steps; ++i) {
    s = rk4Step(model, s, tau, dt);
    if (i % every == 0 || i == steps) observe(s);
  }
  return s;
}

struct EnergyDrift {
  double rel_drift;  // max |E - E0| / T0
  double max_pitch;  // max |phi2'| on the way (the base Euler angles must stay regular)
};

EnergyDrift energyDrift(const acuav::Model& model, double dt) {
  const State s0 = initialState();
  const double E0 = ref::energy(model, s0.q, s0.qd);
  const acuav::Model no_gravity = model.with([](acuav::ModelParameters& p) { p.g = 0; });
  const double T0 = ref::energy(no_gravity, s0.q, s0.qd);  // kinetic energy at t = 0
  EnergyDrift d{0, 0};
  integrate(model, s0, ref::V4d::Zero(), 2.0, dt, 20, [&](const State& s) {
    d.rel_drift = std::max(d.rel_drift, std::abs(ref::energy(model, s.q, s.qd) - E0) / T0);
    d.max_pitch = std::max(d.max_pitch, std::abs(s.q(ref::iPitch)));
  });
  return d;
}

struct MomentumDrift {
  double linear = 0, angular = 0;  // max relative drift
  double linear_scale = 0, angular_scale = 0;
  State final_state;
};

MomentumDrift momentumDrift(const acuav::Model& model, const ref::V4d& tau, double duration) {
  const State s0 = initialState();
  const ref::Momenta m0 = ref::momenta(model, s0.q, s0.qd);
  MomentumDrift d;
  d.linear_scale = m0.linear_scale;
  d.angular_scale = m0.angular_scale;
  d.final_state = integrate(model, s0, tau, duration, kDt, 20, [&](const State& s) {
    const ref::Momenta m = ref::momenta(model, s.q, s.qd);
    d.linear = std::max(d.linear, (m.linear - m0.linear).norm() / m0.linear_scale);
    d.angular = std::max(d.angular, (m.angular - m0.angular).norm() / m0.angular_scale);
  });
  return d;
}

}  // namespace

TEST_CASE("energy is conserved (loads off, zero torques, gravity on), RK4 over 2 s",
          "[conservation]") {
  const acuav::Model model;
  const EnergyDrift fine = energyDrift(model, kDt);
  const EnergyDrift coarse = energyDrift(model, 2 * kDt);
  WARN("energy drift max|E - E0| / T0 over 2 s: dt = " << kDt << ": " << fine.rel_drift
                                                        << ", dt = " << 2 * kDt << ": "
                                                        << coarse.rel_drift);
  INFO("max |pitch| on the way: " << fine.max_pitch << " rad");
  REQUIRE(fine.max_pitch < 1.4);
  CHECK(fine.rel_drift <= kEnergyRelTol);
}

TEST_CASE("linear and angular momentum about the mass centre are conserved (loads off, zero "
          "torques, gravity off), RK4 over 2 s",
          "[conservation]") {
  const acuav::Model model = acuav::Model().with([](acuav::ModelParameters& p) { p.g = 0; });
  const MomentumDrift d = momentumDrift(model, ref::V4d::Zero(), 2.0);
  WARN("momentum drift over 2 s (dt = " << kDt << "): linear " << d.linear << " (scale "
                                        << d.linear_scale << " kg m/s), angular " << d.angular
                                        << " (scale " << d.angular_scale << " kg m^2/s)");
  CHECK(d.linear <= kMomentumRelTol);
  CHECK(d.angular <= kMomentumRelTol);
}

TEST_CASE("an internal torque T233 alone leaves the angular momentum unchanged while the rotor "
          "spins up (loads off, gravity off)",
          "[conservation]") {
  const acuav::Model model = acuav::Model().with([](acuav::ModelParameters& p) { p.g = 0; });
  ref::V4d tau = ref::V4d::Zero();
  tau(2) = 0.05;  // T233 [N m]: B2 drives B3
  const double duration = 0.2;
  const MomentumDrift d = momentumDrift(model, tau, duration);
  const double w0 = initialState().qd(ref::iTheta3);
  const double w1 = d.final_state.qd(ref::iTheta3);
  WARN("T233 = 0.05 N m for " << duration << " s: theta3_dot " << w0 << " -> " << w1
                              << " rad/s; angular momentum drift " << d.angular << " (scale "
                              << d.angular_scale << " kg m^2/s), linear " << d.linear);
  CHECK(w1 - w0 > 100.0);  // the torque does act on the rotor
  CHECK(d.angular <= kMomentumRelTol);
  CHECK(d.linear <= kMomentumRelTol);
}
