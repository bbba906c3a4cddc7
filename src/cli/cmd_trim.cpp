// `acuav trim`: hover trim, Section 6.2 / Eqs. (6.1)-(6.2): rotor speeds and torques at rest.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "acuav/dynamics/trim.hpp"
#include "common.hpp"

namespace acuav::cli {
namespace {

struct TrimArgs {
  ModelOption model;
  LoadFlags loads;
};

int runTrim(const TrimArgs& a) {
  const Model model = a.model.load();
  HoverTrim t{};
  try {
    t = hoverTrim(model.withLoads(a.loads.options()));
  } catch (const Error& e) {
    // Non-convergence: with a valid model this comes from the parameters (e.g. no lift).
    if (e.reason() != ErrorReason::kNoConvergence) throw;
    throw UsageError(std::string("trim: ") + e.what() + " (check the parameters)");
  }
  const Eigen::Vector4d v(t.omega3, t.omega4, t.T233, t.T243);
  requireFiniteOutput(v, "trim");
  const std::string out = "{\"omega3\": " + formatNumber(t.omega3) +
                          ", \"omega4\": " + formatNumber(t.omega4) +
                          ", \"T233\": " + formatNumber(t.T233) +
                          ", \"T243\": " + formatNumber(t.T243) + "}\n";
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

const CommandRegistrar kTrimRegistrar{Command{
    "trim",
    "Hover trim, Eqs. (6.1)-(6.2): rotor speeds omega3 = -omega4 and torques T233 = -T243 that "
    "hold the vehicle at rest",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<TrimArgs>();
      a->model.add(sub);
      a->loads.add(sub);
      sub.footer(
          "Output: one JSON object {\"omega3\": w3, \"omega4\": w4, \"T233\": T3, \"T243\": T4}\n"
          "with 17 significant digits: rotor speeds theta3_dot, theta4_dot [rad/s] (the lower\n"
          "rotor B3 spins negative) and the motor torques of B2 on B3, B4 [N m], found by\n"
          "Newton's method on the direct dynamics (z_dd = theta4_dd = 0 at q = 0, qd = 0 but the\n"
          "rotor speeds). Table 6.1 gives |w| = 627.79 rad/s and |T| = 0.61009 N m.\n"
          "Units: SI, radians. --no-lift (or --no-aero) has no hover: exit 2.\n"
          "Exit status: 0 success; 2 bad input (parameter file, flag, no trim).");
      return [a]() { return runTrim(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
