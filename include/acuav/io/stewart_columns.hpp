/// \file stewart_columns.hpp
/// \brief The actuator-sizing columns of `acuav simulate --stewart`: leg lengths s1 s2 s3 [m],
///        leg forces f1 f2 f3 [N] of the Stewart mechanism (mechanism/stewart.hpp) and the flag
///        f_defined at each output row, the forces from the moment M1c of the full solution R
///        (no sin(phi2) singularity; docs/stewart.md).
///
/// At a singular pose of the legs (cond(H) > stewart::kDefaultMaxCondition, e.g. the hover pose
/// with phi3'' = 0) the lengths are defined but the forces are not: such a row has
/// f1 = f2 = f3 = 0 and f_defined = 0 (1 elsewhere). The CSV holds no NaN.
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
inline std::vector<std::string> stewartColumnNames() {
  return {"s1", "s2", "s3", "f1", "f2", "f3", "f_defined"};
}

/// Legs and forces at one state: out[0..2] = s_k (Eq. 5.39), out[3..5] = f_k (Eqs. 5.47-5.52)
/// with M1c = (R(M1c1), R(M1c2), T1c3) from forwardDynamics(), out[6] = 1. At a singular pose
/// (cond(H) > kDefaultMaxCondition) out[3..5] = 0 and out[6] = 0.
/// \return cond(H) of the pose.
/// \throws what computeLegs() and forwardDynamics() throw (a zero leg, gimbal lock).
inline double stewartColumnValues(const Model& model, Data& data, const stewart::Geometry& g,
                                  double t, const VecX& x, const VecTau<double>& Q, double* out) {
  (void)t;
  const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
  const stewart::Legs legs = stewart::computeLegs(g, q[kPhi2], q[kPhi3]);
  const double cond = stewart::conditionNumber(legs.H);
  for (int k = 0; k < 3; ++k) out[k] = legs.s[k];
  if (!(cond <= stewart::kDefaultMaxCondition)) {  // the legs cannot carry every moment here
    for (int k = 3; k < 7; ++k) out[k] = 0;
    return cond;
  }
  const DynamicsResult r = forwardDynamics(model, data, q, qd, Q);
  const Vec3<double> f = stewart::legForces(g, legs, stewart::m1cFromReactions(r.R, Q));
  for (int k = 0; k < 3; ++k) out[3 + k] = f[k];
  out[6] = 1;
  return cond;
}

/// Adds the group s1 s2 s3 f1 f2 f3 f_defined to `w`; the geometry comes from the model (b0 d0 l0 gamma
/// phi3pp). \throws InvalidParameterError for an invalid geometry.
inline void addStewartColumns(TrajectoryCsvWriter& w, const Model& model) {
  const stewart::Geometry g = stewart::Geometry::fromModel(model);
  auto data = std::make_shared<Data>();
  w.addColumns(stewartColumnNames(), [model, g, data](double t, const VecX& x,
                                                     const VecTau<double>& Q, double* out) {
    (void)stewartColumnValues(model, *data, g, t, x, Q, out);
  });
}

/// cond(H) of the pose (phi2, phi3) of state x, for a check before a run.
inline double stewartCondition(const Model& model, const VecX& x) {
  const stewart::Geometry g = stewart::Geometry::fromModel(model);
  return stewart::conditionNumber(stewart::computeLegs(g, x[kPhi2], x[kPhi3]).H);
}

}  // namespace acuav::io
