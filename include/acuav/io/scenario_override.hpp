/// \file scenario_override.hpp
/// \brief The one rule by which a path override reaches the models of a scenario document
///        (`acuav simulate --set`, `acuav sweep --vary` and `--sample`, `acuav params --set`,
///        the overrides of `acuav.simulate()`; docs/scenarios.md, "Plant and controller"):
///         - "params.NAME" (or "params" as a whole) changes the PLANT only: a controller without
///           "params" of its own first gets a copy of the document's nominal ones
///           (pinControllerModel()), so it keeps the scenario's nominal model;
///         - "controller.params.NAME" changes the CONTROLLER's model only;
///         - "model.NAME" changes both to the same value (the shorthand; in open loop the plant).
///        A value is given as PATH=V (set), PATH*=F (the scenario's value times F) or PATH+=D (the
///        scenario's value plus D); applyOverrideOp() (scenario/override_op.hpp) is their
///        arithmetic. Link `acuav::io`.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "acuav/io/json_path.hpp"
#include "acuav/scenario/override_op.hpp"

namespace acuav::io {

/// A resolved override path: the place it names, and for "model.NAME" of a closed loop also the
/// controller's place, written with the same value.
struct OverridePath : JsonPath {
  std::optional<JsonPath> controller;  ///< model.NAME: controller.params.NAME
};

namespace detail {
inline bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }
}  // namespace detail

/// A path into the plant's parameters: "params", "params.NAME", "params[...]".
inline bool isPlantParamsPath(const std::string& path) {
  return path == "params" || detail::startsWith(path, "params.") || detail::startsWith(path, "params[");
}

/// The shorthand "model.NAME" (plant and controller).
inline bool isModelPath(const std::string& path) { return detail::startsWith(path, "model."); }

/// Gives a controller without "params" of its own a copy of the document's nominal plant
/// parameters (as an object), so that a later change of "params" leaves the controller's model
/// as it was. A document without a controller object is left alone.
/// \throws InvalidParameterError for a parameter file that cannot be read.
inline void pinControllerModel(nlohmann::json& doc, const std::string& base_dir) {
  if (!doc.is_object() || !doc.contains("controller") || !doc["controller"].is_object()) return;
  if (doc["controller"].contains("params")) return;
  materializeParams(doc, "controller.params.", base_dir);
}

/// Resolves an override PATH against `doc` by the rule of the file comment: pins the controller's
/// model for a plant path, makes "params" / "controller.params" objects where the path goes into
/// them, and resolves "model.NAME" to "params.NAME" plus (closed loop) "controller.params.NAME".
/// \throws InvalidInputError naming the path (or InvalidParameterError for an unreadable
///         parameter file).
inline OverridePath resolveOverridePath(nlohmann::json& doc, const std::string& base_dir, const std::string& path,
                                        bool any_type) {
  OverridePath out;
  if (path == "model") throw InvalidInputError("path 'model': expected model.NAME (a parameter of the plant and the controller)");
  if (isModelPath(path)) {
    const std::string name = path.substr(6);
    pinControllerModel(doc, base_dir);
    materializeParams(doc, "params.", base_dir);
    static_cast<JsonPath&>(out) = resolveJsonPath("params." + name, doc, any_type);
    const bool closed = doc.is_object() && doc.contains("controller") && doc["controller"].is_object();
    if (closed) out.controller = resolveJsonPath("controller.params." + name, doc, any_type);
    out.text = path;
    out.canonical = "model" + out.canonical.substr(6);  // "params.NAME" -> "model.NAME"
    return out;
  }
  if (isPlantParamsPath(path)) pinControllerModel(doc, base_dir);
  materializeParams(doc, path, base_dir);
  static_cast<JsonPath&>(out) = resolveJsonPath(path, doc, any_type);
  return out;
}

/// Writes `v` at `p` (and at its controller twin) by assignNumber().
inline void assignOverride(nlohmann::json& doc, const OverridePath& p, double v) {
  assignNumber(doc, p, v);
  if (p.controller) assignNumber(doc, *p.controller, v);
}

/// Writes a JSON value (a bool or a string of `--set`) at `p` and at its controller twin.
inline void assignOverride(nlohmann::json& doc, const OverridePath& p, const nlohmann::json& v) {
  doc[p.pointer] = v;
  if (p.controller) doc[p.controller->pointer] = v;
}

}  // namespace acuav::io
