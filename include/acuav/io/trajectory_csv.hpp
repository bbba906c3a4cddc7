/// \file trajectory_csv.hpp
/// \brief Trajectory CSV files, the one writer of open- and closed-loop runs: one row per output
///        time, comma-separated, SI units and radians, 17 significant digits (every double reads
///        back exactly). Needs Eigen only.
///
/// Columns: `t`, the 20 states (`x ... theta4`, then `x_dot ... theta4_dot`), the 4 torques
/// (`T1c3 Tc22 T233 T243`), then any column groups added with addColumns(): in closed loop the
/// controller's `x_ref ... condition` (addControlColumns(), control/closed_loop.hpp), the
/// reactions `F1c1 ... M242` (addReactionColumns()), the Stewart legs (stewart_columns.hpp).
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/control/closed_loop.hpp"
#include "acuav/integration/common.hpp"
#include "acuav/io/atomic_file.hpp"
#include "acuav/io/input_file.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/scenario/scenario.hpp"

namespace acuav::io {

/// The columns of a trajectory: the 25 fixed ones (t, the 20 states, the 4 torques) and any
/// column groups added with addColumns(), and their values at one row. The CSV writer below and
/// the Python bindings' recorder (acuav.simulate) share it, so both give the same numbers.
class TrajectoryColumns {
 public:
  /// Computes the values of one column group for a row; `out` has room for names.size().
  using ColumnFunction = std::function<void(double t, const VecX& x, const VecTau<double>& Q, double* out)>;

  /// The 25 fixed columns: t, the 20 states, the 4 torques.
  static std::vector<std::string> baseColumns() {
    std::vector<std::string> c{"t"};
    for (const auto& n : stateNames()) c.push_back(n);
    for (const char* n : kTorqueNames) c.emplace_back(n);
    return c;
  }

  /// Appends a column group (before the first row).
  void addColumns(std::vector<std::string> names, ColumnFunction fn) {
    if (frozen_)
      throw Error(ErrorReason::kInvalidCall, "TrajectoryColumns: addColumns() after the header or the first row");
    groups_.push_back({std::move(names), std::move(fn)});
  }

  /// All column names, in order.
  std::vector<std::string> columns() const {
    std::vector<std::string> c = baseColumns();
    for (const auto& g : groups_) c.insert(c.end(), g.names.begin(), g.names.end());
    return c;
  }

  /// The number of columns.
  std::size_t size() const {
    std::size_t n = 1 + kNx + kNQ;
    for (const auto& g : groups_) n += g.names.size();
    return n;
  }

  /// The values of one row in column order into `out` (size()).
  /// 	hrows NonFiniteStateError for a non-finite state, InvalidInputError naming the column
  ///         and t for any other non-finite value.
  void values(double t, const VecX& x, const VecTau<double>& Q, double* out) {
    frozen_ = true;
    acuav::detail::requireFiniteState(t, x, "trajectory row");
    std::size_t k = 0;
    out[k++] = t;
    for (int i = 0; i < kNx; ++i) out[k++] = x[i];
    for (int i = 0; i < kNQ; ++i) out[k++] = Q[i];
    requireFinite(t, out, 0, k);  // before any group sees them
    for (auto& g : groups_) {
      std::fill(out + k, out + k + g.names.size(), 0.0);
      g.fn(t, x, Q, out + k);
      requireFinite(t, out, k, k + g.names.size());
      k += g.names.size();
    }
  }

 protected:
  void freeze() { frozen_ = true; }

 private:
  struct Group {
    std::vector<std::string> names;
    ColumnFunction fn;
  };
  void requireFinite(double t, const double* out, std::size_t begin, std::size_t end) const {
    for (std::size_t i = begin; i < end; ++i)
      if (!std::isfinite(out[i]))
        throw InvalidInputError("non-finite value in column '" + columnName(i) + "' at t = " + formatNumber(t) +
                                 " s: " + formatNumber(out[i]));
  }
  std::string columnName(std::size_t i) const {
    if (i == 0) return "t";
    if (i < 1 + kNx) return stateNames()[i - 1];
    if (i < 1 + kNx + kNQ) return kTorqueNames[i - 1 - kNx];
    i -= 1 + kNx + kNQ;
    for (const auto& g : groups_) {
      if (i < g.names.size()) return g.names[i];
      i -= g.names.size();
    }
    return "?";
  }
  std::vector<Group> groups_;
  bool frozen_ = false;
};

/// Writes trajectory rows to a stream.
class TrajectoryCsvWriter : public TrajectoryColumns {
 public:
  explicit TrajectoryCsvWriter(std::ostream& os) : os_(os) {}

  void writeHeader() {
    const std::vector<std::string> c = columns();
    for (std::size_t i = 0; i < c.size(); ++i) os_ << (i ? "," : "") << c[i];
    os_ << '\n';
    freeze();
  }

  /// Writes one row. \throws NonFiniteStateError for a non-finite state, InvalidInputError
  /// for any other non-finite value (nothing of the row is written then).
  void writeRow(double t, const VecX& x, const VecTau<double>& Q) {
    buf_.resize(size());
    values(t, x, Q, buf_.data());
    line_.clear();
    for (std::size_t i = 0; i < buf_.size(); ++i) {
      if (i) line_ += ',';
      appendNumber(line_, buf_[i]);  // the text of printf("%.17g") (docs/performance.md)
    }
    line_ += '\n';
    os_ << line_;
    ++rows_;
  }

  long rows() const { return rows_; }

 private:
  std::ostream& os_;
  std::vector<double> buf_;
  std::string line_;
  long rows_ = 0;
};

/// Adds the 20 reactions R (F1c1 ... M242, Eq. 3.85) of forwardDynamics at each row.
inline void addReactionColumns(TrajectoryColumns& w, const Model& model) {
  std::vector<std::string> names(kReactionNames.begin(), kReactionNames.end());
  auto data = std::make_shared<Data>();
  w.addColumns(std::move(names), [model, data](double, const VecX& x, const VecTau<double>& Q, double* out) {
    const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
    const DynamicsResult r = forwardDynamics(model, *data, q, qd, Q);
    for (int i = 0; i < kNR; ++i) out[i] = r.R[i];
  });
}

/// Adds the controller's columns (controlColumnNames()) to `w`: each row takes the values of
/// `*current`, which the caller points at that row's ControlOutput before writeRow().
inline void addControlColumns(TrajectoryColumns& w, const ControlOutput* const& current) {
  w.addColumns(controlColumnNames(), [&current](double, const VecX&, const VecTau<double>&, double* out) {
    controlColumnValues(*current, out);
  });
}

/// An observer of runScenario() that writes every row through one TrajectoryCsvWriter: in
/// closed loop with the controller's columns. Add further groups with writer() before the
/// first row; the header is written with the first row.
class ScenarioCsvObserver {
 public:
  ScenarioCsvObserver(std::ostream& os, bool closed_loop) : w_(os) {
    if (closed_loop) addControlColumns(w_, current_);
  }
  ScenarioCsvObserver(const ScenarioCsvObserver&) = delete;
  ScenarioCsvObserver& operator=(const ScenarioCsvObserver&) = delete;
  TrajectoryCsvWriter& writer() { return w_; }
  /// Writes the header now (also when no row follows).
  void writeHeader() {
    if (!header_) w_.writeHeader(), header_ = true;
  }
  void operator()(const ScenarioRow& r) {
    writeHeader();
    current_ = r.control;
    w_.writeRow(r.t, r.x, r.Q);
  }

 private:
  TrajectoryCsvWriter w_;
  const ControlOutput* current_ = nullptr;
  bool header_ = false;
};

/// Writes the rows of a closed-loop log as CSV (the base columns and the controller's), through
/// AtomicFile: to "<path>.tmp.<pid>.<n>", renamed over `path` at the end, so a failed write leaves a
/// previous file intact.
/// \throws InvalidInputError if `path` cannot be written (empty, a directory, a missing
///         directory, no permission), or naming the column and t for a value that is not
///         finite; IoError when a write fails (nothing is renamed then).
inline void writeClosedLoopCsv(const ClosedLoopLog& log, const std::string& path) {
  AtomicFile file(path);
  ScenarioCsvObserver csv(file.stream(), true);
  csv.writeHeader();
  try {
    for (const ClosedLoopRow& r : log.rows) {
      const VecX x = stackState(r.q, r.qd);
      csv(ScenarioRow{r.t, x, r.u.Q, &r.u});
    }
  } catch (const NonFiniteStateError& e) {
    throw InvalidInputError("closed-loop CSV '" + path + "': non-finite value in column '" +
                            stateNames()[static_cast<std::size_t>(e.component())] + "' at t = " +
                            formatNumber(e.time()) + " s; nothing written");
  } catch (Error& e) {
    e.setMessage("closed-loop CSV '" + path + "': " + e.what() + "; nothing written");
    throw;
  }
  file.commit();
}

/// A CSV file read back: the header names and the rows of numbers.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Index of a column by name. \throws InvalidInputError if there is none.
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw InvalidInputError("CSV: no column '" + name + "'");
  }
};

/// The largest CSV readCsv() reads, in bytes: 256 MiB, at least 460 000 rows of the 25 columns of
/// an open-loop trajectory (at most 23 characters a field; a 77-minute run at dt_out = 0.01 s),
/// beyond what a replay page holds.
inline constexpr std::uintmax_t kMaxCsvFileBytes = std::uintmax_t{256} << 20;

/// Reads a numeric CSV with a header line (as written by TrajectoryCsvWriter), a regular file of
/// at most kMaxCsvFileBytes.
/// \throws IoError naming the file for a file that cannot be opened, is not a regular file (a
///         directory, a device, a FIFO) or is too large; InvalidInputError naming the file, and
///         the line and column of the first problem, for an empty file, a row of another
///         length, a field that is no number.
inline CsvTable readCsv(const std::string& path) {
  if (const std::string problem = detail::inputFileProblem(path, kMaxCsvFileBytes); !problem.empty())
    throw IoError("CSV '" + path + "': " + problem);
  std::ifstream in(path);
  if (!in) throw IoError("CSV '" + path + "': cannot open the file");
  CsvTable t;
  std::uintmax_t bytes = 0;  // read so far: the limit holds also where the size is unknown (/proc)
  auto next = [&](std::string& line) {
    if (!std::getline(in, line)) return false;
    bytes += line.size() + 1;
    if (bytes > kMaxCsvFileBytes)
      throw IoError("CSV '" + path + "': " +
                               detail::tooLargeMessage("over " + std::to_string(kMaxCsvFileBytes), kMaxCsvFileBytes));
    return true;
  };
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::string cur;
    for (char c : s) {
      if (c == ',') f.push_back(cur), cur.clear();
      else if (c != '\r') cur += c;
    }
    f.push_back(cur);
    return f;
  };
  if (!next(line)) throw InvalidInputError("CSV '" + path + "': empty file, expected a header");
  t.header = split(line);
  long lineno = 1;
  while (next(line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != t.header.size())
      throw InvalidInputError("CSV '" + path + "': line " + std::to_string(lineno) + " has " +
                               std::to_string(f.size()) + " fields, expected " +
                               std::to_string(t.header.size()));
    std::vector<double> row(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || *end != '\0')
        throw InvalidInputError("CSV '" + path + "': line " + std::to_string(lineno) + ", column '" +
                                 t.header[i] + "': expected a number, got '" + f[i] + "'");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace acuav::io
