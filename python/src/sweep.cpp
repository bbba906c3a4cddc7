// acuav._sweep: a scenario (read as acuav.simulate() reads it) run over the grid of `vary` and
// the Monte-Carlo samples of `sample` by the library's sweep (io/sweep_plan.hpp on
// scenario/sweep_design.hpp: the plan of `acuav sweep`), with the GIL released; the rows are
// the typed fields of io/sweep_csv.hpp, the numbers `acuav sweep` writes, held per column.
// python/acuav/__init__.py wraps the raw result into acuav.SweepResult.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/number_format.hpp"
#include "acuav/io/scenario_source.hpp"
#include "acuav/io/sweep_csv.hpp"
#include "acuav/io/sweep_plan.hpp"
#include "acuav/scenario/sweep_design.hpp"
#include "common.hpp"

namespace acuav::python {
namespace {

/// The rows of a sweep, column by column.
struct ColumnStore {
  std::vector<io::SweepColumnKind> kinds;
  std::vector<std::vector<double>> numbers;        ///< kNumber columns (NaN: an empty metric)
  std::vector<std::vector<long long>> wholes;      ///< kWhole columns
  std::vector<std::vector<std::string>> texts;     ///< kText columns

  explicit ColumnStore(std::vector<io::SweepColumnKind> k)
      : kinds(std::move(k)), numbers(kinds.size()), wholes(kinds.size()), texts(kinds.size()) {}

  void add(std::vector<io::SweepField>&& row) {
    for (std::size_t c = 0; c < kinds.size(); ++c) {
      io::SweepField& f = row[c];
      switch (kinds[c]) {
        case io::SweepColumnKind::kNumber:
          numbers[c].push_back(f.kind == io::SweepField::Kind::kNumber ? f.number
                                                                        : std::numeric_limits<double>::quiet_NaN());
          break;
        case io::SweepColumnKind::kWhole: wholes[c].push_back(f.whole); break;
        case io::SweepColumnKind::kText: texts[c].push_back(std::move(f.text)); break;
      }
    }
  }
};

/// A path key of `vary` / `sample`. \throws py::type_error.
std::string pathKey(const char* what, const py::handle& key) {
  if (!py::isinstance<py::str>(key))
    throw py::type_error(std::string(what) + ": expected str paths as keys, got " +
                         std::string(py::str(py::type::of(key).attr("__name__"))));
  return key.cast<std::string>();
}

/// The SPEC of `vary[path]`: a str as `--vary PATH=SPEC` takes it, or the values listed (each
/// with 17 significant digits, which read back to the same double).
/// \throws py::type_error / py::value_error naming the path.
std::string varySpec(const std::string& path, const py::handle& v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  const std::string label = "vary['" + path + "']";
  if (!py::isinstance<py::iterable>(v) || py::isinstance<py::bytes>(v) || py::isinstance<py::dict>(v))
    throw py::type_error(label + ": expected a list of numbers or a SPEC str (a:b:n or v1,v2,...), got " +
                         std::string(py::str(py::type::of(v).attr("__name__"))));
  std::string spec;
  std::size_t k = 0;
  for (const py::handle item : py::reinterpret_borrow<py::iterable>(v)) {
    const bool real = !py::isinstance<py::bool_>(item) &&
                      (py::isinstance<py::float_>(item) || py::isinstance<py::int_>(item) ||
                       py::hasattr(item, "__float__"));
    if (!real)
      throw py::type_error(label + ": value " + std::to_string(k + 1) + ": expected a real number, got " +
                           std::string(py::str(py::type::of(item).attr("__name__"))));
    const double d = py::float_(py::reinterpret_borrow<py::object>(item)).cast<double>();
    if (!std::isfinite(d))
      throw py::value_error(label + ": value " + std::to_string(k + 1) + ": expected a finite number, got " +
                            std::string(py::repr(item)));
    if (k++) spec += ',';
    io::appendNumber(spec, d, 17);
  }
  if (k == 0) throw py::value_error(label + ": expected at least one value");
  return spec;
}

/// `runs` / `seed`: None -> "", else the decimal text of a non-negative int.
/// \throws py::type_error naming `what`.
std::string countText(const char* what, const py::handle& v) {
  if (v.is_none()) return {};
  if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
    throw py::type_error(std::string(what) + ": expected an int or None, got " +
                         std::string(py::str(py::type::of(v).attr("__name__"))));
  return std::string(py::str(v));
}

py::dict sweepPy(const py::handle& scenario, const py::handle& vary, const py::handle& sample, const py::handle& runs,
                 const py::handle& seed, int jobs, const py::handle& t_end, const py::dict& overrides,
                 const py::handle& base_dir) {
  if (jobs < 0) throw py::value_error("jobs: expected >= 0 (0: one per core), got " + std::to_string(jobs));
  io::ScenarioSource source = scenarioSourceOf(scenario, overrides, fspathOrEmpty(base_dir));
  const Scenario base = loadScenario(source);
  std::optional<double> end;
  if (!t_end.is_none()) {
    end = py::float_(py::reinterpret_borrow<py::object>(t_end)).cast<double>();
    if (!std::isfinite(*end)) throw py::value_error("t_end: expected a finite time, got " + std::string(py::repr(t_end)));
  }
  io::SweepOptionNames names;
  names.vary = "vary";
  names.sample = "sample";
  names.runs = "runs";
  names.seed = "seed";
  names.t_end = "t_end";
  io::SweepPlan plan = io::makeSweepPlan(std::move(source), base, end, names);
  auto items = [](const char* what, const py::handle& d) {
    if (d.is_none()) return py::dict();
    if (!py::isinstance<py::dict>(d))
      throw py::type_error(std::string(what) + ": expected a dict PATH -> ... or None, got " +
                           std::string(py::str(py::type::of(d).attr("__name__"))));
    return py::reinterpret_borrow<py::dict>(d);
  };
  for (const auto& kv : items("vary", vary)) {
    const std::string path = pathKey("vary", kv.first);
    io::addSweepAxis(plan, path + "=" + varySpec(path, kv.second));
  }
  std::vector<std::string> samples;
  for (const auto& kv : items("sample", sample)) {
    const std::string path = pathKey("sample", kv.first);
    if (!py::isinstance<py::str>(kv.second))
      throw py::type_error("sample['" + path + "']: expected a DIST str such as 'uniform(0.9,1.1)', got " +
                           std::string(py::str(py::type::of(kv.second).attr("__name__"))));
    samples.push_back(path + "=" + kv.second.cast<std::string>());
  }
  io::addSweepSamples(plan, samples, countText("runs", runs), countText("seed", seed));
  const std::size_t count = plan.design.runs;
  if (count > kSweepMaxRowsInMemory)
    throw py::value_error("the sweep has " + std::to_string(count) +
                          " runs; acuav.sweep() holds at most 1e7 rows (run `acuav sweep --shard K/N` for more)");

  const io::SweepColumns cols = io::sweepColumns(plan, base);
  std::vector<std::string> column_names;
  std::vector<io::SweepColumnKind> kinds;
  for (const auto& [name, kind] : cols.columns()) {
    column_names.push_back(name);
    kinds.push_back(kind);
  }
  ColumnStore store(kinds);
  for (std::size_t c = 0; c < kinds.size(); ++c) {
    if (kinds[c] == io::SweepColumnKind::kNumber) store.numbers[c].reserve(count);
    if (kinds[c] == io::SweepColumnKind::kWhole) store.wholes[c].reserve(count);
  }
  {
    py::gil_scoped_release release;
    runSweepShard<std::vector<io::SweepField>>(
        count, SweepShard{}, sweepThreads(static_cast<unsigned>(jobs), count),
        [&](std::size_t index) {
          return io::runSweepPoint(plan, index, [&](std::size_t i, const std::vector<double>& point, const Scenario& s,
                                                    const RunSummary& r) { return cols.fields(i, point, s, r); });
        },
        [&](std::vector<io::SweepField>&& row) { store.add(std::move(row)); }, [] {});
  }

  py::list columns;
  for (std::size_t c = 0; c < kinds.size(); ++c) {
    switch (kinds[c]) {
      case io::SweepColumnKind::kNumber: columns.append(toArray(store.numbers[c])); break;
      case io::SweepColumnKind::kWhole: {
        py::array_t<long long> a(static_cast<py::ssize_t>(count));
        std::copy(store.wholes[c].begin(), store.wholes[c].end(), a.mutable_data());
        columns.append(a);
        break;
      }
      case io::SweepColumnKind::kText: columns.append(py::cast(store.texts[c])); break;
    }
  }
  py::list text_columns;
  for (std::size_t c = 0; c < kinds.size(); ++c)
    if (kinds[c] == io::SweepColumnKind::kText) text_columns.append(column_names[c]);
  py::dict d;
  d["first_line"] = io::sweepFirstLine(plan);
  d["column_names"] = column_names;
  d["columns"] = columns;
  d["text_columns"] = text_columns;
  d["closed_loop"] = base.closedLoop();
  d["targets"] = cols.targets;
  return d;
}

}  // namespace

void registerSweep(py::module_& m) {
  m.def("_sweep", &sweepPy, py::arg("scenario"), py::arg("vary"), py::arg("sample"), py::arg("runs"), py::arg("seed"),
        py::arg("jobs"), py::arg("t_end"), py::arg("overrides"), py::arg("base_dir") = py::none(),
        "_sweep(scenario, vary, sample, runs, seed, jobs, t_end, overrides, base_dir=None) -> dict: the raw "
        "result of acuav.sweep() (use that).");
}

}  // namespace acuav::python
