// `acuav simulate` end to end: the CSV it writes (header, rows, precision), the temporary
// file, and exit status 2 with one line for every bad input. Fails when the CLI is not built.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "acuav/io/trajectory_csv.hpp"
#include "acuav/model.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
const std::string kHeader =
    "t,x,y,z,phi1p,phi2p,phi3p,phi2,phi3,theta3,theta4,x_dot,y_dot,z_dot,phi1p_dot,phi2p_dot,"
    "phi3p_dot,phi2_dot,phi3_dot,theta3_dot,theta4_dot,T1c3,Tc22,T233,T243";

struct Run {
  int status = -1;
  std::string err;
};

// Fails (never skips) when the CLI is not built, so that CI cannot pass without these tests.
bool haveCli() {
  const std::string cli = ACUAV_CLI_PATH;
  if (cli.empty() || !fs::exists(cli))
    FAIL("acuav CLI not built (ACUAV_CLI_PATH = '" << cli << "'): build the target acuav_cli");
  return true;
}

/// One directory per process: ctest -j runs the test cases of this file in parallel.
fs::path workDir() {
  static const struct Dir {
    fs::path path = fs::temp_directory_path() / ("acuav_test_sim_cli." + std::to_string(::getpid()));
    Dir() { fs::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } dir;
  return dir.path;
}

/// Runs `acuav simulate ARGS`, stderr captured.
Run simulate(const std::string& args) {
  const fs::path err = workDir() / "stderr.txt";
  const std::string cmd = std::string("'") + ACUAV_CLI_PATH + "' simulate " + args + " 2> '" + err.string() + "'";
  Run r;
  const int rc = std::system(cmd.c_str());
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream f(err);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  return r;
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}
}  // namespace

TEST_CASE("acuav simulate --scenario hover writes the CSV of docs/scenarios.md and renames its temporary file", "[sim][cli]") {
  if (!haveCli()) return;
  const fs::path out = workDir() / "hover.csv";
  fs::remove(out);
  const Run r = simulate("--scenario hover --t-end 1 --dt-out 0.1 --out '" + out.string() + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.err, Contains("steps") && Contains("rhs evals") && Contains("wall"));
  const acuav::io::CsvTable t = acuav::io::readCsv(out.string());
  std::string joined;
  for (std::size_t i = 0; i < t.header.size(); ++i) joined += (i ? "," : "") + t.header[i];
  CHECK(joined == kHeader);
  REQUIRE(t.rows.size() == 11);
  CHECK(t.rows.back()[0] == 1.0);
  CHECK(t.rows[0][20] == Approx(627.79).epsilon(1e-4));  // theta4_dot at the trim
  for (const auto& e : fs::directory_iterator(workDir()))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);

  // Full precision: 17 significant digits in the file.
  std::ifstream f(out);
  std::string header, row0;
  std::getline(f, header);
  std::getline(f, row0);
  // theta4_dot at the trim: the root of 2 (pF2 w^2 + pF1 w) = m g (Eq. 3.48, two rotors carry
  // the weight; Table 6.1), 627.7892708527... rad/s, written with 17 significant digits.
  const acuav::Model m;
  const double w = (-m.pF1() + std::sqrt(m.pF1() * m.pF1() + 2 * m.pF2() * m.totalMass() * m.g())) / (2 * m.pF2());
  std::size_t pos = 0;
  for (int i = 0; i < 20; ++i) pos = row0.find(',', pos) + 1;  // column 20: theta4_dot
  const std::string field = row0.substr(pos, row0.find(',', pos) - pos);
  INFO("theta4_dot field '" << field << "', closed form " << w);
  CHECK(field.size() >= 17);  // 17 significant digits and the point
  CHECK(std::abs(std::stod(field) - w) <= 1e-9 * w);

  // --reactions appends the twenty R.
  const Run rr = simulate("--scenario hover --t-end 0.1 --dt-out 0.1 --reactions --rtol 1e-9 --atol 1e-11 --out '" + out.string() + "'");
  REQUIRE(rr.status == 0);
  const acuav::io::CsvTable tr = acuav::io::readCsv(out.string());
  REQUIRE(tr.header.size() == 45);
  CHECK(tr.header[25] == "F1c1");
  CHECK(tr.header[44] == "M242");
}

TEST_CASE("acuav simulate: rk4, cvode-adams and a scenario FILE run, the open-loop scenario moves every state",
          "[sim][cli]") {
  if (!haveCli()) return;
  const fs::path out = workDir() / "ol.csv";
  const std::string file = std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/open_loop.json";
  for (const char* integ : {"rk4", "cvode-adams", "cvode-bdf"}) {
    const Run r = simulate("--scenario '" + file + "' --integrator " + integ + " --out '" + out.string() + "'");
    INFO(integ << ": " << r.err);
    REQUIRE(r.status == 0);
    const acuav::io::CsvTable t = acuav::io::readCsv(out.string());
    REQUIRE(t.rows.size() == 501);
    for (std::size_t c = 1; c <= 20; ++c) {
      if (c == 9 || c == 10) continue;  // the rotor angles move anyway
      INFO("column " << t.header[c]);
      CHECK(t.rows.back()[c] != t.rows.front()[c]);
    }
  }
}

TEST_CASE("acuav simulate: --jacobian takes the names of the scenario file and their short forms, "
          "difference-quotient = dq and scaled-difference-quotient = scaled-dq bit for bit (identity)",
          "[sim][cli]") {
  if (!haveCli()) return;
  auto csvOf = [](const std::string& jacobian) {
    const fs::path out = workDir() / ("jac_" + jacobian + ".csv");
    const Run r = simulate("--scenario open-loop --t-end 0.5 --jacobian " + jacobian + " --out '" + out.string() + "'");
    INFO(jacobian << ": " << r.err);
    REQUIRE(r.status == 0);
    std::ifstream in(out);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string dq = csvOf("dq"), scaled = csvOf("scaled-dq");
  CHECK(!dq.empty());
  CHECK(csvOf("difference-quotient") == dq);
  CHECK(csvOf("scaled-difference-quotient") == scaled);
}

TEST_CASE("acuav simulate: bad input exits 2 with one line and writes nothing", "[sim][cli]") {
  if (!haveCli()) return;
  const fs::path out = workDir() / "bad.csv";
  fs::remove(out);
  const std::string o = " --out '" + out.string() + "'";
  const std::string bad_file = (workDir() / "bad_scenario.json").string();
  {
    std::ofstream f(bad_file);
    f << R"({"time": {"t_end": 1, "dt_out": 0.1}, "torques": {"Tc22": {"points": [[0, "a"]]}}})";
  }
  std::ofstream(workDir() / "file_not_folder") << "a regular file\n";  // an output under it cannot be created
  const std::pair<std::string, std::string> cases[] = {
      {"--scenario hover --t-end -1" + o, "--t-end"},
      {"--scenario hover --t-end nan" + o, "--t-end"},
      {"--scenario hover --dt-out 0" + o, "--dt-out"},
      {"--scenario hover --rtol -1" + o, "--rtol"},
      {"--scenario hover --integrator euler" + o, "--integrator"},
      {"--scenario no_such_scenario" + o, "unknown scenario"},
      {"--scenario /no/such/file.json" + o, "no such scenario file"},
      {"--scenario '" + bad_file + "'" + o, "torques.Tc22.points[0][1]"},
      {"--scenario hover --out '" + (workDir() / "file_not_folder").string() + "/x.csv'", "not a folder"},
      {"--scenario hover --no-aero" + o, "initial.from"},
  };
  for (const auto& [args, needle] : cases) {
    const Run r = simulate(args);
    INFO(args << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(needle));
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("acuav simulate: a failed run (max steps 1) exits 2 with one line, names CV_TOO_MUCH_WORK and leaves no file", "[sim][cli]") {
  if (!haveCli()) return;
  const fs::path out = workDir() / "fail.csv";
  fs::remove(out);
  const Run r = simulate("--scenario open-loop --max-steps 1 --out '" + out.string() + "'");
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("CV_TOO_MUCH_WORK") && Contains("statistics up to t ="));
  CHECK_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(workDir()))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("acuav simulate: a run that fails part-way keeps the previous output and says where its "
          "partial rows are (<out>.partial, finite rows up to the failure)", "[sim][cli]") {
  if (!haveCli()) return;
  const fs::path out = workDir() / "diverge.csv";
  const fs::path partial = workDir() / "diverge.csv.partial";
  { std::ofstream(out) << "previous\n"; }
  fs::remove(partial);
  // RK4 with a 0.5 s step diverges once the open-loop vehicle tumbles (about t = 9 s).
  const Run r = simulate("--quiet --scenario open-loop --integrator rk4 --rk4-step 0.5 --t-end 20 --out '" +
                         out.string() + "'");
  INFO(r.err);
  REQUIRE(r.status == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("at t = ") && Contains(partial.string()));
  std::ifstream prev(out);
  std::string line;
  std::getline(prev, line);
  CHECK(line == "previous");
  REQUIRE(fs::exists(partial));
  const acuav::io::CsvTable t = acuav::io::readCsv(partial.string());
  REQUIRE(t.rows.size() > 100);
  CHECK(t.rows.front()[0] == 0.0);
  CHECK(t.rows.back()[0] < 20.0);
  for (const auto& row : t.rows)
    for (double v : row) REQUIRE(std::isfinite(v));
}
