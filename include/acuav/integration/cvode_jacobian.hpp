/// \file cvode_jacobian.hpp
/// \brief The exact (AutoDiff) Jacobian for CvodeIntegrator, on request: cvode.hpp alone never
///        compiles the AutoDiff dynamics, which would multiply the compile time and memory of
///        every program with a CvodeIntegrator (docs/performance.md, "Compile times").
///
/// \code
///   acuav::CvodeOptions opt;
///   opt.jacobian = acuav::CvodeJacobian::kExact;      // or leave the default and just call:
///   acuav::CvodeIntegrator sim(model, actuation, opt);
///   acuav::useExactJacobian(sim);                      // StateJacobian, integration/jacobian.hpp
/// \endcode
#pragma once

#include <memory>
#include <type_traits>

#include "acuav/integration/cvode.hpp"
#include "acuav/integration/jacobian.hpp"

namespace acuav {

/// The scalar of StateJacobian (one pass of kNx = 20 derivative directions).
using JacobianAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;
static_assert(std::is_same_v<JacobianAD, StateJacobian<ConstantTorque>::AD>, "StateJacobian's scalar");
#if defined(ACUAV_COMPILED)
ACUAV_SOLVE_INSTANTIATIONS(extern, JacobianAD)  // compiled in acuav::compiled
#endif

namespace detail {
/// StateJacobian behind CvodeIntegrator's Jacobian interface.
template <typename Actuation>
class AutoDiffCvodeJacobian final : public CvodeJacobianBase<Actuation> {
 public:
  explicit AutoDiffCvodeJacobian(const Model& model) : jacobian_(model) {}
  void compute(Actuation& actuation, double t, const VecX& x, MatX& J) override {
    jacobian_.compute(actuation, t, x, J);
  }

 private:
  StateJacobian<Actuation> jacobian_;
};
}  // namespace detail

/// Gives `integrator` the exact Jacobian d xd / d x (StateJacobian: forward-mode AutoDiff
/// through the dynamics) for its Newton iteration; options().jacobian becomes kExact.
/// \throws InvalidInputError with the fixed-point nonlinear solver.
template <typename Actuation>
void useExactJacobian(CvodeIntegrator<Actuation>& integrator) {
  integrator.setExactJacobian(
      std::make_unique<detail::AutoDiffCvodeJacobian<Actuation>>(integrator.model()));
}

}  // namespace acuav
