// acuav._simulate / acuav._simulate_batch: a scenario (a NAME, a FILE or a dict in the JSON
// schema of docs/scenarios.md) read by the loader of `acuav simulate`
// (io/scenario_source.hpp, io/scenario_json.hpp), changed by `--set PATH=VALUE` overrides, run by
// acuav::runScenario (scenario/run.hpp) with the GIL released, the rows recorded through the
// column code of the CSV writer (io::TrajectoryColumns): the numbers `acuav simulate` writes.
// python/acuav/__init__.py wraps the raw result into acuav.SimulationResult.
#include <cmath>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "acuav/io/scenario_source.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "acuav/scenario/parallel_for.hpp"
#include "acuav/scenario/run.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

/// One scenario ready to run, and its output.
struct Job {
  Scenario scenario;
  bool reactions = false;
  std::vector<std::string> columns;
  std::vector<double> data;  ///< rows x columns.size(), row-major
  ScenarioResult result;
  std::exception_ptr error;
};

/// The text of an override value by the rule of `--set PATH=VALUE` (bool -> true/false, a
/// number -> its shortest round-trip decimal, which strtod reads back to the same double, a
/// str as it is). \throws py::value_error naming the path.
std::string overrideText(const std::string& path, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return std::string(py::str(v));
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (!std::isfinite(d)) throw py::value_error("overrides['" + path + "']: expected a finite number, got " +
                                                 std::string(py::repr(v)));
    return std::string(py::repr(v));
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  throw py::value_error("overrides['" + path + "']: expected a number, bool or str, got " +
                        std::string(py::str(py::type::of(v).attr("__name__"))));
}

/// The module's own places for a scenario NAME, after $ACUAV_SCENARIO_PATH
/// (io::scenarioSearchDirs()): an installed prefix's share/acuav/scenarios (the package sits in
/// <prefix>/lib/python3.X/*-packages/acuav/) and the source tree this module was compiled from
/// (ACUAV_PYTHON_SCENARIO_DIR, set by python/CMakeLists.txt; not __FILE__, which ccache's
/// base_dir makes relative).
std::vector<std::filesystem::path> scenarioDirs() {
  namespace fs = std::filesystem;
  const fs::path pkg = fs::path(fspath(py::module_::import("acuav").attr("__file__"))).parent_path();
  std::vector<fs::path> dirs{pkg / ".." / ".." / ".." / ".." / "share" / "acuav" / "scenarios"};
#if defined(ACUAV_PYTHON_SCENARIO_DIR)
  dirs.emplace_back(ACUAV_PYTHON_SCENARIO_DIR);
#endif
  return dirs;
}

}  // namespace

io::ScenarioSource scenarioSourceOf(const py::handle& obj, const py::dict& overrides, const std::string& base_dir) {
  io::ScenarioSource src;
  if (py::isinstance<py::dict>(obj)) {
    const std::string text = py::module_::import("json").attr("dumps")(obj, py::arg("allow_nan") = false).cast<std::string>();
    const py::object name = obj.attr("get")("name", "<dict>");
    src.path = py::isinstance<py::str>(name) ? name.cast<std::string>() : std::string("<dict>");
    src.base_dir = base_dir.empty() ? "." : base_dir;
    src.doc = io::parseScenarioText(text, src.path);
  } else if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    src = io::readScenarioSource(fspath(obj), scenarioDirs());
  } else {
    throw py::value_error("scenario: expected a NAME, a FILE path or a dict (docs/scenarios.md), got " +
                          std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  for (const auto& kv : overrides) {
    std::string path = py::str(kv.first);
    for (std::size_t i; (i = path.find("__")) != std::string::npos;) path.replace(i, 2, ".");
    const std::string text = overrideText(path, kv.second);
    try {
      io::setScenarioValue(src, path, text);
    } catch (const std::exception& e) {
      throw py::value_error("overrides['" + path + "']: " + e.what());
    }
  }
  return src;
}

Scenario loadScenario(const io::ScenarioSource& src) {
  Scenario s = src.load();
  if (!s.warnings.empty()) {
    const py::object warn = py::module_::import("warnings").attr("warn");
    for (const auto& w : s.warnings) warn(src.path + ": " + w);
  }
  validateScenario(s);
  return s;
}

std::string fspathOrEmpty(const py::handle& obj) { return obj.is_none() ? std::string() : fspath(obj); }

namespace {

/// Reads a scenario argument (NAME, FILE, os.PathLike, or a dict) and applies the overrides
/// (a dict PATH -> value; "__" in a key stands for "."). \throws py::value_error / ScenarioError.
Scenario readScenario(const py::handle& obj, const py::dict& overrides, const std::string& base_dir) {
  return loadScenario(scenarioSourceOf(obj, overrides, base_dir));
}

/// Runs one job (no Python calls; the GIL may be released). Errors are kept in job.error.
void runJob(Job& job) {
  try {
    const Scenario& s = job.scenario;
    io::TrajectoryColumns cols;
    const ControlOutput* current = nullptr;
    if (s.closedLoop()) io::addControlColumns(cols, current);
    if (job.reactions) io::addReactionColumns(cols, s.model);
    job.columns = cols.columns();
    const std::size_t n = cols.size();
    job.data.reserve(n * outputTimes(s.t0, s.t_end, s.dt_out).size());
    job.result = runScenario(s, [&](const ScenarioRow& r) {
      current = r.control;
      const std::size_t off = job.data.size();
      job.data.resize(off + n);
      cols.values(r.t, r.x, r.Q, job.data.data() + off);
    });
  } catch (const ScenarioRunError& e) {
    job.error = e.cause() ? e.cause() : std::current_exception();
  } catch (...) {
    job.error = std::current_exception();
  }
}

/// The raw result of one job: a dict for acuav.SimulationResult. Re-raises the job's error
/// with `context` in front.
py::dict jobResult(const Job& job, const std::string& context) {
  if (job.error) {
    try {
      std::rethrow_exception(job.error);
    } catch (...) {
      rethrowWithContext(context);
    }
  }
  const Scenario& s = job.scenario;
  const auto ncol = static_cast<py::ssize_t>(job.columns.size());
  const auto nrow = ncol ? static_cast<py::ssize_t>(job.data.size()) / ncol : 0;
  Array data({nrow, ncol});
  std::copy(job.data.begin(), job.data.end(), data.mutable_data());
  py::dict d;
  d["name"] = s.name;
  d["source"] = s.source;
  d["closed_loop"] = s.closedLoop();
  d["column_names"] = job.columns;
  d["data"] = data;
  const ScenarioResult& r = job.result;
  d["stats"] = statsDict(r.integration.stats);
  d["t_final"] = r.integration.t_final;
  if (r.integration.event) {
    py::dict e;
    e["name"] = r.integration.event->name;
    e["t"] = r.integration.event->t;
    d["event"] = e;
  } else {
    d["event"] = py::none();
  }
  d["metrics_dt"] = r.metrics_dt;
  if (s.closedLoop()) {
    py::dict metrics;
    for (const auto& kv : r.metrics.values) metrics[py::str(kv.first)] = kv.second;
    d["metrics"] = metrics;
    py::list targets;
    for (const TargetResult& t : r.targets) {
      py::dict td;
      td["metric"] = t.target.metric;
      td["max"] = t.target.max;
      td["value"] = t.value;
      td["passed"] = t.passed;
      targets.append(td);
    }
    d["targets"] = targets;
  } else {
    d["metrics"] = py::none();
    d["targets"] = py::none();
  }
  return d;
}

py::dict simulatePy(const py::handle& scenario, const py::dict& overrides, bool reactions,
                    const py::handle& base_dir) {
  Job job;
  job.scenario = readScenario(scenario, overrides, fspathOrEmpty(base_dir));
  job.reactions = reactions;
  {
    py::gil_scoped_release release;
    runJob(job);
  }
  return jobResult(job, "simulate '" + job.scenario.name + "': ");
}

py::list simulateBatchPy(const py::iterable& scenarios, int jobs, const py::dict& overrides, bool reactions,
                         const py::handle& base_dir) {
  if (jobs < 0) throw py::value_error("jobs: expected >= 0 (0: one per core), got " + std::to_string(jobs));
  const std::string dir = fspathOrEmpty(base_dir);
  std::vector<Job> work;
  std::size_t k = 0;
  for (const py::handle item : scenarios) {
    py::handle sc = item;
    py::dict ov = overrides;
    if (py::isinstance<py::tuple>(item)) {  // (scenario, {PATH: value}) : its own overrides on top
      const py::tuple t = py::reinterpret_borrow<py::tuple>(item);
      if (t.size() != 2 || !py::isinstance<py::dict>(t[1]))
        throw py::value_error("scenarios[" + std::to_string(k) + "]: expected a scenario or a pair (scenario, "
                              "{PATH: value})");
      sc = t[0];
      ov = py::reinterpret_steal<py::dict>(PyDict_Copy(overrides.ptr()));  // py::dict(d) is d itself
      if (!ov) throw py::error_already_set();
      for (const auto& kv : py::reinterpret_borrow<py::dict>(t[1])) ov[kv.first] = kv.second;
    }
    try {
      work.push_back(Job{readScenario(sc, ov, dir), reactions, {}, {}, {}, nullptr});
    } catch (...) {
      rethrowWithContext("scenarios[" + std::to_string(k) + "]: ");
    }
    ++k;
  }
  unsigned threads = jobs > 0 ? static_cast<unsigned>(jobs) : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(work.size(), 1)));
  {
    py::gil_scoped_release release;
    parallelFor(work.size(), threads, [&](std::size_t i) { runJob(work[i]); });
  }
  py::list out;
  for (std::size_t i = 0; i < work.size(); ++i)
    out.append(jobResult(work[i], "scenarios[" + std::to_string(i) + "] ('" + work[i].scenario.name + "'): "));
  return out;
}

}  // namespace

void registerSimulate(py::module_& m) {
  m.def("_simulate", &simulatePy, py::arg("scenario"), py::arg("overrides"), py::arg("reactions") = false,
        py::arg("base_dir") = py::none(),
        "_simulate(scenario, overrides, reactions=False, base_dir=None) -> dict: the raw result of "
        "acuav.simulate() (use that).");
  m.def("_simulate_batch", &simulateBatchPy, py::arg("scenarios"), py::arg("jobs"), py::arg("overrides"),
        py::arg("reactions") = false, py::arg("base_dir") = py::none(),
        "_simulate_batch(scenarios, jobs, overrides, reactions=False, base_dir=None) -> list of dict: the raw "
        "results of acuav.simulate_batch() (use that).");
}

}  // namespace acuav::python
