/// \file number_format.hpp
/// \brief The one number formatter of acuav's files and messages (std::to_chars, no locale):
///        17 significant digits for data (reads back to the same double), or fewer for reports.
///        Needs the standard library only.
#pragma once

#include <charconv>
#include <string>
#include <system_error>

namespace acuav::io {

/// Appends `v` with `digits` significant digits in the shortest of fixed and exponent notation,
/// the text of printf("%.<digits>g") ("0.1", "1e-08", "nan", "inf").
inline void appendNumber(std::string& out, double v, int digits = 17) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

/// `v` with 17 significant digits: the decimal text reads back to the same double (CSV, JSON
/// values, the sweep's first line).
inline std::string formatNumber(double v) {
  std::string s;
  appendNumber(s, v, 17);
  return s;
}

/// `v` with `digits` significant digits (messages and one-screen summaries, e.g. "0.0145").
inline std::string formatShort(double v, int digits = 6) {
  std::string s;
  appendNumber(s, v, digits);
  return s;
}

}  // namespace acuav::io
