/// \file command.hpp
/// \brief Registry of the `acuav` subcommands. Each src/cli/cmd_*.cpp defines one subcommand and
///        registers it with a static `CommandRegistrar`; main.cpp builds the CLI11 app from them.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace acuav::cli {

/// Exit code for every bad input (malformed file, bad vector, singular configuration, ...).
constexpr int kExitBadInput = 2;

/// Thrown by a subcommand for bad input; main() prints the one-line message and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A subcommand: `setup` adds options to `sub` and returns the action run after parsing.
struct Command {
  std::string name;
  std::string description;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

inline std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { registry().push_back(std::move(c)); }
};

}  // namespace acuav::cli
