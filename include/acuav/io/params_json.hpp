/// \file params_json.hpp
/// \brief JSON parameter files: load a Model from a file or a string, and write one back.
///
/// This is the only core header that includes nlohmann/json (link `acuav::io`).
///
/// A parameter file is one JSON object whose keys are exactly the names of
/// ACUAV_MODEL_PARAMETERS (model.hpp): `m1 ... omega_switch`, `gamma`, `phi3pp`. Every key is
/// optional; a key that is given overrides the Table 6.1 default. When `omega_switch` is not
/// given it is recomputed from the (possibly overridden) drag fits, `Model::dragFitCrossing()`.
/// `//` and `/* */` comments are allowed (nlohmann's `ignore_comments`).
///
/// Every error throws acuav::InvalidParameterError with a one-line message that names the key or
/// the file and says what was expected and what came:
///   - missing or unreadable file (names the path), empty file, binary data,
///   - malformed or truncated JSON (with the parser's byte position),
///   - top level not an object, unknown key (with the closest known key), duplicate key,
///   - a value that is not a number (string, boolean, null, array, object),
///   - a number that is not finite (1e999 overflows a double to inf),
///   - everything Model::validate() rejects (non-positive mass, J31 != J32, ...).
/// Model::validate()'s warnings (e.g. the triangle inequality of the Table 6.1 rotor inertia,
/// erratum 5) are appended to `*warnings` when it is given.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/atomic_file.hpp"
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

/// Levenshtein distance, case-insensitive (for "did you mean" suggestions).
inline std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// The known key closest to `key`, or "" when none is close enough to be a plausible typo.
inline std::string closestKey(const std::string& key) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& name : parameterNames()) {
    const std::size_t d = editDistance(key, name);
    if (d < best_d) best_d = d, best = name;
  }
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
  return best_d <= limit ? best : std::string();
}

/// A short, printable description of a JSON value: `string "abc"`, `boolean true`, `null`, ...
inline std::string describe(const nlohmann::json& v) {
  std::string dump = v.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  if (dump.size() > 40) dump.replace(37, std::string::npos, "...");
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return "boolean " + dump;
    case nlohmann::json::value_t::string: return "string " + dump;
    case nlohmann::json::value_t::array: return "array " + dump;
    case nlohmann::json::value_t::object: return "object " + dump;
    case nlohmann::json::value_t::binary: return "binary data";
    default: return dump;
  }
}

inline std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// An error of parseJsonStrict(): its kind, the field where it happened (dotted keys and [i]
/// indices from the top level, e.g. "time.t_end" or "torques.T1c3.points[2][0]"; empty when
/// unknown) and a message without the file name. The loaders rephrase it in their own error type.
class JsonTextError : public std::invalid_argument {
 public:
  enum class Kind { kEmpty, kBinary, kMalformed, kOverflow, kDuplicateKey };
  JsonTextError(Kind kind, std::string field, const std::string& msg)
      : std::invalid_argument(msg), kind_(kind), field_(std::move(field)) {}
  Kind kind() const { return kind_; }
  const std::string& field() const { return field_; }

 private:
  Kind kind_;
  std::string field_;
};

/// Throws when `text` holds control bytes that no JSON text contains (NUL, ...): a binary file.
inline void rejectBinary(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      std::ostringstream os;
      os << "expected a JSON text, got binary data (control byte 0x" << std::hex
         << static_cast<int>(c) << std::dec << " at byte " << i << ")";
      throw JsonTextError(JsonTextError::Kind::kBinary, "", os.str());
    }
  }
}

/// True when a bare word NaN / Inf / Infinity (any case) stands near byte `pos` of `text`.
inline bool nearNonFiniteLiteral(const std::string& text, std::size_t pos) {
  const std::size_t from = pos > 12 ? pos - 12 : 0, to = std::min(text.size(), pos + 12);
  std::string word;
  for (std::size_t i = from; i <= to; ++i) {
    const bool alpha = i < to && std::isalpha(static_cast<unsigned char>(text[i]));
    if (alpha) {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
    } else {
      if (word == "nan" || word == "inf" || word == "infinity") return true;
      word.clear();
    }
  }
  return false;
}

/// nlohmann's message without its "[json.exception.parse_error.101] " tag.
inline std::string untaggedWhat(const std::exception& e) {
  std::string what = e.what();
  if (const auto p = what.find("] "); what.rfind("[json.exception", 0) == 0 && p != std::string::npos)
    what = what.substr(p + 2);
  return what;
}

/// Parses JSON text (comments allowed) strictly: rejects an empty or blank text, binary data,
/// malformed or truncated JSON (with the byte position), numbers that overflow a double, and a
/// key given twice in one object (which nlohmann would silently resolve to the last).
/// \throws JsonTextError naming the kind and, where it applies, the field.
inline nlohmann::json parseJsonStrict(const std::string& text) {
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }))
    throw JsonTextError(JsonTextError::Kind::kEmpty, "", "the text is empty");
  rejectBinary(text);

  // The parser callback sees every key: a stack of the open containers gives the field path.
  struct Frame {
    bool array = false;
    std::size_t index = 0;     // arrays: elements so far
    std::string key;           // objects: the current key
    std::set<std::string> keys;
  };
  std::vector<Frame> open;
  std::string duplicate;
  auto pathOf = [&open](std::size_t frames) {
    std::string p;
    for (std::size_t i = 0; i < frames; ++i) {
      if (open[i].array) p += "[" + std::to_string(open[i].index) + "]";
      else p += (p.empty() ? "" : ".") + open[i].key;
    }
    return p;
  };
  auto elementDone = [&open] {
    if (!open.empty() && open.back().array) ++open.back().index;
  };
  auto callback = [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start: open.push_back(Frame{}); break;
      case E::array_start: open.push_back(Frame{true, 0, {}, {}}); break;
      case E::object_end:
      case E::array_end:
        if (!open.empty()) open.pop_back();
        elementDone();
        break;
      case E::key:
        if (!open.empty() && parsed.is_string()) {
          Frame& f = open.back();
          f.key = parsed.get_ref<const std::string&>();
          if (!f.keys.insert(f.key).second && duplicate.empty()) duplicate = pathOf(open.size());
        }
        break;
      case E::value: elementDone(); break;
    }
    return true;
  };

  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, callback, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    std::ostringstream os;
    os << "malformed JSON at byte " << e.byte << ": " << untaggedWhat(e);
    // JSON has no NaN or Infinity literals; say so when that is what tripped the parser.
    if (nearNonFiniteLiteral(text, e.byte))
      os << " (JSON has no NaN or Infinity; every number must be finite)";
    throw JsonTextError(JsonTextError::Kind::kMalformed, pathOf(open.size()), os.str());
  } catch (const nlohmann::json::out_of_range& e) {
    // nlohmann refuses numbers that overflow a double (406, "number overflow parsing '1e999'").
    throw JsonTextError(JsonTextError::Kind::kOverflow, pathOf(open.size()),
                        "expected a finite number, got one that overflows a double (" +
                            untaggedWhat(e) + ")");
  }
  if (!duplicate.empty())
    throw JsonTextError(JsonTextError::Kind::kDuplicateKey, duplicate,
                        "duplicate key; expected each key at most once, got it twice or more "
                        "(JSON parsers would silently keep the last)");
  return j;
}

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

/// Builds a Model from a parsed JSON object: Table 6.1 defaults, overridden by every key of `j`.
/// \param[in]  j        a JSON object whose keys are the ACUAV_MODEL_PARAMETERS names.
/// \param[out] warnings if not null, Model::validate()'s warnings are appended.
/// \param[in]  opt      passed to Model::validate().
/// \throws InvalidParameterError naming the key (unknown, not a number, not finite, invalid).
/// \note An already-parsed object cannot reveal duplicate keys; the text overloads detect them.
inline Model modelFromJson(const nlohmann::json& j, std::vector<std::string>* warnings = nullptr,
                           Model::ValidateOptions opt = {}) {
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
                                  detail::formatNumber(d) +
                                  (std::isinf(d) ? " (the number overflows a double)" : ""));
  }

  Model m;  // Table 6.1
#define ACUAV_READ_FIELD(name, def, kind) \
  if (const auto it = j.find(#name); it != j.end()) m.name = it->get<double>();
  ACUAV_MODEL_PARAMETERS(ACUAV_READ_FIELD)
#undef ACUAV_READ_FIELD
  if (!j.contains("omega_switch")) m.omega_switch = m.dragFitCrossing();  // from the overrides

  std::vector<std::string> w = m.validate(opt);
  if (warnings) warnings->insert(warnings->end(), w.begin(), w.end());
  return m;
}

/// Builds a Model from JSON text (see the file comment for the format and the errors).
/// \throws InvalidParameterError also for empty, binary or malformed text and duplicate keys.
inline Model modelFromJson(const std::string& text, std::vector<std::string>* warnings = nullptr,
                           Model::ValidateOptions opt = {}) {
  return modelFromJson(detail::parseText(text), warnings, opt);
}

/// Overload for string literals (which would otherwise be ambiguous between the two above).
inline Model modelFromJson(const char* text, std::vector<std::string>* warnings = nullptr,
                           Model::ValidateOptions opt = {}) {
  return modelFromJson(std::string(text), warnings, opt);
}

/// Reads a parameter file. Every error message starts with the path.
/// \throws InvalidParameterError when the file is missing, unreadable, or its content is invalid.
inline Model loadModel(const std::string& path, std::vector<std::string>* warnings = nullptr,
                       Model::ValidateOptions opt = {}) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InvalidParameterError("parameter file '" + path + "': expected a file, got a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InvalidParameterError("cannot open parameter file '" + path +
                                "': " + (err ? std::strerror(err) : "unreadable"));
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InvalidParameterError("cannot read parameter file '" + path + "'");
  try {
    return modelFromJson(text, warnings, opt);
  } catch (const InvalidParameterError& e) {
    throw InvalidParameterError("parameter file '" + path + "': " + e.what());
  }
}

/// Every parameter of `m` (all ACUAV_MODEL_PARAMETERS keys, omega_switch included), so that
/// `modelFromJson(toJson(m))` reproduces `m` exactly (nlohmann writes round-trip doubles).
inline nlohmann::json toJson(const Model& m) {
  nlohmann::json j = nlohmann::json::object();
#define ACUAV_WRITE_FIELD(name, def, kind) j[#name] = m.name;
  ACUAV_MODEL_PARAMETERS(ACUAV_WRITE_FIELD)
#undef ACUAV_WRITE_FIELD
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
