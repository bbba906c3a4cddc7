/// \file scenario_source.hpp
/// \brief A scenario as the front ends read it (`acuav simulate --scenario`, `acuav sweep`,
///        `acuav.simulate()` in Python): a NAME looked up in the scenario directories or a FILE,
///        parsed strictly once into a JSON document, changed in place by `--set PATH=VALUE`
///        (paths of json_path.hpp), then loaded by scenarioFromJson(). Link `acuav::io`.
///
/// Errors are InvalidInputError (ScenarioError for the file itself) with one line; the
/// front ends put the flag in front ("--scenario: ", "--set 'PATH=VALUE': ").
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "acuav/io/input_file.hpp"
#include "acuav/io/json_path.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/scenario_override.hpp"

namespace acuav::io {

/// Where a scenario NAME is looked up, in order (docs/scenarios.md):
///  1. every directory of $ACUAV_SCENARIO_PATH (colon-separated),
///  2. next to the executable: <bin>/../share/acuav/scenarios (installed),
///     <bin>/../examples/scenarios and <bin>/examples/scenarios (build trees inside the source),
///  3. `fallback`: the front end's own places, e.g. the source tree it was compiled from
///     (<src>/examples/scenarios; the CLI and the Python module pass theirs).
inline std::vector<std::filesystem::path> scenarioSearchDirs(const std::vector<std::filesystem::path>& fallback = {}) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("ACUAV_SCENARIO_PATH")) {
    std::stringstream ss{std::string(env)};
    std::string cur;
    while (std::getline(ss, cur, ':'))
      if (!cur.empty()) dirs.emplace_back(cur);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    dirs.push_back(bin / ".." / "share" / "acuav" / "scenarios");
    dirs.push_back(bin / ".." / "examples" / "scenarios");
    dirs.push_back(bin / "examples" / "scenarios");
  }
  dirs.insert(dirs.end(), fallback.begin(), fallback.end());
  return dirs;
}

/// Resolves a scenario argument to a file: ARG is a FILE when it contains '/' or ends in .json,
/// otherwise a NAME (`-` and `_` interchangeable: open-loop = open_loop.json), looked up in
/// scenarioSearchDirs(fallback), first match wins.
/// \throws InvalidInputError for a missing FILE, a FILE that is not a regular file (a
///         directory, a device, a FIFO) or is over kMaxJsonFileBytes, or an unknown NAME
///         (listing the directories searched and the scenarios found there).
inline std::string resolveScenario(const std::string& arg, const std::vector<std::filesystem::path>& fallback = {}) {
  namespace fs = std::filesystem;
  const bool is_file = arg.find('/') != std::string::npos ||
                       (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".json") == 0);
  std::error_code ec;
  if (is_file) {
    if (!fs::exists(arg, ec)) throw InvalidInputError("no such scenario file '" + arg + "'");
    if (const std::string problem = detail::inputFileProblem(arg, kMaxJsonFileBytes); !problem.empty())
      throw InvalidInputError("scenario file '" + arg + "': " + problem);
    return arg;
  }
  std::string stem = arg;
  std::replace(stem.begin(), stem.end(), '-', '_');
  std::vector<std::string> searched, found;
  for (const fs::path& dir : scenarioSearchDirs(fallback)) {
    const fs::path candidate = dir / (stem + ".json");
    if (fs::is_regular_file(candidate, ec)) return fs::weakly_canonical(candidate, ec).string();
    if (!fs::is_directory(dir, ec)) continue;
    searched.push_back(fs::weakly_canonical(dir, ec).string());
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".json") {
        std::string name = entry.path().stem().string();  // listed as documented: open-loop
        std::replace(name.begin(), name.end(), '_', '-');
        found.push_back(name);
      }
  }
  std::string msg = "unknown scenario '" + arg + "'";
  if (!searched.empty()) {
    msg += " (looked in";
    for (const auto& d : searched) msg += " " + d;
    msg += ")";
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  if (!found.empty()) {
    msg += "; available:";
    for (const auto& name : found) msg += " " + name;
  }
  throw InvalidInputError(msg + "; or give a FILE.json");
}

/// The parsed scenario document and where it came from.
struct ScenarioSource {
  std::string path;      ///< the resolved file (or a label such as "<dict>")
  std::string base_dir;  ///< relative "params" paths are resolved against it
  nlohmann::json doc;    ///< the strict parse of the file, with the --set changes

  /// The scenario the document describes. \throws ScenarioError naming the field.
  Scenario load(const ScenarioOverrides& overrides = {}) const {
    return scenarioFromJson(doc, path, base_dir, overrides);
  }
};

/// Parses the scenario file at `path` (already resolved). \throws ScenarioError.
inline ScenarioSource scenarioSourceFromFile(const std::string& path) {
  ScenarioSource s;
  s.path = path;
  s.base_dir = detail::scenarioBaseDir(path);
  s.doc = parseScenarioText(detail::readScenarioFile(path), path);
  return s;
}

/// Resolves (resolveScenario()) and parses a scenario NAME or FILE.
/// \throws InvalidInputError / ScenarioError.
inline ScenarioSource readScenarioSource(const std::string& arg, const std::vector<std::filesystem::path>& fallback = {}) {
  return scenarioSourceFromFile(resolveScenario(arg, fallback));
}

/// Resolves PATH against the document by the plant/controller rule of scenario_override.hpp
/// (resolveOverridePath(): "params.NAME" the plant only, "controller.params.NAME" the
/// controller's model, "model.NAME" both).
/// \throws InvalidInputError (or InvalidParameterError for an unreadable parameter file).
inline OverridePath resolveScenarioPath(ScenarioSource& src, const std::string& path, bool any_type) {
  return resolveOverridePath(src.doc, src.base_dir, path, any_type);
}

/// Sets the value at PATH from its text, the rule of `--set PATH=VALUE`: VALUE is a number (it
/// starts with a digit, a sign or '.'; a finite number then, written as an integer where the
/// document holds one), true, false, or else a string.
/// \throws InvalidInputError naming the path or the number (no flag in front).
inline void setScenarioValue(ScenarioSource& src, const std::string& path, const std::string& text) {
  const OverridePath p = resolveScenarioPath(src, path, /*any_type=*/true);
  if (text == "true" || text == "false") {
    assignOverride(src.doc, p, nlohmann::json(text == "true"));
    return;
  }
  const char first = text.empty() ? '\0' : text[0];
  const bool numeric = (first >= '0' && first <= '9') || first == '-' || first == '+' || first == '.';
  if (numeric) assignOverride(src.doc, p, parseFiniteNumber("", text));
  else assignOverride(src.doc, p, nlohmann::json(text));
}

/// One `PATH=VALUE` (setScenarioValue()). \throws InvalidInputError (no flag in front).
inline void applySet(ScenarioSource& src, const std::string& arg) {
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos)
    throw InvalidInputError("expected PATH=VALUE, e.g. params.m1=0.65 or controller.reference.yaw[0].to_deg=30");
  setScenarioValue(src, arg.substr(0, eq), arg.substr(eq + 1));
}

}  // namespace acuav::io
