// `acuav replay TRAJ.csv --out flight.html`: one self-contained HTML page with a 3D replay of a
// trajectory (three.js, data embedded; docs/replay.md). The page template is built from
// web/replay/ by CMake (npm ci + esbuild) into <build>/replay/replay_template.html and installed
// into <prefix>/share/acuav/replay/; this command fills in the title and the data.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/io/atomic_file.hpp"
#include "acuav/io/replay_page.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "common.hpp"
#include "replay_template.hpp"

namespace acuav::cli {
namespace {

struct ReplayArgs {
  std::string csv, out, title;
  ModelOption model;
};

/// The page template (src/cli/replay_template.hpp says where it is looked for).
/// \throws std::runtime_error (exit 1) with one line naming the places looked at.
std::string replayTemplatePath() {
  const ReplayTemplateSearch s = findReplayTemplate();
  if (!s.path.empty()) return s.path;
  if (s.from_env)
    throw std::runtime_error(std::string("replay: the page template $") + kReplayTemplateEnv + " = '" +
                             s.looked.front() + "' is not a file");
  throw std::runtime_error(
      "replay: the page template is not built (looked for " + replayTemplatePlaces(s) +
      "); configure with node and npm on PATH (-DACUAV_BUILD_REPLAY=ON, the default at top level) "
      "and rebuild the acuav program, or set $" + kReplayTemplateEnv + " (docs/replay.md)");
}

std::string replayReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in.good() && !in.eof()) throw std::runtime_error("replay: cannot read '" + path + "'");
  return ss.str();
}

/// A sweep output given as TRAJ.csv: say what it is and what to do with it. Looks at the first
/// 64 KiB of a regular file only (readCsv() names every other problem).
void refuseSweepOutput(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  std::ifstream in(path, std::ios::binary);
  std::string head(std::size_t{64} * 1024, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (io::isSweepOutput(head))
    throw UsageError("replay: '" + path + "' is a sweep output (one summary row per run of `acuav sweep`), "
                     "not a trajectory; summarize it with `acuav sweep-report " + path +
                     " --out-dir DIR`, or replay one run: `acuav simulate --scenario S --set PATH=VALUE "
                     "--out run.csv` writes its trajectory");
}

int runReplay(const ReplayArgs& a) {
  CommandFiles files;  // the page may not replace its CSV or --params
  files.input("TRAJ.csv", a.csv);
  files.input("--params", a.model.path);
  files.output("--out", a.out);
  files.check();
  if (const std::size_t bad = io::invalidUtf8Offset(a.title); bad != std::string::npos)
    throw UsageError("--title: not valid UTF-8 (byte " + std::to_string(bad + 1) + " of the title); give it in UTF-8");
  refuseSweepOutput(a.csv);
  io::CsvTable table;
  try {
    table = io::readCsv(a.csv);
    io::validateReplayTable(table, a.csv);
  } catch (const Error& e) {  // InvalidInputError (the content), IoError (the file)
    throw UsageError(std::string("replay: ") + e.what());
  }
  const Model model = a.model.load();
  const std::string source = io::replaceInvalidUtf8(std::filesystem::path(a.csv).filename().string());
  const std::string title = a.title.empty() ? "acuav replay: " + source : a.title;
  const std::string data = io::replayDataJson(table, model, title, source);
  const std::string tmpl_path = replayTemplatePath();
  const std::string page = io::fillReplayTemplate(replayReadText(tmpl_path), tmpl_path, title, data);

  const std::unique_ptr<io::AtomicFile> out = openOutput("--out", a.out);
  out->stream() << page;
  out->commit();
  const double t0 = table.rows.front()[table.column("t")], t1 = table.rows.back()[table.column("t")];
  std::fprintf(stderr, "acuav replay: %zu rows, t = %s ... %s s -> %s (%.2f MB)\n", table.rows.size(),
               formatNumber(t0).c_str(), formatNumber(t1).c_str(), a.out.c_str(),
               static_cast<double>(page.size()) / 1e6);
  return 0;
}

const CommandRegistrar kReplayRegistrar{Command{
    "replay",
    "Write a self-contained HTML page with a 3D replay of a trajectory CSV (three.js; "
    "docs/replay.md)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<ReplayArgs>();
      sub.add_option("csv", a->csv, "trajectory CSV written by `acuav simulate` (open or closed loop, "
                                    "with or without --reactions and --stewart)")
          ->required()
          ->type_name("TRAJ.csv");
      sub.add_option("--out", a->out, "output HTML page (written to a temporary file, renamed on success; missing folders are created); not the CSV")
          ->required()
          ->type_name("flight.html");
      sub.add_option("--title", a->title, "title of the page, UTF-8 (default: 'acuav replay: TRAJ.csv')")
          ->type_name("T");
      a->model.add(sub);
      sub.footer(
          "The page needs no network: three.js and the data are inside it. It shows the bodies to\n"
          "scale (B1 with its fins, the cross-link, B2, the shaft, the rotors B3 and B4 turning by\n"
          "theta3, theta4, the three Stewart legs), the path of B, the reference path x_ref y_ref\n"
          "z_ref of a closed-loop CSV, arrows of the leg forces f1 f2 f3 of a --stewart CSV, and a HUD;\n"
          "controls: play/pause, speed, time slider, camera follow/orbit, keys (H in the page).\n"
          "--params: the model whose geometry is drawn (b0 d0 l0 h0 h1 c1 c2 tp hf lf h_hub r_shaft\n"
          "gamma phi3pp); give the file the CSV was simulated with.\n"
          "CSV: needs t x y z phi1p phi2p phi3p phi2 phi3 theta3 theta4, all finite, t\n"
          "non-decreasing; uses theta3_dot theta4_dot, x_ref y_ref z_ref, s1..s3 f1..f3 if present.\n"
          "Page template: $ACUAV_REPLAY_TEMPLATE, else <dir of acuav>/replay/replay_template.html\n"
          "(build tree), else <dir>/../share/acuav/replay/ (installed).\n"
          "Exit status: 0 success; 2 bad input (unreadable or bad CSV: missing columns, NaN, no\n"
          "rows, a sweep output; bad --params; --title not UTF-8; unwritable --out, or --out the\n"
          "same file as an input), nothing is written then; 1 the page template is\n"
          "missing (not built: node and npm were not found at configure time).");
      return [a]() { return runReplay(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
