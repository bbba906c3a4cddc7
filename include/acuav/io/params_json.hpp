/// \file params_json.hpp
/// \brief JSON parameter files: load a Model from a file or a string, and write one back.
///
/// This is the only core header that includes nlohmann/json (link `acuav::io`).
///
/// A parameter file is one JSON object whose keys are exactly the names of
/// ACUAV_MODEL_PARAMETERS (model.hpp): `m1 ... omega_switch`, `gamma`, `phi3pp`. Every key is
/// optional; a key that is given overrides the Table 6.1 default. When `omega_switch` is not
/// given it is derived from the (possibly overridden) drag fits, `Model::dragFitCrossing()`, and
/// the model remembers that (Model::omegaSwitchGiven() is false), so toJson() leaves it out.
/// `//` and `/* */` comments are allowed (nlohmann's `ignore_comments`).
///
/// Every error throws acuav::InvalidParameterError with a one-line message that names the key or
/// the file and says what was expected and what came:
///   - missing or unreadable file (names the path), not a regular file (a directory, a device,
///     a FIFO), a file over kMaxJsonFileBytes (64 MiB), empty file, binary data,
///   - malformed or truncated JSON (with the parser's byte position), arrays and objects nested
///     deeper than kMaxJsonDepth (64 levels),
///   - top level not an object, unknown key (with the closest known key), duplicate key,
///   - a value that is not a number (string, boolean, null, array, object),
///   - a number that is not finite (1e999 overflows a double to inf),
///   - everything building a Model rejects (non-positive mass, J31 != J32, ...).
/// the model's validation warnings (Model::warnings()) (e.g. the triangle inequality of the Table 6.1 rotor inertia,
/// erratum 5) are appended to `*warnings` when it is given.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/atomic_file.hpp"
#include "acuav/io/json_reader.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/model.hpp"

namespace acuav::io {

namespace detail {

/// Every parameter name, in the order of ACUAV_MODEL_PARAMETERS.
inline const std::vector<std::string>& parameterNames() {
  static const std::vector<std::string> names = {
#define ACUAV_NAME_FIELD(name, def, kind) #name,
      ACUAV_MODEL_PARAMETERS(ACUAV_NAME_FIELD)
#undef ACUAV_NAME_FIELD
  };
  return names;
}

/// The parameter name closest to `key`, or "" when none is a plausible typo.
inline std::string closestKey(const std::string& key) { return closestName(key, parameterNames()); }

/// Parses the text of a parameter file: parseJsonStrict() with the errors as
/// InvalidParameterError in the wording of the parameter loader.
inline nlohmann::json parseText(const std::string& text) {
  try {
    return parseJsonStrict(text);
  } catch (const JsonTextError& e) {
    using K = JsonTextError::Kind;
    switch (e.kind()) {
      case K::kEmpty:
        throw InvalidParameterError("expected a JSON object of parameters, got an empty text");
      case K::kOverflow:
      case K::kTooDeep:
        throw InvalidParameterError(
            (e.field().empty() ? std::string("a value") : "parameter '" + e.field() + "'") + ": " + e.what());
      case K::kDuplicateKey: throw InvalidParameterError("parameter '" + e.field() + "': " + e.what());
      case K::kBinary:
      case K::kMalformed: break;
    }
    throw InvalidParameterError(e.what());
  }
}

}  // namespace detail

namespace detail {
/// Whether a validation warning of the model concerns a key that `j` sets: a warning that names its
/// parameters in parentheses ("inertia of B3 (J31 J32 J33) ...") does only when `j` has one of
/// them; any other warning always does.
inline bool warningConcernsKeys(const std::string& warning, const nlohmann::json& j) {
  const std::size_t open = warning.find('('), close = warning.find(')', open);
  if (open == std::string::npos || close == std::string::npos) return true;
  std::istringstream names(warning.substr(open + 1, close - open - 1));
  bool any_known = false;
  for (std::string n; names >> n;) {
    const auto& known = parameterNames();
    if (std::find(known.begin(), known.end(), n) == known.end()) return true;  // not a list of keys
    any_known = true;
    if (j.contains(n)) return true;
  }
  return !any_known;
}
}  // namespace detail

/// Which of the model's validation warnings (Model::warnings()) a loader reports.
enum class ModelWarnings {
  kAll,         ///< every warning, also about Table 6.1 values the file does not set
  kSetKeysOnly  ///< only those about keys the file sets (the CLI and the scenario loader)
};

/// Builds a Model from a parsed JSON object: Table 6.1 defaults, overridden by every key of `j`.
/// \param[in]  j        a JSON object whose keys are the ACUAV_MODEL_PARAMETERS names.
/// \param[out] warnings if not null, the model's validation warnings (Model::warnings()) are appended.
/// \param[in]  opt      the validation options the Model is built with.
/// \param[in]  which    kSetKeysOnly: drop the warnings about parameters `j` does not set (the
///                      Table 6.1 rotor inertia of erratum 5 in a file that changes only m1).
/// \throws InvalidParameterError naming the key (unknown, not a number, not finite, invalid).
/// \note An already-parsed object cannot reveal duplicate keys; the text overloads detect them.
inline Model modelFromJson(const nlohmann::json& j, std::vector<std::string>* warnings = nullptr,
                           Model::ValidateOptions opt = {}, ModelWarnings which = ModelWarnings::kAll) {
  if (!j.is_object())
    throw InvalidParameterError("expected a JSON object of parameters at the top level, got " +
                                detail::describe(j));
  // Type and key checks come first, so that an error names the key the user wrote.
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const auto& names = detail::parameterNames();
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      std::string msg = "unknown parameter '" + key + "'";
      const std::string near = detail::closestKey(key);
      if (!near.empty()) {
        msg += "; did you mean '" + near + "'?";
      } else {
        msg += "; expected one of:";
        for (const auto& n : names) msg += " " + n;
      }
      throw InvalidParameterError(msg);
    }
    const auto& v = it.value();
    if (!v.is_number())
      throw InvalidParameterError("parameter '" + key + "': expected a number, got " +
                                  detail::describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d))
      throw InvalidParameterError("parameter '" + key + "': expected a finite number, got " +
                                  formatNumber(d) +
                                  (std::isinf(d) ? " (the number overflows a double)" : ""));
  }

  ModelParameters p;  // Table 6.1
#define ACUAV_READ_FIELD(name, def, kind) \
  if (const auto it = j.find(#name); it != j.end()) p.name = it->get<double>();
  ACUAV_MODEL_PARAMETERS(ACUAV_READ_FIELD)
#undef ACUAV_READ_FIELD
  p.omega_switch_given = j.contains("omega_switch");  // else derived from the overrides

  Model m(p, opt);
  if (warnings)
    for (const std::string& msg : m.warnings())
      if (which == ModelWarnings::kAll || detail::warningConcernsKeys(msg, j)) warnings->push_back(msg);
  return m;
}

/// Builds a Model from JSON text (see the file comment for the format and the errors).
/// \throws InvalidParameterError also for empty, binary or malformed text and duplicate keys.
inline Model modelFromJson(const std::string& text, std::vector<std::string>* warnings = nullptr,
                           Model::ValidateOptions opt = {}, ModelWarnings which = ModelWarnings::kAll) {
  return modelFromJson(detail::parseText(text), warnings, opt, which);
}

/// Overload for string literals (which would otherwise be ambiguous between the two above).
inline Model modelFromJson(const char* text, std::vector<std::string>* warnings = nullptr,
                           Model::ValidateOptions opt = {}, ModelWarnings which = ModelWarnings::kAll) {
  return modelFromJson(std::string(text), warnings, opt, which);
}

/// Reads a parameter file. Every error message starts with the path.
/// \throws InvalidParameterError when the file is missing, unreadable, not a regular file, over
///         kMaxJsonFileBytes, or its content is invalid.
inline Model loadModel(const std::string& path, std::vector<std::string>* warnings = nullptr,
                       Model::ValidateOptions opt = {}, ModelWarnings which = ModelWarnings::kAll) {
  std::string text;
  try {
    text = detail::readInputFile(path, kMaxJsonFileBytes);
  } catch (const detail::InputFileError& e) {
    throw InvalidParameterError(e.cannotOpen() ? "cannot open parameter file '" + path + "': " + e.what()
                                               : "parameter file '" + path + "': " + e.what());
  }
  try {
    return modelFromJson(text, warnings, opt, which);
  } catch (const InvalidParameterError& e) {
    throw InvalidParameterError("parameter file '" + path + "': " + e.what());
  }
}

/// Every parameter of `m` (all ACUAV_MODEL_PARAMETERS keys; omega_switch only when it was given,
/// Model::omegaSwitchGiven()), so that `modelFromJson(toJson(m))` reproduces `m` exactly
/// (nlohmann writes round-trip doubles) and a derived omega_switch stays derived: toJson(m) with
/// another pM1 reads back with the crossing of the new fits.
inline nlohmann::json toJson(const Model& m) {
  nlohmann::json j = nlohmann::json::object();
#define ACUAV_WRITE_FIELD(name, def, kind) j[#name] = m.name();
  ACUAV_MODEL_PARAMETERS(ACUAV_WRITE_FIELD)
#undef ACUAV_WRITE_FIELD
  if (!m.omegaSwitchGiven()) j.erase("omega_switch");  // derived: the reader derives it again
  return j;
}

/// Writes `toJson(m)` to `path`, indented, through AtomicFile (a temporary file renamed at the
/// end), so a failed write leaves a previous file intact.
/// \throws InvalidParameterError naming the path when the file cannot be written.
inline void saveModel(const Model& m, const std::string& path) {
  try {
    AtomicFile out(path);
    out.stream() << toJson(m).dump(2) << "\n";
    out.commit();
  } catch (const std::exception& e) {  // AtomicFile: invalid_argument (path), runtime_error (write)
    throw InvalidParameterError(std::string("cannot write parameter file: ") + e.what());
  }
}

}  // namespace acuav::io
