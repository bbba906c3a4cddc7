/// \file sweep.hpp
/// \brief Parameter studies of a scenario: a grid plan (the Cartesian product of axes, run
///        index -> point) and one run -> one summary (status, final state, metrics, targets).
///        A plan only maps a run index to the values of its paths, so other plans (e.g.
///        sampled ones) sit beside GridPlan. Writes no files.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "acuav/scenario/run.hpp"
#include "acuav/scenario/scenario.hpp"

namespace acuav {

/// One axis of a grid: a path (io/json_path.hpp) and the values it takes, either listed or an
/// evenly spaced range that is evaluated on demand (so a long range holds no array).
struct SweepAxis {
  std::string path;            ///< canonical path
  std::vector<double> values;  ///< the values listed, in order; empty for a range
  double a = 0, b = 0;         ///< a range: n values from a to b, both ends included
  std::size_t n = 0;           ///< a range's count (values empty)
  std::string spec;            ///< how it was given, canonical (the sweep file's first line)

  std::size_t size() const { return values.empty() ? n : values.size(); }
  /// Value k: the k-th listed one, or a + (b - a) k / (n - 1) with the last exactly b.
  double value(std::size_t k) const {
    if (!values.empty()) return values[k];
    return k + 1 == n ? b : a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1);
  }
};

/// The Cartesian product of the axes, the first axis varying slowest:
/// run = i1 n2 n3 ... + i2 n3 ... + ... (0-based).
struct GridPlan {
  std::vector<SweepAxis> axes;

  std::size_t runs() const {
    std::size_t n = 1;
    for (const SweepAxis& a : axes) n *= a.size();
    return n;
  }
  /// The values of run `index`, one per axis.
  std::vector<double> point(std::size_t index) const {
    std::vector<double> p(axes.size());
    for (std::size_t a = axes.size(), r = index; a-- > 0;) {
      p[a] = axes[a].value(r % axes[a].size());
      r /= axes[a].size();
    }
    return p;
  }
};

/// What one run of a sweep reports. A failed run keeps the last output time it reached.
struct RunSummary {
  enum class Status { kOk, kEvent, kFailed };
  Status status = Status::kOk;
  std::string reason;           ///< the event, or what failed (short, one line)
  double t = 0;                 ///< the last output time
  VecX x = VecX::Zero();        ///< the state there
  double max_abs_roll = 0, max_abs_pitch = 0, max_abs_phi2 = 0;  ///< over the metrics samples [rad]
  ClosedLoopMetrics metrics;    ///< of a run that finished (ok or event)
  std::vector<TargetResult> targets;
  long steps = 0, rhs_evals = 0;  ///< rhs_evals: every right-hand side (Jacobians included)

  const char* statusName() const {
    return status == Status::kOk ? "ok" : status == Status::kEvent ? "event" : "failed";
  }
};

/// Whether a run passes: every target met (a run without metrics meets none) when the scenario
/// has targets, else status ok.
inline bool sweepPassed(const RunSummary& r, bool no_targets) {
  if (r.status == RunSummary::Status::kFailed) return false;
  if (no_targets) return r.status == RunSummary::Status::kOk;
  return std::all_of(r.targets.begin(), r.targets.end(), [](const TargetResult& t) { return t.passed; });
}

/// The Wilson score interval of a binomial proportion k / n at 95 % (z = 1.959963984540054, the
/// 97.5 % normal quantile): (p + z^2/2n -+ z sqrt(p (1 - p)/n + z^2/4n^2)) / (1 + z^2/n).
inline std::pair<double, double> wilsonInterval(std::size_t k, std::size_t n) {
  if (n == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double denom = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

/// A short reason for a failed run, from the exception's type and reason() and the time the
/// integrator reached: "CVODE <flag> at t = ...", "non-finite <component> at t = ...",
/// "gimbal lock at t = ...", "singular configuration at t = ...", else `what`.
inline std::string failureReason(const std::exception_ptr& cause, const std::string& what, double t_reached) {
  const std::string at = " at t = " + detail::shortNumber(t_reached) + " s";
  try {
    if (cause) std::rethrow_exception(cause);
  } catch (const CvodeError& c) {
    return "CVODE " + c.flagName() + at;
  } catch (const NonFiniteStateError& n) {
    return "non-finite " + n.componentName() + " at t = " + detail::shortNumber(n.time()) + " s";
  } catch (const Error& e) {
    switch (e.reason()) {
      case ErrorReason::kGimbalLock: return "gimbal lock" + at;
      case ErrorReason::kSingularConfiguration:
      case ErrorReason::kNonFiniteResult: return "singular configuration" + at;
      default: break;
    }
  } catch (...) {
  }
  return what;
}

/// Runs `s` without output rows: a failure of the run becomes Status::kFailed, not an exception.
/// \throws InvalidInputError for a scenario validateScenario() rejects.
inline RunSummary summarizeRun(const Scenario& s) {
  RunSummary out;
  validateScenario(s);
  out.t = s.t0;
  out.x = s.x0();
  try {
    const ScenarioResult r = runScenario(s, [&out](const ScenarioRow& row) {
      out.t = row.t;  // a failed run keeps its last row
      out.x = row.x;
    });
    out.t = r.integration.t_final;
    out.x = r.integration.x_final;
    if (r.integration.event) out.status = RunSummary::Status::kEvent, out.reason = r.integration.event->name;
    out.max_abs_roll = r.samples.maxAbsAngle(kRoll);
    out.max_abs_pitch = r.samples.maxAbsAngle(kPitch);
    out.max_abs_phi2 = r.samples.maxAbsAngle(kPhi2);
    out.metrics = r.metrics;
    out.targets = r.targets;
    out.steps = r.integration.stats.steps;
    out.rhs_evals = r.integration.stats.totalRhsEvals();
  } catch (const ScenarioRunError& e) {
    out.status = RunSummary::Status::kFailed;
    out.reason = failureReason(e.cause(), e.what(), e.stats().t_reached);
    out.steps = e.stats().steps;
    out.rhs_evals = e.stats().totalRhsEvals();
  }
  return out;
}

}  // namespace acuav
