// `acuav stewart`: the Stewart mechanism of Chapter 5. Inverse kinematics and leg forces for a
// tilt (--tilt [--moment]), or forward kinematics for leg lengths (--lengths).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "acuav/mechanism/stewart.hpp"
#include "common.hpp"

namespace acuav::cli {
namespace {

struct StewartArgs {
  std::string tilt, moment, lengths, initial;
  double max_cond = stewart::kDefaultMaxCondition;
  double feasibility_tol = stewart::ForwardOptions{}.feasibility_tolerance;
  ModelOption model;
};

const char* const kTiltNames[] = {"phi2", "phi3"};
const char* const kMomentNames[] = {"M1c1", "M1c2", "T1c3"};
const char* const kLengthNames[] = {"s1", "s2", "s3"};

std::string jsonNumber(double v) {
  if (!std::isfinite(v))
    throw SingularConfigurationError("stewart: a result is not finite (singular pose)");
  return formatNumber(v);
}

int runTilt(const StewartArgs& a, const CLI::App& sub, const stewart::Geometry& g) {
  const Eigen::Vector2d tilt = parseVector<2>("--tilt", a.tilt, kTiltNames);
  const stewart::Legs L = stewart::computeLegs(g, tilt(0), tilt(1));
  const double cond = stewart::conditionNumber(L.H);
  std::string out = "{\"s\": " + jsonArray(L.s) + ", \"mu\": [";
  for (int k = 0; k < 3; ++k) out += (k ? ", " : "") + jsonArray(Eigen::Vector3d(L.mu.col(k)));
  out += "]";
  if (sub.count("--moment")) {
    const Eigen::Vector3d M = parseVector<3>("--moment", a.moment, kMomentNames);
    stewart::ForceOptions opt;
    opt.max_condition = a.max_cond;
    const Eigen::Vector3d f = stewart::legForces(g, L, M, opt);  // throws on a singular pose
    requireFiniteOutput(f, "f");
    out += ", \"f\": " + jsonArray(f);
  }
  out += ", \"cond\": " + jsonNumber(cond) + "}\n";
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

int runLengths(const StewartArgs& a, const CLI::App& sub, const stewart::Geometry& g) {
  const Eigen::Vector3d s = parseVector<3>("--lengths", a.lengths, kLengthNames);
  stewart::ForwardOptions opt;
  opt.feasibility_tolerance = a.feasibility_tol;
  if (sub.count("--initial")) {
    const Eigen::Vector2d x0 = parseVector<2>("--initial", a.initial, kTiltNames);
    opt.initial_phi2 = x0(0);
    opt.initial_phi3 = x0(1);
  }
  stewart::ForwardResult r;
  try {
    r = stewart::forwardKinematics(g, s, opt);
  } catch (const stewart::ForwardKinematicsError& e) {
    throw UsageError(e.what());
  }
  std::string out = "{\"phi2\": " + jsonNumber(r.phi2) + ", \"phi3\": " + jsonNumber(r.phi3) +
                    ", \"iterations\": " + std::to_string(r.iterations) +
                    ", \"residual\": " + jsonNumber(r.residual) +
                    ", \"ambiguous\": " + (r.ambiguous ? "true" : "false");
  if (r.ambiguous)
    out += ", \"alternative\": [" + jsonNumber(r.alternative_phi2) + ", " +
           jsonNumber(r.alternative_phi3) + "]";
  out += "}\n";
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

int runStewart(const StewartArgs& a, const CLI::App& sub) {
  const bool tilt = sub.count("--tilt") > 0, lengths = sub.count("--lengths") > 0;
  if (tilt == lengths)
    throw UsageError("stewart: give exactly one of --tilt phi2,phi3 or --lengths s1,s2,s3");
  if (lengths && sub.count("--moment"))
    throw UsageError("stewart: --moment goes with --tilt, not with --lengths");
  if (tilt && sub.count("--initial"))
    throw UsageError("stewart: --initial goes with --lengths, not with --tilt");
  if (!(a.max_cond >= 1))
    throw UsageError("stewart: --max-cond: expected a number >= 1, got " + formatNumber(a.max_cond));
  if (!(a.feasibility_tol > 0) || !std::isfinite(a.feasibility_tol))
    throw UsageError("stewart: --feasibility-tol: expected a positive finite length, got " +
                     formatNumber(a.feasibility_tol));
  const Model model = a.model.load();
  const stewart::Geometry g = stewart::Geometry::fromModel(model);
  return tilt ? runTilt(a, sub, g) : runLengths(a, sub, g);
}

const CommandRegistrar kStewartRegistrar{Command{
    "stewart",
    "Stewart mechanism, Chapter 5: leg lengths, unit vectors and forces for a tilt, or the tilt "
    "for leg lengths",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<StewartArgs>();
      sub.add_option("--tilt", a->tilt, "tilt of B2 on B1: phi2 (tilt), phi3 (azimuth) [rad]")
          ->type_name("PHI2,PHI3");
      sub.add_option("--moment", a->moment,
                     "with --tilt: M1c = (M1c1, M1c2, T1c3) in F1, the moment B1 applies on the "
                     "cross-link [N m]; prints the leg forces f")
          ->type_name("M1,M2,M3");
      sub.add_option("--lengths", a->lengths, "leg lengths: forward kinematics [m]")
          ->type_name("S1,S2,S3");
      sub.add_option("--initial", a->initial,
                     "with --lengths: first start of the Gauss-Newton iteration (default 0,0, the neutral "
                     "pose); the closed-form starts on both sides of the fold follow")
          ->type_name("PHI2,PHI3");
      sub.add_option("--max-cond", a->max_cond,
                     "with --moment: cond(H) above this is a singular pose (default 1e6)")
          ->type_name("C");
      sub.add_option("--feasibility-tol", a->feasibility_tol,
                     "with --lengths: largest accepted mismatch of the lengths [m] (default 1e-9)")
          ->type_name("M");
      a->model.add(sub);
      sub.footer(
          "Output (one JSON line, 17 significant digits, SI units, radians):\n"
          "  --tilt:    {\"s\": [s1, s2, s3], \"mu\": [[mu1], [mu2], [mu3]], \"f\": [f1, f2, f3],\n"
          "              \"cond\": c}\n"
          "             s_k leg lengths [m] (Eq. 5.39); mu_k unit vectors from D_k to E_k in F1\n"
          "             (5.40); f only with --moment: leg forces [N] on the platform along +mu_k\n"
          "             (f > 0 pushes the platform away from the base), f = H^-1 M1c / d0\n"
          "             (5.52); cond = cond(H), the 2-norm condition number.\n"
          "  --lengths: {\"phi2\": p2, \"phi3\": p3, \"iterations\": n, \"residual\": r,\n"
          "              \"ambiguous\": b[, \"alternative\": [p2', p3']]}, by Gauss-Newton from\n"
          "             --initial and from both sides of the fold phi3 = -phi3'' (three lengths,\n"
          "             two angles: the third leg is redundant); phi3 in (-pi, pi]; r = max\n"
          "             |s(phi) - s| [m]. \"ambiguous\": true when a second tilt, \"alternative\",\n"
          "             fits within --feasibility-tol too (near phi2 = 0: the mirror image).\n"
          "Geometry from --params: b0, d0, l0, gamma, phi3pp (default Table 6.1, phi3'' = 0).\n"
          "With phi3'' = 0 the neutral pose and the whole line phi3 = 0 are singular; see\n"
          "docs/stewart.md for the choice of phi3'' (pi/3 recommended).\n"
          "Exit status: 0 success; 2 bad input (vector, parameter file), a singular pose with\n"
          "--moment (cond(H) > --max-cond), infeasible lengths or no convergence.");
      return [a, &sub]() { return runStewart(*a, sub); };
    }}};

}  // namespace
}  // namespace acuav::cli
