// Trajectory CSV (header, column count, full-precision round trip) and the scenario files
// (the shipped ones load; every bad field gets an error that names it).
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>

#include "dynamics_at.hpp"
#include "acuav/integration/cvode.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "sim_helpers.hpp"

using namespace acuav;
using Catch::Matchers::Contains;

namespace {
const std::string kHeader =
    "t,x,y,z,phi1p,phi2p,phi3p,phi2,phi3,theta3,theta4,x_dot,y_dot,z_dot,phi1p_dot,phi2p_dot,"
    "phi3p_dot,phi2_dot,phi3_dot,theta3_dot,theta4_dot,T1c3,Tc22,T233,T243";

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("acuav_test_sim_io_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string scenarioDir() { return std::string(ACUAV_SOURCE_DIR) + "/examples/scenarios/"; }

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Loads scenario text from a temporary file; returns the error message ("" if it loaded).
std::string scenarioError(const std::string& text) {
  const std::string path = tempPath("scenario.json");
  {
    std::ofstream f(path);
    f << text;
  }
  try {
    io::loadScenario(path);
  } catch (const io::ScenarioError& e) {
    std::remove(path.c_str());
    return e.what();
  }
  std::remove(path.c_str());
  return "";
}
}  // namespace

TEST_CASE("CSV round trip: exact header names, 25 (45 with reactions) columns, every double reads back bit for bit",
          "[sim][io][csv]") {
  const Model m;
  const std::string path = tempPath("traj.csv");
  std::vector<VecX> states;
  std::vector<double> times;
  {
    std::ofstream f(path);
    io::TrajectoryCsvWriter w(f);
    CHECK(w.columns().size() == 25);
    io::addReactionColumns(w, m);
    w.writeHeader();
    for (unsigned k = 0; k < 20; ++k) {
      const VecX x = test::randomState(1000u + k);
      const double t = 0.1 * k + 1.0 / 3.0;
      w.writeRow(t, x, VecTau<double>(1.0 / 7.0, -2e-8 / 3.0, -0.61008972545196138, 0.6 + k * 1e-17));
      states.push_back(x);
      times.push_back(t);
    }
  }
  const io::CsvTable t = io::readCsv(path);
  std::remove(path.c_str());
  REQUIRE(t.header.size() == 45);
  std::string joined;
  for (std::size_t i = 0; i < 25; ++i) joined += (i ? "," : "") + t.header[i];
  CHECK(joined == kHeader);
  CHECK(t.header[25] == "F1c1");
  CHECK(t.header[44] == "M242");
  REQUIRE(t.rows.size() == states.size());
  for (std::size_t r = 0; r < states.size(); ++r) {
    CHECK(t.rows[r][0] == times[r]);
    for (int i = 0; i < kNx; ++i) CHECK(t.rows[r][1 + static_cast<std::size_t>(i)] == states[r][i]);
    CHECK(t.rows[r][21] == 1.0 / 7.0);
    CHECK(t.rows[r][22] == -2e-8 / 3.0);
    const VecQ<double> q = states[r].head<kNq>(), qd = states[r].tail<kNq>();
    const auto dyn = acuav::test::forwardDynamicsAt(m, q, qd, VecTau<double>(t.rows[r][21], t.rows[r][22], t.rows[r][23], t.rows[r][24]));
    CHECK(t.rows[r][25] == dyn.R[0]);
  }
}

TEST_CASE("CSV writer refuses non-finite rows and writes nothing of them", "[sim][io][csv]") {
  std::ostringstream os;
  io::TrajectoryCsvWriter w(os);
  w.writeHeader();
  VecX x = VecX::Zero();
  x[kZ] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(w.writeRow(0.5, x, VecTau<double>::Zero()), NonFiniteStateError);
  CHECK_THROWS_WITH(w.writeRow(0.5, VecX::Zero(), VecTau<double>(std::nan(""), 0, 0, 0)), Contains("T1c3"));
  CHECK(os.str() == kHeader + "\n");
  CHECK(w.rows() == 0);
}

TEST_CASE("The shipped scenarios load: hover (exact trim), open-loop (ramps from zero), free (explicit state, events)",
          "[sim][io][scenario]") {
  const io::Scenario h = io::loadScenario(scenarioDir() + "hover.json");
  REQUIRE(h.trim);
  CHECK(h.t_end == 10.0);
  CHECK(h.qd0[kTheta4] == h.trim->omega4);
  CHECK(h.torques.at(3.0)[kT243] == h.trim->T243);

  const io::Scenario o = io::loadScenario(scenarioDir() + "open_loop.json");
  CHECK(o.name == "open-loop");
  CHECK(o.torques.at(0.0)[kT1c3] == 0.0);
  CHECK(o.torques.at(0.0)[kTc22] == 0.0);
  CHECK(o.torques.at(5.0)[kT1c3] > 0.0);
  CHECK(o.torques.at(5.0)[kTc22] > 0.0);
  CHECK(o.torques.at(1.0)[kT1c3] == Approx(0.5 * o.torques.at(5.0)[kT1c3]));
  CHECK(o.torques.breakpoints() == std::vector<double>{0.5, 1.5});

  const io::Scenario f = io::loadScenario(scenarioDir() + "free.json");
  CHECK_FALSE(f.trim);
  CHECK(f.q0[kZ] == 2.0);
  CHECK(f.qd0[kX] == 0.2);
  CHECK(f.events.z_min);
  CHECK(f.events.build().count() == 2);
  CHECK(f.torques.at(0.5)[kT243] == Approx(0.559126));
  CHECK(f.torques.at(1.5)[kT243] == Approx(0.561126));
}

TEST_CASE("A bad scenario file gets one error that names the file and the field", "[sim][io][scenario]") {
  const std::string ok_time = R"("time": {"t_end": 1, "dt_out": 0.1})";
  CHECK(scenarioError("{" + ok_time + "}").empty());
  CHECK_THAT(scenarioError(""), Contains("empty"));
  CHECK_THAT(scenarioError("{\"time\": {"), Contains("malformed JSON"));
  CHECK_THAT(scenarioError("[1, 2]"), Contains("top level"));
  CHECK_THAT(scenarioError("{}"), Contains("field 'time'"));
  CHECK_THAT(scenarioError(R"({"time": {"t_end": 1}})"), Contains("field 'time.dt_out'"));
  CHECK_THAT(scenarioError(R"({"time": {"t_end": -1, "dt_out": 0.1}})"), Contains("field 'time.t_end'"));
  CHECK_THAT(scenarioError(R"({"time": {"t_end": 1, "dt_out": 0}})"), Contains("field 'time.dt_out'") && Contains("positive"));
  CHECK_THAT(scenarioError(R"({"time": {"t_end": "1s", "dt_out": 0.1}})"), Contains("field 'time.t_end'") && Contains("string"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "torqes": {}})"), Contains("field 'torqes'") && Contains("did you mean 'torques'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "torques": {"Tc22": {"points": [[0, 0], [1, "x"]]}}})"),
             Contains("field 'torques.Tc22.points[1][1]'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "torques": {"Tc22": {"points": [[1, 0], [0.5, 1]]}}})"),
             Contains("field 'torques.Tc22.points[1][0]'") && Contains("increasing"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "torques": {"Tc22": {"points": [[0, 0, 1]]}}})"),
             Contains("field 'torques.Tc22.points[0]'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "torques": {"T233": "hovr"}})"), Contains("field 'torques.T233'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "torques": {"Tc22": {"interpolation": "cubic"}}})"),
             Contains("field 'torques.Tc22.interpolation'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "initial": {"q": [1, 2, 3]}})"), Contains("field 'initial.q'") && Contains("10"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "initial": {"qd": {"zz_dot": 1}}})"), Contains("field 'initial.qd.zz_dot'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "initial": {"from": "flying"}})"), Contains("field 'initial.from'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "integrator": {"method": "euler"}})"), Contains("field 'integrator.method'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "integrator": {"rtol": -1}})"), Contains("field 'integrator.rtol'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "integrator": {"max_steps": 1.5}})"), Contains("field 'integrator.max_steps'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "loads": {"lift": "yes"}})"), Contains("field 'loads.lift'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "params": {"m1": -1}})"), Contains("field 'params'") && Contains("m1"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "params": "no_such_file.json"})"), Contains("field 'params'"));
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "events": {"base_tilt_max": 4}})"), Contains("field 'events.base_tilt_max'"));
  // "hover" with the lift off has no trim: the error names the field that asked for it.
  CHECK_THAT(scenarioError("{" + ok_time + R"(, "loads": "none", "initial": {"from": "hover"}})"),
             Contains("field 'initial.from'") && Contains("hover"));
  CHECK_THROWS_WITH(io::loadScenario("/nonexistent/x.json"), Contains("/nonexistent/x.json") && Contains("cannot open"));
}

// The contract of io::AtomicFile (atomic_file.hpp): every writer has its own temporary file, so
// two writers of one path in one process never write into each other's content; each commit()
// replaces the destination with that writer's complete content (the last one wins) and no
// temporary file is left.
TEST_CASE("AtomicFile: two writers of one path in one process have distinct temporary files",
          "[sim][io][atomic]") {
  namespace fs = std::filesystem;
  const fs::path dir = tempPath("atomic_dir");
  fs::create_directories(dir);
  const std::string path = (dir / "out.csv").string();
  {
    io::AtomicFile first(path), second(path);
    CHECK(first.temporaryPath() != second.temporaryPath());
    CHECK(fs::exists(first.temporaryPath()));
    CHECK(fs::exists(second.temporaryPath()));
    first.stream() << "first\n";
    second.stream() << "second\n";
    first.commit();
    CHECK(fileText(path) == "first\n");
    second.commit();
    CHECK(fileText(path) == "second\n");
  }
  {
    io::AtomicFile kept(path), dropped(path);  // `dropped` is never committed
    kept.stream() << "kept\n";
    dropped.stream() << "dropped\n";
    kept.commit();
  }
  CHECK(fileText(path) == "kept\n");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
  }
  CHECK(files == 1);
  fs::remove_all(dir);
}
