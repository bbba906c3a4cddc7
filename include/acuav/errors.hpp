/// \file errors.hpp
/// \brief The exceptions of acuav. Every exception the library throws is an acuav::Error (a
///        std::runtime_error) whose reason() says why it was thrown; the type says which kind of
///        failure it is:
///
///   type                                  reason()
///   Error                                 any (plain Error: kInvalidCall, kNoConvergence)
///     InvalidInputError                   kInvalidInput
///       InvalidParameterError             kInvalidParameter
///       io::ScenarioError, io::detail::JsonTextError      kInvalidInput (io/)
///     SingularConfigurationError          kSingularConfiguration, kGimbalLock, kNonFiniteResult
///     IntegrationError                    kSolverFailure
///       NonFiniteStateError               kNonFiniteState (integration/common.hpp)
///       StepBudgetError                   kStepBudgetExhausted (integration/common.hpp)
///       CvodeError                        kSolverFailure, with CVODE's flag
///     stewart::ForwardKinematicsError     kInfeasible, kNoConvergence (mechanism/stewart.hpp)
///     IoError                             kFileError
///       io::detail::InputFileError        kFileError (io/input_file.hpp)
///     ScenarioRunError                    its cause's reason, kExternal (scenario/run.hpp)
///
/// Handle a failure by its type or by its reason, never by its message: the messages are for
/// people (they name the value, what was expected and what came) and may be reworded.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace acuav {

/// Why an acuav::Error was thrown.
enum class ErrorReason {
  kInvalidParameter,       ///< a parameter of the model or of a mechanism's geometry
  kInvalidInput,           ///< an argument, option, file or field the library does not accept
  kInvalidCall,            ///< a call the object's state does not allow (e.g. advance() before start())
  kSingularConfiguration,  ///< an ill-conditioned or indefinite system, a singular Stewart pose
  kGimbalLock,             ///< the base's pitch at +-90 deg, where the angles of Eq. (2.9) are singular
  kNonFiniteResult,        ///< a computation with finite input gave NaN or Inf
  kNonFiniteState,         ///< an integrated state, or the rate the dynamics give there, became NaN or Inf
  kStepBudgetExhausted,    ///< a run used up its step budget (max_total_steps)
  kSolverFailure,          ///< the integrator failed (a CVODE failure flag)
  kNoConvergence,          ///< an iteration did not converge (hover trim, Stewart forward kinematics)
  kInfeasible,             ///< Stewart leg lengths that no tilt produces
  kFileError,              ///< a file that cannot be opened, read or written
  kExternal,               ///< an exception from outside the library (a user's callback), wrapped
};

/// The name of a reason in snake case ("gimbal_lock"), as Python's `Error.reason` gives it.
inline const char* errorReasonName(ErrorReason r) {
  switch (r) {
    case ErrorReason::kInvalidParameter: return "invalid_parameter";
    case ErrorReason::kInvalidInput: return "invalid_input";
    case ErrorReason::kInvalidCall: return "invalid_call";
    case ErrorReason::kSingularConfiguration: return "singular_configuration";
    case ErrorReason::kGimbalLock: return "gimbal_lock";
    case ErrorReason::kNonFiniteResult: return "non_finite_result";
    case ErrorReason::kNonFiniteState: return "non_finite_state";
    case ErrorReason::kStepBudgetExhausted: return "step_budget_exhausted";
    case ErrorReason::kSolverFailure: return "solver_failure";
    case ErrorReason::kNoConvergence: return "no_convergence";
    case ErrorReason::kInfeasible: return "infeasible";
    case ErrorReason::kFileError: return "file_error";
    case ErrorReason::kExternal: return "external";
  }
  return "unknown";
}

/// The base of every exception of the library.
class Error : public std::runtime_error {
 public:
  Error(ErrorReason reason, const std::string& what) : std::runtime_error(what), reason_(reason) {}
  ErrorReason reason() const noexcept { return reason_; }
  /// Replaces what(), keeping the type and the reason: a layer that adds context rethrows the
  /// same object (`catch (Error& e) { e.setMessage(prefix + e.what()); throw; }`).
  void setMessage(const std::string& what) { std::runtime_error::operator=(std::runtime_error(what)); }

 private:
  ErrorReason reason_;
};

/// The reason of an exception: its reason() if it is an acuav::Error, else kExternal.
inline ErrorReason reasonOf(const std::exception_ptr& e) {
  try {
    if (e) std::rethrow_exception(e);
  } catch (const Error& err) {
    return err.reason();
  } catch (...) {
  }
  return ErrorReason::kExternal;
}

/// Bad input at the API boundary (an argument, an option, a file, a field); the message names the
/// value, what was expected and what came.
class InvalidInputError : public Error {
 public:
  explicit InvalidInputError(const std::string& what) : Error(ErrorReason::kInvalidInput, what) {}

 protected:
  InvalidInputError(ErrorReason reason, const std::string& what) : Error(reason, what) {}
};

/// Thrown by the model factory and the loaders on invalid parameters; the message names the key.
class InvalidParameterError : public InvalidInputError {
 public:
  explicit InvalidParameterError(const std::string& what)
      : InvalidInputError(ErrorReason::kInvalidParameter, what) {}
};

/// Thrown when the mechanics cannot be solved reliably: kGimbalLock (the base at pitch =
/// +-90 deg), kSingularConfiguration (a mass matrix that is not positive definite, an
/// ill-conditioned matrix, a singular Stewart pose) or kNonFiniteResult (a solve of finite input
/// gave NaN or Inf). The message names the configuration.
class SingularConfigurationError : public Error {
 public:
  explicit SingularConfigurationError(const std::string& what)
      : Error(ErrorReason::kSingularConfiguration, what) {}
  SingularConfigurationError(ErrorReason reason, const std::string& what) : Error(reason, what) {}
};

/// Any failure of an integrator that is not an exception of the user's callables.
class IntegrationError : public Error {
 public:
  IntegrationError(const std::string& what, double t) : Error(ErrorReason::kSolverFailure, what), t_(t) {}
  double time() const { return t_; }  ///< the integrator's time when it failed [s]

 protected:
  IntegrationError(ErrorReason reason, const std::string& what, double t) : Error(reason, what), t_(t) {}

 private:
  double t_;
};

/// A CVODE return flag < 0 (integration/cvode.hpp throws it).
class CvodeError : public IntegrationError {
 public:
  CvodeError(const std::string& what, double t, int flag, std::string flag_name)
      : IntegrationError(ErrorReason::kSolverFailure, what, t), flag_(flag), flag_name_(std::move(flag_name)) {}
  int flag() const { return flag_; }                         ///< e.g. -1
  const std::string& flagName() const { return flag_name_; } ///< e.g. "CV_TOO_MUCH_WORK"

 private:
  int flag_;
  std::string flag_name_;
};

/// A file that cannot be opened, read or written; the message names the file and the cause.
class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(ErrorReason::kFileError, what) {}
};

namespace detail {
/// The accelerations qdd of a solve with finite input are not finite (reducedDynamics()): a
/// SingularConfigurationError (kNonFiniteResult) for a direct call. The integrators' right-hand
/// side reads index() and value() to report the divergence as a NonFiniteStateError.
class NonFiniteAccelerationError : public SingularConfigurationError {
 public:
  NonFiniteAccelerationError(const std::string& what, int index, double value)
      : SingularConfigurationError(ErrorReason::kNonFiniteResult, what), index_(index), value_(value) {}
  int index() const { return index_; }      ///< the first non-finite entry, qdd[index()]
  double value() const { return value_; }   ///< its value (NaN or +-Inf)

 private:
  int index_;
  double value_;
};
}  // namespace detail

}  // namespace acuav
