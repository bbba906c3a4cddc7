/// \file override_op.hpp
/// \brief How a value becomes the value at a scenario path: PATH=V sets it, PATH*=F makes it the
///        scenario's value times F (a relative change), PATH+=D the scenario's value plus D (the
///        rule of `acuav sweep --vary` and `--sample`, and of `acuav.sweep()`'s vary and sample).
///        Needs the standard library only.
#pragma once

#include <optional>
#include <string>

namespace acuav {

/// How a value becomes the value at PATH: PATH=V, PATH*=F, PATH+=D.
enum class OverrideOp { kSet, kScale, kAdd };

/// "=", "*=", "+=".
inline const char* overrideOpText(OverrideOp op) {
  return op == OverrideOp::kScale ? "*=" : op == OverrideOp::kAdd ? "+=" : "=";
}

/// `base` (the scenario's value at the path) combined with `x` by `op`.
inline double applyOverrideOp(OverrideOp op, double base, double x) {
  return op == OverrideOp::kScale ? base * x : op == OverrideOp::kAdd ? base + x : x;
}

/// "PATH=V", "PATH*=V" or "PATH+=V" split at its first '='.
struct OverrideText {
  std::string path;   ///< before "=", "*=" or "+="
  OverrideOp op = OverrideOp::kSet;
  std::string value;  ///< after it
};

/// Splits `arg` at its first '='; empty when it has none or nothing before it.
inline std::optional<OverrideText> splitOverride(const std::string& arg) {
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) return std::nullopt;
  const char mark = arg[eq - 1];
  OverrideText t;
  t.op = mark == '*' ? OverrideOp::kScale : mark == '+' ? OverrideOp::kAdd : OverrideOp::kSet;
  t.path = arg.substr(0, t.op == OverrideOp::kSet ? eq : eq - 1);
  t.value = arg.substr(eq + 1);
  if (t.path.empty()) return std::nullopt;
  return t;
}

}  // namespace acuav
