/// \file control_matrix_analysis.hpp
/// \brief The printed scheme of Eqs. (4.11)-(4.13) measured: B-hat and f-bar at a state, their
///        singular values, rank and condition (erratum 13: B-hat is singular at every state).
///        Uses the dense affine split of direct_dynamics.hpp (an analysis, not a hot path).
#pragma once

#include <Eigen/SVD>

#include <limits>

#include "acuav/dynamics/direct_dynamics.hpp"

namespace acuav {

// ---- analysis of the printed scheme (4.11)-(4.13) ---------------------------------------------

/// Singular values, numerical rank and condition of B-hat of Eq. (4.11).
struct ControlMatrixAnalysis {
  Eigen::Matrix4d Bhat;           ///< rows x, y, z, phi3'; columns T1c3, Tc22, T233, T243
  Eigen::Vector4d fbar;           ///< drift of (4.11)
  Eigen::Vector4d singular_values;  ///< descending
  int rank = 0;                   ///< number of singular values above rank_tolerance * sigma_max
  double condition = 0;           ///< sigma_max / sigma_min (inf when sigma_min == 0)
  double column_difference = 0;   ///< max |Bhat(:, T233) - Bhat(:, T243)| (0: erratum 13)
};

/// Relative tolerance that decides the numerical rank of B-hat.
constexpr double kRankTolerance = 1e-9;

/// Measures B-hat at (q, qd). It is singular at every state: the T233 and T243 columns are equal.
inline ControlMatrixAnalysis analyseControlMatrix(const Model& model, const VecQ<double>& q,
                                                  const VecQ<double>& qd) {
  const ControlMatricesTpl<double> cm = controlMatrices(model, q, qd);
  ControlMatrixAnalysis a;
  a.Bhat = cm.Bhat;
  a.fbar = cm.fbar;
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(a.Bhat);
  a.singular_values = svd.singularValues();
  const double smax = a.singular_values[0];
  a.rank = 0;
  for (int i = 0; i < 4; ++i)
    if (a.singular_values[i] > kRankTolerance * smax) ++a.rank;
  a.condition = a.singular_values[3] > 0 ? smax / a.singular_values[3]
                                         : std::numeric_limits<double>::infinity();
  a.column_difference = (a.Bhat.col(kT233) - a.Bhat.col(kT243)).cwiseAbs().maxCoeff();
  return a;
}

}  // namespace acuav
