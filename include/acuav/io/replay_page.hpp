/// \file replay_page.hpp
/// \brief The data of the 3D replay page (`acuav replay`, docs/replay.md): checks a trajectory
///        CSV, turns it and the model geometry into the page's JSON (schema "acuav-replay/1")
///        and fills the page template built from web/replay/. Needs Eigen and the standard
///        library only; the template file itself is located by the CLI.
///
/// The JSON keeps every number exactly: each value is written as the shortest decimal that reads
/// back to the same double (std::to_chars), so the page's poses equal the CSV's to the last bit.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/trajectory_csv.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "acuav/model.hpp"

namespace acuav::io {

/// The schema tag of the page data.
inline constexpr const char* kReplaySchema = "acuav-replay/1";

/// The propeller radius drawn by the page: APC 9x6 (thesis Section 6.1), 9 in diameter. The
/// model has no such parameter (the rotors enter only through their inertia and the fits).
inline constexpr double kReplayBladeRadius = 0.1143;

/// Columns every replayed CSV must have: t and the 10 generalized coordinates (Eq. 2.5).
inline const std::vector<std::string>& replayRequiredColumns() {
  static const std::vector<std::string> c{"t",     "x",     "y",    "z",    "phi1p", "phi2p",
                                          "phi3p", "phi2",  "phi3", "theta3", "theta4"};
  return c;
}

/// Columns copied into the page when present: rotor speeds (HUD), the closed-loop reference of
/// B and of the yaw (reference path), the Stewart legs and forces of --stewart (arrows).
inline const std::vector<std::string>& replayOptionalColumns() {
  static const std::vector<std::string> c{"theta3_dot", "theta4_dot", "x_ref", "y_ref", "z_ref",
                                          "yaw_ref",    "s1",         "s2",    "s3",    "f1",
                                          "f2",         "f3"};
  return c;
}

/// Checks a CSV read by readCsv() for the replay.
/// \throws InvalidInputError naming the file and the first problem: no data rows, a
///         repeated column, missing required columns (all named), a non-finite value (column,
///         row, t), t decreasing.
inline void validateReplayTable(const CsvTable& table, const std::string& path) {
  const std::string where = "CSV '" + path + "': ";
  for (std::size_t i = 0; i < table.header.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (table.header[i] == table.header[j])
        throw InvalidInputError(where + "column '" + table.header[i] + "' appears twice");
  std::string missing;
  for (const std::string& c : replayRequiredColumns())
    if (std::find(table.header.begin(), table.header.end(), c) == table.header.end())
      missing += (missing.empty() ? "" : ", ") + c;
  if (!missing.empty())
    throw InvalidInputError(where + "missing column(s) " + missing +
                                " (expected a trajectory of `acuav simulate`: t, x ... theta4, ...)");
  if (table.rows.empty()) throw InvalidInputError(where + "no data rows after the header");
  const std::size_t it = table.column("t");
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::vector<double>& row = table.rows[r];
    for (std::size_t c = 0; c < row.size(); ++c)
      if (!std::isfinite(row[c]))
        throw InvalidInputError(where + "data row " + std::to_string(r + 1) + ", column '" +
                                    table.header[c] + "': expected a finite number, got " +
                                    (std::isnan(row[c]) ? "NaN" : "an infinity"));
    if (r > 0 && row[it] < table.rows[r - 1][it]) {
      char a[32], b[32];
      *std::to_chars(a, a + sizeof a - 1, table.rows[r - 1][it]).ptr = '\0';
      *std::to_chars(b, b + sizeof b - 1, row[it]).ptr = '\0';
      throw InvalidInputError(where + "data row " + std::to_string(r + 1) +
                                  ": t decreases (" + a + " s, then " + b + " s)");
    }
  }
}

/// Whether `head`, the first bytes of a file, is the start of an output of `acuav sweep` or
/// `acuav sweep-merge` (io/sweep_csv.hpp) rather than a trajectory: its first line is the
/// format tag "# acuav-sweep/...", or its header starts with the column "run" and has the
/// columns status, reason and t_final of a sweep row.
inline bool isSweepOutput(const std::string& head) {
  if (head.rfind("# acuav-sweep/", 0) == 0) return true;
  const std::string header = head.substr(0, head.find('\n'));
  return header.rfind("run,", 0) == 0 && header.find(",status,reason,t_final,") != std::string::npos;
}

namespace detail {

/// The UTF-8 sequence at s[i] (Unicode Standard, Section 3.9, Table 3-7: no overlong forms, no
/// surrogates, nothing above U+10FFFF): its length 1 ... 4 if it is well formed, else minus the
/// length of its maximal ill-formed subpart (the bytes one U+FFFD replaces).
inline int utf8Sequence(const std::string& s, std::size_t i) {
  const auto byte = [&s](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  int n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c == 0xE0) n = 3, lo = 0xA0;
  else if (c >= 0xE1 && c <= 0xEF) n = 3, hi = c == 0xED ? 0x9F : 0xBF;
  else if (c == 0xF0) n = 4, lo = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) n = 4;
  else if (c == 0xF4) n = 4, hi = 0x8F;
  else return -1;  // 0x80 ... 0xC1, 0xF5 ... 0xFF never start a sequence
  for (int k = 1; k < n; ++k) {
    if (i + static_cast<std::size_t>(k) >= s.size()) return -k;
    const unsigned char d = byte(i + static_cast<std::size_t>(k));
    if (d < (k == 1 ? lo : 0x80) || d > (k == 1 ? hi : 0xBF)) return -k;
  }
  return n;
}

}  // namespace detail

/// The offset of the first byte of `s` that is not part of well-formed UTF-8, or npos.
inline std::size_t invalidUtf8Offset(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const int n = detail::utf8Sequence(s, i);
    if (n < 0) return i;
    i += static_cast<std::size_t>(n);
  }
  return std::string::npos;
}

/// `s` with each maximal ill-formed subpart replaced by U+FFFD (the Unicode recommendation), so
/// that any text, e.g. a file name, can go into the page.
inline std::string replaceInvalidUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const int n = detail::utf8Sequence(s, i);
    if (n > 0) out.append(s, i, static_cast<std::size_t>(n));
    else out += "\xEF\xBF\xBD";  // U+FFFD
    i += static_cast<std::size_t>(n > 0 ? n : -n);
  }
  return out;
}

namespace detail {

/// Shortest round-trip decimal of a finite double (valid JSON: "1e-05", "-0", "3.25").
inline void appendJsonNumber(std::string& out, double v) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

/// A JSON string literal; '<', '>', '&' and the line separators are escaped too, so that the
/// text can sit inside an HTML <script> element.
inline void appendJsonString(std::string& out, const std::string& s) {
  static const char* const hex = "0123456789abcdef";
  out += '"';
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '"') out += "\\\"";
    else if (c == '\\') out += "\\\\";
    else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
      out += "\\u00";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else if (c == 0xE2 && i + 2 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0x80 &&
               (static_cast<unsigned char>(s[i + 2]) == 0xA8 ||
                static_cast<unsigned char>(s[i + 2]) == 0xA9)) {
      out += static_cast<unsigned char>(s[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += static_cast<char>(c);
    }
  }
  out += '"';
}

}  // namespace detail

/// Text for an HTML element or attribute: & < > " ' as character references.
inline std::string htmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

/// The page data (JSON, schema kReplaySchema): title, source, rows, the geometry of the model
/// (metres and radians: b0 d0 l0 h0 h1 c1 c2 tp hf lf h_hub r_shaft gamma phi3pp blade_radius)
/// and the columns of replayRequiredColumns() and those of replayOptionalColumns() present.
/// \pre validateReplayTable(table, ...) passed.
/// \throws InvalidParameterError for an invalid Stewart geometry (gamma, b0, d0, l0);
///         InvalidInputError if `title` or `source` is not UTF-8 (replaceInvalidUtf8()).
inline std::string replayDataJson(const CsvTable& table, const Model& model, const std::string& title,
                                  const std::string& source) {
  (void)stewart::Geometry::fromModel(model);  // validates gamma in (0, pi) and the radii
  for (const std::string* text : {&title, &source})
    if (const std::size_t bad = invalidUtf8Offset(*text); bad != std::string::npos)
      throw InvalidInputError(std::string("replay page: the ") + (text == &title ? "title" : "source") +
                                  " is not UTF-8 (byte " + std::to_string(bad + 1) + ")");
  std::string out;
  out.reserve(64 + table.rows.size() * 24 * 20);
  out += "{\"schema\":";
  detail::appendJsonString(out, kReplaySchema);
  out += ",\"title\":";
  detail::appendJsonString(out, title);
  out += ",\"source\":";
  detail::appendJsonString(out, source);
  out += ",\"rows\":" + std::to_string(table.rows.size());
  out += ",\"geometry\":{";
  const std::pair<const char*, double> geometry[] = {
      {"b0", model.b0()},   {"d0", model.d0()},       {"l0", model.l0()},         {"h0", model.h0()},
      {"h1", model.h1()},   {"c1", model.c1()},       {"c2", model.c2()},         {"tp", model.tp()},
      {"hf", model.hf()},   {"lf", model.lf()},       {"h_hub", model.h_hub()},   {"r_shaft", model.r_shaft()},
      {"gamma", model.gamma()}, {"phi3pp", model.phi3pp()}, {"blade_radius", kReplayBladeRadius}};
  bool first = true;
  for (const auto& [key, value] : geometry) {
    if (!first) out += ',';
    first = false;
    detail::appendJsonString(out, key);
    out += ':';
    detail::appendJsonNumber(out, value);
  }
  out += "},\"columns\":{";
  first = true;
  auto addColumn = [&](const std::string& name) {
    const std::size_t c = table.column(name);
    if (!first) out += ',';
    first = false;
    detail::appendJsonString(out, name);
    out += ":[";
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (r) out += ',';
      detail::appendJsonNumber(out, table.rows[r][c]);
    }
    out += ']';
  };
  for (const std::string& c : replayRequiredColumns()) addColumn(c);
  for (const std::string& c : replayOptionalColumns())
    if (std::find(table.header.begin(), table.header.end(), c) != table.header.end()) addColumn(c);
  out += "}}";
  return out;
}

/// Markers of the page template (web/replay/template.html after web/replay/build.mjs).
inline constexpr const char* kReplayTitleMarker = "<!--ACUAV_TITLE-->";
inline constexpr const char* kReplayDataMarker = "<!--ACUAV_DATA-->";

/// The page: the template with every title marker replaced by the HTML-escaped title and the one
/// data marker by `data_json` (from replayDataJson(), safe inside a <script> element).
/// \throws IoError naming `template_name` if the data marker is missing or repeated.
inline std::string fillReplayTemplate(const std::string& tmpl, const std::string& template_name,
                                      const std::string& title, const std::string& data_json) {
  const std::string data_marker = kReplayDataMarker, title_marker = kReplayTitleMarker;
  const std::size_t d = tmpl.find(data_marker);
  if (d == std::string::npos || tmpl.find(data_marker, d + 1) != std::string::npos)
    throw IoError("replay page template '" + template_name + "': expected exactly one " +
                             data_marker + " (rebuild it from web/replay)");
  const std::string html_title = htmlEscape(title);
  std::string out;
  out.reserve(tmpl.size() + data_json.size() + 4 * html_title.size());
  // Markers are searched in the template only, never in the inserted text.
  auto appendWithTitles = [&](std::size_t from, std::size_t to) {
    while (from < to) {
      const std::size_t m = tmpl.find(title_marker, from);
      if (m == std::string::npos || m >= to) {
        out.append(tmpl, from, to - from);
        return;
      }
      out.append(tmpl, from, m - from);
      out += html_title;
      from = m + title_marker.size();
    }
  };
  appendWithTitles(0, d);
  out += data_json;
  appendWithTitles(d + data_marker.size(), tmpl.size());
  return out;
}

}  // namespace acuav::io
