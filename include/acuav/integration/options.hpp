/// \file options.hpp
/// \brief IntegratorOptions: the one configuration of an integration (method, tolerances, step
///        limits, Jacobian), and the one table of its names, which the scenario files, the CLI
///        and Python all read. Needs no SUNDIALS: CvodeIntegrator and Rk4Integrator take their
///        own options, built from these (cvodeOptions() in cvode.hpp, rk4Options() in rk4.hpp).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace acuav {

/// The default step budget of one run (IntegratorOptions::max_total_steps, CvodeOptions,
/// Rk4Options): the steps allowed over the whole run, whatever the output interval. The
/// largest count of a shipped scenario is 15 000 (RK4 at 1 ms over 15 s; CVODE: 1 001,
/// docs/scenarios.md, "Step budget"), so a run that needs 13 times that has diverged or was
/// given a step far too small: it fails (StepBudgetError), or, where the count is known before
/// the run (RK4: duration / step; CVODE with max_step: duration / max_step), it is refused up
/// front.
constexpr long kDefaultMaxTotalSteps = 200000;

/// The integrator: "cvode-bdf" (the default everywhere), "cvode-adams", "rk4".
enum class IntegratorMethod { kCvodeBdf, kCvodeAdams, kRk4 };

/// The Newton matrix of a CVODE run.
enum class JacobianMethod {
  kAuto,                      ///< unset: scaled difference quotients in closed loop, CVODE's in open loop
  kDifferenceQuotient,        ///< "difference-quotient" ("dq"): CVODE's own difference quotients
  kScaledDifferenceQuotient,  ///< "scaled-difference-quotient" ("scaled-dq"): acuav's (cvode.hpp)
  kExact                      ///< "exact": AutoDiff (open loop only)
};

/// The configuration of an integration. CVODE reads rtol, atol, max_steps, max_step and
/// jacobian; RK4 reads rk4_step; both read max_total_steps. The defaults are those of a
/// scenario file without an "integrator" block, of `acuav simulate`, of the Simulator and of
/// Python.
struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kCvodeBdf;
  double rtol = 1e-8;          ///< CVODE: relative tolerance (> 0)
  double atol = 1e-10;         ///< CVODE: absolute tolerance, every component (> 0)
  long max_steps = 500000;     ///< CVODE: steps per output interval
  /// Both: steps over the whole run. RK4 (and CVODE with max_step) refuse a run that needs
  /// more before it starts; otherwise the run fails with StepBudgetError.
  long max_total_steps = kDefaultMaxTotalSteps;
  double max_step = 0;         ///< CVODE: largest step [s], 0 = no limit
  double rk4_step = 1e-3;      ///< RK4: fixed step [s]
  JacobianMethod jacobian = JacobianMethod::kAuto;  ///< CVODE's Newton matrix
};

/// One entry of a name table: the name, and the short alias the CLI also accepts (or null).
template <typename E> struct OptionName {
  E value;
  const char* name;
  const char* alias;
};

/// The names of IntegratorMethod.
inline constexpr std::array<OptionName<IntegratorMethod>, 3> kIntegratorMethodNames = {{
    {IntegratorMethod::kCvodeBdf, "cvode-bdf", nullptr},
    {IntegratorMethod::kCvodeAdams, "cvode-adams", nullptr},
    {IntegratorMethod::kRk4, "rk4", nullptr},
}};

/// The names of JacobianMethod (kAuto has none: it is the absence of a choice).
inline constexpr std::array<OptionName<JacobianMethod>, 3> kJacobianMethodNames = {{
    {JacobianMethod::kDifferenceQuotient, "difference-quotient", "dq"},
    {JacobianMethod::kScaledDifferenceQuotient, "scaled-difference-quotient", "scaled-dq"},
    {JacobianMethod::kExact, "exact", nullptr},
}};

namespace detail {
template <typename E, std::size_t N>
std::optional<E> parseOption(const std::array<OptionName<E>, N>& table, const std::string& text) {
  for (const auto& e : table)
    if (text == e.name || (e.alias && text == e.alias)) return e.value;
  return std::nullopt;
}
template <typename E, std::size_t N> const char* optionName(const std::array<OptionName<E>, N>& table, E v) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return "auto";
}
/// The names of a table, in order (without the aliases).
template <typename E, std::size_t N> std::vector<std::string> optionNames(const std::array<OptionName<E>, N>& table) {
  std::vector<std::string> out;
  out.reserve(N);
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}
/// "a|b|c" (with the aliases when `aliases`).
template <typename E, std::size_t N>
std::string optionChoices(const std::array<OptionName<E>, N>& table, bool aliases) {
  std::string out;
  for (const auto& e : table) {
    out += (out.empty() ? "" : "|") + std::string(e.name);
    if (aliases && e.alias) out += "|" + std::string(e.alias);
  }
  return out;
}
}  // namespace detail

/// The method of a name ("cvode-bdf", "cvode-adams", "rk4"), or nothing.
inline std::optional<IntegratorMethod> parseIntegratorMethod(const std::string& text) {
  return detail::parseOption(kIntegratorMethodNames, text);
}
/// The Jacobian of a name or alias ("difference-quotient" or "dq", "scaled-difference-quotient"
/// or "scaled-dq", "exact"), or nothing.
inline std::optional<JacobianMethod> parseJacobianMethod(const std::string& text) {
  return detail::parseOption(kJacobianMethodNames, text);
}
inline const char* integratorMethodName(IntegratorMethod m) { return detail::optionName(kIntegratorMethodNames, m); }
/// The name of a Jacobian ("auto" for kAuto).
inline const char* jacobianMethodName(JacobianMethod j) { return detail::optionName(kJacobianMethodNames, j); }

/// The Jacobian a CVODE run uses: the one given, else acuav's scaled difference quotients in
/// closed loop (fewer steps than CVODE's, docs/performance.md "The Newton matrix of closed-loop
/// runs") and CVODE's own in open loop.
inline JacobianMethod effectiveJacobian(const IntegratorOptions& o, bool closed_loop) {
  if (o.jacobian != JacobianMethod::kAuto) return o.jacobian;
  return closed_loop ? JacobianMethod::kScaledDifferenceQuotient : JacobianMethod::kDifferenceQuotient;
}

}  // namespace acuav
