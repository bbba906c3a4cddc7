// The `acuav` command-line program (src/cli), run as a child process through the shell.
//
// References: the C++ API (acuav::forwardDynamics, acuav::hoverTrim) for the same input; the
// 17-significant-digit output must read back to the same doubles (to 1e-15 relative). The exit
// codes and the one-line error messages are the contract of docs/cli.md. The hover figures are
// Eqs. (6.1)-(6.2) of the thesis and docs/model.md, "Reference figures".
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "acuav/io/params_json.hpp"

namespace {

constexpr double kRoundTripRelTol = 1e-15;  // 17 digits read back; relative to max(|a|,|b|, |v|_inf)
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

const std::string kCli = ACUAV_CLI_PATH;

/// A per-process scratch directory, removed with its content when the test program exits.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir()
      : path(std::filesystem::temp_directory_path() /
             ("acuav_test_cli_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::filesystem::path tempDir() {
  static const ScratchDir dir;
  return dir.path;
}

std::string writeTemp(const std::string& name, const std::string& content) {
  const auto p = tempDir() / name;
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

struct Run {
  int code = -1;
  std::string out, err;
};

/// Runs `acuav <args> < stdin_file > out 2> err` through the shell.
Run runCli(const std::string& args, const std::string& stdin_text = "") {
  static int counter = 0;
  const std::string tag = std::to_string(counter++);
  const std::string in = writeTemp("in" + tag, stdin_text);
  const auto out = tempDir() / ("out" + tag), err = tempDir() / ("err" + tag);
  const std::string cmd = "'" + kCli + "' " + args + " <'" + in + "' >'" + out.string() + "' 2>'" +
                          err.string() + "'";
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  std::error_code ec;
  std::filesystem::remove(in, ec);
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return r;
}

// Fails (never skips) when the CLI is not built, so that CI cannot pass without these tests.
bool cliAvailable() {
  if (kCli.empty()) FAIL("ACUAV_CLI_PATH is empty (the CLI is not built): build the target acuav_cli");
  return true;
}

std::size_t countLines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

bool hasNan(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s.find("nan") != std::string::npos || s.find("inf") != std::string::npos;
}

std::string csv(const Eigen::VectorXd& v) {
  std::string s;
  char buf[40];
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    s += (i ? "," : "") + std::string(buf);
  }
  return s;
}

std::string spaced(const Eigen::VectorXd& v) {
  std::string s = csv(v);
  std::replace(s.begin(), s.end(), ',', ' ');
  return s;
}

/// |a - b| <= tol * max(|a|, |b|, scale): relative, with the vector's size as the floor.
void checkClose(const std::vector<double>& got, const Eigen::VectorXd& want) {
  REQUIRE(got.size() == static_cast<std::size_t>(want.size()));
  const double scale = want.cwiseAbs().maxCoeff();
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("element " << i << ": CLI " << got[i] << " vs API " << want[i]);
    CHECK(std::abs(got[i] - want[i]) <=
          kRoundTripRelTol * std::max({std::abs(got[i]), std::abs(want[i]), scale}));
  }
}

struct State {
  acuav::VecQ<double> q, qd;
  acuav::VecTau<double> tau;
};

std::vector<State> someStates() {
  std::mt19937 gen(20240611);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<State> states;
  // Hover-like state at the origin.
  State hover;
  hover.q.setZero();
  hover.qd.setZero();
  hover.qd[acuav::kTheta3] = -627.79;
  hover.qd[acuav::kTheta4] = 627.79;
  hover.tau << 0.01, -0.02, -0.61, 0.61;
  states.push_back(hover);
  for (int k = 0; k < 4; ++k) {
    State s;
    for (int i = 0; i < acuav::kNq; ++i) s.q[i] = u(gen), s.qd[i] = 2 * u(gen);
    s.qd[acuav::kTheta3] = -600 + 100 * u(gen);
    s.qd[acuav::kTheta4] = 600 + 100 * u(gen);
    for (int i = 0; i < acuav::kNQ; ++i) s.tau[i] = 0.5 * u(gen);
    states.push_back(s);
  }
  return states;
}

std::string dynamicsArgs(const State& s) {
  return "dynamics --q " + csv(s.q) + " --qd " + csv(s.qd) + " --torques " + csv(s.tau);
}

/// The numbers of one whitespace-separated line.
std::vector<double> numbersOf(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) v.push_back(std::strtod(tok.c_str(), nullptr));
  return v;
}

}  // namespace

TEST_CASE("CLI dynamics prints {qdd[10], R[20]} equal to acuav::forwardDynamics (17 digits)",
          "[cli]") {
  if (!cliAvailable()) return;
  const acuav::Model model;
  for (const bool no_aero : {false, true}) {
    const acuav::LoadOptions opts = no_aero ? acuav::LoadOptions::none() : acuav::LoadOptions();
    for (const State& s : someStates()) {
      const Run r = runCli(dynamicsArgs(s) + (no_aero ? " --no-aero" : ""));
      INFO("stderr: " << r.err);
      REQUIRE(r.code == kExitOk);
      CHECK(r.err.empty());
      CHECK_FALSE(hasNan(r.out));
      CHECK(countLines(r.out) == 1);
      const nlohmann::json j = nlohmann::json::parse(r.out);
      REQUIRE(j.is_object());
      CHECK(j.size() == 2);
      REQUIRE(j.at("qdd").is_array());
      REQUIRE(j.at("R").is_array());
      CHECK(j["qdd"].size() == 10);
      CHECK(j["R"].size() == 20);
      const auto api = acuav::test::forwardDynamicsAt(model.withLoads(opts), s.q, s.qd, s.tau);
      checkClose(j["qdd"].get<std::vector<double>>(), api.qdd);
      checkClose(j["R"].get<std::vector<double>>(), api.R);
    }
  }
}

TEST_CASE("CLI dynamics: each finer load flag matches the same LoadOptions in the API", "[cli]") {
  if (!cliAvailable()) return;
  const acuav::Model model;
  const State s = someStates()[1];
  struct Flag {
    const char* name;
    bool acuav::LoadOptions::*field;
  };
  const Flag flags[] = {{"--no-lift", &acuav::LoadOptions::lift},
                        {"--no-drag-moment", &acuav::LoadOptions::drag_moment},
                        {"--no-downwash", &acuav::LoadOptions::downwash},
                        {"--no-damping", &acuav::LoadOptions::damping},
                        {"--no-translational-drag", &acuav::LoadOptions::translational_drag}};
  for (const auto& f : flags) {
    INFO(f.name);
    acuav::LoadOptions opts;
    opts.*f.field = false;
    const Run r = runCli(dynamicsArgs(s) + " " + f.name);
    REQUIRE(r.code == kExitOk);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const auto api = acuav::test::forwardDynamicsAt(model.withLoads(opts), s.q, s.qd, s.tau);
    checkClose(j["qdd"].get<std::vector<double>>(), api.qdd);
    checkClose(j["R"].get<std::vector<double>>(), api.R);
  }
}

TEST_CASE("CLI dynamics --batch writes one line of 30 numbers per input line, equal to the API",
          "[cli]") {
  if (!cliAvailable()) return;
  const acuav::Model model;
  const auto states = someStates();
  std::string input = "# q[10] qd[10] torques[4]\n";
  for (std::size_t k = 0; k < states.size(); ++k) {
    input += spaced(states[k].q) + "  " + spaced(states[k].qd) + "\t" + spaced(states[k].tau);
    input += (k == 2 ? "\r\n\n   \n" : "\n");  // CRLF and blank lines are tolerated
  }
  const Run r = runCli("dynamics --batch", input);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == kExitOk);
  CHECK(r.err.empty());
  CHECK_FALSE(hasNan(r.out));
  REQUIRE(countLines(r.out) == states.size());
  std::istringstream lines(r.out);
  std::string line;
  for (const State& s : states) {
    std::getline(lines, line);
    const std::vector<double> v = numbersOf(line);
    REQUIRE(v.size() == 30);
    const auto api = acuav::test::forwardDynamicsAt(model, s.q, s.qd, s.tau);
    checkClose(std::vector<double>(v.begin(), v.begin() + 10), api.qdd);
    checkClose(std::vector<double>(v.begin() + 10, v.end()), api.R);
  }

  SECTION("empty input gives empty output and exit 0") {
    const Run e = runCli("dynamics --batch", "");
    CHECK(e.code == kExitOk);
    CHECK(e.out.empty());
  }
}

TEST_CASE("CLI trim prints {omega3, omega4, T233, T243} equal to acuav::hoverTrim, "
          "Eqs. (6.1)-(6.2)",
          "[cli]") {
  if (!cliAvailable()) return;
  const Run r = runCli("trim");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == kExitOk);
  CHECK(r.err.empty());
  CHECK_FALSE(hasNan(r.out));
  const nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.is_object());
  CHECK(j.size() == 4);
  const auto t = acuav::hoverTrim(acuav::Model());
  const Eigen::Vector4d api(t.omega3, t.omega4, t.T233, t.T243);
  checkClose({j.at("omega3").get<double>(), j.at("omega4").get<double>(),
              j.at("T233").get<double>(), j.at("T243").get<double>()},
             api);
  // Eqs. (6.1)-(6.2) to the thesis' rounding: lower rotor negative.
  CHECK(j["omega3"].get<double>() == Approx(-627.8005).margin(0.05));
  CHECK(j["omega4"].get<double>() == Approx(627.8005).margin(0.05));
  CHECK(j["T233"].get<double>() == Approx(-0.6101).margin(1e-4));
  CHECK(j["T243"].get<double>() == Approx(0.6101).margin(1e-4));

  SECTION("--params overrides reach the trim") {
    const std::string p = writeTemp("heavy.json", R"({"m1": 0.7})");
    const Run h = runCli("trim --params '" + p + "'");
    REQUIRE(h.code == kExitOk);
    const acuav::Model heavy = acuav::io::loadModel(p);
    const auto th = acuav::hoverTrim(heavy);
    const nlohmann::json jh = nlohmann::json::parse(h.out);
    checkClose({jh["omega3"].get<double>(), jh["omega4"].get<double>(), jh["T233"].get<double>(),
                jh["T243"].get<double>()},
               Eigen::Vector4d(th.omega3, th.omega4, th.T233, th.T243));
    CHECK(jh["omega4"].get<double>() > j["omega4"].get<double>());
  }
}

TEST_CASE("CLI --params: overrides reach the dynamics, warnings go to stderr as one line each",
          "[cli]") {
  if (!cliAvailable()) return;
  const State s = someStates()[2];
  SECTION("override") {
    const std::string p = writeTemp("override.json", R"({"m1": 0.6, "J31": 1.71e-5, "J32": 1.71e-5,
                                                        "J41": 1.71e-5, "J42": 1.71e-5})");
    const Run r = runCli(dynamicsArgs(s) + " --params " + p);
    REQUIRE(r.code == kExitOk);
    CHECK(r.err.empty());  // consistent rotor inertia: no warning
    const acuav::Model m = acuav::io::loadModel(p);
    const auto api = acuav::test::forwardDynamicsAt(m, s.q, s.qd, s.tau);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    checkClose(j["qdd"].get<std::vector<double>>(), api.qdd);
  }
  SECTION("Table 6.1 rotor inertia in a file: triangle-inequality warnings, exit 0") {
    const std::string p = writeTemp("thesis.json", acuav::io::toJson(acuav::Model()).dump(2));
    const Run r = runCli(dynamicsArgs(s) + " --params " + p);
    REQUIRE(r.code == kExitOk);
    CHECK(countLines(r.err) == 2);  // B3 and B4
    CHECK_THAT(r.err, Catch::StartsWith("acuav: warning: "));
    CHECK_THAT(r.err, Catch::Contains("triangle inequality"));
    CHECK(nlohmann::json::parse(r.out).size() == 2);
  }
}

TEST_CASE("CLI bad input: exit 2, one line on stderr naming the problem, nothing on stdout",
          "[cli][errors]") {
  if (!cliAvailable()) return;
  const std::string z10 = "0,0,0,0,0,0,0,0,0,0", z4 = "0,0,0,0";
  const std::string ok = " --q " + z10 + " --qd " + z10 + " --torques " + z4;
  const std::string malformed = writeTemp("malformed.json", "{\"m1\": 0.5,");
  const std::string unknown = writeTemp("unknown.json", R"({"omega_swich": 1000})");
  const std::string typed = writeTemp("typed.json", R"({"m1": "heavy"})");
  const std::string dup = writeTemp("dup.json", R"({"m1": 0.5, "m1": 0.6})");
  const std::string negative = writeTemp("negative.json", R"({"m2": -0.1})");
  const std::string huge = writeTemp("huge.json", R"({"h0": 1e999})");
  const std::string empty = writeTemp("empty.json", "");
  const std::string binary = writeTemp("binary.json", std::string("\x00\x01\x02\x03", 4));
  const std::string pitch = "0,0,0,0,1.5707963267948966,0,0,0,0,0";
  const std::string pitch_neg = "0,0,0,0,-1.5707963267948966,0,0,0,0,0";

  struct Case {
    std::string args, stdin_text, expect;
  };
  const std::vector<Case> cases = {
      {"dynamics --q 0,0,0,0,0,0,0,0,0 --qd " + z10 + " --torques " + z4, "",
       "--q: expected 10 comma-separated numbers, got 9"},
      {"dynamics --q " + z10 + " --qd " + z10 + ",0 --torques " + z4, "",
       "--qd: expected 10 comma-separated numbers, got 11"},
      {"dynamics --q " + z10 + " --qd " + z10 + " --torques 0,0,0", "",
       "--torques: expected 4 comma-separated numbers, got 3"},
      {"dynamics --q 0,0,nan,0,0,0,0,0,0,0 --qd " + z10 + " --torques " + z4, "", "--q"},
      {"dynamics --q " + z10 + " --qd 0,0,0,0,0,0,0,0,inf,0 --torques " + z4, "", "--qd"},
      {"dynamics --q " + z10 + " --qd " + z10 + " --torques 0,0,-inf,0", "", "--torques"},
      {"dynamics --q " + z10 + " --qd " + z10 + " --torques 0,0,1e999,0", "", "finite"},
      {"dynamics --q " + z10 + " --qd " + z10 + " --torques 0,x,0,0", "", "'x'"},
      {"dynamics --q " + z10 + " --qd " + z10 + " --torques 0,,0,0", "", "empty"},
      {"dynamics --q " + z10 + " --qd " + z10, "", "--torques"},
      {"dynamics" + ok + " --frobnicate", "", "--frobnicate"},
      {"dynamics" + ok + " --params /nonexistent/p.json", "", "/nonexistent/p.json"},
      {"dynamics" + ok + " --params ''", "", "--params: expected a file name"},
      {"dynamics" + ok + " --params " + tempDir().string(), "", "directory"},
      {"dynamics" + ok + " --q " + z10, "", "--q"},  // given twice
      {"dynamics" + ok + " --params " + malformed, "", "malformed JSON at byte"},
      {"dynamics" + ok + " --params " + unknown, "", "did you mean 'omega_switch'"},
      {"dynamics" + ok + " --params " + typed, "", "parameter 'm1': expected a number"},
      {"dynamics" + ok + " --params " + dup, "", "duplicate"},
      {"dynamics" + ok + " --params " + negative, "", "parameter 'm2'"},
      {"dynamics" + ok + " --params " + huge, "", "parameter 'h0'"},
      {"dynamics" + ok + " --params " + empty, "", "empty"},
      {"dynamics" + ok + " --params " + binary, "", "binary"},
      {"dynamics --q " + pitch + " --qd " + z10 + " --torques " + z4, "", "singular"},
      {"dynamics --q " + pitch_neg + " --qd " + z10 + " --torques " + z4, "", "singular"},
      {"dynamics --batch --q " + z10, "", "--batch"},
      {"trim --params " + unknown, "", "omega_swich"},
      {"trim --no-aero", "", "lift"},
      {"trim --bogus", "", "--bogus"},
      {"nosuchcommand", "", "subcommand"},  // CLI11: "A subcommand is required"
  };
  for (const Case& c : cases) {
    INFO("acuav " << c.args);
    const Run r = runCli(c.args, c.stdin_text);
    INFO("stderr: " << r.err);
    CHECK(r.code == kExitBadInput);
    CHECK(countLines(r.err) == 1);
    CHECK_THAT(r.err, Catch::StartsWith("acuav: "));
    CHECK_THAT(r.err, Catch::Contains(c.expect));
    CHECK(r.out.empty());
  }
}

TEST_CASE("CLI dynamics --batch: a bad line exits 2 naming the line, NaN never reaches stdout",
          "[cli][errors]") {
  if (!cliAvailable()) return;
  const State s = someStates()[0];
  const std::string good = spaced(s.q) + " " + spaced(s.qd) + " " + spaced(s.tau) + "\n";
  const std::string zeros23 = "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0";
  struct Case {
    std::string input, expect;
  };
  const std::vector<Case> cases = {
      {good + "\n" + zeros23 + "\n", "line 3: expected 24 whitespace-separated numbers"},
      {good + zeros23 + " 0 0\n", "line 2: expected 24"},
      {good + good + zeros23 + " nan\n", "line 3"},
      {good + "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 inf 0 0 0 0 0\n", "line 2"},
      {good + zeros23 + " abc\n", "line 2"},
      {"0 0 0 0 1.5707963267948966 " + zeros23.substr(0, 37) + "\n", "line 1: singular"},
      {good + "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n", "line 2"}};
  for (const Case& c : cases) {
    INFO(c.input);
    const Run r = runCli("dynamics --batch", c.input);
    INFO("stderr: " << r.err);
    CHECK(r.code == kExitBadInput);
    CHECK(countLines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains(c.expect));
    CHECK_FALSE(hasNan(r.out));
    // The lines before the bad one are written, each complete.
    std::istringstream lines(r.out);
    std::string line;
    while (std::getline(lines, line)) CHECK(numbersOf(line).size() == 30);
  }
}

TEST_CASE("CLI --help of every subcommand describes units, the order of q and the torques",
          "[cli]") {
  if (!cliAvailable()) return;
  const Run d = runCli("dynamics --help");
  CHECK(d.code == kExitOk);
  for (const char* s : {"radians", "SI", "x y z phi1' phi2' phi3' phi2 phi3 theta3 theta4",
                        "T1c3 Tc22 T233 T243", "--batch", "--no-aero", "--no-lift",
                        "--no-drag-moment", "--no-downwash", "--no-damping",
                        "--no-translational-drag", "--params", "17 significant digits"}) {
    INFO(s);
    CHECK_THAT(d.out, Catch::Contains(s));
  }
  const Run t = runCli("trim --help");
  CHECK(t.code == kExitOk);
  for (const char* s : {"omega3", "T243", "rad/s", "--params", "radians"}) {
    INFO(s);
    CHECK_THAT(t.out, Catch::Contains(s));
  }
  const Run top = runCli("--help");
  CHECK(top.code == kExitOk);
  CHECK_THAT(top.out, Catch::Contains("dynamics") && Catch::Contains("trim"));
}

// docs/cli.md, "Output files": every output creates its missing folders (mkdir -p); an output
// that names an input is refused (exit 2) and the input keeps every byte.
TEST_CASE("CLI outputs: missing folders are created, an output never replaces an input", "[cli][files]") {
  if (!cliAvailable()) return;
  const std::filesystem::path dir = tempDir() / "files";
  const std::string hover = " --scenario hover --t-end 0.02 --dt-out 0.01 --quiet";
  const std::filesystem::path traj = dir / "a" / "b" / "traj.csv";
  Run r = runCli("simulate" + hover + " --out '" + traj.string() + "'");
  CHECK(r.code == kExitOk);
  CHECK(countLines(readFile(traj)) == 4);  // the header and t = 0, 0.01, 0.02
  const std::filesystem::path metrics = dir / "c" / "m.json", cl_traj = dir / "d" / "cl.csv";
  r = runCli("simulate --scenario altitude-yaw --t-end 0.02 --quiet --metrics '" + metrics.string() + "' --out '" +
             cl_traj.string() + "'");
  CHECK(r.code == kExitOk);
  CHECK(nlohmann::json::parse(readFile(metrics)).is_object());
  CHECK(std::filesystem::is_regular_file(cl_traj));
  const std::filesystem::path swept = dir / "e" / "sweep.csv";
  r = runCli("sweep --scenario hover --t-end 0.01 --vary integrator.rtol=1e-8 --quiet --out '" + swept.string() + "'");
  CHECK(r.code == kExitOk);
  CHECK(readFile(swept).rfind("# acuav-sweep/1 runs=1 ", 0) == 0);
  const std::filesystem::path merged = dir / "f" / "merged.csv";
  r = runCli("sweep-merge --out '" + merged.string() + "' '" + swept.string() + "'");
  CHECK(r.code == kExitOk);
  CHECK(readFile(merged) == readFile(swept));  // one shard 1/1: the same bytes

  const std::string scenario = writeTemp("own_scenario.json", "{\"time\": {\"t_end\": 0.02, \"dt_out\": 0.01}}\n");
  const std::string before = readFile(scenario);
  for (const std::string& cmd : {"simulate --scenario '" + scenario + "' --out '" + scenario + "'",
                                 "sweep --scenario '" + scenario + "' --vary time.t_end=0.01 --out '" + scenario + "'"}) {
    r = runCli(cmd);
    INFO(cmd << "\n" << r.err);
    CHECK(r.code == kExitBadInput);
    CHECK(countLines(r.err) == 1);
    CHECK(readFile(scenario) == before);
  }
}

// The --help of simulate and sweep: "--quiet: print nothing but warnings and errors". The data
// asked for on stdout (--metrics -) is still written, and is the whole of stdout.
TEST_CASE("CLI --quiet: simulate (open and closed loop) and sweep print nothing", "[cli]") {
  if (!cliAvailable()) return;
  const std::string out = " --out '" + (tempDir() / "quiet.csv").string() + "'";
  for (const std::string& cmd :
       {"simulate --quiet --scenario hover --t-end 0.02" + out, "simulate --quiet --scenario altitude-yaw --t-end 0.02" + out,
        "sweep --quiet --scenario hover --t-end 0.01 --vary integrator.rtol=1e-8" + out}) {
    const Run r = runCli(cmd);
    INFO(cmd);
    CHECK(r.code == kExitOk);
    CHECK(r.out == "");
    CHECK(r.err == "");
  }
  const Run m = runCli("simulate --quiet --scenario altitude-yaw --t-end 0.02 --metrics -" + out);
  CHECK(m.code == kExitOk);
  CHECK(m.err == "");
  CHECK(nlohmann::json::parse(m.out).is_object());
}

// docs/scenarios.md: a NAME may be written with '-' or '_' (open-loop = open_loop.json); the
// messages list the names as the docs and --help write them, with '-'.
TEST_CASE("CLI scenario names: both spellings load, an unknown NAME lists the documented spelling", "[cli]") {
  if (!cliAvailable()) return;
  std::string csv[2];
  const char* names[2] = {"open-loop", "open_loop"};
  for (int k = 0; k < 2; ++k) {
    const std::filesystem::path p = tempDir() / ("names_" + std::to_string(k) + ".csv");
    const Run r = runCli(std::string("simulate --quiet --scenario ") + names[k] + " --t-end 0.02 --out '" + p.string() + "'");
    CHECK(r.code == kExitOk);
    csv[k] = readFile(p);
  }
  CHECK(!csv[0].empty());
  CHECK(csv[0] == csv[1]);
  const Run bad = runCli("simulate --scenario no-such-name --out '" + (tempDir() / "names.csv").string() + "'");
  CHECK(bad.code == kExitBadInput);
  CHECK_THAT(bad.err, Catch::Contains(" open-loop") && Catch::Contains(" altitude-yaw"));
  CHECK(bad.err.find("open_loop") == std::string::npos);
  CHECK(bad.err.find("altitude_yaw") == std::string::npos);
}
