// Integrators against each other and against closed forms: CVODE (BDF, Adams) vs RK4 on a
// free flight, RK4's cost per step (four RHS calls, no heap allocation), output times,
// breakpoints, events against the free-fall time sqrt(2 h / g), and the gimbal-lock stop
// against the crossing time of a constant-rate pitch rotation.
#if defined(__GNUC__) && !defined(__clang__)
// The replaced global operator new/delete below pair malloc with free; GCC's inliner cannot
// see that and warns at every inlined delete.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>

#include <Eigen/Geometry>

#include "acuav/integration/cvode.hpp"
#include "acuav/integration/rk4.hpp"
#include "acuav/integration/simulator.hpp"
#include "sim_helpers.hpp"

// ---- heap allocation counter (this test executable only) --------------------------------------
// Every non-aligned form of the global operator new/delete is replaced (all on malloc/free), so
// that AddressSanitizer sees matching pairs. Nothing here allocates over-aligned memory.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace acuav;

namespace {
constexpr double kAgreeTol = 1e-7;  ///< CVODE (rtol 1e-10) vs RK4 (h = 2e-4), per component, relative to max(1, |x|)

/// Max over components of |a - b| / max(1, |a|).
double scaledDifference(const VecX& a, const VecX& b) {
  double d = 0;
  for (int i = 0; i < kNx; ++i) d = std::max(d, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(a[i])));
  return d;
}
}  // namespace

// The flight starts from a random perturbation of hover (angles within 3 mrad, rates within
// 5 mrad/s, rotor speeds within 50 rad/s of the trim): open-loop hover is unstable (+2.8 1/s),
// so larger perturbations tumble the vehicle within 2 s, through the gimbal lock of the base
// angles, where no two integrators agree.
TEST_CASE("CVODE BDF at rtol 1e-10 and RK4 at h = 2e-4 agree to 1e-7 on a 2 s free flight from a random state (independent integrators)",
          "[sim][cvode][rk4]") {
  const Model model;
  const VecX x0 = test::randomState(20240611u, 0.01);
  const HoverTrim trim = hoverTrim(model);
  const ConstantTorque Q{VecTau<double>(0, 0, trim.T233, trim.T243)};
  const std::vector<double> times = outputTimes(0.0, 2.0, 0.25);

  CvodeOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  CvodeIntegrator<ConstantTorque> cvode(model, Q, opt);
  Trajectory a;
  const IntegrationResult ra = cvode.integrate(0.0, x0, times, a);

  Rk4Integrator<ConstantTorque> rk4(model, Q, Rk4Options{2e-4});
  Trajectory b;
  const IntegrationResult rb = rk4.integrate(0.0, x0, times, b);

  REQUIRE(a.size() == times.size());
  REQUIRE(b.size() == times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    CHECK(a.t[i] == times[i]);
    CHECK(b.t[i] == times[i]);
    INFO("t = " << times[i]);
    CHECK(scaledDifference(a.x[i], b.x[i]) <= kAgreeTol);
  }
  // The state has really moved (not a trivial agreement).
  CHECK((ra.x_final - x0).head<8>().norm() > 0.01);
  CHECK(std::abs(ra.x_final[kPhi2] - x0[kPhi2]) > 1e-3);
  CHECK(rb.stats.steps == 10000);
  CHECK(rb.stats.rhs_evals == 4 * rb.stats.steps);
  CHECK(ra.stats.steps > 0);
  CHECK(ra.stats.rhs_evals > 0);
}

TEST_CASE("CVODE Adams (Newton and fixed point) agrees with BDF at rtol 1e-10 (independent methods)", "[sim][cvode]") {
  const Model model;
  const VecX x0 = test::randomState(7u, 0.01);
  const ConstantTorque Q{VecTau<double>(0, 0, -0.61, 0.61)};
  const std::vector<double> times = outputTimes(0.0, 1.0, 0.5);
  CvodeOptions bdf;
  bdf.rtol = 1e-10;
  bdf.atol = 1e-12;
  CvodeOptions adams = bdf;
  adams.method = CvodeMethod::kAdams;
  CvodeOptions fixed = adams;
  fixed.nonlinear_solver = CvodeNonlinearSolver::kFixedPoint;
  Trajectory tb, ta, tf;
  CvodeIntegrator<ConstantTorque>(model, Q, bdf).integrate(0.0, x0, times, tb);
  CvodeIntegrator<ConstantTorque>(model, Q, adams).integrate(0.0, x0, times, ta);
  CvodeIntegrator<ConstantTorque> sf(model, Q, fixed);
  sf.integrate(0.0, x0, times, tf);
  CHECK(sf.stats().jacobian_evals == 0);
  for (std::size_t i = 0; i < times.size(); ++i) {
    CHECK(scaledDifference(tb.x[i], ta.x[i]) <= kAgreeTol);
    CHECK(scaledDifference(tb.x[i], tf.x[i]) <= kAgreeTol);
  }
}

TEST_CASE("RK4 step makes exactly four RHS calls and no heap allocation (allocation counter)", "[sim][rk4]") {
  const Model model;
  const ConstantTorque Q{VecTau<double>(0, 0, -0.6, 0.6)};
  Rk4Integrator<ConstantTorque> rk4(model, Q, Rk4Options{1e-3});
  VecX x = test::randomState(3u);
  rk4.step(0.0, x, 1e-3);  // warm-up
  rk4.resetStats();
  const long before = g_allocations.load();
  double t = 0;
  for (int i = 0; i < 1000; ++i, t += 1e-3) rk4.step(t, x, 1e-3);
  const long after = g_allocations.load();
  CHECK(after - before == 0);
  CHECK(rk4.stats().steps == 1000);
  CHECK(rk4.stats().rhs_evals == 4000);
}

TEST_CASE("RK4 lands exactly on output times off its grid and on breakpoints", "[sim][rk4]") {
  const Model model;
  const ConstantTorque Q{VecTau<double>(0, 0, -0.6, 0.6)};
  Rk4Integrator<ConstantTorque> rk4(model, Q, Rk4Options{1e-3});
  rk4.setBreakpoints({0.0105, 0.0305});
  const std::vector<double> times = {0.0, 0.0025, 0.01, 0.0333, 0.05};
  Trajectory tr;
  const IntegrationResult r = rk4.integrate(0.0, test::randomState(5u), times, tr);
  REQUIRE(tr.size() == times.size());
  for (std::size_t i = 0; i < times.size(); ++i) CHECK(tr.t[i] == times[i]);
  // 50 grid steps, plus one extra step for each of 0.0025, 0.0105, 0.0305 and 0.0333.
  CHECK(r.stats.steps == 54);
}

TEST_CASE("Ground event: free fall from h hits z = 0 at sqrt(2 h / g) in CVODE and RK4 (closed form)",
          "[sim][events]") {
  const Model model;
  const double h = 2.0;
  const double t_hit = std::sqrt(2 * h / model.g());
  VecX x0 = VecX::Zero();
  x0[kZ] = h;
  Events ev;
  addGroundEvent(ev, 0.0);

  CvodeOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  CvodeIntegrator<ConstantTorque> cvode(model.withLoads(LoadOptions::none()), ConstantTorque{}, opt);
  cvode.setEvents(ev);
  Trajectory a;
  const IntegrationResult ra = cvode.integrate(0.0, x0, outputTimes(0, 5, 0.1), a);
  REQUIRE(ra.event);
  CHECK(ra.event->index == 0);
  CHECK(ra.event->t == Approx(t_hit).epsilon(1e-8));
  CHECK(a.t.back() == ra.event->t);
  CHECK(std::abs(a.x.back()[kZ]) < 1e-8);
  CHECK(ra.stats.root_evals > 0);

  Rk4Integrator<ConstantTorque> rk4(model.withLoads(LoadOptions::none()), ConstantTorque{}, Rk4Options{1e-3});
  rk4.setEvents(ev);
  Trajectory b;
  const IntegrationResult rb = rk4.integrate(0.0, x0, outputTimes(0, 5, 0.1), b);
  REQUIRE(rb.event);
  CHECK(rb.event->t == Approx(t_hit).epsilon(1e-9));
  CHECK(std::abs(b.x.back()[kZ]) < 1e-9);
}

TEST_CASE("Base-tilt and platform-tilt events fire where the tilt, computed independently from "
          "Eigen::AngleAxis rotations, reaches the limit (the first crossing)",
          "[sim][events]") {
  const Model model;
  CvodeOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  // Angle between u3^(1) and the vertical: C01 = Rz(phi3') Ry(phi2') Rx(phi1') (Eq. 2.9).
  const auto base_tilt = [](const VecX& x) {
    const Eigen::Matrix3d C01 = (Eigen::AngleAxisd(x[kYaw], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(x[kPitch], Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(x[kRoll], Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    return std::acos(std::clamp((C01 * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
  };
  // CVODE from x0 with the events, all loads off, zero torques, the rows in tr; checks that the
  // event `index` named `name` stopped the run inside (0, 5) s.
  const auto run = [&](const VecX& x0, const Events& ev, Trajectory& tr, int index, const char* name) {
    CvodeIntegrator<ConstantTorque> sim(model.withLoads(LoadOptions::none()), ConstantTorque{}, opt);
    sim.setEvents(ev);
    const IntegrationResult r = sim.integrate(0.0, x0, outputTimes(0, 5, 0.01), tr);
    REQUIRE(r.event);
    CHECK(r.event->index == index);
    CHECK_THAT(r.event->name, Catch::Contains(name));
    CHECK(r.event->t > 0.0);
    CHECK(r.event->t < 5.0);
    CHECK(tr.t.back() == r.event->t);
    return r;
  };
  SECTION("base tilt: rolling and pitching from level, all loads off") {
    VecX x0 = VecX::Zero();
    x0[kNq + kRoll] = 0.8;
    x0[kNq + kPitch] = -0.5;
    Events ev;
    addBaseTiltEvent(ev, 0.3);
    Trajectory tr;
    const IntegrationResult r = run(x0, ev, tr, 0, "base tilt limit");
    CHECK(base_tilt(r.x_final) == Approx(0.3).epsilon(1e-8));
    for (std::size_t i = 0; i + 1 < tr.size(); ++i) CHECK(base_tilt(tr.x[i]) < 0.3);
  }
  SECTION("platform tilt: phi2 swinging negative, |phi2| reaches the limit") {
    VecX x0 = VecX::Zero();
    x0[kNq + kPhi2] = -1.0;
    Events ev;
    addGroundEvent(ev, -100.0);  // a second root function that must not fire
    addPlatformTiltEvent(ev, 0.2);
    Trajectory tr;
    const IntegrationResult r = run(x0, ev, tr, 1, "platform tilt limit");
    CHECK(r.x_final[kPhi2] == Approx(-0.2).epsilon(1e-8));
    for (std::size_t i = 0; i + 1 < tr.size(); ++i) CHECK(std::abs(tr.x[i][kPhi2]) < 0.2);
    // RK4 finds the same root (its own bracketing, docs/scenarios.md).
    Rk4Integrator<ConstantTorque> rk4(model.withLoads(LoadOptions::none()), ConstantTorque{}, Rk4Options{1e-3});
    rk4.setEvents(ev);
    Trajectory b;
    const IntegrationResult rb = rk4.integrate(0.0, x0, outputTimes(0, 5, 0.01), b);
    REQUIRE(rb.event);
    CHECK(rb.event->index == 1);
    CHECK(rb.event->t == Approx(r.event->t).epsilon(1e-6));
    CHECK(std::abs(rb.x_final[kPhi2] + 0.2) < 1e-9);
  }
}

TEST_CASE("outputTimes: t0 + k dt, last time exactly t_end, bad arguments are rejected", "[sim]") {
  const auto t = outputTimes(0.0, 1.0, 0.3);
  REQUIRE(t.size() == 5);
  CHECK(t[3] == Approx(0.9));
  CHECK(t.back() == 1.0);
  const auto u = outputTimes(0.0, 10.0, 0.01);
  CHECK(u.size() == 1001);
  CHECK(u.back() == 10.0);
  CHECK(outputTimes(2.0, 2.0, 0.1).size() == 1);
  CHECK_THROWS_AS(outputTimes(0.0, -1.0, 0.1), acuav::InvalidInputError);
  CHECK_THROWS_AS(outputTimes(0.0, 1.0, 0.0), acuav::InvalidInputError);
  CHECK_THROWS_AS(outputTimes(0.0, std::nan(""), 0.1), acuav::InvalidInputError);
}

// ---- gimbal lock as an event ----------------------------------------------------------------
// A rigid rotation at a constant pitch rate omega: every body at rest relative to the base, the
// rotors stopped, no aerodynamic loads and no torques. The rotation axis u2 is a principal axis
// of the vehicle (its bodies and joints lie in the x-z plane of the base), so the rotation stays
// a pure pitch rotation, phi2'(t) = theta0 + omega t (checked on the rows), and it is in the
// gimbal-lock band |cos(phi2')| <= kGimbalLockTolerance from t_in = (acos(tol) - theta0) / omega
// to t_out = (acos(-tol) - theta0) / omega (closed form; 1e-6 s). Both integrators step across
// +-90 deg between two evaluations of the dynamics; the root of detail::gimbalLockRoot() (zero
// on the band) stops them in the band: RK4 at its edge t_in, CVODE where its rootfinding lands.
namespace {
constexpr double kPitch0 = 1.3, kPitchRate = 2.0;   ///< theta0 [rad], omega [rad/s]
constexpr double kLinearPitchTol = 1e-9;            ///< |phi2' - (theta0 + omega t)| on the rows [rad]
constexpr double kCrossingTimeTol = 1e-9;           ///< slack of t_stop beyond [t_in, t_out] [s]

VecX pitchSpin() {
  VecX x = VecX::Zero();
  x[kXz] = 10.0;
  x[kXPitch] = kPitch0;
  x[kXPitchDot] = kPitchRate;
  return x;
}

/// t_in (side +1) and t_out (side -1) of the comment above.
double gimbalCrossingTime(double side = 1) { return (std::acos(side * kGimbalLockTolerance) - kPitch0) / kPitchRate; }

/// t_stop in [t_in, t_out], within kCrossingTimeTol.
bool inGimbalBand(double t_stop) {
  return t_stop > gimbalCrossingTime(1) - kCrossingTimeTol && t_stop < gimbalCrossingTime(-1) + kCrossingTimeTol;
}

/// Runs `sim` over 1 s (rows every 10 ms) and returns the time it stopped at, after checking
/// that it threw SingularConfigurationError naming gimbal lock and that the rows followed the
/// closed form up to there.
template <typename Sim>
double runIntoGimbalLock(Sim& sim) {
  Trajectory rows;
  bool threw = false;
  try {
    sim.integrate(0.0, pitchSpin(), outputTimes(0, 1, 0.01), rows);
  } catch (const SingularConfigurationError& e) {
    threw = true;
    CHECK(std::string(e.what()).find("gimbal lock of the base at t = ") != std::string::npos);
  }
  CHECK(threw);
  REQUIRE(rows.size() > 5);
  double worst = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    worst = std::max(worst, std::abs(rows.x[i][kXPitch] - (kPitch0 + kPitchRate * rows.t[i])));
  CHECK(worst < kLinearPitchTol);
  CHECK(rows.t.back() < gimbalCrossingTime());  // no row at or beyond the singular attitude
  return sim.stats().t_reached;
}
}  // namespace

TEST_CASE("Gimbal lock: a constant-rate pitch rotation stops between (acos(1e-6) - theta0) / omega and "
          "(acos(-1e-6) - theta0) / omega in RK4 (at the first) and CVODE, not beyond (closed form)",
          "[sim][events][errors]") {
  const Model model;
  const double t_star = gimbalCrossingTime();
  SECTION("RK4") {
    Rk4Integrator<ConstantTorque> rk4(model.withLoads(LoadOptions::none()), ConstantTorque{}, Rk4Options{1e-3});
    CHECK(std::abs(runIntoGimbalLock(rk4) - t_star) < kCrossingTimeTol);  // the band's edge
  }
  SECTION("CVODE") {
    CvodeOptions opt;
    opt.rtol = 1e-10;
    opt.atol = 1e-12;
    CvodeIntegrator<ConstantTorque> cvode(model.withLoads(LoadOptions::none()), ConstantTorque{}, opt);
    CHECK(inGimbalBand(runIntoGimbalLock(cvode)));
  }
  SECTION("Simulator (RK4, step(0.01) at a time)") {
    const VecX x0 = pitchSpin();
    SimulatorOptions so;
    so.integrator.method = IntegratorMethod::kRk4;
    Simulator sim(model.withLoads(LoadOptions::none()), x0.head<kNq>(), x0.tail<kNq>(), so);
    bool threw = false;
    try {
      while (sim.t() < 1.0) sim.step(0.01);
    } catch (const SingularConfigurationError& e) {
      threw = true;
      CHECK(std::string(e.what()).find("gimbal lock of the base at t = ") != std::string::npos);
    }
    CHECK(threw);
    CHECK(sim.t() < t_star);
    CHECK(sim.t() > t_star - 0.01);  // the last good state is the step before the crossing
  }
}

TEST_CASE("The gimbal-lock root changes no step: RK4 integrate() ends where the same steps by step() end, bit for "
          "bit (identity)",
          "[sim][rk4][events]") {
  const Model model;
  const ConstantTorque Q{VecTau<double>(0, 0, -0.6, 0.6)};
  const double h = 1e-3;
  const long n = 300;
  const VecX x0 = test::randomState(11u, 0.1);
  Rk4Integrator<ConstantTorque> by_integrate(model, Q, Rk4Options{h});
  const IntegrationResult r = by_integrate.integrate(0.0, x0, {0.0, static_cast<double>(n) * h}, [](double, const VecX&) {});
  Rk4Integrator<ConstantTorque> by_step(model, Q, Rk4Options{h});
  VecX x = x0;
  double t = 0;
  for (long k = 0; k < n; ++k) {  // the grid of integrate(): t0 + (k + 1) h
    const double next = static_cast<double>(k + 1) * h;
    by_step.step(t, x, next - t);
    t = next;
  }
  CHECK(r.stats.steps == n);
  CHECK(r.stats.root_evals == n + 1);
  CHECK((r.x_final.array() == x.array()).all());
}

TEST_CASE("formatStats of an RK4 run names only RK4's counters, of a CVODE run, CVODE's as well", "[sim][rk4]") {
  const Model model;
  const VecX x0 = test::randomState(2u, 0.1);
  Rk4Integrator<ConstantTorque> rk4(model, ConstantTorque{}, Rk4Options{1e-3});
  const std::string a = formatStats(rk4.integrate(0.0, x0, {0.0, 0.01}, [](double, const VecX&) {}).stats);
  CHECK(a.find("steps 10, rhs evals 40") == 0);
  CHECK(a.find("Jacobian") == std::string::npos);
  CHECK(a.find("nonlinear") == std::string::npos);
  CvodeIntegrator<ConstantTorque> cvode(model, ConstantTorque{});
  const std::string b = formatStats(cvode.integrate(0.0, x0, {0.0, 0.01}, [](double, const VecX&) {}).stats);
  CHECK(b.find("Jacobian evals") != std::string::npos);
  CHECK(b.find("nonlinear iterations") != std::string::npos);
}
