/// \file stewart_columns.hpp
/// \brief The actuator-sizing columns of `acuav simulate --stewart`: leg lengths s1 s2 s3 [m]
///        and leg forces f1 f2 f3 [N] of the Stewart mechanism (mechanism/stewart.hpp) at each
///        output row, the forces from the moment M1c of the full solution R (no sin(phi2)
///        singularity; docs/stewart.md).
#pragma once

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "acuav/dynamics/direct_dynamics.hpp"
#include "acuav/io/number_format.hpp"
#include "acuav/io/trajectory_csv.hpp"
#include "acuav/mechanism/stewart.hpp"
#include "acuav/model.hpp"

namespace acuav::io {

/// Column names of the Stewart group, in order.
inline std::vector<std::string> stewartColumnNames() { return {"s1", "s2", "s3", "f1", "f2", "f3"}; }

/// Legs and forces at one state: out[0..2] = s_k (Eq. 5.39), out[3..5] = f_k (Eqs. 5.47-5.52)
/// with M1c = (R(M1c1), R(M1c2), T1c3) from forwardDynamics().
/// \throws SingularConfigurationError naming t, the pose and cond(H) when the pose is singular.
inline void stewartColumnValues(const Model& model, const stewart::Geometry& g, const LoadOptions& loads,
                                double t, const VecX& x, const VecTau<double>& Q,
                                DynamicsWorkspaceTpl<double>& ws, double* out) {
  const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
  const stewart::Legs legs = stewart::computeLegs(g, q[kPhi2], q[kPhi3]);
  const DynamicsResult r = forwardDynamics(model, q, qd, Q, loads, ws);
  Vec3<double> f;
  try {
    f = stewart::legForces(g, legs, stewart::m1cFromReactions(r.R, Q));
  } catch (const SingularConfigurationError& e) {
    throw SingularConfigurationError("--stewart at t = " + formatNumber(t) + " s: " + e.what());
  }
  for (int k = 0; k < 3; ++k) {
    out[k] = legs.s[k];
    out[3 + k] = f[k];
  }
}

/// Adds the group s1 s2 s3 f1 f2 f3 to `w`; the geometry comes from the model (b0 d0 l0 gamma
/// phi3pp). \throws InvalidParameterError for an invalid geometry.
inline void addStewartColumns(TrajectoryCsvWriter& w, const Model& model, const LoadOptions& loads) {
  const stewart::Geometry g = stewart::Geometry::fromModel(model);
  auto ws = std::make_shared<DynamicsWorkspaceTpl<double>>();
  w.addColumns(stewartColumnNames(), [model, g, loads, ws](double t, const VecX& x,
                                                          const VecTau<double>& Q, double* out) {
    stewartColumnValues(model, g, loads, t, x, Q, *ws, out);
  });
}

/// cond(H) of the pose (phi2, phi3) of state x, for a check before a run.
inline double stewartCondition(const Model& model, const VecX& x) {
  const stewart::Geometry g = stewart::Geometry::fromModel(model);
  return stewart::conditionNumber(stewart::computeLegs(g, x[kPhi2], x[kPhi3]).H);
}

}  // namespace acuav::io
