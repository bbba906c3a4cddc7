// Where `acuav replay` finds its page template (web/replay/ bundled by esbuild; docs/replay.md),
// shared by the replay subcommand and `acuav --version`.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace acuav::cli {

constexpr const char* kReplayTemplateName = "replay_template.html";
constexpr const char* kReplayTemplateEnv = "ACUAV_REPLAY_TEMPLATE";

/// The outcome of the search: the template's path (empty when none was found), the places looked
/// at in order, and whether $ACUAV_REPLAY_TEMPLATE chose the place.
struct ReplayTemplateSearch {
  std::string path;
  std::vector<std::string> looked;
  bool from_env = false;
};

/// $ACUAV_REPLAY_TEMPLATE when it is set and not empty (then only that place); else beside the
/// program (<dir>/replay/, the build tree), then the installed share directory
/// (<dir>/../share/acuav/replay/). Never throws.
inline ReplayTemplateSearch findReplayTemplate() {
  namespace fs = std::filesystem;
  ReplayTemplateSearch s;
  std::error_code ec;
  if (const char* env = std::getenv(kReplayTemplateEnv); env && *env) {
    s.from_env = true;
    s.looked.emplace_back(env);
    if (fs::is_regular_file(env, ec)) s.path = env;
    return s;
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return s;
  for (const fs::path& p : {exe.parent_path() / "replay" / kReplayTemplateName,
                            exe.parent_path().parent_path() / "share" / "acuav" / "replay" / kReplayTemplateName}) {
    s.looked.push_back(p.lexically_normal().string());
    if (s.path.empty() && fs::is_regular_file(p, ec)) s.path = s.looked.back();
    if (!s.path.empty()) break;
  }
  return s;
}

/// "a, b" of the places looked at, or "the program's directory" when it could not be read.
inline std::string replayTemplatePlaces(const ReplayTemplateSearch& s) {
  std::string out;
  for (const std::string& p : s.looked) out += (out.empty() ? "" : ", ") + p;
  return out.empty() ? std::string("the program's directory (unreadable /proc/self/exe)") : out;
}

/// The line `acuav --version` prints about the template.
inline std::string replayTemplateStatus() {
  const ReplayTemplateSearch s = findReplayTemplate();
  if (!s.path.empty())
    return std::string("replay page template: ") + s.path + (s.from_env ? " ($" + std::string(kReplayTemplateEnv) + ")" : "");
  return "replay page template: not available (looked for " + replayTemplatePlaces(s) +
         "); `acuav replay` needs node and npm at configure time (docs/replay.md)";
}

}  // namespace acuav::cli
