/// \file scenario_lookup.hpp
/// \brief `--scenario NAME|FILE`: io::resolveScenario() (include/acuav/io/scenario_source.hpp,
///        the lookup of docs/scenarios.md, "Finding a scenario NAME") with its errors as
///        UsageError naming the flag. Shared by the subcommands that take a scenario.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "acuav/io/scenario_source.hpp"
#include "command.hpp"

namespace acuav::cli {

/// The file of `--scenario ARG`; after the usual places (io::scenarioSearchDirs()) the source
/// tree this program was compiled from (this header sits in <src>/src/cli/).
/// \throws UsageError for a missing FILE or an unknown NAME.
inline std::string resolveScenario(const std::string& arg) {
  try {
    return io::resolveScenario(arg, {std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "examples" / "scenarios"});
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--scenario: ") + e.what());
  }
}

}  // namespace acuav::cli
