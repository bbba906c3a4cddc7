/// \file modal.hpp
/// \brief Modal analysis of a linear system x' = A x + B u (Eigen only): eigenvalues with natural
///        frequency, damping ratio, time constant or doubling time; normalised eigenvectors
///        with the names of their dominant states; controllability (rank by the staircase
///        reduction, and the uncontrollable modes by the PBH test).
///
/// Conventions (docs/linearization.md):
///  - lambda = re + i im [1/s]; wn = |lambda| [rad/s]; zeta = -re / wn (1 for lambda = 0, where
///    it is undefined: such a mode is reported as `zero`);
///  - a stable real part gives the time constant tau = -1 / re, an unstable one the doubling
///    time ln 2 / re; an oscillatory mode (im != 0) the damped period 2 pi / |im|;
///  - a complex pair is listed once, with im > 0; modes are sorted by decreasing real part
///    (the least stable first);
///  - eigenvectors have unit 2-norm, the largest component real and positive; the dominant
///    states are those whose component is at least `dominant_fraction` of the largest;
///  - PBH test: at each distinct eigenvalue (the zero modes together at lambda = 0) the
///    deficiency d = n - rank([A - lambda I, B]) (singular values <= `pbh_tolerance` *
///    max(1, ||[A B]||_max)) is the number of uncontrollable modes there; each is reported with
///    its left null vector w (w^H A = lambda w^H, w^H B = 0: the combination w^H x that no input
///    moves) and that vector's dominant states. A repeated eigenvalue (the free integrators x,
///    y, ... at 0) can be partly controllable, so the direction, not a particular eigenvector,
///    is what is uncontrollable. An uncontrollable Jordan chain (at hover: y <- y' <- roll) has
///    one direction per eigenvalue, so the directions can be fewer than n - controllable_rank;
///  - controllable rank: the dimension of the controllable subspace, by the orthogonal
///    staircase reduction of (A, B) (the rank of [B AB ... A^(n-1) B] computed stably).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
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

/// One mode (one real eigenvalue, or one complex pair listed with im > 0).
struct Mode {
  double re = 0, im = 0;      ///< eigenvalue [1/s]
  double wn = 0;              ///< natural frequency |lambda| [rad/s]
  double zeta = 1;            ///< damping ratio -re / wn (1 for a zero eigenvalue)
  double time_constant = 0;   ///< -1 / re for re < 0 [s], else 0
  double doubling_time = 0;   ///< ln 2 / re for re > 0 [s], else 0
  double period = 0;          ///< 2 pi / |im| for an oscillatory mode [s], else 0
  bool zero = false;          ///< |lambda| <= the zero tolerance (a free coordinate: x, y, ...);
                              ///< re, im, wn are then set to 0
  Eigen::VectorXcd vector;    ///< right eigenvector, unit 2-norm, largest component real > 0
  std::vector<std::string> dominant;  ///< names of the states with the largest components
  double pbh_sigma = 0;       ///< sigma_min([A - lambda I, B]) / max(1, ||[A B]||_max)
  bool controllable = true;   ///< PBH: no uncontrollable direction at this eigenvalue
};

/// One uncontrollable direction (PBH): w^H x evolves as exp(lambda t) whatever the input.
struct UncontrollableDirection {
  double re = 0, im = 0;               ///< its eigenvalue [1/s] (0 for the zero modes)
  Eigen::VectorXcd w;                  ///< left null vector of [A - lambda I, B], unit norm
  std::vector<std::string> dominant;   ///< names of w's largest components
};

/// Tolerances of modalAnalysis().
struct ModalOptions {
  double dominant_fraction = 0.3;  ///< component >= this fraction of the largest -> dominant
  int max_dominant = 4;            ///< at most this many dominant names
  double zero_tolerance = 1e-7;    ///< |lambda| <= this * max(1, ||D^-1 A D||_max) counts as zero
                                   ///< (D: the balancing scale, detail::balancingScale())
  double pbh_tolerance = 1e-9;     ///< relative sigma_min below which a mode is uncontrollable
  double rank_tolerance = 1e-9;    ///< relative singular value of the staircase steps
};

/// The modes of A and the controllability of (A, B).
struct ModalAnalysis {
  std::vector<Mode> modes;
  int controllable_rank = 0;              ///< dimension of the controllable subspace (<= n)
  /// PBH: one entry per uncontrollable direction (a complex pair listed once, with im > 0)
  std::vector<UncontrollableDirection> uncontrollable;
};

/// Dimension of the controllable subspace of (A, B): the orthogonal staircase reduction (each
/// step an SVD of the current input block; singular values below `tol` * max(1, ||[A B]||_max)
/// count as zero).
ACUAV_COMPILED_INLINE int controllableRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = 1e-9);

/// Eigen-decomposition of A with the conventions of the file comment, and the PBH test of every
/// mode against B. `names` labels the states (size n).
/// \throws std::invalid_argument on mismatched sizes or a non-finite A or B.
ACUAV_COMPILED_INLINE ModalAnalysis modalAnalysis(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                  const std::vector<std::string>& names,
                                                  const ModalOptions& opt = {});

// The definitions: compiled once in acuav::compiled for the programs that link it
// (ACUAV_COMPILED_BODY, fwd.hpp); its dense eigenvalue and SVD solvers are the heaviest part.
#if ACUAV_COMPILED_BODY
namespace detail {
/// Unit norm, largest component real and positive; the names of the components of at least
/// `fraction` of the largest (at most `max_names`, largest first).
inline std::vector<std::string> normaliseAndName(Eigen::VectorXcd& v, const std::vector<std::string>& names,
                                                 double fraction, int max_names) {
  Eigen::Index imax = 0;
  v.cwiseAbs().maxCoeff(&imax);
  const double vnorm = v.norm();
  if (vnorm > 0) v *= std::conj(v[imax]) / (std::abs(v[imax]) * vnorm);
  const Eigen::VectorXd mag = v.cwiseAbs();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(v.size()));
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return mag[a] > mag[b]; });
  std::vector<std::string> out;
  for (const Eigen::Index i : order) {
    if (static_cast<int>(out.size()) >= max_names || mag[i] < fraction * mag[imax]) break;
    out.push_back(names[static_cast<std::size_t>(i)]);
  }
  return out;
}
}  // namespace detail

ACUAV_COMPILED_INLINE int controllableRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n)
    throw std::invalid_argument("controllableRank: A must be n x n and B n x m, got A " +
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
    throw std::invalid_argument("modalAnalysis: A must be n x n, B n x m and names n long, got A " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ", B " +
                                std::to_string(B.rows()) + "x" + std::to_string(B.cols()) + ", " +
                                std::to_string(names.size()) + " names");
  if (!A.allFinite() || !B.allFinite()) throw std::invalid_argument("modalAnalysis: A or B is not finite");
  ModalAnalysis out;
  if (n == 0) return out;
  const double a_scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  const double ab_scale = std::max(a_scale, B.size() ? B.cwiseAbs().maxCoeff() : 0.0);
  Eigen::MatrixXd A_bal = A;
  const Eigen::VectorXd D = detail::balancingScale(A_bal);
  const double bal_scale = std::max(1.0, A_bal.cwiseAbs().maxCoeff());  // the zero tolerance's scale
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A_bal, true);
  if (es.info() != Eigen::Success) throw std::runtime_error("modalAnalysis: the eigenvalue iteration failed");
  const Eigen::VectorXcd& lambda = es.eigenvalues();
  const Eigen::MatrixXcd V = D.cast<std::complex<double>>().asDiagonal() * es.eigenvectors();
  const double two_pi = 6.28318530717958647692;
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::complex<double> l = lambda[k];
    if (l.imag() < 0) continue;  // the conjugate of a listed pair
    Mode m;
    m.re = l.real();
    m.im = l.imag();
    m.wn = std::abs(l);
    m.zero = m.wn <= opt.zero_tolerance * bal_scale;
    if (m.zero) m.re = m.im = m.wn = 0;  // rounding noise of a free coordinate's eigenvalue
    m.zeta = m.zero ? 1.0 : -m.re / m.wn;
    if (!m.zero && m.re < 0) m.time_constant = -1.0 / m.re;
    if (!m.zero && m.re > 0) m.doubling_time = std::log(2.0) / m.re;
    if (m.im > 0) m.period = two_pi / m.im;
    m.vector = V.col(k);
    m.dominant = detail::normaliseAndName(m.vector, names, opt.dominant_fraction, opt.max_dominant);
    out.modes.push_back(std::move(m));
  }
  std::stable_sort(out.modes.begin(), out.modes.end(), [](const Mode& a, const Mode& b) {
    return a.re != b.re ? a.re > b.re : a.im < b.im;
  });
  // PBH at each distinct eigenvalue (the zero modes at exactly 0).
  std::vector<std::complex<double>> done;
  for (Mode& m : out.modes) {
    const std::complex<double> l = m.zero ? std::complex<double>(0, 0) : std::complex<double>(m.re, m.im);
    Eigen::MatrixXcd P(n, n + B.cols());
    P.leftCols(n) = A.cast<std::complex<double>>();
    P.leftCols(n).diagonal().array() -= l;
    P.rightCols(B.cols()) = B.cast<std::complex<double>>();
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(P, Eigen::ComputeFullU);
    const Eigen::VectorXd& sv = svd.singularValues();  // n of them (n <= n + m), descending
    m.pbh_sigma = sv[n - 1] / ab_scale;
    m.controllable = m.pbh_sigma > opt.pbh_tolerance;
    const bool seen = std::any_of(done.begin(), done.end(), [&](const std::complex<double>& d) {
      return std::abs(d - l) <= 1e-6 * std::max(1.0, std::abs(l));
    });
    if (seen) continue;
    done.push_back(l);
    for (Eigen::Index i = n - 1; i >= 0 && sv[i] <= opt.pbh_tolerance * ab_scale; --i) {
      UncontrollableDirection u;
      u.re = l.real();
      u.im = l.imag();
      u.w = svd.matrixU().col(i);
      u.dominant = detail::normaliseAndName(u.w, names, opt.dominant_fraction, opt.max_dominant);
      out.uncontrollable.push_back(std::move(u));
    }
  }
  out.controllable_rank = controllableRank(A, B, opt.rank_tolerance);
  return out;
}
#endif  // ACUAV_COMPILED_BODY

}  // namespace acuav
