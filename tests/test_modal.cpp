// analysis/modal.hpp and the hover modes.
// References: closed forms (a damped oscillator's lambda = -zeta wn +- i wn sqrt(1 - zeta^2);
// a system with a decoupled, unactuated state has rank n - 1 and that state as its PBH
// direction), the eigen-equation A v = lambda v, matrices built as V J V^-1 from a known Jordan
// form J (the construction is the reference for the eigenvalues and both multiplicities),
// Eigen's ComplexEigenSolver (complex Schur, an independent solver) and the rank of A for the
// hover, the Kalman rank and a constructed uncontrollable eigenvalue for the PBH test, and the
// independent model of the hover (one real unstable mode near +2.8 1/s with zero tilt torques,
// all stable with a PD tilt servo).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

#include "acuav/analysis/linearize.hpp"
#include "acuav/dynamics/trim.hpp"

namespace {

using namespace acuav;

/// ||A v - lambda v|| / (||A|| ||v||) of every mode.
// The hover A is defective: the positions that do not enter f give repeated zero eigenvalues
// with Jordan chains (x with x', ...), whose computed eigenpairs are accurate only to about
// sqrt(eps) relative, not eps. Measured: 1e-10 relative at the free-tilt hover.
constexpr double kHoverEigenResidual = 1e-9;

double worstEigenResidual(const Eigen::MatrixXd& A, const ModalAnalysis& ma) {
  double worst = 0;
  const double scale = A.norm();
  for (const Mode& m : ma.modes) {
    const std::complex<double> l(m.re, m.im);
    const Eigen::VectorXcd r = A.cast<std::complex<double>>() * m.vector - l * m.vector;
    worst = std::max(worst, r.norm() / (scale * m.vector.norm()));
  }
  return worst;
}

LinearModel hoverModel(std::optional<TiltServoGains> servo, std::vector<std::string> remove = {}) {
  const Model m;
  const LoadOptions L = LoadOptions::all();
  const HoverTrim t = hoverTrim(m.withLoads(L));
  VecQ<double> q, qd;
  hoverState(t, q, qd);
  LinearizeOptions opt;
  opt.tilt_servo = servo;
  opt.remove = std::move(remove);
  return linearize(m, stackState(q, qd), VecTau<double>(0, 0, t.T233, t.T243), opt);
}

const std::vector<std::string> kFree = {"x", "y", "phi3p", "theta3", "theta4"};

/// The modes' eigenvalues counted with multiplicity, and the verdict's total.
int countedEigenvalues(const ModalAnalysis& ma) {
  int total = 0;
  for (const Mode& m : ma.modes) total += m.count();
  CHECK(ma.unstable + ma.marginal + ma.stable == total);
  return total;
}

std::vector<std::string> stateLabels(Eigen::Index n) {
  std::vector<std::string> v;
  for (Eigen::Index i = 0; i < n; ++i) v.push_back("s" + std::to_string(i));
  return v;
}

/// One Jordan block of a real Jordan form: eigenvalue re + i im (im > 0: the real 2x2 form
/// [re im; -im re] for the pair), `size` its block size (per eigenvalue of the pair).
struct Block {
  double re, im;
  int size;
};

/// The real Jordan form of `blocks`, block-diagonal, ones on the superdiagonal of each chain.
Eigen::MatrixXd realJordan(const std::vector<Block>& blocks) {
  int n = 0;
  for (const Block& b : blocks) n += b.size * (b.im > 0 ? 2 : 1);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  int at = 0;
  for (const Block& b : blocks) {
    const int w = b.im > 0 ? 2 : 1;
    for (int k = 0; k < b.size; ++k) {
      const int i = at + k * w;
      if (w == 1) {
        J(i, i) = b.re;
      } else {
        J.block(i, i, 2, 2) << b.re, b.im, -b.im, b.re;
      }
      if (k + 1 < b.size) J.block(i, i + w, w, w).setIdentity();
    }
    at += b.size * w;
  }
  return J;
}

/// A random V = Q diag(d) (Q orthogonal, d in [0.5, 2]: cond(V) <= 4), so A = V J V^-1.
Eigen::MatrixXd randomBasis(Eigen::Index n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), d(0.5, 2);
  Eigen::MatrixXd G(n, n);
  for (Eigen::Index i = 0; i < G.size(); ++i) G(i) = u(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ();
  Eigen::VectorXd s(n);
  for (Eigen::Index i = 0; i < n; ++i) s[i] = d(rng);
  return Q * s.asDiagonal();
}

}  // namespace

TEST_CASE("modal: a damped oscillator gives its closed-form wn, zeta, period and time constant", "[modal]") {
  const double wn = 3.0, zeta = 0.2;
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  Eigen::MatrixXd B(2, 1);
  B << 0, 1;
  const ModalAnalysis ma = modalAnalysis(A, B, {"p", "p_dot"});
  REQUIRE(ma.modes.size() == 1);  // the pair, listed once
  const Mode& m = ma.modes[0];
  CHECK(m.re == Approx(-zeta * wn).epsilon(1e-12));
  CHECK(m.im == Approx(wn * std::sqrt(1 - zeta * zeta)).epsilon(1e-12));
  CHECK(m.wn == Approx(wn).epsilon(1e-12));
  CHECK(m.zeta == Approx(zeta).epsilon(1e-12));
  CHECK(m.time_constant == Approx(1 / (zeta * wn)).epsilon(1e-12));
  CHECK(m.period == Approx(2 * M_PI / (wn * std::sqrt(1 - zeta * zeta))).epsilon(1e-12));
  CHECK(m.vector.norm() == Approx(1.0).epsilon(1e-14));
  CHECK(ma.controllable_rank == 2);
  CHECK(ma.uncontrollable.empty());
  CHECK(worstEigenResidual(A, ma) <= 1e-14);
}

TEST_CASE("modal: a badly scaled similarity S T S^-1 of a triangular T (entries 1e-6 .. 1e6) keeps T's "
          "eigenvalues, the slow ones included (closed form: the diagonal of T)",
          "[modal]") {
  // The scaling of a closed loop: slow poles beside entries near 1e6 (acuav linearize --scenario).
  Eigen::MatrixXd T(4, 4);
  T << -0.0676, 1, 5, 0,    //
      0, -1.32, 1, 0.25,    //
      0, 0, -40, 1,         //
      0, 0, 0, -92;
  Eigen::VectorXd s(4);
  s << 1e6, 1e3, 1, 1e-3;  // A(0, 2) = 5e6: unbalanced, the zero tolerance swallowed -0.0676
  const Eigen::MatrixXd A = s.asDiagonal() * T * s.cwiseInverse().asDiagonal();
  CHECK(A.cwiseAbs().maxCoeff() >= 1e6);
  const ModalAnalysis ma = modalAnalysis(A, Eigen::MatrixXd::Zero(4, 1), {"a", "b", "c", "d"});
  REQUIRE(ma.modes.size() == 4);
  const double expected[4] = {-0.0676, -1.32, -40, -92};  // sorted by decreasing real part
  for (int k = 0; k < 4; ++k) {
    INFO("mode " << k);
    CHECK_FALSE(ma.modes[k].zero);
    CHECK(ma.modes[k].re == Approx(expected[k]).epsilon(1e-9));
    CHECK(ma.modes[k].im == 0.0);
  }
  CHECK(worstEigenResidual(A, ma) <= 1e-12);
}

TEST_CASE("modal: an unactuated decoupled state is the PBH direction and lowers the rank", "[modal]") {
  Eigen::MatrixXd A(3, 3);
  A << 0, 1, 0, 0, -1, 0, 0, 0, 0.5;  // p, p_dot actuated; r' = 0.5 r alone
  Eigen::MatrixXd B(3, 1);
  B << 0, 1, 0;
  const ModalAnalysis ma = modalAnalysis(A, B, {"p", "p_dot", "r"});
  CHECK(ma.controllable_rank == 2);
  REQUIRE(ma.uncontrollable.size() == 1);
  CHECK(ma.uncontrollable[0].re == Approx(0.5));
  CHECK(ma.uncontrollable[0].dominant == std::vector<std::string>{"r"});
  REQUIRE(ma.modes.size() == 3);
  CHECK(ma.modes[0].re == Approx(0.5));  // sorted: the least stable first
  CHECK(ma.modes[0].doubling_time == Approx(std::log(2.0) / 0.5));
  CHECK_FALSE(ma.modes[0].controllable);
  CHECK(ma.modes[1].zero);
  CHECK(ma.modes[2].controllable);
  CHECK_THROWS_AS(modalAnalysis(A, B, {"p"}), acuav::InvalidInputError);
}

TEST_CASE("modal: hover with zero tilt torques has one real unstable mode near +2.8 1/s (phi2 with x)",
          "[modal][hover]") {
  for (const auto& remove : {std::vector<std::string>{}, kFree}) {
    const LinearModel lm = hoverModel(std::nullopt, remove);
    CHECK(worstEigenResidual(lm.A, lm.modal) <= kHoverEigenResidual);
    int unstable = 0;
    for (const Mode& m : lm.modal.modes)
      if (m.re > 1e-9) {
        ++unstable;
        CHECK(m.im == 0.0);
        CHECK(m.re == Approx(2.8).epsilon(0.05));  // an independent model of the hover: "near +2.8"
        const auto& d = m.dominant;
        CHECK(std::find(d.begin(), d.end(), "phi2_dot") != d.end());
        CHECK(std::find(d.begin(), d.end(), "x_dot") != d.end());
      }
    CHECK(unstable == 1);
  }
}

TEST_CASE("modal: hover with the tilt-servo PD is stable, the lateral/roll block stays uncontrollable",
          "[modal][hover]") {
  for (const TiltServoGains g : {TiltServoGains{2, 0.5}, TiltServoGains{200, 50}}) {
    const LinearModel lm = hoverModel(g, kFree);
    CHECK(worstEigenResidual(lm.A, lm.modal) <= kHoverEigenResidual);
    for (const Mode& m : lm.modal.modes) {
      INFO("lambda = " << m.re << " + " << m.im << "i, KP = " << g.kp);
      CHECK((m.zero || m.re < 0));
    }
    // At phi3 = 0 neither tilt torque acts about x: y', roll, roll' (y is removed) are not controllable
    // (the singular B-hat of Eq. 4.11, erratum 13); the rotors' angles are removed, so z and the
    // heading rate are.
    CHECK(lm.modal.controllable_rank == static_cast<int>(lm.x_names.size()) - 3);  // y_dot, roll, roll_dot
  }
}

TEST_CASE("modal: V J V^-1 with a known Jordan form (defective blocks of size 2 and 3, repeated semisimple "
          "eigenvalues, complex pairs, zero): the modes are J's eigenvalues with J's algebraic and geometric "
          "multiplicities, counted to n",
          "[modal]") {
  // Reference: the construction. A distinct eigenvalue's algebraic multiplicity is the sum of
  // its blocks' sizes, its geometric multiplicity the number of its blocks. With B = 0 the
  // PBH deficiency n - rank[A - lambda I, 0] is the geometric multiplicity itself.
  const std::vector<std::vector<Block>> forms = {
      {{-1.5, 0, 3}, {0.7, 0, 2}, {2, 0, 1}, {2, 0, 1}, {-0.5, 2, 1}},
      {{0, 0, 2}, {0, 0, 1}, {-3, 0, 1}, {-1, 1.5, 2}},
      {{0.25, 0, 3}, {-2, 0, 2}, {-2, 0, 1}, {1, 3, 1}, {1, 3, 1}, {0, 0, 3}},
  };
  std::mt19937 rng(29);
  for (std::size_t f = 0; f < forms.size(); ++f)
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::MatrixXd J = realJordan(forms[f]);
      const Eigen::Index n = J.rows();
      const Eigen::MatrixXd V = randomBasis(n, rng);
      const Eigen::MatrixXd A = V * J * V.inverse();
      const ModalAnalysis ma = modalAnalysis(A, Eigen::MatrixXd::Zero(n, 1), stateLabels(n));
      INFO("form " << f << ", trial " << trial);
      CHECK(countedEigenvalues(ma) == n);
      std::vector<Block> distinct;  // (re, im) with size = algebraic; geometric counted apart
      std::vector<int> geometric;
      for (const Block& b : forms[f]) {
        auto it = std::find_if(distinct.begin(), distinct.end(),
                               [&](const Block& d) { return d.re == b.re && d.im == b.im; });
        if (it == distinct.end()) {
          distinct.push_back(b);
          geometric.push_back(1);
        } else {
          it->size += b.size;
          ++geometric[static_cast<std::size_t>(it - distinct.begin())];
        }
      }
      REQUIRE(ma.modes.size() == distinct.size());
      for (std::size_t k = 0; k < distinct.size(); ++k) {
        const std::complex<double> expected(distinct[k].re, distinct[k].im);
        const auto m = std::find_if(ma.modes.begin(), ma.modes.end(), [&](const Mode& md) {
          return std::abs(std::complex<double>(md.re, md.im) - expected) <= 1e-9 * std::max(1.0, std::abs(expected));
        });
        INFO("lambda = " << expected);
        REQUIRE(m != ma.modes.end());
        CHECK(m->zero == (expected == 0.0));
        CHECK(m->algebraic == distinct[k].size);
        CHECK(m->geometric == geometric[k]);
        CHECK(m->eigenspace.cols() == geometric[k]);
        CHECK(m->uncontrollable_directions == geometric[k]);
        // The basis spans eigenvectors: (A - lambda I) E = 0 to rounding (cond(V) <= 4).
        const Eigen::MatrixXcd R = A.cast<std::complex<double>>() * m->eigenspace - expected * m->eigenspace;
        CHECK(R.norm() <= 1e-8 * A.norm());
      }
    }
}

TEST_CASE("modal: the hover A is accounted for (counts sum to n, the eigenvalues with multiplicity are "
          "ComplexEigenSolver's, the zero mode's geometric multiplicity is n - rank(A))",
          "[modal][hover]") {
  // References: Eigen's ComplexEigenSolver on the unbalanced A (complex Schur form, another
  // algorithm than the balanced real EigenSolver), and the rank of A by a full-pivoting LU.
  for (const auto& remove : {std::vector<std::string>{}, kFree}) {
    const LinearModel lm = hoverModel(std::nullopt, remove);
    const Eigen::Index n = lm.A.rows();
    INFO(n << " states");
    CHECK(countedEigenvalues(lm.modal) == n);
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> ces(lm.A.cast<std::complex<double>>(), false);
    REQUIRE(ces.info() == Eigen::Success);
    const Eigen::VectorXcd& mu = ces.eigenvalues();
    // Each mode claims the reference eigenvalues within its cluster's radius: 1e-3 absolute at
    // zero (a Jordan block of size 2 or 3 at 0 splits by (1e-16 ||A||)^(1/k) < 1e-3), 1e-6
    // relative elsewhere; every reference eigenvalue is claimed exactly once.
    std::vector<int> claimed(static_cast<std::size_t>(n), 0);
    for (const Mode& m : lm.modal.modes)
      for (int side = 0; side < (m.im > 0 ? 2 : 1); ++side) {  // a pair: lambda and its conjugate
        const std::complex<double> l(m.re, side ? -m.im : m.im);
        int near = 0;
        for (Eigen::Index k = 0; k < n; ++k)
          if (std::abs(mu[k] - l) <= (m.zero ? 1e-3 : 1e-6 * std::abs(l))) {
            ++near;
            ++claimed[static_cast<std::size_t>(k)];
          }
        INFO("lambda = " << l);
        CHECK(near == m.algebraic);
      }
    CHECK(std::all_of(claimed.begin(), claimed.end(), [](int c) { return c == 1; }));
    Eigen::FullPivLU<Eigen::MatrixXd> lu(lm.A);
    lu.setThreshold(1e-9);
    const auto zero = std::find_if(lm.modal.modes.begin(), lm.modal.modes.end(), [](const Mode& m) { return m.zero; });
    REQUIRE(zero != lm.modal.modes.end());
    CHECK(zero->geometric == n - lu.rank());
  }
}

TEST_CASE("modal: PBH per distinct eigenvalue on a similarity of (A0, B0) with a known uncontrollable "
          "direction at a repeated eigenvalue, the controllable rank is the Kalman rank",
          "[modal]") {
  // A0 = diag(-3, -3, 1, -2), B0 = (1, 0, 1, 1): the second state has no input and no coupling,
  // so at -3 (algebraic = geometric = 2) rank[A0 + 3 I, B0] = 3: one uncontrollable direction
  // (e2), the other mode at -3 controllable; 1 and -2 are controllable. Kalman rank 3. The
  // similarity T (A0, B0) keeps all of it; the direction becomes w^H = e2^T T^-1.
  Eigen::MatrixXd A0 = Eigen::Vector4d(-3, -3, 1, -2).asDiagonal();
  const Eigen::Vector4d B0(1, 0, 1, 1);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd T = randomBasis(4, rng), Ti = T.inverse();
    const Eigen::MatrixXd A = T * A0 * Ti, B = T * B0;
    const ModalAnalysis ma = modalAnalysis(A, B, stateLabels(4));
    CHECK(countedEigenvalues(ma) == 4);
    REQUIRE(ma.modes.size() == 3);
    for (const Mode& m : ma.modes) {
      INFO("lambda = " << m.re);
      const bool repeated = std::abs(m.re + 3) < 1e-9;
      CHECK(m.algebraic == (repeated ? 2 : 1));
      CHECK(m.geometric == m.algebraic);
      CHECK(m.uncontrollable_directions == (repeated ? 1 : 0));
      CHECK(m.controllable == !repeated);
    }
    Eigen::MatrixXd K(4, 4);  // Kalman: [B AB A^2 B A^3 B]
    K.col(0) = B;
    for (int k = 1; k < 4; ++k) K.col(k) = A * K.col(k - 1);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    lu.setThreshold(1e-9);
    CHECK(ma.controllable_rank == lu.rank());
    CHECK(lu.rank() == 3);
    REQUIRE(ma.uncontrollable.size() == 1);
    const Eigen::VectorXcd& w = ma.uncontrollable[0].w;
    CHECK(ma.uncontrollable[0].re == Approx(-3).epsilon(1e-9));
    const Eigen::RowVectorXcd wh = w.adjoint();
    CHECK((wh * A.cast<std::complex<double>>() + 3.0 * wh).norm() <= 1e-12 * A.norm());
    CHECK((wh * B.cast<std::complex<double>>()).norm() <= 1e-12 * B.norm());
    const Eigen::RowVectorXcd e2 = Ti.row(1).cast<std::complex<double>>().normalized();
    CHECK(std::abs(e2.dot(wh)) == Approx(1.0).epsilon(1e-9));  // parallel to e2^T T^-1
  }
}
