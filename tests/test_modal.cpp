// analysis/modal.hpp, and the hover modes of issue #14.
// References: closed forms (a damped oscillator's lambda = -zeta wn +- i wn sqrt(1 - zeta^2);
// a system with a decoupled, unactuated state has rank n - 1 and that state as its PBH
// direction), the eigen-equation A v = lambda v, and the independent model of the
// hover (one real unstable mode near +2.8 1/s with zero tilt torques, all stable with a PD
// tilt servo).
#include <catch2/catch.hpp>

#include <cmath>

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
  const HoverTrim t = hoverTrim(m, L);
  VecQ<double> q, qd;
  hoverState(t, q, qd);
  LinearizeOptions opt;
  opt.loads = L;
  opt.tilt_servo = servo;
  opt.remove = std::move(remove);
  return linearize(m, stackState(q, qd), VecTau<double>(0, 0, t.T233, t.T243), opt);
}

const std::vector<std::string> kFree = {"x", "y", "phi3p", "theta3", "theta4"};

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
  CHECK_THROWS_AS(modalAnalysis(A, B, {"p"}), std::invalid_argument);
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
