/// \file sweep_file.hpp
/// \brief Test helper: an `acuav sweep` output read back (its first line, the CSV header, the
///        rows as fields; docs/cli.md, "The output").
#pragma once

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace acuav::test {

/// The fields of one CSV line (no quoting: sweep outputs have none).
inline std::vector<std::string> splitFields(const std::string& line, char sep = ',') {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, sep);) f.push_back(x);
  if (!line.empty() && line.back() == sep) f.emplace_back();
  return f;
}

/// A sweep output: the first line, the header and the rows as fields.
struct SweepFile {
  std::string first;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    FAIL("no column " << name);
    return 0;
  }
  /// The field of `run` (0-based row) in column `name`.
  const std::string& at(std::size_t run, const std::string& name) const { return rows.at(run).at(col(name)); }
};

/// Reads `file`; every row must have the header's number of fields.
inline SweepFile readSweepFile(const std::string& file) {
  std::ifstream f(file);
  SweepFile s;
  std::string line;
  std::getline(f, s.first);
  std::getline(f, line);
  s.header = splitFields(line);
  while (std::getline(f, line)) {
    s.rows.push_back(splitFields(line));
    REQUIRE(s.rows.back().size() == s.header.size());
  }
  return s;
}

}  // namespace acuav::test
