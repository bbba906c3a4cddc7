/// \file bad_input_helpers.hpp
/// \brief Shared pieces of tests/test_bad_input_*.cpp and tests/test_determinism.cpp: a scratch
///        directory per process (cli_run.hpp), small file helpers, a child-process runner that
///        reports a crash (signal), a hang (timeout) and the exit status apart, and the table
///        runner of the API battery (a case passes when it throws the documented type with the
///        needles in its message).
#pragma once

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_run.hpp"

extern char** environ;

namespace acuav::test {

namespace fs = std::filesystem;

/// The scratch directory of this test program (cli_run.hpp: one per process, removed at exit).
inline fs::path scratchDir() { return cliWorkDir("test"); }

/// Writes `content` (binary) to `p` and returns the path as a string.
inline std::string writeFile(const fs::path& p, const std::string& content) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << content;
  if (!f) throw std::runtime_error("test: cannot write '" + p.string() + "'");
  return p.string();
}

inline std::size_t countLines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

/// True if the text holds "nan" or "inf" in any case (what printf prints for non-finite values).
inline bool mentionsNonFinite(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s.find("nan") != std::string::npos || s.find("inf") != std::string::npos;
}

/// The files left in `dir` whose names contain ".tmp." (temporary output files).
inline std::vector<std::string> temporaryFilesIn(const fs::path& dir) {
  std::vector<std::string> left;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) left.push_back(e.path().string());
  return left;
}

// ---- child processes -------------------------------------------------------------------------

/// The programs under test; empty when they are not built (tests/CMakeLists.txt).
inline const std::string kAcuavProgram = ACUAV_CLI_PATH;
inline const std::string kClosedLoopProgram = ACUAV_CLOSED_LOOP_PATH;

/// Whether `path` names a built program; a WARN says which test is skipped when not.
/// Fails the test case (never skips it) when the program is not built.
inline bool haveProgram(const std::string& path, const char* what) {
  if (!path.empty() && fs::exists(path)) return true;
  FAIL(what << " not built (path '" << path << "'): build it (ACUAV_BUILD_CLI, ACUAV_BUILD_EXAMPLES)");
  return false;
}

/// How a child process ended.
struct ProcessResult {
  bool signaled = false;   ///< killed by a signal (a crash or an abort)
  int signal = 0;
  bool timed_out = false;  ///< `timeout` stopped it: a hang
  int exit_code = -1;      ///< valid unless signaled or timed_out
  std::string out, err;    ///< what it wrote on stdout and stderr
};

/// Runs `timeout -k 5 T argv...` without a shell, stdin from a file holding `stdin_text`, stdout
/// and stderr captured. GNU timeout exits 124 on a timeout and re-raises the child's signal, so a
/// crash shows as WIFSIGNALED here.
inline ProcessResult runProcess(const std::vector<std::string>& argv, const std::string& stdin_text = "",
                                int timeout_seconds = 60) {
  static int counter = 0;
  const fs::path dir = scratchDir();
  const std::string tag = std::to_string(counter++);
  const std::string in = writeFile(dir / ("in" + tag), stdin_text);
  const std::string out = (dir / ("out" + tag)).string(), err = (dir / ("err" + tag)).string();

  std::vector<std::string> args = {"timeout", "-k", "5", std::to_string(timeout_seconds)};
  args.insert(args.end(), argv.begin(), argv.end());
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "timeout", &fa, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("test: cannot start 'timeout': " + std::to_string(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("test: waitpid failed");
  ProcessResult r;
  if (WIFSIGNALED(status)) {
    r.signaled = true;
    r.signal = WTERMSIG(status);
  } else if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    r.timed_out = r.exit_code == 124 || r.exit_code == 137;
  }
  r.out = readText(out);
  r.err = readText(err);
  std::error_code ec;
  fs::remove(in, ec);
  fs::remove(out, ec);
  fs::remove(err, ec);
  return r;
}

// ---- the API battery -------------------------------------------------------------------------

/// A documented exception type: its name and a test of whether an exception is one.
struct ExpectedType {
  const char* name;
  bool (*matches)(const std::exception&);
};

template <typename T>
ExpectedType expectType(const char* name) {
  return {name, [](const std::exception& e) { return dynamic_cast<const T*>(&e) != nullptr; }};
}

/// One case of a battery: `run` must throw `expect` with every needle in its (one-line) message.
struct BatteryCase {
  std::string name;
  std::function<void()> run;
  ExpectedType expect;
  std::vector<std::string> needles;
  /// Optional check after the throw (e.g. a previous file is intact); "" when fine.
  std::function<std::string()> after = nullptr;
};

/// Runs one case; "" if it passed, else what went wrong.
inline std::string runBatteryCase(const BatteryCase& c) {
  std::string what;
  try {
    c.run();
    return std::string("no exception (expected ") + c.expect.name + ")";
  } catch (const std::exception& e) {
    what = e.what();
    if (!c.expect.matches(e)) return std::string("wrong exception type (expected ") + c.expect.name + "): " + what;
  } catch (...) {
    return "an exception that is not a std::exception";
  }
  for (const std::string& n : c.needles)
    if (what.find(n) == std::string::npos) return "message lacks '" + n + "': " + what;
  if (what.find('\n') != std::string::npos) return "message has more than one line: " + what;
  if (c.after) {
    const std::string a = c.after();
    if (!a.empty()) return a + " (message: " + what + ")";
  }
  return "";
}

/// Runs `check` on every case of a table (one CHECK each; "" is a pass) and reports
/// "<label>: P of N cases passed" as a WARN. \return the number of cases that passed.
template <typename Case, typename Check>
std::size_t checkTable(const std::vector<Case>& cases, const std::string& label, Check check) {
  std::size_t passed = 0;
  for (const Case& c : cases) {
    const std::string problem = check(c);
    INFO("case: " << c.name);
    CHECK(problem == "");
    if (problem.empty()) ++passed;
  }
  WARN(label << ": " << passed << " of " << cases.size() << " cases passed");
  return passed;
}

inline std::size_t checkBattery(const std::vector<BatteryCase>& cases, const std::string& label) {
  return checkTable(cases, label, runBatteryCase);
}

/// "" if `path` holds `content` and no temporary file is left beside it.
inline std::string fileIntact(const std::string& path, const std::string& content) {
  if (readText(path) != content) return "the previous file '" + path + "' was changed";
  const auto left = temporaryFilesIn(fs::path(path).parent_path());
  if (!left.empty()) return "a temporary file was left: " + left.front();
  return "";
}

/// A battery table of (name, file content, needles): one case per row that writes the content to
/// "<scratch>/<prefix>_<i>.json" and calls `load` on the path; the path is a needle too, behind
/// `path_prefix` (e.g. "scenario '").
using FileRows = std::vector<std::tuple<std::string, std::string, std::vector<std::string>>>;
inline void addFileCases(std::vector<BatteryCase>& out, const std::string& group, const std::string& prefix,
                         const FileRows& rows, const std::function<void(const std::string&)>& load,
                         ExpectedType expect, const std::string& path_prefix = "") {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& [name, text, needles] = rows[i];
    const std::string p = writeFile(scratchDir() / (prefix + "_" + std::to_string(i) + ".json"), text);
    std::vector<std::string> n = needles;
    n.push_back(path_prefix + p);
    out.push_back({group + ": " + name, [load, p] { load(p); }, expect, n});
  }
}

}  // namespace acuav::test
