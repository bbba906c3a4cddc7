// The acuav command-line program. Subcommands live in cmd_*.cpp and register themselves.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include <sstream>
#include <string>
#include <vector>

#include "acuav/fwd.hpp"
#include "acuav/io/json_reader.hpp"  // closestName(): the "did you mean" of the scenario keys
#include "command.hpp"
#include "replay_template.hpp"

namespace {

/// "; did you mean 'x'?" for an unknown word, or "" when no name is close.
std::string didYouMean(const std::string& word, const std::vector<std::string>& names) {
  const std::string near = acuav::io::detail::closestName(word, names);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

/// The long and short option names of `app` ("--rtol", "-h").
std::vector<std::string> optionNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& sn : o->get_snames()) names.push_back("-" + sn);
  }
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace acuav::cli;
  CLI::App app{"acuav: multibody dynamics of an articulated coaxial-rotor UAV (thesis model)."};
#if defined(ACUAV_BUILD_ARCH)
  const char* const arch = " (built for " ACUAV_BUILD_ARCH ")";  // -DACUAV_ARCH (CMakeLists.txt)
#else
  const char* const arch = "";
#endif
  // The first line names the program and its CPU level; the second where the page template of
  // `acuav replay` was found, or where it was looked for.
  app.set_version_flag("--version", [arch]() {
    return std::string("acuav ") + ACUAV_VERSION + arch + "\n" + replayTemplateStatus();
  });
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
    std::vector<std::string> names;
    for (const Command& c : cmds) names.push_back(c.name);  // NOLINT(performance-inefficient-vector-operation): error-message / setup path, not the hot loop
    std::cerr << "acuav: unknown subcommand '" << argv[1] << "'" << didYouMean(argv[1], names) << " (see --help)\n";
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
  } catch (const CLI::ExtrasError& e) {
    // Unknown options: name the closest option of the subcommand.
    const CLI::App* sub = &app;
    for (const auto& entry : actions)
      if (entry.first->parsed()) sub = entry.first;
    std::string hint;
    const std::string what = e.what();
    std::istringstream extras(what.substr(what.find(": ") == std::string::npos ? 0 : what.find(": ") + 2));
    for (std::string extra; extras >> extra;) {
      const std::string word = extra.substr(0, extra.find('='));
      if (!word.empty() && word[0] == '-' && hint.empty()) {
        hint = didYouMean(word, optionNames(*sub));
        if (!hint.empty()) hint = " ('" + word + "'" + hint.substr(1) + ")";  // NOLINT(performance-inefficient-string-concatenation): error-message / setup path, not the hot loop
      }
    }
    std::cerr << "acuav: " << e.what() << hint << " (see " << (sub == &app ? "" : sub->get_name() + " ") << "--help)\n";
    return kExitBadInput;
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
  } catch (const acuav::InvalidInputError& e) {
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
