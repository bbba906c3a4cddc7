/// \file sweep_csv.hpp
/// \brief The file of a sweep (`acuav sweep` writes it, `acuav sweep-merge` joins the shards of
///        one; docs/cli.md, "acuav sweep"): a first line '# acuav-sweep/1 runs=N ...' that names
///        the sweep (the grid, the samples, the scenario and its digest, t_end), a CSV header,
///        one row per run by run index (17 significant digits). Closed-loop sweeps add the
///        plant's and the controller's value of the parameters that differ or are varied, the
///        metrics and a pass/fail per target. Also the typed fields of a row (what
///        `acuav.sweep()` returns), the writer of a shard and the merge of shards.
///        Link `acuav::io`.
#pragma once

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "acuav/io/number_format.hpp"
#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"
#include "acuav/io/sweep_plan.hpp"
#include "acuav/scenario/sweep.hpp"
#include "acuav/scenario/sweep_design.hpp"

namespace acuav::io {

/// First line of every sweep output (and of every shard): the format, the number of runs of the
/// whole grid, and what defines the sweep. sweep-merge requires it to be identical in all shards.
constexpr const char* kSweepMagic = "# acuav-sweep/1 runs=";

/// A CSV-safe text: no commas, quotes or line breaks; at most 160 characters.
inline std::string csvSafe(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ';';
    else if (c == '"') c = '\'';
    else if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  if (text.size() > 160) text.replace(157, std::string::npos, "...");
  return text;
}

/// 64-bit FNV-1a, to tell the scenario files of two shards apart.
inline std::string sweepDigest(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// The first line (without its '\n'): kSweepMagic, the runs of the whole sweep, the scenario's
/// file stem and the digest of its document (with the paths resolved), t_end, one
/// " vary=PATH=SPEC" per axis and " sample=PATH=DIST ... samples=N seed=S" with samples, so
/// that shards of different plans do not merge.
inline std::string sweepFirstLine(const SweepPlan& plan) {
  std::string first = kSweepMagic + std::to_string(plan.design.runs) + " scenario=" +
                      std::filesystem::path(plan.source.path).stem().string() + " digest=fnv1a64:" +
                      sweepDigest(plan.source.doc.dump()) + " t_end=" +
                      (plan.t_end ? formatNumber(*plan.t_end) : std::string("scenario"));
  for (const SweepAxis& ax : plan.design.grid.axes) first += " vary=" + ax.path + ax.spec;
  const SweepSampling& s = plan.design.sampling;
  if (!s.active()) return first;
  for (std::size_t k = 0; k < s.plan.params.size(); ++k)
    first += " sample=" + s.plan.params[k].path + overrideOpText(s.ops[k]) + s.plan.params[k].dist.text;
  return first + " samples=" + std::to_string(s.plan.samples) + " seed=" + std::to_string(s.plan.seed);
}

/// "pass rate P % (Wilson 95 % interval [lo, hi] %) of the runs with every target met" (or
/// "... ok" without targets), 4 significant digits.
inline std::string passRateText(std::size_t passed, std::size_t runs, bool targets) {
  if (runs == 0) return "no runs";
  const auto [lo, hi] = wilsonInterval(passed, runs);
  auto pct = [](double v) { return formatShort(100 * v, 4); };
  return "pass rate " + pct(static_cast<double>(passed) / static_cast<double>(runs)) + " % (Wilson 95 % interval [" +
         pct(lo) + ", " + pct(hi) + "] %; " + std::to_string(passed) + " of " + std::to_string(runs) +
         (targets ? " runs met every target)" : " runs ok)");
}

/// The parameters a closed-loop sweep writes the plant's and the controller's value of: those
/// in which the base scenario's models differ and those a path changes (params.NAME,
/// controller.params.NAME, model.NAME; controller.model_mass_scale: m1 ... m4), in the order of
/// ACUAV_MODEL_PARAMETERS. The same for every run, so the rows keep one header.
inline std::vector<std::string> sweepModelColumns(const Scenario& base, const std::vector<std::string>& paths) {
  std::vector<std::string> touched;
  for (const ParameterDifference& d : modelDifferences(base)) touched.push_back(d.name);
  for (const std::string& p : paths) {
    for (const char* prefix : {"params.", "controller.params.", "model."}) {
      const std::string pre(prefix);
      if (p.rfind(pre, 0) == 0) touched.push_back(p.substr(pre.size()));
    }
    if (p == "controller.model_mass_scale") touched.insert(touched.end(), {"m1", "m2", "m3", "m4"});
  }
  std::vector<std::string> names;
  for (const std::string& n : detail::parameterNames())
    if (std::find(touched.begin(), touched.end(), n) != touched.end()) names.push_back(n);
  return names;
}

/// What a column of a sweep row holds.
enum class SweepColumnKind {
  kNumber,  ///< a double (17 significant digits); a metric column may be empty in a row
  kWhole,   ///< a whole number: run, steps, rhs_evals, pass:<metric>, all_passed (0/1)
  kText,    ///< status (ok, event, failed), reason (csvSafe())
};

/// One field of a sweep row, as it is written.
struct SweepField {
  enum class Kind { kNumber, kWhole, kText, kEmpty };
  Kind kind = Kind::kEmpty;
  double number = 0;    ///< kNumber
  long long whole = 0;  ///< kWhole
  std::string text;     ///< kText

  static SweepField ofNumber(double v) { return {Kind::kNumber, v, 0, {}}; }
  static SweepField ofWhole(long long v) { return {Kind::kWhole, 0, v, {}}; }
  static SweepField ofText(std::string t) { return {Kind::kText, 0, 0, std::move(t)}; }

  /// Appends the CSV text of the field to `out`.
  void appendTo(std::string& out) const {
    switch (kind) {
      case Kind::kNumber: appendNumber(out, number, 17); break;
      case Kind::kWhole: out += std::to_string(whole); break;
      case Kind::kText: out += text; break;
      case Kind::kEmpty: break;
    }
  }
};

/// The columns of a sweep row.
struct SweepColumns {
  std::vector<std::string> paths;    ///< one per value of a point
  /// Closed loop: the parameters with the columns plant:NAME and controller:NAME (the values of
  /// the run's plant and controller's model), before status.
  std::vector<std::string> model_names;
  bool closed_loop = false;
  std::vector<std::string> targets;  ///< the base scenario's target metrics (closed loop)

  /// Closed loop: the metrics columns (every metric name but the counters, which have their own).
  static std::vector<std::string> metricColumns() {
    std::vector<std::string> m;
    for (const std::string& n : detail::targetMetricNames())
      if (n != "steps" && n != "rhs_evals") m.push_back(n);
    return m;
  }

  /// The summary columns every row has after the models, in order, with their kinds.
  static const std::vector<std::pair<const char*, SweepColumnKind>>& summaryColumns() {
    using K = SweepColumnKind;
    static const std::vector<std::pair<const char*, SweepColumnKind>> c{
        {"status", K::kText},        {"reason", K::kText},        {"t_final", K::kNumber},
        {"x", K::kNumber},           {"y", K::kNumber},           {"z", K::kNumber},
        {"phi1p", K::kNumber},       {"phi2p", K::kNumber},       {"phi3p", K::kNumber},
        {"max_abs_phi1p", K::kNumber}, {"max_abs_phi2p", K::kNumber}, {"max_abs_phi2", K::kNumber},
        {"steps", K::kWhole},        {"rhs_evals", K::kWhole}};
    return c;
  }

  /// The column names, in the order of the header, and what each holds.
  std::vector<std::pair<std::string, SweepColumnKind>> columns() const {
    using K = SweepColumnKind;
    std::vector<std::pair<std::string, SweepColumnKind>> c{{"run", K::kWhole}};
    for (const std::string& p : paths) c.emplace_back(p, K::kNumber);
    for (const std::string& n : model_names) {
      c.emplace_back("plant:" + n, K::kNumber);
      c.emplace_back("controller:" + n, K::kNumber);
    }
    for (const auto& [name, kind] : summaryColumns()) c.emplace_back(name, kind);
    if (closed_loop) {
      for (const std::string& m : metricColumns()) c.emplace_back(m, K::kNumber);
      for (const std::string& t : targets) c.emplace_back("pass:" + t, K::kWhole);
      c.emplace_back("all_passed", K::kWhole);
    }
    return c;
  }

  /// The CSV header line, with its '\n'.
  std::string header() const {
    std::string h;
    for (const auto& c : columns()) {
      if (!h.empty()) h += ',';
      h += c.first;
    }
    return h + "\n";
  }

  /// The fields of one row, in the order of columns(): run index, its values, its models (of
  /// scenario `s`), the summary. A metric a run does not have is empty; a failed run has no
  /// metrics and passes no target.
  std::vector<SweepField> fields(std::size_t index, const std::vector<double>& point, const Scenario& s,
                                 const RunSummary& r) const {
    std::vector<SweepField> f;
    f.push_back(SweepField::ofWhole(static_cast<long long>(index)));
    for (double v : point) f.push_back(SweepField::ofNumber(v));
    if (!model_names.empty()) {
      const Model controller = controllerModel(s);
      for (const std::string& n : model_names) {
        f.push_back(SweepField::ofNumber(parameterValue(s.model, n)));
        f.push_back(SweepField::ofNumber(parameterValue(controller, n)));
      }
    }
    f.push_back(SweepField::ofText(r.statusName()));
    f.push_back(SweepField::ofText(csvSafe(r.reason)));
    f.push_back(SweepField::ofNumber(r.t));
    for (int c : {kX, kY, kZ, kRoll, kPitch, kYaw}) f.push_back(SweepField::ofNumber(r.x[c]));
    f.push_back(SweepField::ofNumber(r.max_abs_roll));
    f.push_back(SweepField::ofNumber(r.max_abs_pitch));
    f.push_back(SweepField::ofNumber(r.max_abs_phi2));
    f.push_back(SweepField::ofWhole(r.steps));
    f.push_back(SweepField::ofWhole(r.rhs_evals));
    if (closed_loop) {
      const bool failed = r.status == RunSummary::Status::kFailed;
      for (const std::string& m : metricColumns())
        f.push_back(!failed && r.metrics.has(m) ? SweepField::ofNumber(r.metrics.at(m)) : SweepField{});
      bool all = !failed;
      for (const std::string& t : targets) {
        bool pass = false;
        for (const TargetResult& tr : r.targets)
          if (tr.target.metric == t) pass = tr.passed;
        pass = pass && !failed;
        all = all && pass;
        f.push_back(SweepField::ofWhole(pass ? 1 : 0));
      }
      f.push_back(SweepField::ofWhole(all ? 1 : 0));
    }
    return f;
  }

  /// One CSV row of fields(), with its '\n'.
  std::string row(std::size_t index, const std::vector<double>& point, const Scenario& s, const RunSummary& r) const {
    std::string line;
    bool first = true;
    for (const SweepField& f : fields(index, point, s, r)) {
      if (!first) line += ',';
      first = false;
      f.appendTo(line);
    }
    return line + '\n';
  }
};

/// The columns of the plan's rows: a column per path, and for a closed loop (`base`, the
/// plan's scenario) the models' parameters (sweepModelColumns()), the metrics and the targets.
inline SweepColumns sweepColumns(const SweepPlan& plan, const Scenario& base) {
  SweepColumns cols;
  cols.paths = plan.design.paths();
  cols.closed_loop = base.closedLoop();
  if (base.closedLoop()) cols.model_names = sweepModelColumns(base, cols.paths);
  if (base.controller)
    for (const ControlTarget& t : base.controller->targets) cols.targets.push_back(t.metric);
  return cols;
}

/// How the runs of a shard ended.
struct SweepCounts {
  std::size_t runs = 0, ok = 0, event = 0, passed = 0;  ///< passed: sweepPassed()
  std::size_t failed() const { return runs - ok - event; }
};

/// Writes the shard `shard` of the plan to `os` (the whole sweep for 1/1): the first line
/// (sweepFirstLine()), the header, then the rows in run order, run on `jobs` threads a chunk at a
/// time (runSweepShard()); the bytes are the same for every `jobs`. `tick(done)` runs on the
/// calling thread after each of its runs, with the runs done so far (progress).
/// \throws SweepPointError (runSweepPoint()) for a point that makes a bad scenario.
template <typename Tick>
SweepCounts writeSweep(std::ostream& os, const SweepPlan& plan, const SweepColumns& cols, SweepShard shard, unsigned jobs,
                       Tick&& tick) {
  struct Row {
    std::string text;  ///< with its '\n'
    RunSummary::Status status = RunSummary::Status::kOk;
    bool passed = false;
  };
  os << sweepFirstLine(plan) << '\n' << cols.header();
  SweepCounts counts;
  counts.runs = shard.count(plan.design.runs);
  std::atomic<std::size_t> done{0};
  const bool no_targets = cols.targets.empty();
  runSweepShard<Row>(
      counts.runs, shard, jobs,
      [&](std::size_t index) {
        Row row = runSweepPoint(plan, index, [&](std::size_t i, const std::vector<double>& point, const Scenario& s,
                                                 const RunSummary& r) {
          return Row{cols.row(i, point, s, r), r.status, sweepPassed(r, no_targets)};
        });
        ++done;
        return row;
      },
      [&](Row&& row) {
        os << row.text;
        counts.ok += row.status == RunSummary::Status::kOk;
        counts.event += row.status == RunSummary::Status::kEvent;
        counts.passed += row.passed;
      },
      [&] { tick(done.load()); });
  return counts;
}

/// What a field of a sweep row in column `name` may hold (the format SweepColumns writes);
/// empty when `field` is that, else what is expected. `runs` bounds the run index.
inline std::string sweepFieldError(const std::string& name, std::string_view field, std::size_t runs) {
  auto whole = [&](std::string_view f) {
    return !f.empty() && f.size() <= 19 && std::all_of(f.begin(), f.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  auto number = [&](std::string_view f) {
    double v = 0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    return !f.empty() && r.ec == std::errc() && r.ptr == f.data() + f.size();
  };
  if (name == "run") {
    if (!whole(field) || std::stoull(std::string(field)) >= runs)
      return "expected a run number from 0 to " + std::to_string(runs == 0 ? 0 : runs - 1);
  } else if (name == "status") {
    if (field != "ok" && field != "event" && field != "failed") return "expected ok, event or failed";
  } else if (name == "reason") {
    if (field.size() > 160 || std::any_of(field.begin(), field.end(), [](char c) {
          return c == '"' || static_cast<unsigned char>(c) < 0x20;
        }))
      return "expected a reason of at most 160 characters without quotes or control characters";
  } else if (name == "steps" || name == "rhs_evals") {
    if (!whole(field)) return "expected a whole number";
  } else if (name == "all_passed" || name.rfind("pass:", 0) == 0) {
    if (field != "0" && field != "1") return "expected 0 or 1";
  } else {
    const std::vector<std::string> metrics = SweepColumns::metricColumns();
    const bool metric = std::find(metrics.begin(), metrics.end(), name) != metrics.end();
    if (!(number(field) || (metric && field.empty())))
      return metric ? "expected a number or an empty field" : "expected a number";
  }
  return {};
}

/// The shards of one sweep, checked and put in run order (mergeSweepShards()).
struct SweepMerge {
  std::string first, header;           ///< the first line and the header, without '\n'
  std::vector<std::string> texts;      ///< the files' contents
  std::vector<std::string_view> rows;  ///< every row with its '\n', into `texts`, by run index
  std::size_t runs = 0;

  /// Writes the merged file: the bytes of the unsharded sweep.
  void write(std::ostream& os) const {
    os << first << '\n' << header << '\n';
    for (const std::string_view r : rows) os << r;
  }
};

namespace detail {

/// The comma-separated fields of a line (no quoting: sweep outputs have none).
inline std::vector<std::string_view> splitSweepFields(std::string_view line) {
  std::vector<std::string_view> f;
  for (std::size_t p = 0;;) {
    const std::size_t c = line.find(',', p);
    f.push_back(line.substr(p, c == std::string_view::npos ? std::string_view::npos : c - p));
    if (c == std::string_view::npos) return f;
    p = c + 1;
  }
}

}  // namespace detail

/// Reads the outputs of `acuav sweep --shard K/N` (all N, in any order) and checks that every
/// file comes from the same sweep (identical first line and header), that every field holds what
/// its column does (sweepFieldError(); naming the file, line and column), that no run appears
/// twice and none is missing (naming them); the rows come sorted by run index.
/// \throws InvalidInputError with one line starting "sweep-merge: ".
inline SweepMerge mergeSweepShards(const std::vector<std::string>& names) {
  struct Line {
    std::size_t index;
    std::size_t file, line;
    std::string_view text;  ///< the whole line with its '\n', into texts[file]
  };
  SweepMerge out;
  out.texts.resize(names.size());
  std::vector<Line> rows;
  std::vector<std::string_view> columns;  ///< the header's names, into out.header
  for (std::size_t f = 0; f < names.size(); ++f) {
    const std::string& name = names[f];
    const std::string tag = "sweep-merge: '" + name + "'";
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(f), name) !=
        names.begin() + static_cast<std::ptrdiff_t>(f))
      throw InvalidInputError(tag + " is given twice");
    std::ifstream in(name, std::ios::binary);
    if (!in) throw InvalidInputError("sweep-merge: cannot open '" + name + "': " + std::strerror(errno));
    out.texts[f].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const std::string& t = out.texts[f];
    if (t.empty() || t.back() != '\n') throw InvalidInputError(tag + ": empty or truncated (no newline at the end)");
    const std::size_t l1 = t.find('\n'), l2 = t.find('\n', l1 + 1);
    if (t.compare(0, std::strlen(kSweepMagic), kSweepMagic) != 0 || l2 == std::string::npos)
      throw InvalidInputError(tag + ": not an acuav sweep output (expected the first line '" + kSweepMagic +
                                  "...' and a header)");
    const std::string f1 = t.substr(0, l1), f2 = t.substr(l1 + 1, l2 - l1 - 1);
    if (f == 0) {
      out.first = f1, out.header = f2;
      const std::size_t p = std::strlen(kSweepMagic), sp = out.first.find(' ', p);
      out.runs = parseSweepCount(tag + ": runs= of the first line",
                                 out.first.substr(p, sp == std::string::npos ? sp : sp - p), 0, kSweepMaxRuns);
    } else if (f1 != out.first) {
      throw InvalidInputError(tag + ": another sweep than '" + names[0] +
                                  "' (the first lines, with the grid, scenario and t_end, differ)");
    } else if (f2 != out.header) {
      throw InvalidInputError(tag + ": the column header differs from that of '" + names[0] + "'");
    }
    if (f == 0) columns = detail::splitSweepFields(out.header);
    std::size_t line = 3;
    for (std::size_t p = l2 + 1; p < t.size(); ++line) {
      const std::size_t e = t.find('\n', p);
      const std::string_view text(t.data() + p, e + 1 - p);
      const std::string where = tag + " line " + std::to_string(line);
      const std::vector<std::string_view> fields = detail::splitSweepFields(text.substr(0, text.size() - 1));
      if (fields.size() != columns.size())
        throw InvalidInputError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                                    std::to_string(columns.size()));
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string col(columns[c]);
        const std::string err = sweepFieldError(col, fields[c], out.runs);
        if (!err.empty())
          // NOLINTNEXTLINE(performance-inefficient-string-concatenation): error path
          throw InvalidInputError(where + ", column '" + col + "' (" + std::to_string(c + 1) + "): " + err +
                                      ", got '" + csvSafe(std::string(fields[c].substr(0, 40))) + "'");
      }
      const std::size_t index = std::stoull(std::string(fields[0]));
      rows.push_back({index, f, line, text});
      if (rows.size() > kSweepMaxRowsInMemory) throw InvalidInputError("sweep-merge: more than 1e7 rows");
      p = e + 1;
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Line& x, const Line& y) { return x.index < y.index; });
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].index == rows[i - 1].index)
      throw InvalidInputError("sweep-merge: run " + std::to_string(rows[i].index) + " appears twice: '" +
                                  names[rows[i - 1].file] + "' line " + std::to_string(rows[i - 1].line) + " and '" +
                                  names[rows[i].file] + "' line " + std::to_string(rows[i].line));
  if (rows.size() != out.runs) {
    std::string missing;
    std::size_t shown = 0, r = 0;
    for (std::size_t i = 0; i < out.runs && shown < 5; ++i) {
      if (r < rows.size() && rows[r].index == i) {
        ++r;
        continue;
      }
      missing += (shown++ ? ", " : "") + std::to_string(i);
    }
    throw InvalidInputError("sweep-merge: " + std::to_string(out.runs - rows.size()) + " of " +
                                std::to_string(out.runs) + " runs missing (runs " + missing +
                                (out.runs - rows.size() > shown ? ", ..." : "") +
                                "); give the outputs of every shard 1/N ... N/N");
  }
  out.rows.reserve(rows.size());
  for (const Line& l : rows) out.rows.push_back(l.text);
  return out;
}

}  // namespace acuav::io
