/// \file json_path.hpp
/// \brief Dotted paths into a scenario's JSON ("controller.gains.altitude.kp",
///        "torques.T1c3.points[1][1]" or "...points.1.1"): the places `acuav sweep --vary` and
///        `acuav simulate --set` change. Link `acuav::io`.
///
/// A path names keys joined by '.' and array elements as [i] (or .i). Array elements must
/// exist; an object key that is absent is created by assignment (the strict scenario loader
/// then rejects it if the schema has no such key). "params.NAME" and "controller.params.NAME"
/// work whatever form the file's "params" has (materializeParams()).
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "acuav/io/json_reader.hpp"
#include "acuav/io/params_json.hpp"

namespace acuav::io {

/// A resolved path.
struct JsonPath {
  std::string text;                      ///< as given
  std::string canonical;                 ///< keys joined by '.', indices as [i]
  nlohmann::json::json_pointer pointer;  ///< the same place as a JSON pointer
  bool exists = false;                   ///< the document has a value there
  bool integer = false;                  ///< it holds an integer (e.g. integrator.max_steps)
  std::string missing;                   ///< !exists: "no key 'k' in 'a.b' (it has: ...)"
};

/// Resolves `text` against `doc` (see the file comment). An existing value must be a number
/// unless `any_type`.
/// \throws InvalidInputError "path '<text>': ..." for a malformed path, an index out of
///         range, a step into a value that is no object or array, or a value that is no number.
inline JsonPath resolveJsonPath(const std::string& text, const nlohmann::json& doc, bool any_type = false) {
  JsonPath out;
  out.text = text;
  auto fail = [&](const std::string& msg) { throw InvalidInputError("path '" + text + "': " + msg); };
  if (text.empty()) fail("expected a dotted PATH, got an empty one");
  const nlohmann::json* node = &doc;
  auto where = [&] { return out.canonical.empty() ? std::string("the top level") : "'" + out.canonical + "'"; };
  auto isDigits = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  auto stepIndex = [&](const std::string& digits) {
    if (!node) fail(where() + " does not exist; no index " + digits);
    if (!isDigits(digits) || digits.size() > 9) fail("expected an array index [0, 1, ...], got '" + digits + "'");
    const std::size_t k = std::stoul(digits);
    if (!node->is_array()) fail(where() + " is " + detail::describe(*node) + ", not an array; no index " + digits);
    if (k >= node->size()) fail(where() + " has " + std::to_string(node->size()) + " elements; no index " + digits);
    node = &(*node)[k];
    out.pointer /= k;
    out.canonical += "[" + digits + "]";
  };
  std::size_t i = 0;
  while (i <= text.size()) {
    const std::size_t end = text.find_first_of(".[", i);
    const std::string key = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) fail("empty key at character " + std::to_string(i + 1) + "; expected keys separated by '.'");
    if (key.find_first_of("], \t\"#=") != std::string::npos) fail("unexpected character in the key '" + key + "'");
    if (node && node->is_array() && isDigits(key)) {
      stepIndex(key);
    } else if (!node) {  // below a key that is created
      out.pointer /= key;
      out.canonical += "." + key;
    } else {
      if (!node->is_object()) fail(where() + " is " + detail::describe(*node) + ", not an object; no key '" + key + "'");
      const auto it = node->find(key);
      if (it == node->end()) {
        std::string keys;
        for (auto k = node->begin(); k != node->end(); ++k) keys += (keys.empty() ? "" : ", ") + k.key();
        out.missing = "no key '" + key + "' in " + where() + (keys.empty() ? "" : " (it has: " + keys + ")");
        node = nullptr;
      } else {
        node = &*it;
      }
      out.pointer /= key;
      out.canonical += (out.canonical.empty() ? "" : ".") + key;
    }
    i = end == std::string::npos ? text.size() : end;
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string::npos) fail("unclosed '[' at character " + std::to_string(i + 1));
      stepIndex(text.substr(i + 1, close - i - 1));
      i = close + 1;
    }
    if (i >= text.size()) break;
    if (text[i] != '.') fail("expected '.' or '[' at character " + std::to_string(i + 1) + ", got '" + text[i] + "'");
    ++i;
    if (i == text.size()) fail("ends in '.'; expected a key after it");
  }
  out.exists = node != nullptr;
  if (node && !any_type && !node->is_number())
    fail("'" + out.canonical + "' is " + detail::describe(*node) + "; expected a number there");
  out.integer = node && node->is_number_integer();
  return out;
}

/// Writes `v` at `p` (creating absent keys): as an integer where the document holds an integer,
/// or the key is absent, and v is whole (so that an absent integer setting such as
/// integrator.max_steps can be set; a real-valued setting reads an integer too), else as a double.
inline void assignNumber(nlohmann::json& doc, const JsonPath& p, double v) {
  if ((p.integer || !p.exists) && v == std::floor(v) && std::abs(v) < 9e15)
    doc[p.pointer] = static_cast<std::int64_t>(v);
  else doc[p.pointer] = v;
}

/// Makes "params" (when `path` starts with "params.") or "controller.params" (with
/// "controller.params.") an object of parameters, so that a path can name any parameter:
/// "thesis" or absent -> {} (Table 6.1), a file name -> the file's object (relative to
/// `base_dir`); an absent "controller.params" -> a copy of the plant's. The document then
/// describes the same models.
/// \throws InvalidParameterError for a parameter file that cannot be read.
inline void materializeParams(nlohmann::json& doc, const std::string& path, const std::string& base_dir) {
  if (!doc.is_object()) return;
  auto asObject = [&](const nlohmann::json& p) -> nlohmann::json {
    if (p.is_object()) return p;
    if (p.is_string() && p.get<std::string>() != "thesis") {
      std::filesystem::path f(p.get<std::string>());
      if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
      const std::string text = detail::readTextFile<InvalidParameterError>(f.string(), "parameter file '" + f.string() + "'");
      return detail::parseText(text);
    }
    if (p.is_string() || p.is_null()) return nlohmann::json::object();
    return p;  // a wrong type: the loader names it
  };
  auto starts = [&](const char* prefix) { return path.rfind(prefix, 0) == 0; };
  if (starts("params.") || starts("params[")) {
    doc["params"] = asObject(doc.contains("params") ? doc["params"] : nlohmann::json());
  } else if (starts("controller.params.") && doc.contains("controller") && doc["controller"].is_object()) {
    nlohmann::json& c = doc["controller"];
    c["params"] = asObject(c.contains("params") ? c["params"] : (doc.contains("params") ? doc["params"] : nlohmann::json()));
  }
}

}  // namespace acuav::io
