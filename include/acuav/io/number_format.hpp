/// \file number_format.hpp
/// \brief The one number formatter of acuav's files and messages (std::to_chars, no locale):
///        17 significant digits for data (reads back to the same double), or fewer for reports;
///        and the strict parser of one number given as text (command-line values, `--set`).
///        Needs the standard library only.
#pragma once

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

#include "acuav/errors.hpp"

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

/// "[a, b, c]": the elements v(0) ... v(n-1) of a vector (an Eigen vector, a matrix row) with
/// 17 significant digits (formatNumber()), for JSON output.
template <typename Vector>
std::string jsonArray(const Vector& v) {
  std::string s = "[";
  for (decltype(v.size()) i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    appendNumber(s, v(i), 17);
  }
  return s + "]";
}

/// Parses one finite number; `what` names it in the message ("--q element 3 (phi1')"; empty:
/// no name). Accepts what strtod accepts (decimal, exponent, leading sign), rejects trailing
/// junk, NaN, Inf and overflow (1e999).
/// \throws InvalidInputError "<what>: expected a number, got 'x'".
inline double parseFiniteNumber(const std::string& what, const std::string& token) {
  const std::string prefix = what.empty() ? std::string() : what + ": ";
  const char* s = token.c_str();
  while (std::isspace(static_cast<unsigned char>(*s))) ++s;
  if (*s == '\0') throw InvalidInputError(prefix + "expected a number, got an empty field");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  const char* rest = end;
  while (std::isspace(static_cast<unsigned char>(*rest))) ++rest;
  if (end == s || *rest != '\0') throw InvalidInputError(prefix + "expected a number, got '" + token + "'");
  if (!std::isfinite(v)) {
    const bool overflow = errno == ERANGE;
    throw InvalidInputError(prefix + "expected a finite number, got '" + token + "'" +
                                (overflow ? " (overflows a double)" : ""));
  }
  return v;
}

}  // namespace acuav::io
