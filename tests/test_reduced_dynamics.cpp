// The reduced (Kane) form M qdd = h + S Q of reduced_dynamics.hpp against the 30x30 augmented
// Newton-Euler system of newton_euler.hpp / direct_dynamics.hpp. The 30x30 path is an
// independent formulation of the same equations (the reactions are unknowns there, eliminated
// here by the projection onto the influence coefficients), so agreement checks the projection,
// the actuation map S and the structured solve at once.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <random>

#include "acuav/acuav.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"

#include "random_states.hpp"

namespace {
constexpr double kAgreeTol = 1e-10;       // required agreement: <= 1e-10 relative
constexpr double kProjectionTol = 1e-12;  // P [N -D] = [M 0] etc., relative to the block's scale
constexpr int kRandomStates = 200;

using Vq = acuav::VecQ<double>;
using Vt = acuav::VecTau<double>;

using acuav::test::RandomState;
using acuav::test::randomState;
using acuav::test::relErr;

/// The projection P (10 x 30) of the 30 equations onto the partial velocities: for each body's
/// six rows, [V_k; Omega_k]^T of its mass centre and angular velocity in its resolution frame.
/// The massless cross-link Bc moves with Q and rotates with Omega_1 + u3^(1) phi3_dot (in Fc);
/// its rows of [N -D] are written as "sum of loads = 0" (the massive bodies' as "m a - loads"),
/// hence the minus sign on its block.
Eigen::Matrix<double, acuav::kNq, acuav::kNeq> kaneProjection(const acuav::Model& m,
                                                              const acuav::KinematicsTpl<double>& k) {
  using namespace acuav;
  Eigen::Matrix<double, kNq, kNeq> P;
  const Eigen::Matrix3d Cc1 = k.C1c.transpose();
  const Eigen::Vector3d rC1Q(0, 0, m.l0() - m.c1());
  const Mat3x10<double> VQ1 = k.V[kB1] - ssm(rC1Q) * k.Omega[kB1];  // v_Q = v_C1 + w1 x r_C1Q
  Mat3x10<double> Wc = Cc1 * k.Omega[kB1];
  Wc(2, kPhi3) += 1.0;
  P.block<kNq, 3>(0, kRowB1) = k.V[kB1].transpose();
  P.block<kNq, 3>(0, kRowB1 + 3) = k.Omega[kB1].transpose();
  P.block<kNq, 3>(0, kRowBc) = -(Cc1 * VQ1).transpose();
  P.block<kNq, 3>(0, kRowBc + 3) = -Wc.transpose();
  const int rows[3] = {kRowB2, kRowB3, kRowB4};
  for (int b = 1; b < 4; ++b) {
    P.block<kNq, 3>(0, rows[b - 1]) = k.V[b].transpose();
    P.block<kNq, 3>(0, rows[b - 1] + 3) = k.Omega[b].transpose();
  }
  return P;
}
}  // namespace

TEST_CASE("reduced dynamics agrees with the 30x30 augmented system (independent formulation) on "
          "random states, loads on and off",
          "[reduced]") {
  const acuav::Model model;
  std::mt19937 rng(20240611);
  acuav::Data rws;
  acuav::DenseDynamicsWorkspaceTpl<double> dws;
  double worst = 0;
  for (int n = 0; n < kRandomStates; ++n) {
    const RandomState s = randomState(rng);
    for (const acuav::LoadOptions opt : {acuav::LoadOptions::none(), acuav::LoadOptions::all()}) {
      const Vq ref = acuav::forwardDynamicsDense(model.withLoads(opt), s.q, s.qd, s.Q, dws).qdd;
      const Vq qdd = acuav::reducedDynamics(model.withLoads(opt), rws, s.q, s.qd, s.Q);
      const double e = relErr(qdd, ref);
      worst = std::max(worst, e);
      INFO("state " << n << " loads " << (opt.lift ? "on" : "off") << ": rel. error " << e);
      REQUIRE(e <= kAgreeTol);
      // The attitude block alone (small next to the rotor accelerations) agrees as well.
      REQUIRE(relErr(qdd.segment<5>(acuav::kRoll), ref.segment<5>(acuav::kRoll)) <= kAgreeTol);
    }
  }
  WARN("worst relative difference reduced vs 30x30: " << worst);
}

TEST_CASE("Kane projection of the 30x30 equations: P [N -D] = [M 0], P A = S, P f = h "
          "(reactions do no virtual work, actuation maps to phi3, phi2, theta3, theta4), the "
          "structured solve equals a dense LLT of M",
          "[reduced]") {
  using namespace acuav;
  const Model model;
  std::mt19937 rng(7);
  for (int n = 0; n < 50; ++n) {
    const RandomState s = randomState(rng);
    Data ws;
    prepareReducedDynamics(model, ws, s.q, s.qd);
    AugmentedSystemTpl<double> sys;
    assembleAugmentedMatrix(model, ws.kin, ws.loads, sys);
    const auto P = kaneProjection(model, ws.kin);

    const Eigen::Matrix<double, kNq, kNq> PN = P * sys.K.leftCols<kNq>();
    const Eigen::Matrix<double, kNq, kNR> PD = P * sys.K.rightCols<kNR>();
    const Eigen::Matrix<double, kNq, kNQ> PA = P * sys.A;
    const Vq Pf = P * sys.f;
    Eigen::Matrix<double, kNq, kNq> M;
    Vq h;
    computeMassMatrix(model, ws.kin, M);
    computeGeneralizedForces(ws.kin, ws.f_known, ws.n_known, h);
    const double scaleM = M.cwiseAbs().maxCoeff();
    const double scaleD = (P.cwiseAbs() * sys.K.rightCols<kNR>().cwiseAbs()).maxCoeff();
    CHECK((PN - M).cwiseAbs().maxCoeff() <= kProjectionTol * scaleM);
    CHECK(PD.cwiseAbs().maxCoeff() <= kProjectionTol * scaleD);
    CHECK((PA - actuationMatrix<double>()).cwiseAbs().maxCoeff() <= kProjectionTol);
    CHECK((Pf - h).cwiseAbs().maxCoeff() <= kProjectionTol * std::max(1.0, Pf.cwiseAbs().maxCoeff()));
    // M is symmetric positive definite; the structured solve equals a dense LLT of M.
    CHECK((M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-15 * scaleM);
    const Eigen::LLT<Eigen::Matrix<double, kNq, kNq>> llt(M);
    REQUIRE(llt.info() == Eigen::Success);
    const Vq rhs = h + generalizedActuation(s.Q);
    const Vq qdd = reducedDynamics(model, ws, s.q, s.qd, s.Q);
    CHECK(relErr(qdd, llt.solve(rhs)) <= kAgreeTol);
    // The 5x5 attitude Schur complement built directly (two-body form) equals the one of M
    // after eliminating translations {x, y, z} and rotor spins {theta3, theta4}.
    const int a[5] = {kRoll, kPitch, kYaw, kPhi2, kPhi3}, e[5] = {kX, kY, kZ, kTheta3, kTheta4};
    Eigen::Matrix<double, 5, 5> Maa, Mee;
    Eigen::Matrix<double, 5, 5> Mae;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) {
        Maa(i, j) = M(a[i], a[j]);
        Mee(i, j) = M(e[i], e[j]);
        Mae(i, j) = M(a[i], e[j]);
      }
    const Eigen::Matrix<double, 5, 5> schur_ref = Maa - Mae * Mee.inverse() * Mae.transpose();
    Eigen::Matrix<double, 5, 5> schur;
    Eigen::Matrix<double, 3, 5> Vua;
    computeAttitudeSchurComplement(model, ws.kin, upperAssembly(model), schur, Vua);
    CHECK((schur - schur_ref).cwiseAbs().maxCoeff() <= 1e-12 * schur_ref.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("reduced dynamics passes Eigen::AutoDiffScalar: dqdd/dQ equals G of the dense affine split",
          "[reduced][autodiff]") {
  using namespace acuav;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNQ, 1>>;
  const Model model;
  std::mt19937 rng(3);
  for (int n = 0; n < 10; ++n) {
    const RandomState s = randomState(rng);
    VecQ<AD> q, qd;
    VecTau<AD> Q;
    for (int i = 0; i < kNq; ++i) {
      q[i] = AD(s.q[i]);
      qd[i] = AD(s.qd[i]);
      q[i].derivatives().setZero();
      qd[i].derivatives().setZero();
    }
    for (int i = 0; i < kNQ; ++i) Q[i] = AD(s.Q[i], kNQ, i);
    DataTpl<AD> ws;
    const VecQ<AD> qdd = reducedDynamics(model.cast<AD>(), ws, q, qd, Q);
    const AffineSplitTpl<double> split = affineSplit(model, s.q, s.qd);
    Eigen::Matrix<double, kNq, kNQ> G;
    Vq val;
    for (int i = 0; i < kNq; ++i) {
      G.row(i) = qdd[i].derivatives().transpose();
      val[i] = qdd[i].value();
    }
    CHECK((G - split.G).norm() <= kAgreeTol * split.G.norm());
    CHECK(relErr(val, split.G * s.Q + split.h) <= kAgreeTol);
  }
}

TEST_CASE("reduced dynamics has the input checks of forwardDynamics", "[reduced][errors]") {
  using namespace acuav;
  const Model model;
  Vq q = Vq::Zero(), qd = Vq::Zero();
  Vt Q = Vt::Zero();
  Data ws;
  SECTION("non-finite input names the vector and the index") {
    q[kPhi2] = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(reducedDynamics(model, ws, q, qd, Q), Catch::Contains("q[6]"));
    q[kPhi2] = 0;
    qd[kTheta4] = std::numeric_limits<double>::infinity();
    REQUIRE_THROWS_AS(reducedDynamics(model, ws, q, qd, Q), acuav::InvalidInputError);
    qd[kTheta4] = 0;
    Q[kT243] = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(reducedDynamics(model, ws, q, qd, Q), Catch::Contains("Q[3]"));
  }
  SECTION("gimbal lock of the base") {
    q[kPitch] = 1.5707963267948966;
    REQUIRE_THROWS_AS(reducedDynamics(model, ws, q, qd, Q), SingularConfigurationError);
  }
  SECTION("a non-finite result") {
    qd[kRoll] = 1e200;  // finite input whose squares overflow
    REQUIRE_THROWS_AS(reducedDynamics(model, ws, q, qd, Q), SingularConfigurationError);
  }
}
