/// \file scenario_source.hpp
/// \brief A scenario file as the subcommands read it: resolved (`--scenario NAME|FILE`), parsed
///        strictly once, changed in place by `--set PATH=VALUE` / `--vary PATH=SPEC` (paths of
///        io/json_path.hpp), then loaded by io::scenarioFromJson(). Shared by `simulate` and
///        `sweep`.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "acuav/io/json_path.hpp"
#include "acuav/io/scenario_json.hpp"
#include "command.hpp"
#include "common.hpp"
#include "scenario_lookup.hpp"

namespace acuav::cli {

/// The parsed file and where it came from.
struct ScenarioSource {
  std::string path;      ///< the resolved file
  std::string base_dir;  ///< relative "params" paths are resolved against it
  nlohmann::json doc;    ///< the strict parse of the file, with the --set changes

  /// The scenario the document describes. \throws io::ScenarioError naming the field.
  Scenario load(const io::ScenarioOverrides& overrides = {}) const {
    return io::scenarioFromJson(doc, path, base_dir, overrides);
  }
};

/// Resolves and parses `--scenario ARG`. \throws UsageError / io::ScenarioError (exit 2).
inline ScenarioSource readScenarioSource(const std::string& arg) {
  ScenarioSource s;
  s.path = resolveScenario(arg);
  s.base_dir = io::detail::scenarioBaseDir(s.path);
  s.doc = io::parseScenarioText(io::detail::readScenarioFile(s.path), s.path);
  return s;
}

/// Resolves PATH of `flag` against the document, making "params" / "controller.params" objects
/// first when the path goes into them. \throws UsageError naming the flag.
inline io::JsonPath resolveScenarioPath(const std::string& flag, ScenarioSource& src, const std::string& path,
                                        bool any_type) {
  try {
    io::materializeParams(src.doc, path, src.base_dir);
    return io::resolveJsonPath(path, src.doc, any_type);
  } catch (const std::exception& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

/// One `--set PATH=VALUE`: VALUE is a number, true, false, or else a string.
/// \throws UsageError naming the flag.
inline void applySet(ScenarioSource& src, const std::string& arg) {
  const std::string flag = "--set '" + arg + "'";
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos)
    throw UsageError(flag + ": expected PATH=VALUE, e.g. params.m1=0.65 or controller.reference.yaw[0].to_deg=30");
  const std::string path = arg.substr(0, eq), text = arg.substr(eq + 1);
  const io::JsonPath p = resolveScenarioPath(flag, src, path, /*any_type=*/true);
  if (text == "true" || text == "false") {
    src.doc[p.pointer] = text == "true";
    return;
  }
  const char first = text.empty() ? '\0' : text[0];
  const bool numeric = (first >= '0' && first <= '9') || first == '-' || first == '+' || first == '.';
  if (numeric) io::assignNumber(src.doc, p, parseFiniteNumber(flag, text));
  else src.doc[p.pointer] = text;
}

}  // namespace acuav::cli
