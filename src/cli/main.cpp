// The acuav command-line program. Subcommands live in cmd_*.cpp and register themselves.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "acuav/fwd.hpp"
#include "command.hpp"

int main(int argc, char** argv) {
  using namespace acuav::cli;
  CLI::App app{"acuav: multibody dynamics of an articulated coaxial-rotor UAV (thesis model)."};
  app.set_version_flag("--version", std::string("acuav ") + ACUAV_VERSION);
  app.require_subcommand(1);
  auto& cmds = registry();
  std::sort(cmds.begin(), cmds.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> actions;
  for (auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions[sub] = c.setup(*sub);
  }
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(cmds.begin(), cmds.end(), [&](const Command& c) { return c.name == argv[1]; })) {
    std::cerr << "acuav: unknown subcommand '" << argv[1] << "' (see --help)\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "acuav: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const UsageError& e) {
    std::cerr << "acuav: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "acuav: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const acuav::SingularConfigurationError& e) {
    std::cerr << "acuav: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "acuav: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
