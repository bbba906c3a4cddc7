/// \file cli_run.hpp
/// \brief Test helper: run the `acuav` program (ACUAV_CLI_PATH) in a per-process temporary
///        directory and capture its exit status, stdout and stderr.
#pragma once

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace acuav::test {

struct CliRun {
  int status = -1;       ///< exit status; -1 if the program did not exit normally (a signal)
  std::string out, err;  ///< stdout and stderr
};

/// Fails the test case (never skips it) when the CLI is not built: a CLI test that returns
/// quietly would pass in CI without testing anything.
inline bool haveCli() {
  const std::string cli = ACUAV_CLI_PATH;
  if (cli.empty() || !std::filesystem::exists(cli))
    FAIL("acuav CLI not built (ACUAV_CLI_PATH = '" << cli << "'): build the target acuav_cli");
  return true;
}

/// One directory per process (ctest -j runs the cases of a file in parallel), removed at exit.
inline std::filesystem::path cliWorkDir(const std::string& tag) {
  namespace fs = std::filesystem;
  static const struct Dir {
    fs::path path;
    explicit Dir(const std::string& t)
        : path(fs::temp_directory_path() / ("acuav_" + t + "." + std::to_string(::getpid()))) {
      fs::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } dir(tag);
  return dir.path;
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs `acuav ARGS` (ARGS already shell-quoted) with stdout and stderr captured into `dir`.
inline CliRun runCli(const std::string& args, const std::filesystem::path& dir) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + ACUAV_CLI_PATH + "' " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = readText(out);
  r.err = readText(err);
  return r;
}

}  // namespace acuav::test
