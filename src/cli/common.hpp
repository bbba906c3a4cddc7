/// \file common.hpp
/// \brief Helpers shared by the `acuav` subcommands: strict number and vector parsing, the
///        `--params` option (with warnings on stderr), the load switches (`--no-aero`, ...),
///        17-significant-digit output that never prints NaN, and the output files (distinct from
///        each other and from the inputs, missing folders created, written atomically).
///
/// Every parse error throws acuav::cli::UsageError with a one-line message that names the flag
/// (or the input line) and says what was expected and what came; main() prints it and exits 2.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "acuav/dynamics/aerodynamics.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/model.hpp"
#include "acuav/state.hpp"
#include "command.hpp"

namespace acuav::cli {

// ---- help texts ------------------------------------------------------------------------------

/// Units and orderings, for the footers of --help.
inline const char* kStateHelp =
    "Units: SI throughout (m, kg, s, N, N m), angles in radians, rates in rad/s.\n"
    "q  (10): x y z phi1' phi2' phi3' phi2 phi3 theta3 theta4  (Eq. 2.5)\n"
    "         position of B [m]; roll, pitch, yaw of the base B1 (RFB-321); tilt phi2 and\n"
    "         azimuth phi3 of the upper platform B2; spin angles of the lower (B3) and upper\n"
    "         (B4) propeller. Pitch phi2' = +-pi/2 is singular (gimbal lock, exit 2).\n"
    "qd (10): time derivatives of q, same order.\n"
    "torques (4): T1c3 Tc22 T233 T243 [N m]  (Eq. 3.84): universal-joint torques about u3^(1)\n"
    "         and u2^(2); motor torques of B2 on the lower (T233) and upper (T243) rotor.\n"
    "R (20): F1c1 F1c2 F1c3 Fc21 Fc22 Fc23 F231 F232 F233 F241 F242 F243\n"
    "        M1c1 M1c2 Mc21 Mc23 M231 M232 M241 M242  [N, N m]  (Eq. 3.85).\n"
    "Negative numbers: write --q=-0.1,0,... or --q -0.1,0,... (both work).\n"
    "Exit status: 0 success; 2 bad input (parameter file, vector, flag, singular configuration).";

// ---- numbers ---------------------------------------------------------------------------------

/// Formats with 17 significant digits, so that the printed decimal reads back to the same double.
using io::formatNumber;

/// io::parseFiniteNumber() (strtod, no trailing junk, no NaN, Inf or overflow) with its message
/// as a UsageError; `what` names the number ("--q element 3 (phi1')").
inline double parseFiniteNumber(const std::string& what, const std::string& token) {
  try {
    return io::parseFiniteNumber(what, token);
  } catch (const InvalidInputError& e) {
    throw UsageError(e.what());
  }
}

/// Splits `text` at commas and parses exactly `n` finite numbers.
/// \param[in] flag    the option, e.g. "--q", used in the messages
/// \param[in] names   optional element names (size n) for the messages, e.g. kCoordNames
/// \throws UsageError "--q: expected 10 comma-separated numbers, got 9", or naming the element.
inline std::vector<double> parseNumberList(const std::string& flag, const std::string& text,
                                           std::size_t n, const char* const* names = nullptr) {
  std::vector<std::string> fields;
  std::string cur;
  for (char c : text) {
    if (c == ',') fields.push_back(cur), cur.clear();
    else cur += c;
  }
  fields.push_back(cur);
  // A single empty field means no numbers at all.
  const bool empty = fields.size() == 1 &&
                     fields[0].find_first_not_of(" \t\r\n") == std::string::npos;
  const std::size_t got = empty ? 0 : fields.size();
  if (got != n) {
    std::ostringstream os;
    os << flag << ": expected " << n << " comma-separated numbers, got " << got;
    throw UsageError(os.str());
  }
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::ostringstream what;
    what << flag << ": element " << i;
    if (names) what << " (" << names[i] << ")";
    out[i] = parseFiniteNumber(what.str(), fields[i]);
  }
  return out;
}

/// parseNumberList() into a fixed-size Eigen vector.
template <int N>
Eigen::Matrix<double, N, 1> parseVector(const std::string& flag, const std::string& text,
                                        const char* const* names = nullptr) {
  const std::vector<double> v = parseNumberList(flag, text, N, names);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
}

/// Throws SingularConfigurationError if any entry is NaN/Inf; call before printing results.
template <typename Derived>
void requireFiniteOutput(const Eigen::MatrixBase<Derived>& v, const std::string& what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i)))
      throw SingularConfigurationError(ErrorReason::kNonFiniteResult, what + "[" + std::to_string(i) +
                                       "] is not finite: the configuration is singular or the "
                                       "parameters are degenerate");
}

/// "[a, b, c]" with 17 significant digits.
using io::jsonArray;

// ---- --params --------------------------------------------------------------------------------

/// The `--params P.json` option: the Table 6.1 model unless a file is given.
struct ModelOption {
  std::string path;              ///< empty: Table 6.1 defaults
  CLI::Option* option = nullptr;  ///< set by add(); tells "--params ''" from no --params

  /// Adds `--params` to `app`.
  void add(CLI::App& app) {
    option = app.add_option("--params", path,
                   "JSON parameter file: an object whose keys are the model parameters "
                   "(m1 ... omega_switch, gamma, phi3pp; see docs/cli.md). Any subset overrides "
                   "Table 6.1; default: Table 6.1")
        ->type_name("P.json");
  }

  /// Loads the model. Warnings about the keys the file sets (e.g. the triangle inequality of a
  /// rotor inertia, erratum 5) go to stderr as "acuav: warning: ..."; the Table 6.1 values the
  /// file leaves alone are used silently.
  /// \throws InvalidParameterError for every problem with the file (main exits 2).
  Model load() const {
    if (path.empty()) {
      if (option && option->count() > 0)
        throw UsageError("--params: expected a file name, got an empty string");
      return Model::thesis();
    }
    std::vector<std::string> warnings;
    Model m = io::loadModel(path, &warnings, {}, io::ModelWarnings::kSetKeysOnly);
    for (const auto& w : warnings) std::cerr << "acuav: warning: " << path << ": " << w << "\n";
    return m;
  }
};

// ---- load switches ---------------------------------------------------------------------------

/// `--no-aero` and the finer `--no-lift --no-drag-moment --no-downwash --no-damping
/// --no-translational-drag`. Gravity and actuation are always on.
struct LoadFlags {
  bool no_aero = false, no_lift = false, no_drag_moment = false, no_downwash = false,
       no_damping = false, no_translational_drag = false;

  void add(CLI::App& app) {
    app.add_flag("--no-aero", no_aero,
                 "switch off every load but gravity and actuation (all five below)");
    app.add_flag("--no-lift", no_lift, "switch off rotor lift, Eqs. (3.47)-(3.50)");
    app.add_flag("--no-drag-moment", no_drag_moment,
                 "switch off the rotor drag moment, Eqs. (3.51)-(3.55)");
    app.add_flag("--no-downwash", no_downwash, "switch off downwash on the fins, Eqs. (3.28)-(3.46)");
    app.add_flag("--no-damping", no_damping, "switch off the roll/pitch damping of B1, Eq. (4.23)");
    app.add_flag("--no-translational-drag", no_translational_drag,
                 "switch off the translational drag at C1, Eq. (4.24)");
  }

  LoadOptions options() const {
    if (no_aero) return LoadOptions::none();
    LoadOptions o;
    o.lift = !no_lift;
    o.drag_moment = !no_drag_moment;
    o.downwash = !no_downwash;
    o.damping = !no_damping;
    o.translational_drag = !no_translational_drag;
    return o;
  }
};

// ---- input and output files ------------------------------------------------------------------

/// The files one subcommand reads and writes, each with the flag that names it. check() runs
/// before any output is opened: it refuses two outputs that are one file, and an output that is
/// one of the inputs (either would destroy data: the writers share the destination, or the
/// input is replaced by the output). Two paths are one file when they resolve to the same
/// absolute path (std::filesystem::weakly_canonical: "./", "../" and symbolic links), or when
/// both exist and are the same file (a hard link). Outputs that are not regular files
/// (/dev/null, a FIFO, a terminal) and "-" (stdout) are not compared; empty names are left to
/// the checks of the subcommand.
class CommandFiles {
 public:
  /// A file read, e.g. input("--scenario", path) or input("TRAJ.csv", path).
  void input(const std::string& flag, const std::string& path) { add(inputs_, flag, path); }
  /// A file written.
  void output(const std::string& flag, const std::string& path) { add(outputs_, flag, path); }

  /// \throws UsageError naming both flags and paths, e.g.
  ///   "--metrics 'f.csv': the same file as --out 'f.csv'; give each output its own file".
  void check() const {
    for (std::size_t i = 0; i < outputs_.size(); ++i) {
      const File& o = outputs_[i];
      if (!o.compared) continue;
      for (std::size_t j = 0; j < i; ++j)
        if (outputs_[j].compared && sameFile(outputs_[j], o))
          throw UsageError(o.label() + ": the same file as " + outputs_[j].label() + "; give each output its own file");
      for (const File& in : inputs_)
        if (in.compared && sameFile(in, o))
          throw UsageError(o.label() + ": the same file as the input " + in.label() +
                           "; write the output to another file (the input would be replaced)");
    }
  }

 private:
  struct File {
    std::string flag, path;
    std::filesystem::path resolved;
    bool compared = false;
    std::string label() const { return flag + " '" + path + "'"; }
  };

  static void add(std::vector<File>& files, const std::string& flag, const std::string& path) {
    namespace fs = std::filesystem;
    File f{flag, path, {}, false};
    std::error_code ec;
    if (!path.empty() && path != "-") {
      const fs::file_status st = fs::status(path, ec);
      const bool special = !ec && fs::exists(st) && !fs::is_regular_file(st);
      f.resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
      f.compared = !special && !ec;
    }
    files.push_back(std::move(f));
  }

  static bool sameFile(const File& a, const File& b) {
    if (a.resolved == b.resolved) return true;
    std::error_code ec;
    return std::filesystem::equivalent(a.resolved, b.resolved, ec) && !ec;  // false unless both exist
  }

  std::vector<File> inputs_, outputs_;
};

/// Opens an output file of a subcommand through io::AtomicFile (a temporary file beside it,
/// renamed over it by commit()). Missing parent folders are created first, as `mkdir -p` does;
/// they stay even if the command fails later.
/// \throws UsageError naming the flag: a parent that is a file rather than a folder, a folder
///         that cannot be created, a path that names a folder, a file that cannot be written.
inline std::unique_ptr<io::AtomicFile> openOutput(const std::string& flag, const std::string& path) {
  namespace fs = std::filesystem;
  const std::string label = flag + " '" + path + "'";
  const fs::path p(path);
  if (!path.empty() && !p.has_filename()) throw UsageError(label + ": expected a file name, got a folder");
  const fs::path parent = p.parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    fs::path prefix;
    for (const fs::path& part : parent) {
      prefix /= part;
      if (fs::exists(prefix, ec) && !fs::is_directory(prefix, ec))
        throw UsageError(label + ": cannot create the folder '" + parent.string() + "': '" + prefix.string() +
                         "' is a file, not a folder");
    }
    fs::create_directories(parent, ec);
    if (ec) throw UsageError(label + ": cannot create the folder '" + parent.string() + "': " + ec.message());
  }
  try {
    return std::make_unique<io::AtomicFile>(path);
  } catch (const InvalidInputError& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

}  // namespace acuav::cli
