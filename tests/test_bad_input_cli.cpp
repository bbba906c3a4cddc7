// The bad-input battery at the command line: `acuav` (trim, stewart, dynamics,
// simulate, linearize) and `examples/closed_loop`, run as child processes under `timeout 60`, without a
// shell. One table; for every case:
//   - no crash or abort (the child is not killed by a signal) and no hang (no timeout);
//   - the documented exit status: 2 for bad input, with exactly one line on stderr that starts
//     with the program's name and names the offending flag, file, key or field; 1 for a run that
//     failed (CVODE gave up, the motion diverged), whose last stderr line is "<prog>: error: ..."
//     (docs/cli.md, `acuav simulate --help`, examples/closed_loop.cpp);
//   - nothing on stdout that contains nan or inf (nothing at all for exit 2);
//   - no output file written, a previous output file left intact, no temporary file left.
// Fails when the programs are not built. The C++ API half: test_bad_input_{api,control,sim}.cpp.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "bad_input_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using acuav::test::scratchDir;
using acuav::test::writeFile;

const std::string& kCli = acuav::test::kAcuavProgram;
const std::string& kClosedLoop = acuav::test::kClosedLoopProgram;
constexpr int kBadInput = 2;
constexpr int kRunFailed = 2;         ///< `acuav`: a failed run is one line and exit 2 as well
constexpr int kExampleRunFailed = 1;  ///< examples/closed_loop: "error: ..." and exit 1

struct CliCase {
  std::string name;
  std::vector<std::string> argv;  ///< argv[0] is the program
  int exit_code;                  ///< kBadInput or kRunFailed
  std::string needle;             ///< must occur on stderr
  std::string stdin_text = "";
  std::string absent = "";        ///< an output path that must not exist afterwards
  std::string intact = "";        ///< an output file that must keep kPrevious
};

const std::string kPrevious = "previous output\n";

std::string file(const std::string& name, const std::string& content) {
  return writeFile(scratchDir() / name, content);
}

/// "" if the case passed, else what went wrong.
std::string check(const CliCase& c) {
  const fs::path prog = c.argv.front();
  const std::string who = prog.filename().string() + ": ";
  const acuav::test::ProcessResult r = acuav::test::runProcess(c.argv, c.stdin_text, 60);
  const std::string got = " (stderr: " + r.err + ", stdout: " + r.out.substr(0, 200) + ")";
  if (r.signaled) return "killed by signal " + std::to_string(r.signal) + got;
  if (r.timed_out) return "timed out (60 s)" + got;
  if (r.exit_code != c.exit_code)
    return "exit status " + std::to_string(r.exit_code) + ", expected " + std::to_string(c.exit_code) + got;
  if (acuav::test::mentionsNonFinite(r.out)) return "stdout mentions nan/inf" + got;
  const std::size_t lines = acuav::test::countLines(r.err);
  if (c.exit_code == kBadInput) {  // also kRunFailed: the same value
    if (!r.out.empty()) return "stdout is not empty" + got;
    if (lines != 1 || r.err.rfind(who, 0) != 0) return "expected one line '" + who + "...' on stderr" + got;
  } else {
    const std::size_t last = r.err.rfind('\n', r.err.size() - 2);
    const std::string tail = last == std::string::npos ? r.err : r.err.substr(last + 1);
    if (lines < 1 || lines > 2 || tail.rfind(who + "error: ", 0) != 0)
      return "expected at most two lines on stderr, the last '" + who + "error: ...'" + got;
  }
  if (r.err.find(c.needle) == std::string::npos) return "stderr lacks '" + c.needle + "'" + got;
  if (!c.absent.empty() && fs::exists(c.absent)) return "the output '" + c.absent + "' was written" + got;
  if (!c.intact.empty() && acuav::test::readText(c.intact) != kPrevious)
    return "the previous output '" + c.intact + "' was changed" + got;
  const auto left = acuav::test::temporaryFilesIn(scratchDir());
  if (!left.empty()) return "a temporary file was left: " + left.front() + got;
  return "";
}

std::vector<CliCase> acuavCases() {
  const std::string dir = scratchDir().string();
  const std::string out = dir + "/out.csv";
  std::vector<CliCase> c;
  auto simulate = [&](std::vector<std::string> args) {
    std::vector<std::string> a = {kCli, "simulate", "--quiet"};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  const std::vector<std::string> hover = {"--scenario", "hover", "--t-end", "0.02", "--dt-out", "0.01"};
  auto hoverWith = [&](std::vector<std::string> extra, const std::string& out_path) {
    std::vector<std::string> a = hover;
    a.insert(a.end(), extra.begin(), extra.end());
    a.push_back("--out");
    a.push_back(out_path);
    return simulate(a);
  };

  // Parameter files, through three subcommands: trim, stewart, simulate.
  const std::vector<std::tuple<std::string, std::string, std::string>> params = {
      {"malformed", "{\"m1\": 0.5,, }", "malformed JSON at byte"},
      {"truncated", "{\"m1\": 0.5", "malformed JSON at byte"},
      {"empty", "", "empty"},
      {"binary", std::string("\x00\x01\x02\xff", 4), "binary"},
      {"wrong type", R"({"m1": "0.5"})", "parameter 'm1': expected a number"},
      {"unknown key", R"({"omega_swich": 1000})", "did you mean 'omega_switch'"},
      {"duplicate key", R"({"m2": 0.25, "m2": 0.26})", "parameter 'm2': duplicate key"},
      {"zero mass", R"({"m3": 0})", "parameter 'm3'"},
      {"negative length", R"({"d0": -0.075})", "parameter 'd0'"},
      {"zero inertia", R"({"J12": 0})", "parameter 'J12'"},
      {"non-axisymmetric rotor", R"({"J31": 1e-6})", "axisymmetric"},
      {"overflow", R"({"h1": 1e999})", "parameter 'h1'"},
      {"NaN literal", R"({"l0": NaN})", "NaN or Infinity"},
  };
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto& [name, text, needle] = params[i];
    const std::string p = file("params_" + std::to_string(i) + ".json", text);
    c.push_back({"trim --params: " + name, {kCli, "trim", "--params", p}, kBadInput, needle});
    c.push_back({"stewart --params: " + name, {kCli, "stewart", "--tilt", "0.1,0.2", "--params", p}, kBadInput, needle});
    c.push_back({"simulate --params: " + name, hoverWith({"--params", p}, out), kBadInput, needle, "", out});
  }
  c.push_back({"trim --params: missing file", {kCli, "trim", "--params", dir + "/none.json"}, kBadInput, "No such file"});

  // Open-loop scenario files.
  const std::string t = R"("time": {"t_end": 0.02, "dt_out": 0.01})";
  const std::vector<std::tuple<std::string, std::string, std::string>> scenarios = {
      {"malformed", "{" + t + ",, }", "malformed JSON at byte"},
      {"truncated", "{" + t + ", \"initial\": {", "malformed JSON at byte"},
      {"empty", "", "empty"},
      {"binary", std::string("{\"a\x00\x01", 5), "binary"},
      {"wrong type", "{" + t + R"(, "loads": {"lift": 1}})", "field 'loads.lift'"},
      {"unknown key", "{" + t + R"(, "integrater": {}})", "did you mean 'integrator'"},
      {"duplicate top-level key", "{" + t + ", " + t + "}", "field 'time': duplicate key"},
      {"duplicate nested key", R"({"time": {"t_end": 1, "dt_out": 0.1, "dt_out": 0.2}})", "field 'time.dt_out': duplicate key"},
      {"zero mass", "{" + t + R"(, "params": {"m1": 0}})", "parameter 'm1'"},
      {"non-axisymmetric rotor", "{" + t + R"(, "params": {"J42": 2e-6}})", "axisymmetric"},
      {"overflow in the state", "{" + t + R"(, "initial": {"qd": [0, 0, 1e999, 0, 0, 0, 0, 0, 0, 0]}})", "field 'initial.qd[2]'"},
      {"NaN literal in a torque", "{" + t + R"(, "torques": {"T1c3": NaN}})", "NaN or Infinity"},
      {"state vector too short", "{" + t + R"(, "initial": {"q": [0, 0, 0, 0, 0, 0, 0, 0, 0]}})", "field 'initial.q'"},
      {"gimbal lock +90 deg", "{" + t + R"(, "initial": {"q": {"phi2p": 1.5707963267948966}}})", "gimbal lock"},
      {"gimbal lock -90 deg", "{" + t + R"(, "initial": {"q": {"phi2p": -1.5707963267948966}}})", "gimbal lock"},
      {"negative t_end", R"({"time": {"t_end": -1, "dt_out": 0.01}})", "field 'time.t_end'"},
      {"zero dt_out", R"({"time": {"t_end": 1, "dt_out": 0}})", "field 'time.dt_out'"},
      {"zero max_steps", "{" + t + R"(, "integrator": {"max_steps": 0}})", "field 'integrator.max_steps'"},
  };
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const auto& [name, text, needle] = scenarios[i];
    const std::string p = file("scenario_" + std::to_string(i) + ".json", text);
    c.push_back({"simulate --scenario: " + name, simulate({"--scenario", p, "--out", out}), kBadInput, needle, "", out});
  }
  c.push_back({"simulate --scenario: a directory", simulate({"--scenario", dir + "/", "--out", out}), kBadInput, "--scenario", "", out});

  // Closed-loop scenario files ("controller") through simulate.
  const std::string cl = "{" + t + R"(, "initial": {"from": "hover"}, "controller": {)";
  const std::vector<std::tuple<std::string, std::string, std::string>> closed = {
      {"duplicate key in the gains", cl + R"("gains": {"tilt": {"kp": 1, "kp": 2}}}})", "field 'controller.gains.tilt.kp': duplicate key"},
      {"unknown target metric", cl + R"("targets": {"x_rsm": 1}}})", "did you mean 'x_rms'"},
      {"wrong type", cl + R"("model_mass_scale": "1.1"}})", "field 'controller.model_mass_scale'"},
      {"overflow", cl + R"("gains": {"yaw": {"kd": 1e999}}}})", "field 'controller.gains.yaw.kd'"},
      {"torques and a controller", "{" + t + R"(, "torques": {}, "controller": {}})", "field 'torques'"},
  };
  for (std::size_t i = 0; i < closed.size(); ++i) {
    const auto& [name, text, needle] = closed[i];
    const std::string p = file("sim_closed_" + std::to_string(i) + ".json", text);
    c.push_back({"simulate closed loop: " + name, simulate({"--scenario", p, "--out", out}), kBadInput, needle, "", out});
  }
  const std::string cl_ok = file("sim_closed_ok.json", cl + "}}");
  const std::string prev_out = file("previous_closed.csv", kPrevious);
  c.push_back({"simulate closed loop: --metrics under /proc",
               simulate({"--scenario", cl_ok, "--metrics", "/proc/acuav_m.json", "--out", out}), kBadInput, "--metrics", "", out});
  c.push_back({"simulate closed loop: --mass-scale 0", simulate({"--scenario", cl_ok, "--mass-scale", "0", "--out", out}),
               kBadInput, "--mass-scale", "", out});
  c.push_back({"simulate closed loop: CVODE gives up, previous output intact",
               simulate({"--scenario", cl_ok, "--max-steps", "1", "--out", prev_out}), kRunFailed, "CV_TOO_MUCH_WORK", "", "", prev_out});

  // simulate flags: times, tolerances, integrator settings.
  const std::vector<std::tuple<std::string, std::string, std::string>> flags = {
      {"--t-end", "-1", "--t-end"}, {"--t-end", "nan", "--t-end"}, {"--t-end", "inf", "--t-end"},
      {"--t-end", "1e999", "--t-end"}, {"--dt-out", "0", "--dt-out"}, {"--dt-out", "-0.01", "--dt-out"},
      {"--dt-out", "nan", "--dt-out"}, {"--rtol", "0", "--rtol"}, {"--rtol", "nan", "--rtol"},
      {"--atol", "-1e-10", "--atol"}, {"--max-steps", "0", "--max-steps"}, {"--max-steps", "2.5", "--max-steps"},
      {"--rk4-step", "0", "--rk4-step"}, {"--integrator", "euler", "--integrator"}, {"--jacobian", "exactly", "--jacobian"},
  };
  for (const auto& [flag, value, needle] : flags)
    c.push_back({"simulate " + flag + " " + value, hoverWith({flag, value}, out), kBadInput, needle, "", out});

  // Output paths that cannot be written (as root a read-only mode would not stop the write).
  for (const std::string& bad : {dir, std::string(""), std::string("/proc/acuav_out.csv"), std::string("/proc/self/status")})
    c.push_back({"simulate --out '" + bad + "'", hoverWith({}, bad), kBadInput, "--out"});

  // Outputs and inputs (docs/cli.md, "Output files"): missing folders are created, but not
  // through a regular file; two outputs that are one file, or an output that is an input, are
  // refused before anything is written. "One file" after resolving ./, ../, symbolic and hard links.
  const std::string plain = file("plain_file.txt", kPrevious);
  c.push_back({"simulate --out through a regular file", hoverWith({}, plain + "/sub/out.csv"), kBadInput,
               "cannot create the folder '" + plain + "/sub': '" + plain + "' is a file, not a folder", "", "", plain});
  const std::string same = file("same.csv", kPrevious);
  fs::create_symlink(same, scratchDir() / "same_link.csv");
  fs::create_hard_link(same, scratchDir() / "same_hard.csv");
  for (const std::string& alias : {same, dir + "/./nowhere/../same.csv", dir + "/same_link.csv", dir + "/same_hard.csv"})
    c.push_back({"simulate --metrics '" + alias + "' --out '" + same + "'",
                 simulate({"--scenario", cl_ok, "--metrics", alias, "--out", same}), kBadInput,
                 "--metrics '" + alias + "': the same file as --out '" + same + "'", "", "", same});
  const std::string own = file("own_scenario.json", "{" + t + "}");
  c.push_back({"simulate --out equal to --scenario", simulate({"--scenario", own, "--out", own}), kBadInput,
               "--out '" + own + "': the same file as the input --scenario"});
  const std::string own_params = file("own_params.json", "{}");
  c.push_back({"simulate --out equal to --params", hoverWith({"--params", own_params}, own_params), kBadInput,
               "the same file as the input --params"});
  file("named_params.json", "{}");
  const std::string naming = file("naming_scenario.json", "{" + t + R"(, "params": "named_params.json"})");
  c.push_back({"simulate --out equal to the scenario's \"params\" file",
               simulate({"--scenario", naming, "--out", dir + "/named_params.json"}), kBadInput,
               "the same file as the input \"params\" of --scenario"});
  c.push_back({"sweep --out equal to its scenario file",
               {kCli, "sweep", "--quiet", "--scenario", own, "--vary", "time.t_end=0.01", "--out", own}, kBadInput,
               "--out '" + own + "': the same file as the input --scenario"});
  const std::string replayed = file("replayed.csv", "t,x,y,z,phi1p,phi2p,phi3p,phi2,phi3,theta3,theta4\n0,0,0,0,0,0,0,0,0,0,0\n");
  c.push_back({"replay X.csv --out X.csv", {kCli, "replay", replayed, "--out", dir + "/../" + scratchDir().filename().string() + "/replayed.csv"},
               kBadInput, "the same file as the input TRAJ.csv"});
  // replay of a sweep output: recognised by its first line, or by its columns without it.
  const std::string sweep_row = "run,status,reason,t_final,x\n0,ok,,1,0\n";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"sweep_out.csv", "# acuav-sweep/1 runs=1 vary=a=1,2,3\n" + sweep_row},
                                   {"sweep_headless.csv", sweep_row}})
    c.push_back({"replay of a sweep output (" + name + ")", {kCli, "replay", file(name, text), "--out", dir + "/page.html"},
                 kBadInput, "is a sweep output (one summary row per run of `acuav sweep`), not a trajectory; summarize it with `acuav sweep-report",
                 "", dir + "/page.html"});
  // replay --title: bytes that are not UTF-8 (a lone continuation byte, an overlong '/', a
  // surrogate, a truncated sequence; Unicode Table 3-7) never reach the page.
  for (const std::string& bad : {std::string("a\x80"), std::string("\xC0\xAF"), std::string("x\xED\xA0\x80"), std::string("\xE2\x82")})
    c.push_back({"replay --title not UTF-8", {kCli, "replay", replayed, "--title", bad, "--out", dir + "/page.html"}, kBadInput,
                 "--title: not valid UTF-8", "", dir + "/page.html"});
  // An unknown scenario NAME lists the names as --help and the docs spell them.
  c.push_back({"simulate --scenario open-lop (unknown NAME)", simulate({"--scenario", "open-lop", "--out", out}), kBadInput,
               "available: altitude-yaw ", "", out});
  const std::string shard = file("shard.csv", "# acuav-sweep/1 runs=1 scenario=s\nrun,a\n0,1\n");
  c.push_back({"sweep-merge --out equal to a shard", {kCli, "sweep-merge", "--out", shard, shard}, kBadInput,
               "--out '" + shard + "': the same file as the input shard"});

  // Forced failures of the run: exit 1, nothing written, a previous output intact.
  const std::string prev = file("previous.csv", kPrevious);
  c.push_back({"simulate: CVODE gives up (--max-steps 1)",
               simulate({"--scenario", "open-loop", "--max-steps", "1", "--out", out}), kRunFailed, "CV_TOO_MUCH_WORK", "", out});
  c.push_back({"simulate: CVODE gives up, previous output intact",
               simulate({"--scenario", "open-loop", "--max-steps", "1", "--out", prev}), kRunFailed, "output not written", "", "", prev});
  c.push_back({"simulate: impossible tolerance", hoverWith({"--rtol", "1e-300", "--atol", "1e-300"}, out), kRunFailed, "CV_", "", out});
  c.push_back({"simulate: RK4 diverges (step 0.5 s)",
               simulate({"--scenario", "open-loop", "--integrator", "rk4", "--rk4-step", "0.5", "--t-end", "20", "--out", out}),
               kRunFailed, "simulate 'open-loop'", "", out});

  // dynamics and stewart: vectors of the wrong length, NaN and Inf, singular and infeasible poses.
  const std::string z10 = "0,0,0,0,0,0,0,0,0,0", z4 = "0,0,0,0";
  auto dynamics = [&](const std::string& q, const std::string& qd, const std::string& tq) {
    return std::vector<std::string>{kCli, "dynamics", "--q", q, "--qd", qd, "--torques", tq};
  };
  c.push_back({"dynamics: gimbal lock near -90 deg", dynamics("0,0,0,0,-1.5707963,0,0,0,0,0", z10, z4), kBadInput, "gimbal lock"});
  c.push_back({"dynamics: Inf in qd", dynamics(z10, "0,0,0,0,0,0,0,0,-inf,0", z4), kBadInput, "--qd: element 8"});
  c.push_back({"dynamics: 5 torques", dynamics(z10, z10, "0,0,0,0,0"), kBadInput, "--torques: expected 4"});
  c.push_back({"dynamics --batch: NaN torque", {kCli, "dynamics", "--batch"}, kBadInput, "stdin line 1",
               "0 0 0 0 0 0 0 0 0 0  0 0 0 0 0 0 0 0 -627 627  0 0 NaN 0.6\n"});
  auto stewart = [&](std::vector<std::string> args) {
    std::vector<std::string> a = {kCli, "stewart"};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  c.push_back({"stewart: --tilt of length 1", stewart({"--tilt", "0.1"}), kBadInput, "--tilt: expected 2"});
  c.push_back({"stewart: --tilt NaN", stewart({"--tilt", "nan,0"}), kBadInput, "--tilt: element 0"});
  c.push_back({"stewart: --moment Inf", stewart({"--tilt", "0.1,0.5", "--moment", "0,inf,0"}), kBadInput, "--moment: element 1"});
  c.push_back({"stewart: --lengths of length 2", stewart({"--lengths", "0.15,0.15"}), kBadInput, "--lengths: expected 3"});
  c.push_back({"stewart: singular pose with --moment", stewart({"--tilt", "0,0", "--moment", "0,0,0.01"}), kBadInput, "singular"});
  c.push_back({"stewart: infeasible lengths", stewart({"--lengths", "1,1,1"}), kBadInput, "infeasible"});
  c.push_back({"stewart: negative length", stewart({"--lengths", "0.15,-0.15,0.15"}), kBadInput, "s2"});
  c.push_back({"stewart: singular forward kinematics (neutral, phi3'' = 0)",
               stewart({"--lengths", "0.125,0.125,0.125"}), kBadInput, "Stewart"});
  // Tilts outside the parametrisation C12 = Rz(phi3) Ry(phi2): |phi2| <= pi/2, |phi3| <= pi.
  c.push_back({"stewart: --tilt 1e308,1e308", stewart({"--tilt", "1e308,1e308"}), kBadInput, "--tilt: phi2 = "});
  c.push_back({"stewart: --tilt phi2 beyond pi/2", stewart({"--tilt", "1.6,0"}), kBadInput, "expected a tilt in [-pi/2, pi/2]"});
  c.push_back({"stewart: --tilt phi3 beyond pi", stewart({"--tilt", "0.1,-3.2"}), kBadInput, "--tilt: phi3 = "});
  // --batch: every error names the line; nothing is written.
  const std::string batch_out = dir + "/stewart_batch.csv";
  c.push_back({"stewart --batch: a bad number names the line",
               stewart({"--batch", file("stewart_bad_number.csv", "phi2,phi3\n0.1,0.2\n\n0.1,x\n"), "--out", batch_out}),
               kBadInput, "line 4: phi3: expected a number", "", batch_out});
  c.push_back({"stewart --batch: a tilt out of range names the line",
               stewart({"--batch", file("stewart_bad_tilt.csv", "phi2,phi3\n0.1,0.2\n2,0\n"), "--out", batch_out}),
               kBadInput, "line 3: phi2 = 2 rad", "", batch_out});
  c.push_back({"stewart --batch: infeasible lengths name the line",
               stewart({"--batch", file("stewart_bad_lengths.csv", "s1,s2,s3\n1,1,1\n"), "--out", batch_out}),
               kBadInput, "line 2: Stewart: leg length s1", "", batch_out});
  c.push_back({"stewart --batch: a row of the wrong length",
               stewart({"--batch", file("stewart_short_row.csv", "s1,s2,s3\n0.15,0.15\n")}), kBadInput,
               "line 2: expected 3 comma-separated numbers, got 2"});
  c.push_back({"stewart --batch: an unknown header", stewart({"--batch", file("stewart_header.csv", "a,b\n1,2\n")}),
               kBadInput, "line 1: expected the header"});
  c.push_back({"stewart --batch: a singular pose with moments (stdin)", stewart({"--batch", "-"}), kBadInput,
               "stdin line 2: Stewart: singular pose", "phi2,phi3,M1c1,M1c2,T1c3\n0,0,0,0,0.01\n"});
  c.push_back({"stewart --batch: the output is the input",
               stewart({"--batch", file("stewart_same.csv", "phi2,phi3\n0.1,0.2\n"), "--out", dir + "/stewart_same.csv"}),
               kBadInput, "the same file as the input"});
  // The weight (m1 + ... + m4) g overflows: the mass is named (not the lift fit pF2).
  const std::string heavy = file("params_heavy.json", R"({"m1": 1e308})");
  c.push_back({"trim: a mass whose weight overflows", {kCli, "trim", "--params", heavy}, kBadInput, "parameter 'm1'"});
  c.push_back({"simulate: a mass whose weight overflows", hoverWith({"--params", heavy}, out), kBadInput, "parameter 'm1'", "", out});
  // Step counts and budgets: a run of more steps than integrator.max_total_steps is refused before
  // it starts where the count is known (RK4: duration / step), and fails fast where it is not
  // (CVODE). Reference: the counts are duration / step; the table's 60 s timeout bounds the time.
  const std::string rk4_file = file("rk4_scenario.json", "{" + t + R"(, "integrator": {"method": "rk4"}})");
  c.push_back({"simulate: --rk4-step 1e-300 (2e298 steps) is refused up front",
               hoverWith({"--integrator", "rk4", "--rk4-step", "1e-300"}, out), kBadInput, "makes 2e+298 steps", "", out});
  c.push_back({"simulate: --set integrator.rk4_step=1e-300 is refused up front",
               simulate({"--scenario", rk4_file, "--set", "integrator.rk4_step=1e-300", "--out", out}), kBadInput,
               "integrator.rk4_step: a step of 1e-300 s", "", out});
  c.push_back({"simulate: a scenario file with rk4_step 1e-300 is refused up front",
               simulate({"--scenario", file("rk4_tiny.json", "{" + t + R"(, "integrator": {"method": "rk4", "rk4_step": 1e-300}})"),
                         "--out", out}),
               kBadInput, "step budget", "", out});
  c.push_back({"sweep: --vary integrator.rk4_step=1e-300 is refused up front",
               {kCli, "sweep", "--quiet", "--scenario", rk4_file, "--vary", "integrator.rk4_step=1e-300", "--out", out},
               kBadInput, "makes 2e+298 steps", "", out});
  c.push_back({"simulate: --max-total-steps 0", hoverWith({"--max-total-steps", "0"}, out), kBadInput, "--max-total-steps", "", out});
  // CVODE's first step from hover is far below 0.01 s and each next is at most 10 times longer.
  c.push_back({"simulate: a budget of 2 steps is exhausted", hoverWith({"--max-total-steps", "2"}, out), kRunFailed,
               "step budget of 2 steps exhausted at t = ", "", out});
  // Torques of 1e3 N m on both joints: the motion diverges and CVODE's steps shrink. max_steps
  // counts per output interval, so without a budget of the whole run this took minutes.
  c.push_back({"simulate: a diverging run (1e3 N m) exhausts the default step budget in seconds",
               simulate({"--scenario",
                         file("torque_1e3.json", R"({"time": {"t_end": 5, "dt_out": 0.01}, "initial": {"from": "hover"},
                               "torques": {"T1c3": 1000, "Tc22": 1000, "T233": "hover", "T243": "hover"}})"),
                         "--out", out}),
               kRunFailed, "step budget of 200000 steps exhausted at t = ", "", out});
  // Pitch rotating at 2 rad/s from 1.3 rad, nothing else moving, no loads: it crosses 90 deg at
  // t* = (acos(1e-6) - 1.3) / 2 = 0.135398 s (closed form), which both integrators step across.
  const std::string spin = file("pitch_spin.json", R"({"time": {"t_end": 1, "dt_out": 0.01}, "loads": "none",
      "initial": {"q": {"z": 10, "phi2p": 1.3}, "qd": {"phi2p_dot": 2}}})");
  for (const char* method : {"cvode-bdf", "rk4"})
    c.push_back({std::string("simulate: ") + method + " stops where the pitch crosses 90 deg",
                 simulate({"--scenario", spin, "--integrator", method, "--out", out}), kRunFailed,
                 "gimbal lock of the base at t = 0.13539", "", out});

  // g = 0: no hover trim exists without gravity (said before Newton's method runs).
  const std::string weightless = file("params_weightless.json", R"({"g": 0})");
  c.push_back({"trim: no gravity", {kCli, "trim", "--params", weightless}, kBadInput, "no hover trim exists without gravity"});
  c.push_back({"linearize: no gravity", {kCli, "linearize", "--params", weightless}, kBadInput,
               "no hover trim exists without gravity"});

  // linearize: a singular state, non-finite numbers, unknown state names, bad gains.
  const std::string hover20 = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,-627.79,627.79";
  auto linearize = [&](std::vector<std::string> args) {
    std::vector<std::string> a = {kCli, "linearize"};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  c.push_back({"linearize: gimbal lock", linearize({"--state", "0,0,0,0,1.5707963267948966,0,0,0,0,0,0,0,0,0,0,0,0,0,-627.79,627.79"}),
               kBadInput, "gimbal lock"});
  c.push_back({"linearize: NaN in --state", linearize({"--state", "0,0,nan,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,-627.79,627.79"}),
               kBadInput, "--state: element 2 (z)"});
  c.push_back({"linearize: 19 numbers in --state", linearize({"--state", hover20.substr(2)}), kBadInput, "--state: expected 20"});
  c.push_back({"linearize: Inf torque", linearize({"--torques", "0,inf,0,0"}), kBadInput, "--torques: element 1 (Tc22)"});
  c.push_back({"linearize: unknown state name", linearize({"--remove", "x,psi"}), kBadInput, "--remove: unknown state name 'psi'"});
  c.push_back({"linearize: empty name in --remove", linearize({"--remove", "x,,y"}), kBadInput, "--remove: empty name at position 2"});
  c.push_back({"linearize: trailing comma in --remove", linearize({"--remove", "x,"}), kBadInput, "--remove: empty name at position 2"});
  c.push_back({"linearize: --tilt-servo of length 1", linearize({"--tilt-servo", "2"}), kBadInput, "--tilt-servo: expected 2"});
  c.push_back({"linearize: --format bogus", linearize({"--format", "bogus"}), kBadInput, "--format"});
  c.push_back({"linearize: --trim with --state", linearize({"--trim", "--state", hover20}), kBadInput, "--trim"});
  c.push_back({"linearize: open-loop scenario", linearize({"--scenario", "hover"}), kBadInput, "controller"});

  // JSON nested 100 000 deep (200 kB) in a numeric field, through every subcommand that reads a
  // parameter or scenario file: refused at the documented limit of 64 levels (io::kMaxJsonDepth,
  // docs/cli.md), before anything recurses over the value (a message's description of it).
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string deep_params = file("params_deep.json", "{\"m1\": " + deep + "}");
  const std::string deep_needle = "params_deep.json': parameter 'm1': expected at most 64 levels of nested arrays";
  const std::string csv_ok = file("replay_ok.csv", "t,x,y,z,phi1p,phi2p,phi3p,phi2,phi3,theta3,theta4\n0,0,0,0,0,0,0,0,0,0,0\n");
  const std::string html = dir + "/replay_out.html";
  const std::vector<std::pair<std::string, std::vector<std::string>>> readers = {
      {"trim", {kCli, "trim"}},
      {"stewart", {kCli, "stewart", "--tilt", "0.1,0.2"}},
      {"simulate", hoverWith({}, out)},
      {"linearize", linearize({})},
      {"replay", {kCli, "replay", csv_ok, "--out", html}},
      {"dynamics", dynamics(z10, z10, z4)},
  };
  for (const auto& [name, argv] : readers) {
    std::vector<std::string> a = argv;
    a.insert(a.end(), {"--params", deep_params});
    c.push_back({name + " --params: arrays nested 100 000 deep", a, kBadInput, deep_needle, "", name == "replay" ? html : out});
  }
  const std::string deep_scenario = file("scenario_deep.json", R"({"time": {"t_end": )" + deep + R"(, "dt_out": 0.01}})");
  const std::string deep_scenario_needle = "scenario_deep.json': field 'time.t_end': expected at most 64 levels of nested arrays";
  c.push_back({"simulate --scenario: arrays nested 100 000 deep", simulate({"--scenario", deep_scenario, "--out", out}),
               kBadInput, deep_scenario_needle, "", out});
  c.push_back({"sweep --scenario: arrays nested 100 000 deep",
               {kCli, "sweep", "--quiet", "--scenario", deep_scenario, "--vary", "params.m2=0.25", "--out", out}, kBadInput,
               deep_scenario_needle, "", out});
  c.push_back({"linearize --scenario: arrays nested 100 000 deep",
               linearize({"--scenario", file("cl_deep.json", R"({"controller": {"gains": )" + deep + "}}")}), kBadInput,
               "cl_deep.json': field 'controller.gains': expected at most 64 levels of nested arrays"});
  // sweep has no --params: its parameter file is the scenario's.
  const std::string scenario_deep_params = file("scenario_deep_params.json", "{" + t + R"(, "params": "params_deep.json"})");
  c.push_back({"simulate --scenario: a parameter file of the scenario nested 100 000 deep",
               simulate({"--scenario", scenario_deep_params, "--out", out}), kBadInput, deep_needle, "", out});
  c.push_back({"sweep --scenario: a parameter file of the scenario nested 100 000 deep",
               {kCli, "sweep", "--quiet", "--scenario", scenario_deep_params, "--vary", "params.m2=0.25", "--out", out}, kBadInput,
               deep_needle, "", out});
  std::string deep_objects;
  for (int i = 0; i < 100000; ++i) deep_objects += "{\"a\": ";
  deep_objects += "1" + std::string(100000, '}');
  c.push_back({"trim --params: objects nested 100 000 deep", {kCli, "trim", "--params", file("params_deep_objects.json", deep_objects)},
               kBadInput, "expected at most 64 levels of nested arrays and objects"});

  // Inputs that are not regular files, or larger than the documented limits (64 MiB of JSON,
  // io::kMaxJsonFileBytes; 256 MiB of CSV, io::kMaxCsvFileBytes; docs/cli.md): refused before
  // they are read. The large files are sparse (no disk space).
  const fs::path fifo = scratchDir() / "params_fifo.json";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  auto sparse = [&](const std::string& name, std::uintmax_t size) {
    const std::string p = file(name, "");
    fs::resize_file(p, size);
    return p;
  };
  const std::string big_json = sparse("big.json", (std::uintmax_t{64} << 20) + 1);
  const std::string big_csv = sparse("big.csv", (std::uintmax_t{256} << 20) + 1);
  const std::string too_large_json = "too large (67108865 bytes, the limit is 67108864)";
  c.push_back({"trim --params /dev/zero", {kCli, "trim", "--params", "/dev/zero"}, kBadInput,
               "parameter file '/dev/zero': not a regular file (a character device)"});
  c.push_back({"trim --params: a directory", {kCli, "trim", "--params", dir}, kBadInput, "not a regular file (a directory)"});
  c.push_back({"trim --params: a FIFO", {kCli, "trim", "--params", fifo.string()}, kBadInput, "params_fifo.json': not a regular file (a FIFO)"});
  c.push_back({"trim --params: over 64 MiB", {kCli, "trim", "--params", big_json}, kBadInput, "big.json': " + too_large_json});
  c.push_back({"simulate --scenario /dev/zero", simulate({"--scenario", "/dev/zero", "--out", out}), kBadInput,
               "--scenario: scenario file '/dev/zero': not a regular file (a character device)", "", out});
  c.push_back({"simulate --scenario: a directory (named)", simulate({"--scenario", dir + "/", "--out", out}), kBadInput,
               "not a regular file (a directory)", "", out});
  c.push_back({"simulate --scenario: over 64 MiB", simulate({"--scenario", big_json, "--out", out}), kBadInput,
               "--scenario: scenario file '" + big_json + "': " + too_large_json, "", out});
  c.push_back({"sweep --scenario /dev/zero", {kCli, "sweep", "--quiet", "--scenario", "/dev/zero", "--vary", "params.m2=0.25", "--out", out},
               kBadInput, "--scenario: scenario file '/dev/zero': not a regular file (a character device)", "", out});
  c.push_back({"simulate --set into a scenario whose parameter file is /dev/zero",
               simulate({"--scenario", file("scenario_params_zero.json", "{" + t + R"(, "params": "/dev/zero"})"), "--set", "params.m1=0.6",
                         "--out", out}),
               kBadInput, "parameter file '/dev/zero': not a regular file (a character device)", "", out});
  c.push_back({"replay /dev/zero", {kCli, "replay", "/dev/zero", "--out", html}, kBadInput,
               "replay: CSV '/dev/zero': not a regular file (a character device)", "", html});
  c.push_back({"replay: a directory", {kCli, "replay", dir, "--out", html}, kBadInput, "not a regular file (a directory)", "", html});
  c.push_back({"replay: a CSV over 256 MiB", {kCli, "replay", big_csv, "--out", html}, kBadInput,
               "big.csv': too large (268435457 bytes, the limit is 268435456)", "", html});

  // sweep-report (scripts/sweep_report.py): every check before anything is drawn; a missing
  // --out-dir stays missing, an existing one keeps its report.md. Needs /usr/bin/python3 with numpy.
  if (std::system("/usr/bin/python3 -c 'import numpy, scipy' > /dev/null 2>&1") == 0) {
    const std::string sweep = "# acuav-sweep/1 runs=3 scenario=hover digest=fnv1a64:0 t_end=scenario vary=params.m1=1:1:3\n"
                              "run,params.m1,status,reason,z_max,pass:z_max\n0,1,ok,,0.1,true\n1,2,ok,,0.2,true\n2,3,ok,,0.3,false\n";
    const std::string good = file("report_sweep.csv", sweep), rep = dir + "/report_out";
    auto report = [&](const std::string& csv, const std::string& out_dir) {
      return std::vector<std::string>{kCli, "sweep-report", csv, "--out-dir", out_dir};
    };
    c.push_back({"sweep-report: run number 'x1'", report(file("report_run.csv", sweep.substr(0, sweep.find("1,2,ok")) + "x1,2,ok,,0.2,true\n"), rep),
                 kBadInput, "line 4: column 'run' holds 'x1', not a run number", "", rep});
    c.push_back({"sweep-report: byte 0xff", report(file("report_utf8.csv", sweep + "\xff\n"), rep), kBadInput,
                 "line 6, column 1: byte 0xff is not UTF-8", "", rep});
    const fs::path has_json_dir = scratchDir() / "report_json_dir";
    fs::create_directories(has_json_dir / "report.json");
    const std::string prev_md = writeFile(has_json_dir / "report.md", kPrevious);
    c.push_back({"sweep-report: report.json is a folder", report(good, has_json_dir.string()), kBadInput,
                 "report.json' is a folder", "", (has_json_dir / "pass_rates.png").string(), prev_md});
    const std::string a_file = file("report_a_file", kPrevious);
    c.push_back({"sweep-report: --out-dir under a regular file", report(good, a_file + "/rep"), kBadInput,
                 "report_a_file' is not a folder", "", "", a_file});
  }
  return c;
}

std::vector<CliCase> closedLoopCases() {
  const std::string dir = scratchDir().string();
  const std::string out = dir + "/cl_out";
  std::vector<CliCase> c;
  const std::string t = R"("time": {"t_end": 0.05, "dt_out": 0.01}, "initial": {"from": "hover"})";
  auto cl = [&](const std::string& ctrl, const std::string& extra = "") {
    return "{" + t + extra + R"(, "controller": {)" + ctrl + "}}";
  };
  const std::vector<std::tuple<std::string, std::string, std::string>> files = {
      {"malformed", cl("\"type\": ,"), "malformed JSON at byte"},
      {"truncated", cl("").substr(0, 30), "malformed JSON at byte"},
      {"empty", "", "empty"},
      {"binary", std::string("\x1f\x8b\x08\x00", 4), "binary"},
      {"duplicate key in the gains", cl(R"("gains": {"yaw": {"kd": 1, "kd": 2}})"), "field 'controller.gains.yaw.kd': duplicate key"},
      {"duplicate controller", "{" + t + R"(, "controller": {}, "controller": {}})", "field 'controller': duplicate key"},
      {"wrong type", cl(R"("acceleration_feedforward": 1)"), "field 'controller.acceleration_feedforward'"},
      {"unknown key", cl(R"("gain": {})"), "did you mean 'gains'"},
      {"unknown target metric", cl(R"("targets": {"zrms": 1})"), "field 'controller.targets.zrms'"},
      {"zero mass", cl("", R"(, "params": {"m4": 0})"), "parameter 'm4'"},
      {"overflow", cl(R"("gains": {"altitude": {"ki": -1e999}})"), "field 'controller.gains.altitude.ki'"},
      {"no controller", "{" + t + "}", "field 'controller'"},
      {"gimbal lock", R"({"time": {"t_end": 0.05, "dt_out": 0.01}, "initial": {"q": {"phi2p": 1.5707963267948966}}, "controller": {}})",
       "gimbal lock"},
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    const auto& [name, text, needle] = files[i];
    const std::string p = file("cl_" + std::to_string(i) + ".json", text);
    c.push_back({"closed_loop: " + name, {kClosedLoop, p, "--out", out}, kBadInput, needle, "", out});
  }
  const std::string good = file("cl_good.json", cl(R"("reference": {"z": [{"t0": 0, "t1": 0.05, "to": 0.01}]})"));
  c.push_back({"closed_loop: missing file", {kClosedLoop, dir + "/none.json", "--out", out}, kBadInput, "cannot open", "", out});
  c.push_back({"closed_loop: --integrator bogus", {kClosedLoop, good, "--integrator", "bogus", "--out", out}, kBadInput,
               "--integrator", "", out});
  c.push_back({"closed_loop: --mass-scale 0", {kClosedLoop, good, "--mass-scale", "0", "--out", out}, kBadInput, "--mass-scale", "", out});
  c.push_back({"closed_loop: --rk4-step nan", {kClosedLoop, good, "--rk4-step", "nan", "--out", out}, kBadInput, "--rk4-step", "", out});
  c.push_back({"closed_loop: --out under /proc", {kClosedLoop, good, "--out", "/proc/acuav_cl"}, kBadInput, "/proc/acuav_cl"});
  const std::string a_file = file("cl_not_a_dir", kPrevious);
  c.push_back({"closed_loop: --out is a file", {kClosedLoop, good, "--out", a_file}, kBadInput, "cl_not_a_dir", "", "", a_file});
  // A failed run: exit 1, the previous trajectory.csv intact.
  const std::string fail = file("cl_fail.json", "{" + t + R"(, "integrator": {"max_steps": 1}, "controller": {}})");
  const fs::path prev_dir = scratchDir() / "cl_prev";
  fs::create_directories(prev_dir);
  const std::string prev = writeFile(prev_dir / "trajectory.csv", kPrevious);
  c.push_back({"closed_loop: CVODE gives up, previous output intact", {kClosedLoop, fail, "--out", prev_dir.string()},
               kExampleRunFailed, "CV_TOO_MUCH_WORK", "", "", prev});
  return c;
}

}  // namespace

TEST_CASE("Bad-input battery, CLI acuav: exit 2 and one line, no crash, hang, NaN or output",
          "[cli][errors][battery]") {
  if (!acuav::test::haveProgram(kCli, "the acuav CLI")) return;
  const std::vector<CliCase> cases = acuavCases();
  CHECK(acuav::test::checkTable(cases, "bad-input battery (CLI acuav)", check) == cases.size());
}

TEST_CASE("Bad-input battery, CLI closed_loop: exit 2 and one line, previous output intact",
          "[cli][errors][battery][control]") {
  if (!acuav::test::haveProgram(kClosedLoop, "examples/closed_loop")) return;
  const std::vector<CliCase> cases = closedLoopCases();
  CHECK(acuav::test::checkTable(cases, "bad-input battery (CLI closed_loop)", check) == cases.size());
}
