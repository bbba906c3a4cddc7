/// \file scenario_lookup.hpp
/// \brief `--scenario NAME|FILE`: io::resolveScenario() (include/acuav/io/scenario_source.hpp,
///        the lookup of docs/scenarios.md, "Finding a scenario NAME") with its errors as
///        UsageError naming the flag, and the files a scenario reads (for CommandFiles).
///        Shared by the subcommands that take a scenario.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "acuav/io/scenario_source.hpp"
#include "command.hpp"
#include "common.hpp"

namespace acuav::cli {

/// The file of `--scenario ARG`; after the usual places (io::scenarioSearchDirs()) the source
/// tree this program was compiled from (this header sits in <src>/src/cli/).
/// \throws UsageError for a missing FILE or an unknown NAME.
inline std::string resolveScenario(const std::string& arg) {
  try {
    return io::resolveScenario(arg, {std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "examples" / "scenarios"});
  } catch (const InvalidInputError& e) {
    throw UsageError(std::string("--scenario: ") + e.what());
  }
}

/// Records the files the scenario `src` reads as inputs of `files`: the scenario file (as
/// --scenario) and the parameter files its "params" and "controller.params" name (a relative
/// name is resolved against the scenario's folder, as the loader does).
inline void addScenarioInputs(CommandFiles& files, const io::ScenarioSource& src) {
  files.input("--scenario", src.path);
  auto paramsFile = [&](const nlohmann::json* p, const char* field) {
    if (!p || !p->is_string() || p->get<std::string>() == "thesis") return;
    std::filesystem::path path(p->get<std::string>());
    if (path.is_relative()) path = std::filesystem::path(src.base_dir) / path;
    files.input(std::string("\"") + field + "\" of --scenario", path.string());
  };
  const nlohmann::json& d = src.doc;
  if (!d.is_object()) return;
  paramsFile(d.contains("params") ? &d["params"] : nullptr, "params");
  if (d.contains("controller") && d["controller"].is_object() && d["controller"].contains("params"))
    paramsFile(&d["controller"]["params"], "controller.params");
}

}  // namespace acuav::cli
