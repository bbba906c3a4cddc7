/// \file scenario_integrator.hpp
/// \brief The integrator that a scenario's "integrator" block asks for (CVODE BDF or Adams, or
///        RK4), built for the scenario's model, torque schedule and loads. Shared by the
///        subcommands that integrate a scenario (`sweep`; `simulate` can switch to it).
#pragma once

#include <string>

#if defined(ACUAV_HAVE_CVODE)
#include "acuav/integration/cvode.hpp"  // src/CMakeLists.txt defines ACUAV_HAVE_CVODE with acuav::cvode
#include "acuav/integration/cvode_jacobian.hpp"
#endif
#include "acuav/integration/rk4.hpp"
#include "acuav/io/scenario_json.hpp"
#include "command.hpp"

namespace acuav::cli {

#if defined(ACUAV_HAVE_CVODE)
/// The CVODE options of an integrator block (method, tolerances, step limits, Jacobian).
inline CvodeOptions cvodeOptions(const io::IntegratorSettings& settings) {
  CvodeOptions o;
  o.method = settings.kind == io::IntegratorKind::kCvodeAdams ? CvodeMethod::kAdams : CvodeMethod::kBdf;
  o.rtol = settings.rtol;
  o.atol = settings.atol;
  o.max_steps = settings.max_steps;
  o.max_step = settings.max_step;
  o.jacobian = settings.exact_jacobian ? CvodeJacobian::kExact : CvodeJacobian::kDifferenceQuotient;
  return o;
}
#endif

/// Builds the integrator of `s.integrator` (Rk4Integrator or CvodeIntegrator on the scenario's
/// io::TorqueSchedule) and returns `use(integrator)`; `use` is called with either type, so it
/// is a generic callable, e.g. `[&](auto& sim) { return sim.integrate(...); }`.
/// \throws UsageError for a CVODE method in a build without SUNDIALS; what the integrator's
///         constructor throws; what `use` throws.
template <typename Use>
auto withScenarioIntegrator(const io::Scenario& s, Use&& use) {
  const io::IntegratorSettings& settings = s.integrator;
  if (settings.kind == io::IntegratorKind::kRk4) {
    Rk4Integrator<io::TorqueSchedule> sim(s.model, s.torques, s.loads, Rk4Options{settings.rk4_step});
    return use(sim);
  }
#if defined(ACUAV_HAVE_CVODE)
  CvodeIntegrator<io::TorqueSchedule> sim(s.model, s.torques, s.loads, cvodeOptions(settings));
  if (settings.exact_jacobian) useExactJacobian(sim);
  return use(sim);
#else
  throw UsageError(std::string("integrator ") + io::integratorName(settings.kind) +
                   ": this acuav was built without SUNDIALS (CVODE); use rk4");
#endif
}

}  // namespace acuav::cli
