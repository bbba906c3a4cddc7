// `acuav stewart`: the Stewart mechanism of Chapter 5. Inverse kinematics and leg forces for a
// tilt (--tilt [--moment]), forward kinematics for leg lengths (--lengths), or either for every
// row of a CSV file (--batch).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "acuav/math/scalar.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "common.hpp"

namespace acuav::cli {
namespace {

struct StewartArgs {
  std::string tilt, moment, lengths, initial, batch, out;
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


/// The range of the tilt parametrisation C12 = Rz(phi3) Ry(phi2): |phi2| <= pi/2 (the shaft
/// u3^(2) points at or above the base plane, cos(phi2) >= 0) and |phi3| <= pi (one turn; the
/// forward kinematics answers in (-pi, pi]). \throws UsageError naming `where` and the angle.
void requireTiltInRange(const std::string& where, double phi2, double phi3) {
  if (!(std::abs(phi2) <= kPi / 2))
    throw UsageError(where + "phi2 = " + formatNumber(phi2) +
                     " rad: expected a tilt in [-pi/2, pi/2] (beyond it the shaft points below the base)");
  if (!(std::abs(phi3) <= kPi))
    throw UsageError(where + "phi3 = " + formatNumber(phi3) + " rad: expected an azimuth in [-pi, pi]");
}

/// Legs, cond(H) and, with a moment, the leg forces of one tilt.
struct TiltAnswer {
  stewart::Legs legs;
  double cond = 0;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
};

TiltAnswer answerTilt(const StewartArgs& a, const stewart::Geometry& g, double phi2, double phi3,
                      const Eigen::Vector3d* moment) {
  TiltAnswer r;
  r.legs = stewart::computeLegs(g, phi2, phi3);
  r.cond = stewart::conditionNumber(r.legs.H);
  if (moment) {
    stewart::ForceOptions opt;
    opt.max_condition = a.max_cond;
    r.f = stewart::legForces(g, r.legs, *moment, opt);  // throws on a singular pose
    requireFiniteOutput(r.f, "f");
  }
  return r;
}

/// The forward-kinematics options of --initial and --feasibility-tol.
stewart::ForwardOptions forwardOptions(const StewartArgs& a, const CLI::App& sub) {
  stewart::ForwardOptions opt;
  opt.feasibility_tolerance = a.feasibility_tol;
  if (sub.count("--initial")) {
    const Eigen::Vector2d x0 = parseVector<2>("--initial", a.initial, kTiltNames);
    opt.initial_phi2 = x0(0);
    opt.initial_phi3 = x0(1);
  }
  return opt;
}

stewart::ForwardResult answerLengths(const stewart::Geometry& g, const Eigen::Vector3d& s,
                                     const stewart::ForwardOptions& opt) {
  try {
    return stewart::forwardKinematics(g, s, opt);
  } catch (const stewart::ForwardKinematicsError& e) {
    throw UsageError(e.what());
  }
}

int runTilt(const StewartArgs& a, const CLI::App& sub, const stewart::Geometry& g) {
  const Eigen::Vector2d tilt = parseVector<2>("--tilt", a.tilt, kTiltNames);
  requireTiltInRange("--tilt: ", tilt(0), tilt(1));
  const bool with_moment = sub.count("--moment") > 0;
  const Eigen::Vector3d M =
      with_moment ? parseVector<3>("--moment", a.moment, kMomentNames) : Eigen::Vector3d::Zero();
  const TiltAnswer t = answerTilt(a, g, tilt(0), tilt(1), with_moment ? &M : nullptr);
  const stewart::Legs& L = t.legs;
  std::string out = "{\"s\": " + jsonArray(L.s) + ", \"mu\": [";
  for (int k = 0; k < 3; ++k) out += (k ? ", " : "") + jsonArray(Eigen::Vector3d(L.mu.col(k)));
  out += "]";
  if (with_moment) out += ", \"f\": " + jsonArray(t.f);
  out += ", \"cond\": " + jsonNumber(t.cond) + "}\n";
  std::fputs(out.c_str(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}

int runLengths(const StewartArgs& a, const CLI::App& sub, const stewart::Geometry& g) {
  const Eigen::Vector3d s = parseVector<3>("--lengths", a.lengths, kLengthNames);
  const stewart::ForwardResult r = answerLengths(g, s, forwardOptions(a, sub));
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

// ---- --batch ---------------------------------------------------------------------------------

/// The longest line --batch reads (a row has at most five numbers).
constexpr std::size_t kMaxBatchLine = 4096;

/// The input columns of --batch, and what each row gives (docs/stewart.md, "CLI").
enum class BatchKind { kTilt, kTiltMoment, kLengths };

const char* const kBatchTiltOut = "phi2,phi3,s1,s2,s3,cond";
const char* const kBatchTiltMomentOut = "phi2,phi3,M1c1,M1c2,T1c3,s1,s2,s3,cond,f1,f2,f3";
const char* const kBatchLengthsOut =
    "s1,s2,s3,phi2,phi3,iterations,residual,ambiguous,alternative_phi2,alternative_phi3";

/// Reads one line of at most kMaxBatchLine characters (without the '\n' and a trailing '\r').
/// \return false at the end of the input. \throws UsageError naming the line when it is longer.
bool readBatchLine(std::istream& in, const std::string& where, std::string& line) {
  line.clear();
  char c = 0;
  bool any = false;
  while (in.get(c)) {
    any = true;
    if (c == '\n') break;
    if (line.size() >= kMaxBatchLine)
      throw UsageError(where + ": longer than " + std::to_string(kMaxBatchLine) + " characters");
    line += c;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return any;
}

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',') fields.emplace_back();
    else if (c != ' ' && c != '\t') fields.back() += c;
  }
  return fields;
}

/// The CSV of --batch for the rows of `in` (named `name` in messages); nothing is returned, and
/// nothing written, unless every row has an answer.
std::string runBatchRows(const StewartArgs& a, const CLI::App& sub, const stewart::Geometry& g,
                         std::istream& in, const std::string& name) {
  const stewart::ForwardOptions fk = forwardOptions(a, sub);
  std::string line, out;
  long line_no = 0;
  bool have_header = false;
  BatchKind kind = BatchKind::kTilt;
  std::vector<std::string> columns;
  while (true) {
    const std::string where = "--batch: " + name + " line " + std::to_string(line_no + 1);
    if (!readBatchLine(in, where, line)) break;
    ++line_no;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;  // blank or comment
    const std::vector<std::string> fields = splitCommas(line);
    if (!have_header) {
      const std::string header = line.substr(first);
      std::string joined;
      for (const std::string& f : fields) joined += (joined.empty() ? "" : ",") + f;
      if (joined == "phi2,phi3") kind = BatchKind::kTilt;
      else if (joined == "phi2,phi3,M1c1,M1c2,T1c3") kind = BatchKind::kTiltMoment;
      else if (joined == "s1,s2,s3") kind = BatchKind::kLengths;
      else
        throw UsageError(where + ": expected the header 'phi2,phi3', 'phi2,phi3,M1c1,M1c2,T1c3' or "
                         "'s1,s2,s3', got '" + header + "'");  // NOLINT(performance-inefficient-string-concatenation): error path
      columns = fields;
      out = std::string(kind == BatchKind::kTilt         ? kBatchTiltOut
                        : kind == BatchKind::kTiltMoment ? kBatchTiltMomentOut
                                                         : kBatchLengthsOut) + "\n";
      have_header = true;
      continue;
    }
    if (fields.size() != columns.size())
      throw UsageError(where + ": expected " + std::to_string(columns.size()) + " comma-separated numbers, got " +
                       std::to_string(fields.size()));
    double v[5] = {};
    for (std::size_t i = 0; i < fields.size(); ++i) v[i] = parseFiniteNumber(where + ": " + columns[i], fields[i]);
    std::string row;
    for (std::size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + formatNumber(v[i]);
    try {
      if (kind == BatchKind::kLengths) {
        const stewart::ForwardResult r = answerLengths(g, Eigen::Vector3d(v[0], v[1], v[2]), fk);
        row += "," + jsonNumber(r.phi2) + "," + jsonNumber(r.phi3) + "," + std::to_string(r.iterations) + "," +
               jsonNumber(r.residual) + "," + (r.ambiguous ? "1," + jsonNumber(r.alternative_phi2) + "," +
                                                                  jsonNumber(r.alternative_phi3)
                                                            : std::string("0,,"));
      } else {
        requireTiltInRange("", v[0], v[1]);
        const Eigen::Vector3d M(v[2], v[3], v[4]);
        const TiltAnswer t = answerTilt(a, g, v[0], v[1], kind == BatchKind::kTiltMoment ? &M : nullptr);
        for (int k = 0; k < 3; ++k) row += "," + jsonNumber(t.legs.s(k));
        row += "," + jsonNumber(t.cond);
        if (kind == BatchKind::kTiltMoment)
          for (int k = 0; k < 3; ++k) row += "," + jsonNumber(t.f(k));
      }
    } catch (const std::exception& e) {  // name the line in front of the mechanism's message
      throw UsageError(where + ": " + e.what());
    }
    out += row + "\n";
  }
  if (in.bad()) throw UsageError("--batch: error reading " + name);
  if (!have_header) throw UsageError("--batch: " + name + ": no header line (expected 'phi2,phi3' or 's1,s2,s3')");
  return out;
}

int runBatch(const StewartArgs& a, const CLI::App& sub, const stewart::Geometry& g) {
  namespace fs = std::filesystem;
  const bool from_stdin = a.batch == "-", to_stdout = a.out.empty() || a.out == "-";
  std::string csv;
  if (from_stdin) {
    csv = runBatchRows(a, sub, g, std::cin, "stdin");
  } else {
    std::error_code ec;
    const fs::file_status st = fs::status(a.batch, ec);
    if (ec || !fs::exists(st)) throw UsageError("--batch '" + a.batch + "': No such file");
    if (!fs::is_regular_file(st)) throw UsageError("--batch '" + a.batch + "': not a regular file");
    if (!to_stdout && fs::equivalent(a.batch, a.out, ec) && !ec)
      throw UsageError("--out '" + a.out + "': the same file as the input --batch '" + a.batch +
                       "'; write the output to another file (the input would be replaced)");
    std::ifstream in(a.batch, std::ios::binary);
    if (!in) throw UsageError("--batch '" + a.batch + "': cannot open it");
    csv = runBatchRows(a, sub, g, in, "'" + a.batch + "'");
  }
  if (to_stdout) {
    std::fputs(csv.c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  std::unique_ptr<io::AtomicFile> file;
  try {
    file = std::make_unique<io::AtomicFile>(a.out);
    file->stream() << csv;
    file->commit();
  } catch (const std::exception& e) {
    throw UsageError(std::string("--out: ") + e.what());
  }
  return 0;
}

int runStewart(const StewartArgs& a, const CLI::App& sub) {
  const bool tilt = sub.count("--tilt") > 0, lengths = sub.count("--lengths") > 0,
             batch = sub.count("--batch") > 0;
  if ((tilt ? 1 : 0) + (lengths ? 1 : 0) + (batch ? 1 : 0) != 1)
    throw UsageError("stewart: give exactly one of --tilt phi2,phi3, --lengths s1,s2,s3 or --batch IN.csv");
  if (!batch && sub.count("--out")) throw UsageError("stewart: --out goes with --batch");
  if (batch && sub.count("--moment"))
    throw UsageError("stewart: --moment goes with --tilt; in --batch give the columns M1c1,M1c2,T1c3");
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
  if (batch) return runBatch(a, sub, g);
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
      sub.add_option("--batch", a->batch,
                     "CSV in, CSV out: every row of IN.csv (\"-\": stdin) through --tilt or "
                     "--lengths, chosen by its header (see below)")
          ->type_name("IN.csv");
      sub.add_option("--out", a->out, "with --batch: the output CSV (default \"-\": stdout)")
          ->type_name("OUT.csv");
      sub.add_option("--initial", a->initial,
                     "with --lengths or --batch: first start of the Gauss-Newton iteration (default 0,0, the neutral "
                     "pose); the closed-form starts on both sides of the fold follow")
          ->type_name("PHI2,PHI3");
      sub.add_option("--max-cond", a->max_cond,
                     "with --moment or --batch: cond(H) above this is a singular pose (default 1e6)")
          ->type_name("C");
      sub.add_option("--feasibility-tol", a->feasibility_tol,
                     "with --lengths or --batch: largest accepted mismatch of the lengths [m] (default 1e-9)")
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
          "  --batch:   a CSV whose first line (blank lines and lines starting with # aside) is\n"
          "             the header; each row is answered as one call above (17 digits):\n"
          "               phi2,phi3                -> phi2,phi3,s1,s2,s3,cond\n"
          "               phi2,phi3,M1c1,M1c2,T1c3 -> phi2,phi3,M1c1,M1c2,T1c3,s1,s2,s3,cond,f1,f2,f3\n"
          "               s1,s2,s3                 -> s1,s2,s3,phi2,phi3,iterations,residual,\n"
          "                                           ambiguous,alternative_phi2,alternative_phi3\n"
          "             ambiguous is 1 or 0; the alternative_* fields are empty unless it is 1.\n"
          "             A bad row stops with exit 2 naming its line; nothing is written then.\n"
          "Angles: phi2 in [-pi/2, pi/2] (the tilt; the shaft points at or above the base) and\n"
          "phi3 in [-pi, pi] (one turn); others are refused (exit 2).\n"
          "Geometry from --params: b0, d0, l0, gamma, phi3pp (default Table 6.1, phi3'' = 0).\n"
          "With phi3'' = 0 the neutral pose and the whole line phi3 = 0 are singular; see\n"
          "docs/stewart.md for the choice of phi3'' (pi/3 recommended).\n"
          "Exit status: 0 success; 2 bad input (vector, angle out of range, batch row, parameter\n"
          "file), a singular pose with --moment (cond(H) > --max-cond), infeasible lengths or no\n"
          "convergence.");
      return [a, &sub]() { return runStewart(*a, sub); };
    }}};

}  // namespace
}  // namespace acuav::cli
