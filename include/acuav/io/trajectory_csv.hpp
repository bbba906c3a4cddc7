/// \file trajectory_csv.hpp
/// \brief Trajectory CSV files: one row per output time, comma-separated, SI units and radians,
///        17 significant digits (every double reads back exactly). Needs Eigen only.
///
/// Columns: `t`, the 20 states (`x ... theta4`, then `x_dot ... theta4_dot`), the 4 torques
/// (`T1c3 Tc22 T233 T243`), then any column groups added with addColumns() (the reactions
/// `F1c1 ... M242` with addReactionColumns(); later e.g. the Stewart legs).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/integration/common.hpp"

namespace acuav::io {

/// Writes trajectory rows to a stream.
class TrajectoryCsvWriter {
 public:
  /// Computes the values of one column group for a row; `out` has room for names.size().
  using ColumnFunction = std::function<void(double t, const VecX& x, const VecTau<double>& Q, double* out)>;

  explicit TrajectoryCsvWriter(std::ostream& os) : os_(os) {}

  /// The 25 fixed columns: t, the 20 states, the 4 torques.
  static std::vector<std::string> baseColumns() {
    std::vector<std::string> c{"t"};
    for (const auto& n : stateNames()) c.push_back(n);
    for (const char* n : kTorqueNames) c.emplace_back(n);
    return c;
  }

  /// Appends a column group (before writeHeader()).
  void addColumns(std::vector<std::string> names, ColumnFunction fn) {
    if (header_written_) throw std::logic_error("TrajectoryCsvWriter: addColumns() after writeHeader()");
    groups_.push_back({std::move(names), std::move(fn)});
  }

  /// All column names, in order.
  std::vector<std::string> columns() const {
    std::vector<std::string> c = baseColumns();
    for (const auto& g : groups_) c.insert(c.end(), g.names.begin(), g.names.end());
    return c;
  }

  void writeHeader() {
    const std::vector<std::string> c = columns();
    for (std::size_t i = 0; i < c.size(); ++i) os_ << (i ? "," : "") << c[i];
    os_ << '\n';
    header_written_ = true;
  }

  /// Writes one row. \throws NonFiniteStateError for a non-finite state, std::runtime_error
  /// for any other non-finite value (nothing of the row is written then).
  void writeRow(double t, const VecX& x, const VecTau<double>& Q) {
    acuav::detail::requireFiniteState(t, x, "trajectory row");
    line_.clear();
    append(t, "t", t);
    for (int i = 0; i < kNx; ++i) append(x[i], stateNames()[static_cast<std::size_t>(i)].c_str(), t);
    for (int i = 0; i < kNQ; ++i) append(Q[i], kTorqueNames[static_cast<std::size_t>(i)], t);
    for (auto& g : groups_) {
      buf_.assign(g.names.size(), 0.0);
      g.fn(t, x, Q, buf_.data());
      for (std::size_t i = 0; i < g.names.size(); ++i) append(buf_[i], g.names[i].c_str(), t);
    }
    line_ += '\n';
    os_ << line_;
    ++rows_;
  }

  long rows() const { return rows_; }

 private:
  struct Group {
    std::vector<std::string> names;
    ColumnFunction fn;
  };
  void append(double v, const char* name, double t) {
    if (!std::isfinite(v)) {
      std::ostringstream os;
      os.precision(17);
      os << "non-finite value in column '" << name << "' at t = " << t << " s: " << v;
      throw std::runtime_error(os.str());
    }
    char b[40];
    // Same text as printf("%.17g") (17 significant digits, round-trip exact), and faster
    // (docs/performance.md, "Figures formerly quoted in the headers").
    const std::to_chars_result r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 17);
    if (!line_.empty()) line_ += ',';
    line_.append(b, static_cast<std::size_t>(r.ptr - b));
  }

  std::ostream& os_;
  std::vector<Group> groups_;
  std::vector<double> buf_;
  std::string line_;
  bool header_written_ = false;
  long rows_ = 0;
};

/// Adds the 20 reactions R (F1c1 ... M242, Eq. 3.85) of forwardDynamics at each row.
inline void addReactionColumns(TrajectoryCsvWriter& w, const Model& model, const LoadOptions& loads) {
  std::vector<std::string> names(kReactionNames.begin(), kReactionNames.end());
  auto ws = std::make_shared<DynamicsWorkspaceTpl<double>>();
  w.addColumns(std::move(names), [model, loads, ws](double, const VecX& x, const VecTau<double>& Q, double* out) {
    const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
    const DynamicsResult r = forwardDynamics(model, q, qd, Q, loads, *ws);
    for (int i = 0; i < kNR; ++i) out[i] = r.R[i];
  });
}

/// A CSV file read back: the header names and the rows of numbers.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Index of a column by name. \throws std::out_of_range if there is none.
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::out_of_range("CSV: no column '" + name + "'");
  }
};

/// Reads a numeric CSV with a header line (as written by TrajectoryCsvWriter).
/// \throws std::runtime_error naming the file, line and column of the first problem.
inline CsvTable readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("CSV '" + path + "': cannot open the file");
  CsvTable t;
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
  if (!std::getline(in, line)) throw std::runtime_error("CSV '" + path + "': empty file, expected a header");
  t.header = split(line);
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != t.header.size())
      throw std::runtime_error("CSV '" + path + "': line " + std::to_string(lineno) + " has " +
                               std::to_string(f.size()) + " fields, expected " +
                               std::to_string(t.header.size()));
    std::vector<double> row(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || *end != '\0')
        throw std::runtime_error("CSV '" + path + "': line " + std::to_string(lineno) + ", column '" +
                                 t.header[i] + "': expected a number, got '" + f[i] + "'");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace acuav::io
