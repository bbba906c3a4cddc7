/// \file scenario_lookup.hpp
/// \brief `--scenario NAME|FILE`: where a scenario NAME is looked up and how the argument is
///        resolved to a file (docs/scenarios.md, "Finding a scenario NAME"). Shared by the
///        subcommands that take a scenario (`sweep`; `simulate` is to switch to it).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "command.hpp"

namespace acuav::cli {

/// Where a scenario NAME is looked up, in order (docs/scenarios.md):
///  1. every directory of $ACUAV_SCENARIO_PATH (colon-separated),
///  2. next to the executable: <bin>/../share/acuav/scenarios (installed),
///     <bin>/../examples/scenarios and <bin>/examples/scenarios (build trees inside the source),
///  3. the source tree this program was compiled from (<src>/examples/scenarios).
inline std::vector<std::filesystem::path> scenarioSearchDirs() {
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
  // This header sits in <src>/src/cli/.
  dirs.push_back(fs::path(__FILE__).parent_path() / ".." / ".." / "examples" / "scenarios");
  return dirs;
}

/// Resolves `--scenario ARG` to a file: ARG is a FILE when it contains '/' or ends in .json,
/// otherwise a NAME (`-` and `_` interchangeable: open-loop = open_loop.json), looked up in
/// scenarioSearchDirs(), first match wins.
/// \throws UsageError for a missing FILE, or an unknown NAME (listing the directories searched
///         and the scenarios found there).
inline std::string resolveScenario(const std::string& arg) {
  namespace fs = std::filesystem;
  const bool is_file = arg.find('/') != std::string::npos ||
                       (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".json") == 0);
  std::error_code ec;
  if (is_file) {
    if (!fs::is_regular_file(arg, ec)) throw UsageError("--scenario: no such scenario file '" + arg + "'");
    return arg;
  }
  std::string stem = arg;
  std::replace(stem.begin(), stem.end(), '-', '_');
  std::vector<std::string> searched, found;
  for (const fs::path& dir : scenarioSearchDirs()) {
    const fs::path candidate = dir / (stem + ".json");
    if (fs::is_regular_file(candidate, ec)) return fs::weakly_canonical(candidate, ec).string();
    if (!fs::is_directory(dir, ec)) continue;
    searched.push_back(fs::weakly_canonical(dir, ec).string());
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".json") found.push_back(entry.path().stem().string());
  }
  std::string msg = "--scenario: unknown scenario '" + arg + "'";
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
  throw UsageError(msg + "; or give a FILE.json");
}

}  // namespace acuav::cli
