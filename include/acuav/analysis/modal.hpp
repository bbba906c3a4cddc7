/// \file modal.hpp
/// \brief Modal analysis of a linear system x' = A x + B u (Eigen only): the distinct eigenvalues
///        with their algebraic and geometric multiplicities, natural frequency, damping ratio,
///        time constant or doubling time; eigenvectors (an orthonormal basis of each eigenspace)
///        with the names of their dominant states; controllability per distinct eigenvalue (the
///        PBH test) and the rank of the controllable subspace (the staircase reduction); a
///        verdict (unstable, marginal, stable), counted with multiplicity.
///
/// Conventions (docs/linearization.md):
///  - lambda = re + i im [1/s]; wn = |lambda| [rad/s]; zeta = -re / wn (1 for lambda = 0, where
///    it is undefined: such a mode is reported as `zero`);
///  - a stable real part gives the time constant tau = -1 / re, an unstable one the doubling
///    time ln 2 / re; an oscillatory mode (im != 0) the damped period 2 pi / |im|;
///  - the eigenvalues are those of the balanced D^-1 A D (detail::balancingScale()); s is
///    max(1, ||D^-1 A D||_max);
///  - multiplicity: a Jordan block of size k splits under a relative rounding e into k
///    eigenvalues about e^(1/k) s apart, so the computed eigenvalues are clustered. Candidates:
///    single linkage (two share a group when |lambda_i - lambda_j| <= r, transitively) at
///    r = `cluster_tolerance` s. A group of k is kept when its members lie within
///    min(`cluster_tolerance`, (1e-12)^(1/k)) s of their mean mu (the splitting of a block of
///    size k under a relative rounding of 1e-12) and mu is an eigenvalue to the rank tolerance
///    (sigma_min(D^-1 A D - mu I) <= `geometric_tolerance` s; the mean of a split block is its
///    trace, which rounding does not split); otherwise it is split again at r / 10. One Mode per cluster: its
///    eigenvalue is the mean, its algebraic multiplicity the cluster's size. A cluster with
///    |mean| <= `zero_tolerance` s is a zero mode (re = im = wn = 0); one whose mean is real to
///    1e-8 relative holds its conjugates and is real (im = 0);
///  - a complex pair is listed once, with im > 0, and stands for 2 x algebraic eigenvalues
///    (Mode::count()); the counts of all modes sum to n; modes are sorted by decreasing real
///    part (the least stable first);
///  - geometric multiplicity: n - rank(A - lambda I), the rank of D^-1 A D - lambda I with
///    singular values <= `geometric_tolerance` s counted as zero, clamped to [1, algebraic] (an
///    eigenvalue has at least one eigenvector and at most algebraic many);
///  - eigenvectors: an orthonormal basis of the eigenspace (the right singular vectors of those
///    small singular values, mapped by D); `vector` is its first column with the largest
///    component real and positive. The dominant states are those whose row of the basis has at
///    least `dominant_fraction` of the largest row norm (the row norm is the cosine between the
///    state's axis and the eigenspace, so it does not depend on the basis), at most
///    `max_dominant` per eigenvector;
///  - PBH test, at each distinct eigenvalue (the zero modes at exactly 0): the deficiency
///    d = n - rank([A - lambda I, B]) (singular values <= `pbh_tolerance` * max(1, ||[A B]||_max))
///    is the number of independent uncontrollable directions there (0 <= d <= geometric): left
///    null vectors w (w^H A = lambda w^H, w^H B = 0), each a combination w^H x that no input
///    moves and that evolves as exp(lambda t). d = 0: every mode at lambda can be moved. A
///    repeated eigenvalue can be partly controllable (0 < d < geometric), so controllability is
///    a property of the eigenvalue and its directions, not of a chosen eigenvector. An
///    uncontrollable Jordan chain has one direction, so the directions can be fewer than
///    n - controllable_rank;
///  - controllable rank: the dimension of the controllable subspace, by the orthogonal
///    staircase reduction of (A, B) (the rank of [B AB ... A^(n-1) B] computed stably);
///  - verdict, counted with multiplicity (sums to n): marginal = zero, or |re| <=
///    `zero_tolerance` s (an undamped oscillation); unstable = re above that; stable = below.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "acuav/fwd.hpp"  // ACUAV_COMPILED_BODY

namespace acuav {

/// Where an eigenvalue lies (the file comment's verdict).
enum class Stability { unstable, marginal, stable };

/// One distinct eigenvalue (a real one, or a complex pair listed once with im > 0), with its
/// multiplicities.
struct Mode {
  double re = 0, im = 0;      ///< eigenvalue [1/s] (the mean of its cluster)
  double wn = 0;              ///< natural frequency |lambda| [rad/s]
  double zeta = 1;            ///< damping ratio -re / wn (1 for a zero eigenvalue)
  double time_constant = 0;   ///< -1 / re for re < 0 [s], else 0
  double doubling_time = 0;   ///< ln 2 / re for re > 0 [s], else 0
  double period = 0;          ///< 2 pi / |im| for an oscillatory mode [s], else 0
  bool zero = false;          ///< |lambda| <= the zero tolerance (free coordinates: x, y, ...);
                              ///< re, im, wn are then set to 0
  int algebraic = 1;          ///< algebraic multiplicity (of each of lambda and conj(lambda) for a pair)
  int geometric = 1;          ///< n - rank(A - lambda I), 1 <= geometric <= algebraic
  Stability stability = Stability::stable;
  Eigen::MatrixXcd eigenspace;  ///< orthonormal basis of the eigenspace (n x geometric)
  Eigen::VectorXcd vector;    ///< eigenspace's first column, largest component real > 0
  std::vector<std::string> dominant;  ///< names of the states with the largest rows of `eigenspace`
  double pbh_sigma = 0;       ///< sigma_min([A - lambda I, B]) / max(1, ||[A B]||_max)
  int uncontrollable_directions = 0;  ///< PBH deficiency n - rank([A - lambda I, B]), 0 ... geometric
  bool controllable = true;   ///< PBH: uncontrollable_directions == 0
  /// The eigenvalues this mode stands for, counted with multiplicity (a pair: both of it).
  int count() const { return (im > 0 ? 2 : 1) * algebraic; }
};

/// One uncontrollable direction (PBH): w^H x evolves as exp(lambda t) whatever the input.
struct UncontrollableDirection {
  double re = 0, im = 0;               ///< its eigenvalue [1/s] (0 for the zero modes)
  Eigen::VectorXcd w;                  ///< left null vector of [A - lambda I, B], unit norm
  std::vector<std::string> dominant;   ///< names of w's largest components
};

/// Tolerances of modalAnalysis() (relative; the file comment says to what).
struct ModalOptions {
  double dominant_fraction = 0.3;  ///< row norm >= this fraction of the largest -> dominant
  int max_dominant = 4;            ///< at most this many dominant names per eigenvector
  double zero_tolerance = 1e-7;    ///< |lambda| <= this * s counts as zero
  /// Candidate clusters link eigenvalues within this * s: a Jordan block of size 3 splits by
  /// about (cond * 1e-16)^(1/3) ~ 1e-5 relative. Must be >= 2 zero_tolerance (the zeros form one
  /// cluster). Candidates whose mean is not an eigenvalue are split (the file comment).
  double cluster_tolerance = 1e-4;
  /// Relative singular value of D^-1 A D - lambda I counted as zero (the geometric multiplicity,
  /// and whether a cluster's mean is an eigenvalue).
  double geometric_tolerance = 1e-9;
  double pbh_tolerance = 1e-9;     ///< relative singular value of [A - lambda I, B] counted as zero
  double rank_tolerance = 1e-9;    ///< relative singular value of the staircase steps
};

/// The modes of A and the controllability of (A, B).
struct ModalAnalysis {
  std::vector<Mode> modes;                ///< one per distinct eigenvalue (a pair once)
  int controllable_rank = 0;              ///< dimension of the controllable subspace (<= n)
  /// PBH: one entry per uncontrollable direction (a complex pair listed once, with im > 0)
  std::vector<UncontrollableDirection> uncontrollable;
  /// The verdict, counted with multiplicity: unstable + marginal + stable = n.
  int unstable = 0, marginal = 0, stable = 0;
};

/// Dimension of the controllable subspace of (A, B): the orthogonal staircase reduction (each
/// step an SVD of the current input block; singular values below `tol` * max(1, ||[A B]||_max)
/// count as zero).
ACUAV_COMPILED_INLINE int controllableRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = 1e-9);

/// Eigen-decomposition of A with the conventions of the file comment, and the PBH test of every
/// mode against B. `names` labels the states (size n).
/// \throws InvalidInputError on mismatched sizes or a non-finite A or B.
ACUAV_COMPILED_INLINE ModalAnalysis modalAnalysis(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                  const std::vector<std::string>& names,
                                                  const ModalOptions& opt = {});

// The definitions: compiled once in acuav::compiled for the programs that link it
// (ACUAV_COMPILED_BODY, fwd.hpp); its dense eigenvalue and SVD solvers are the heaviest part.
#if ACUAV_COMPILED_BODY
namespace detail {
/// The names of the states whose weight is at least `fraction` of the largest (at most
/// `max_names`, largest first).
inline std::vector<std::string> dominantNames(const Eigen::VectorXd& weight, const std::vector<std::string>& names,
                                              double fraction, int max_names) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(weight.size()));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return weight[a] > weight[b]; });
  std::vector<std::string> out;
  const double largest = weight.size() ? weight.maxCoeff() : 0.0;
  for (const Eigen::Index i : order) {
    if (static_cast<int>(out.size()) >= max_names || weight[i] < fraction * largest) break;
    out.push_back(names[static_cast<std::size_t>(i)]);
  }
  return out;
}

/// Unit norm, largest component real and positive; the names of its dominant components.
inline std::vector<std::string> normaliseAndName(Eigen::VectorXcd& v, const std::vector<std::string>& names,
                                                 double fraction, int max_names) {
  Eigen::Index imax = 0;
  v.cwiseAbs().maxCoeff(&imax);
  const double vnorm = v.norm();
  if (vnorm > 0) v *= std::conj(v[imax]) / (std::abs(v[imax]) * vnorm);
  return dominantNames(v.cwiseAbs(), names, fraction, max_names);
}

/// Single-linkage groups of the eigenvalues l[members]: two share a group when they lie within
/// r of each other, transitively.
inline std::vector<std::vector<Eigen::Index>> linkEigenvalues(const Eigen::VectorXcd& l,
                                                               const std::vector<Eigen::Index>& members, double r) {
  std::vector<std::vector<Eigen::Index>> groups;
  std::vector<bool> taken(members.size(), false);
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (taken[i]) continue;
    taken[i] = true;
    std::vector<Eigen::Index> group{members[i]};
    for (std::size_t g = 0; g < group.size(); ++g)
      for (std::size_t j = 0; j < members.size(); ++j)
        if (!taken[j] && std::abs(l[group[g]] - l[members[j]]) <= r) {
          taken[j] = true;
          group.push_back(members[j]);
        }
    groups.push_back(std::move(group));
  }
  return groups;
}

/// The clusters of the file comment: the groups of linkEigenvalues() at radius r, each kept when
/// `accept(mean, spread, size)` (spread: the largest distance from the mean), else split again
/// at r / 10; a single eigenvalue is always kept.
template <class Accept>
void clusterEigenvalues(const Eigen::VectorXcd& l, const std::vector<Eigen::Index>& members, double r,
                        const Accept& accept, std::vector<std::vector<Eigen::Index>>& out) {
  for (std::vector<Eigen::Index>& group : linkEigenvalues(l, members, r)) {
    std::complex<double> mean = 0;
    for (const Eigen::Index k : group) mean += l[k];
    mean /= static_cast<double>(group.size());
    double spread = 0;
    for (const Eigen::Index k : group) spread = std::max(spread, std::abs(l[k] - mean));
    if (group.size() == 1 || accept(mean, spread, static_cast<int>(group.size()))) {
      out.push_back(std::move(group));
    } else {
      clusterEigenvalues(l, group, r / 10, accept, out);
    }
  }
}
}  // namespace detail

ACUAV_COMPILED_INLINE int controllableRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n)
    throw InvalidInputError("controllableRank: A must be n x n and B n x m, got A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "x" + std::to_string(B.cols()));
  const double scale = std::max({1.0, A.cwiseAbs().maxCoeff(), B.size() ? B.cwiseAbs().maxCoeff() : 0.0});
  Eigen::MatrixXd Ar = A, Br = B;
  int rank = 0;
  while (Ar.rows() > 0 && Br.cols() > 0) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Br, Eigen::ComputeFullU);
    const Eigen::VectorXd& s = svd.singularValues();
    Eigen::Index r = 0;
    while (r < s.size() && s[r] > tol * scale) ++r;
    if (r == 0) break;
    rank += static_cast<int>(r);
    const Eigen::Index rest = Ar.rows() - r;
    if (rest == 0) break;
    const Eigen::MatrixXd& U = svd.matrixU();
    const Eigen::MatrixXd T = U.transpose() * Ar * U;
    Br = T.bottomLeftCorner(rest, r);
    Ar = T.bottomRightCorner(rest, rest);
  }
  return rank;
}

namespace detail {
/// Diagonal balancing (Parlett and Reinsch; the scaling step of LAPACK's dgebal): D with powers
/// of 2 such that the rows and columns of D^-1 A D have comparable norms. Eigen's EigenSolver
/// does not balance, and a closed loop mixes entries of 1e-2 and 1e6 (the altitude loop's z
/// column acts on the light rotors): unbalanced, its slow poles came out as "zero". The
/// eigenvalues are D^-1 A D's; an eigenvector v of it is D v for A.
inline Eigen::VectorXd balancingScale(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (bool converged = false; !converged;) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i));
      double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0 || r == 0) continue;
      const double s = c + r;
      double f = 1;
      while (c < r / 2) { f *= 2; c *= 4; }
      while (c >= r * 2) { f /= 2; c /= 4; }
      if ((c + r) / f < 0.95 * s) {
        converged = false;
        d[i] *= f;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
  }
  return d;
}
}  // namespace detail

ACUAV_COMPILED_INLINE ModalAnalysis modalAnalysis(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                  const std::vector<std::string>& names,
                                                  const ModalOptions& opt) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || static_cast<Eigen::Index>(names.size()) != n)
    throw InvalidInputError("modalAnalysis: A must be n x n, B n x m and names n long, got A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "x" + std::to_string(B.cols()) + ", " +
                                std::to_string(names.size()) + " names");
  if (!A.allFinite() || !B.allFinite()) throw InvalidInputError("modalAnalysis: A or B is not finite");
  ModalAnalysis out;
  if (n == 0) return out;
  const double a_scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  const double ab_scale = std::max(a_scale, B.size() ? B.cwiseAbs().maxCoeff() : 0.0);
  Eigen::MatrixXd A_bal = A;
  const Eigen::VectorXd D = detail::balancingScale(A_bal);
  const double s = std::max(1.0, A_bal.cwiseAbs().maxCoeff());  // the scale of the relative tolerances
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A_bal, false);
  if (es.info() != Eigen::Success)
    throw Error(ErrorReason::kNoConvergence, "modalAnalysis: the eigenvalue iteration failed");
  const Eigen::VectorXcd& lambda = es.eigenvalues();
  const Eigen::MatrixXcd Ac = A.cast<std::complex<double>>(), Ac_bal = A_bal.cast<std::complex<double>>();
  // sigma_min(D^-1 A D - mu I) / s: 0 to the rank tolerance when mu is an eigenvalue.
  const auto relative_sigma_min = [&](std::complex<double> mu) {
    Eigen::MatrixXcd M = Ac_bal;
    M.diagonal().array() -= mu;
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues()[n - 1] / s;
  };
  std::vector<std::vector<Eigen::Index>> clusters;
  std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), Eigen::Index(0));
  detail::clusterEigenvalues(lambda, all, opt.cluster_tolerance * s,
                             [&](std::complex<double> mu, double spread, int k) {
                               // rounding e = 1e-12 splits a block of size k by at most e^(1/k) s
                               const double split = std::min(opt.cluster_tolerance, std::pow(1e-12, 1.0 / k)) * s;
                               return spread <= split && relative_sigma_min(mu) <= opt.geometric_tolerance;
                             },
                             clusters);
  const double two_pi = 6.28318530717958647692;
  for (const std::vector<Eigen::Index>& members : clusters) {
    std::complex<double> mean = 0;
    for (const Eigen::Index k : members) mean += lambda[k];
    const int size = static_cast<int>(members.size());
    mean /= static_cast<double>(size);
    Mode m;
    m.zero = std::abs(mean) <= opt.zero_tolerance * s;
    // A cluster that holds its conjugates (a real eigenvalue, perhaps split into a pair by
    // rounding) has a mean on the real axis to rounding.
    const bool real = std::abs(mean.imag()) <= 1e-8 * std::abs(mean);
    if (!m.zero && !real && mean.imag() < 0) continue;  // the conjugate of a listed pair's cluster
    const std::complex<double> l =
        m.zero ? std::complex<double>(0, 0) : real ? std::complex<double>(mean.real(), 0) : mean;
    m.re = l.real();
    m.im = l.imag();
    m.wn = std::abs(l);
    m.algebraic = size;
    m.zeta = m.zero ? 1.0 : -m.re / m.wn;
    if (!m.zero && m.re < 0) m.time_constant = -1.0 / m.re;
    if (!m.zero && m.re > 0) m.doubling_time = std::log(2.0) / m.re;
    if (m.im > 0) m.period = two_pi / m.im;
    const bool on_axis = m.zero || std::abs(m.re) <= opt.zero_tolerance * s;
    m.stability = on_axis ? Stability::marginal : m.re > 0 ? Stability::unstable : Stability::stable;
    // Geometric multiplicity and the eigenspace: the null space of D^-1 A D - lambda I, mapped by D.
    Eigen::MatrixXcd M = Ac_bal;
    M.diagonal().array() -= l;
    const Eigen::JacobiSVD<Eigen::MatrixXcd> geo(M, Eigen::ComputeFullV);
    const Eigen::VectorXd& gs = geo.singularValues();
    int g = 0;
    while (g < n && gs[n - 1 - g] <= opt.geometric_tolerance * s) ++g;
    m.geometric = std::clamp(g, 1, size);
    const Eigen::MatrixXcd basis =
        D.cast<std::complex<double>>().asDiagonal() * geo.matrixV().rightCols(m.geometric);
    const Eigen::HouseholderQR<Eigen::MatrixXcd> qr(basis);
    m.eigenspace = qr.householderQ() * Eigen::MatrixXcd::Identity(n, m.geometric);
    m.dominant = detail::dominantNames(m.eigenspace.rowwise().norm(), names, opt.dominant_fraction,
                                       opt.max_dominant * m.geometric);
    m.vector = m.eigenspace.col(0);
    detail::normaliseAndName(m.vector, names, opt.dominant_fraction, opt.max_dominant);
    // PBH at lambda.
    Eigen::MatrixXcd P(n, n + B.cols());
    P.leftCols(n) = Ac;
    P.leftCols(n).diagonal().array() -= l;
    P.rightCols(B.cols()) = B.cast<std::complex<double>>();
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(P, Eigen::ComputeFullU);
    const Eigen::VectorXd& sv = svd.singularValues();  // n of them (n <= n + m), descending
    m.pbh_sigma = sv[n - 1] / ab_scale;
    for (Eigen::Index i = n - 1; i >= 0 && sv[i] <= opt.pbh_tolerance * ab_scale; --i) {
      ++m.uncontrollable_directions;
      UncontrollableDirection u;
      u.re = m.re;
      u.im = m.im;
      u.w = svd.matrixU().col(i);
      u.dominant = detail::normaliseAndName(u.w, names, opt.dominant_fraction, opt.max_dominant);
      out.uncontrollable.push_back(std::move(u));
    }
    m.controllable = m.uncontrollable_directions == 0;
    (m.stability == Stability::unstable ? out.unstable
     : m.stability == Stability::marginal ? out.marginal
                                          : out.stable) += m.count();
    out.modes.push_back(std::move(m));
  }
  const auto less_stable = [](double re_a, double im_a, double re_b, double im_b) {
    return re_a != re_b ? re_a > re_b : im_a < im_b;
  };
  std::stable_sort(out.modes.begin(), out.modes.end(),
                   [&](const Mode& a, const Mode& b) { return less_stable(a.re, a.im, b.re, b.im); });
  std::stable_sort(out.uncontrollable.begin(), out.uncontrollable.end(),
                   [&](const UncontrollableDirection& a, const UncontrollableDirection& b) {
                     return less_stable(a.re, a.im, b.re, b.im);
                   });
  out.controllable_rank = controllableRank(A, B, opt.rank_tolerance);
  return out;
}
#endif  // ACUAV_COMPILED_BODY

}  // namespace acuav
