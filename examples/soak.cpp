// soak: the closed-loop hover for a long time (default 600 s of simulated time), issue #7.
// The computed-torque controller of include/acuav/control/ holds the hover at the origin with
// yaw 0, starting from the plant's hover trim displaced by a small disturbance (5 mm in x, y and
// z, 1 deg of yaw), integrated by CVODE (BDF, rtol 1e-8, atol 1e-10) with output every 10 ms.
// The observer keeps running maxima only (60 000 rows are not stored), so memory must stay flat.
//
//   soak [--t-end T] [--disturbance S] [--max-z-error M] [--max-rss-growth F]
//
// --disturbance S scales the start disturbance (default 1; 0 starts at the exact trim).
//
// Reports: no NaN; the largest altitude (z) and yaw error over the whole run and after the
// first 60 s (the disturbance has decayed by then); the current and the peak RSS
// (/proc/self/status VmRSS and VmHWM, getrusage ru_maxrss) at t = 60 s and at the end; the wall
// time.
// Exit status 0 when every check holds, 1 when one fails (a NaN state or an exception, a z error
// above --max-z-error [default 6 mm: the 5 mm start plus 1 mm of overshoot], a z error after
// 60 s above 1 um, an x,y error after 60 s above 0.1 m, or VmRSS at the end above (1 + F)
// times VmRSS at 60 s [default F = 0.10]),
// 2 for bad arguments. The CTest `soak_closed_loop_hover` (label "soak") runs it.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "acuav/acuav.hpp"
#include "acuav/scenario/builtin.hpp"
#include "acuav/scenario/run.hpp"

namespace {

/// A field of /proc/self/status in KiB ("VmRSS:" current, "VmHWM:" peak), 0 if unreadable.
long procStatusKiB(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key(field);
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::strtol(line.c_str() + key.size(), nullptr, 10);
  return 0;
}

/// Peak RSS of this process [KiB] (Linux: ru_maxrss is in KiB).
long maxRssKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

double number(const std::string& flag, const char* text, bool allow_zero = false) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || !(v > 0 || (allow_zero && v == 0)))
    throw std::invalid_argument(flag + ": expected a " + (allow_zero ? "non-negative" : "positive") +
                                " number, got '" + text + "'");
  return v;
}

struct Memory {
  double t = 0;
  long rss = 0, hwm = 0, maxrss = 0;  // KiB: VmRSS, VmHWM, ru_maxrss
  static Memory now(double t) { return {t, procStatusKiB("VmRSS:"), procStatusKiB("VmHWM:"), maxRssKiB()}; }
};

}  // namespace

int main(int argc, char** argv) {
  double t_end = 600, disturbance = 1, max_z_error = 6e-3, max_rss_growth = 0.10;
  constexpr double kSettle = 60;         // [s] the disturbance has decayed by then
  constexpr double kSteadyZError = 1e-6; // [m] the z error allowed after kSettle
  // [m] the x,y error allowed after kSettle: 20 times the start. The x-y cascade does not settle
  // to zero: it keeps a limit cycle of about 3 cm with |phi2| about 0.3 deg, below the 0.5 deg
  // azimuth threshold of the tilt servo (see the report of the run); this bound catches a
  // divergence, not that cycle.
  constexpr double kMaxXyError = 0.1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
      if (a == "--t-end") t_end = number(a, argv[++i]);
      else if (a == "--disturbance") disturbance = number(a, argv[++i], true);
      else if (a == "--max-z-error") max_z_error = number(a, argv[++i]);
      else if (a == "--max-rss-growth") max_rss_growth = number(a, argv[++i]);
      else throw std::invalid_argument("unknown option '" + a + "'");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "soak: " << e.what()
              << "\nusage: soak [--t-end T] [--disturbance S] [--max-z-error M] [--max-rss-growth F]\n";
    return 2;
  }

  // At rest in hover trim, default gains (6.3)-(6.5), reference: hold the origin, yaw 0; then
  // displaced by the disturbance (the reference starts at the origin, not at the initial state).
  acuav::Scenario s = acuav::closedLoopScenario("hover-soak", "600 s hover from a displaced start", t_end);
  s.q0[acuav::kX] = s.q0[acuav::kY] = s.q0[acuav::kZ] = 5e-3 * disturbance;
  s.q0[acuav::kYaw] = acuav::kDegree * disturbance;

  double z_max = 0, yaw_max = 0, z_late = 0, yaw_late = 0, pos_late = 0;
  double w_z = 0, w_yaw = 0, w_xy = 0, w_tilt = 0, next_window = kSettle;  // per 60 s window
  long rows = 0, nonfinite = 0;
  Memory at_settle, at_end;
  const auto start = std::chrono::steady_clock::now();
  auto observe = [&](const acuav::ScenarioRow& row) {
    const double t = row.t;
    const acuav::VecX& x = row.x;
    ++rows;
    if (!x.allFinite()) ++nonfinite;  // the integrator throws first; counted for the report
    const acuav::ControlOutput& u = *row.control;
    if (!u.Q.allFinite()) ++nonfinite;
    const double ez = std::abs(u.z.pos - x[acuav::kZ]);
    const double eyaw = std::abs(acuav::wrapToPi(u.yaw.pos - x[acuav::kYaw])) / acuav::kDegree;
    const double exy = std::hypot(u.x.pos - x[acuav::kX], u.y.pos - x[acuav::kY]);
    z_max = std::max(z_max, ez);
    yaw_max = std::max(yaw_max, eyaw);
    w_z = std::max(w_z, ez);
    w_yaw = std::max(w_yaw, eyaw);
    w_xy = std::max(w_xy, exy);
    w_tilt = std::max(w_tilt, std::abs(x[acuav::kPhi2]) / acuav::kDegree);
    if (t >= next_window || t >= t_end) {  // one line per window of simulated time
      std::printf("soak: t = %5.0f s: max over the last %.0f s: |z error| %.3g m, |yaw error| %.3g deg, "
                  "|x,y error| %.3g m, |phi2| %.3g deg; VmRSS %ld KiB\n",
                  t, kSettle, w_z, w_yaw, w_xy, w_tilt, procStatusKiB("VmRSS:"));
      w_z = w_yaw = w_xy = w_tilt = 0;
      next_window += kSettle;
    }
    if (t >= kSettle) {
      z_late = std::max(z_late, ez);
      yaw_late = std::max(yaw_late, eyaw);
      pos_late = std::max(pos_late, exy);
      if (at_settle.rss == 0) at_settle = Memory::now(t);
    }
  };
  acuav::IntegrationResult res;
  try {
    res = acuav::runScenario(s, observe).integration;
  } catch (const std::exception& e) {
    std::cerr << "soak: FAILED: the run stopped: " << e.what() << "\n";
    return 1;
  }
  at_end = Memory::now(res.t_final);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("soak: closed-loop hover, %.0f s simulated in %.1f s wall (%.1fx real time), %ld rows\n",
              res.t_final, wall, res.t_final / wall, rows);
  std::printf("soak: %s\n", acuav::formatStats(res.stats).c_str());
  std::printf("soak: non-finite states or torques: %ld\n", nonfinite);
  std::printf("soak: max |z error| %.4g m, max |yaw error| %.4g deg (start: %.3g mm, %.3g deg)\n", z_max, yaw_max,
              5 * disturbance, disturbance);
  std::printf("soak: after %.0f s: max |z error| %.4g m, max |yaw error| %.4g deg, max |x,y error| %.4g m\n",
              kSettle, z_late, yaw_late, pos_late);
  for (const Memory& m : {at_settle, at_end})
    std::printf("soak: memory at t = %.0f s: VmRSS %ld KiB, VmHWM %ld KiB, ru_maxrss %ld KiB\n", m.t, m.rss,
                m.hwm, m.maxrss);
  bool ok = true;
  auto fail = [&](const std::string& what) {
    std::printf("soak: FAILED: %s\n", what.c_str());
    ok = false;
  };
  if (nonfinite > 0) fail("non-finite values");
  if (!(z_max <= max_z_error)) fail("max |z error| above " + std::to_string(max_z_error) + " m");
  if (t_end > kSettle && !(z_late <= kSteadyZError)) fail("z error after 60 s above 1 um: the loop does not settle");
  if (t_end > kSettle && !(pos_late <= kMaxXyError)) fail("x,y error after 60 s above 0.1 m: the position loop diverges");
  if (t_end > kSettle && at_settle.rss > 0 &&
      !(static_cast<double>(at_end.rss) <= (1 + max_rss_growth) * static_cast<double>(at_settle.rss)))
    fail("VmRSS grew by more than " + std::to_string(100 * max_rss_growth) + " % from t = 60 s to the end");
  std::printf("soak: %s\n", ok ? "passed" : "FAILED");
  return ok ? 0 : 1;
}
