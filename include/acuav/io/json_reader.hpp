/// \file json_reader.hpp
/// \brief The strict JSON reader shared by every loader (parameter files, scenario files): the
///        text checks (empty, binary, malformed, overflow, duplicate keys at any depth, nesting
///        deeper than kMaxJsonDepth), the bounded file read (input_file.hpp), value
///        descriptions and "did you mean" suggestions for the messages, and JsonReader, whose
///        accessors check one field each and throw one line that names it. Link `acuav::io`.
///
/// A message reads `<prefix>: field '<field>': <what was expected>, got <what came>`, e.g.
///   scenario 'open_loop.json': field 'torques.Tc22.points[2][0]': expected a number, got string "1s"
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "acuav/io/input_file.hpp"

namespace acuav::io {

/// The deepest nesting of arrays and objects a JSON input may have (the top-level object counts
/// as 1): 64. The deepest document the loaders read is 5 levels deep; the limit keeps a hostile
/// text (100 000 nested arrays in 400 kB) from reaching code that recurses over a value (the
/// descriptions in the messages, nlohmann's dump()). parseJsonStrict() refuses deeper text while
/// parsing, before the value holds more than this many levels.
inline constexpr std::size_t kMaxJsonDepth = 64;

namespace detail {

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

/// The name of `known` closest to `key`, or "" when none is close enough to be a plausible
/// typo (edit distance at most max(2, |key| / 3)).
inline std::string closestName(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& name : known) {
    const std::size_t d = editDistance(key, name);
    if (d < best_d) best_d = d, best = name;
  }
  return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : std::string();
}

/// "; did you mean 'x'?" or "; expected one of: a b c" for an unknown `key`.
inline std::string suggestion(const std::string& key, const std::vector<std::string>& known) {
  const std::string near = closestName(key, known);
  if (!near.empty()) return "; did you mean '" + near + "'?";
  std::string msg = "; expected one of:";
  for (const auto& k : known) msg += " " + k;
  return msg;
}

/// A short, printable description of a JSON value: `string "abc"`, `boolean true`, `null`, ...
inline std::string describe(const nlohmann::json& v) {
  std::string dump = v.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  if (dump.size() > 60) dump.replace(57, std::string::npos, "...");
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

/// An error of parseJsonStrict(): its kind, the field where it happened (dotted keys and [i]
/// indices from the top level, e.g. "time.t_end" or "torques.T1c3.points[2][0]"; empty when
/// unknown) and a message without the file name. The loaders rephrase it in their own error type.
class JsonTextError : public InvalidInputError {
 public:
  enum class Kind { kEmpty, kBinary, kMalformed, kOverflow, kDuplicateKey, kTooDeep };
  JsonTextError(Kind kind, std::string field, const std::string& msg)
      : InvalidInputError(msg), kind_(kind), field_(std::move(field)) {}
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
/// key given twice in one object (which nlohmann would silently resolve to the last), and
/// arrays and objects nested deeper than kMaxJsonDepth (refused from the parser's callback when
/// the level after the limit opens; nlohmann's parser and destructor do not recurse).
/// \throws JsonTextError naming the kind and, where it applies, the field (for kTooDeep the
///         keys down to the first array, at most 80 characters).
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
  auto tooDeep = [&open, &pathOf] {
    std::size_t keys = 0;  // the object frames above the first array: "torques.T1c3.points"
    while (keys < open.size() && !open[keys].array) ++keys;
    std::string field = pathOf(std::min(keys, open.size() - 1));
    if (field.size() > 80) field.replace(77, std::string::npos, "...");
    return JsonTextError(JsonTextError::Kind::kTooDeep, field,
                         "expected at most " + std::to_string(kMaxJsonDepth) +
                             " levels of nested arrays and objects, got more");
  };
  auto elementDone = [&open] {
    if (!open.empty() && open.back().array) ++open.back().index;
  };
  auto callback = [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        open.push_back(Frame{event == E::array_start, 0, {}, {}});
        if (open.size() > kMaxJsonDepth) throw tooDeep();
        break;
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

/// The text of a JSON input file, at most kMaxJsonFileBytes (readInputFile()).
/// \throws Error("<prefix>: ...") for a missing or unreadable file, one that is not a regular
///         file (a directory, a device, a FIFO) or one that is too large.
template <typename Error>
std::string readTextFile(const std::string& path, const std::string& prefix) {
  try {
    return readInputFile(path, kMaxJsonFileBytes);
  } catch (const InputFileError& e) {
    throw Error(prefix + ": " + (e.cannotOpen() ? "cannot open the file: " : "") + e.what());
  }
}

}  // namespace detail

/// Reads the fields of one parsed JSON document; each accessor names the field it reads in its
/// errors, which are `Error` (a std::exception constructible from a string) with one line
/// "<prefix>: field '<field>': <message>".
template <typename Error>
class JsonReader {
 public:
  explicit JsonReader(std::string prefix) : prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw Error(prefix_ + ": field '" + field + "': " + msg);
  }
  [[noreturn]] void failFile(const std::string& msg) const { throw Error(prefix_ + ": " + msg); }

  /// Rejects keys of `obj` not in `known`, suggesting the closest one.
  void requireKnownKeys(const nlohmann::json& obj, const std::string& field,
                        const std::vector<std::string>& known) const {
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (std::find(known.begin(), known.end(), it.key()) == known.end())
        fail(join(field, it.key()), "unknown key" + detail::suggestion(it.key(), known));
  }

  const nlohmann::json& object(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "expected an object, got " + detail::describe(v));
    return v;
  }
  double number(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "expected a number, got " + detail::describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "expected a finite number, got " + v.dump());
    return d;
  }
  double positive(const nlohmann::json& v, const std::string& field) const {
    const double d = number(v, field);
    if (!(d > 0)) fail(field, "expected a positive number, got " + v.dump());
    return d;
  }
  long positiveInteger(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number_integer() || v.get<long>() <= 0)
      fail(field, "expected a positive integer, got " + detail::describe(v));
    return v.get<long>();
  }
  bool boolean(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_boolean()) fail(field, "expected true or false, got " + detail::describe(v));
    return v.get<bool>();
  }
  std::string string(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "expected a string, got " + detail::describe(v));
    return v.get<std::string>();
  }
  std::string choice(const nlohmann::json& v, const std::string& field,
                     const std::vector<std::string>& options) const {
    std::string s = string(v, field);
    if (std::find(options.begin(), options.end(), s) == options.end()) {
      std::string msg = "expected one of";
      for (const auto& o : options) msg += " \"" + o + "\"";
      fail(field, msg + ", got \"" + s + "\"");
    }
    return s;
  }

  /// Parses a document with detail::parseJsonStrict(); its errors become `Error`, naming the field
  /// of an overflow, a duplicate key or a nesting too deep.
  nlohmann::json parse(const std::string& text) const {
    try {
      return detail::parseJsonStrict(text);
    } catch (const detail::JsonTextError& e) {
      using K = detail::JsonTextError::Kind;
      if (e.kind() == K::kEmpty) failFile("the file is empty; expected a JSON object");
      if ((e.kind() == K::kDuplicateKey || e.kind() == K::kOverflow || e.kind() == K::kTooDeep) && !e.field().empty())
        fail(e.field(), e.what());
      failFile(e.what());
    }
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  static std::string index(const std::string& a, std::size_t i) { return a + "[" + std::to_string(i) + "]"; }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string prefix_;
};

}  // namespace acuav::io
