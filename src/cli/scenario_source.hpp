/// \file scenario_source.hpp
/// \brief A scenario file as the subcommands read it: io::ScenarioSource
///        (include/acuav/io/scenario_source.hpp: resolved, parsed strictly once, changed in place
///        by `--set PATH=VALUE`, then loaded), with the errors as UsageError naming the flag.
///        Shared by `simulate` and `sweep`.
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/io/json_path.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/scenario_source.hpp"
#include "command.hpp"
#include "common.hpp"
#include "scenario_lookup.hpp"

namespace acuav::cli {

using io::ScenarioSource;

/// Resolves and parses `--scenario ARG`. \throws UsageError / io::ScenarioError (exit 2).
inline ScenarioSource readScenarioSource(const std::string& arg) {
  return io::scenarioSourceFromFile(resolveScenario(arg));
}

/// Adds the repeatable `--set PATH=VALUE` option (the paths and the plant/controller rule of
/// io/scenario_override.hpp) to `sub`, with the subcommand's own words in front.
inline void addSetOption(CLI::App& sub, std::vector<std::string>& sets, const std::string& what) {
  sub.add_option("--set", sets,
                 what + ": PATH=VALUE with the paths of `acuav sweep --vary` (params.m1=0.65 the plant only, "
                        "controller.params.m1=0.5 the controller's model only, model.m1=0.65 both; "
                        "controller.reference.yaw[0].to_deg=30, integrator.method=rk4); repeatable")
      ->type_name("PATH=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

/// One `--set PATH=VALUE` (io::applySet(): a number, true, false, or else a string).
/// \throws UsageError naming the flag.
inline void applySet(ScenarioSource& src, const std::string& arg) {
  try {
    io::applySet(src, arg);
  } catch (const std::exception& e) {
    throw UsageError("--set '" + arg + "': " + e.what());
  }
}

}  // namespace acuav::cli
