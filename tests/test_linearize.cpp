// analysis/linearize.hpp: the exact A, B, dR/dx, dR/du of the plant.
// References: central differences of forwardDynamics() (an independent evaluation of f and R;
// at hover with Richardson extrapolation, see below), the affine split of the dense LU of
// Eq. (3.86) (affineSplit()), the hover trim's definition (qdd = 0), and the closed-loop
// right-hand side f(x, u0 + K x) for the tilt servo. The JSON text of io/linear_model_json.hpp
// against nlohmann-json's reading of it (the 17-digit round trip: the same doubles).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dynamics_at.hpp"
#include "acuav/analysis/linearize.hpp"
#include "acuav/dynamics/trim.hpp"
#include "acuav/io/linear_model_json.hpp"

namespace {

using namespace acuav;

constexpr double kRelTol = 1e-7;    // required: <= 1e-7 relative, row by row
constexpr double kAbsFloor = 1e-8;  // a row that is zero: the differences' rounding (eps |f| / h)

using Stack = Eigen::Matrix<double, kNx + kNR, 1>;  // [xdot; R]
using Jac = Eigen::Matrix<double, kNx + kNR, kNx + kNQ>;

Stack evalPlant(const Model& m, const LoadOptions& L, const VecX& x, const VecTau<double>& u) {
  const VecQ<double> q = x.head<kNq>(), qd = x.tail<kNq>();
  const DynamicsResult r = acuav::test::forwardDynamicsAt(m.withLoads(L), q, qd, u);
  Stack s;
  s << qd, r.qdd, r.R;
  return s;
}

/// Central differences in (x, u), step h_j = 1e-5 max(1, |v_j|); with `richardson`, the
/// extrapolation (4 D(h) - D(2h)) / 3 ... is not enough at a kink, so 2 D(h) - D(2h) is used:
/// it cancels a first-order error term exactly (the drag c v |v| at v = 0, whose central
/// difference is c h, not 0), leaving O(h^2).
Jac centralDifferences(const Model& m, const LoadOptions& L, const VecX& x, const VecTau<double>& u, bool richardson) {
  Jac J;
  for (int j = 0; j < kNx + kNQ; ++j) {
    const double base = j < kNx ? x[j] : u[j - kNx];
    auto diff = [&](double h) {
      VecX xp = x, xm = x;
      VecTau<double> up = u, um = u;
      if (j < kNx) {
        xp[j] += h;
        xm[j] -= h;
      } else {
        up[j - kNx] += h;
        um[j - kNx] -= h;
      }
      return Stack((evalPlant(m, L, xp, up) - evalPlant(m, L, xm, um)) / (2 * h));
    };
    const double h = 1e-5 * std::max(1.0, std::abs(base));
    J.col(j) = richardson ? Stack(2 * diff(h) - diff(2 * h)) : diff(h);
  }
  return J;
}

Jac analytic(const PlantJacobians& P) {
  Jac J;
  J << P.A, P.B, P.dRdx, P.dRdu;
  return J;
}

/// The largest row-relative difference, and the row where it occurs.
double worstRowError(const Jac& a, const Jac& b, int* where) {
  double worst = 0;
  for (int i = 0; i < a.rows(); ++i) {
    const double scale = std::max(a.row(i).cwiseAbs().maxCoeff(), kAbsFloor / kRelTol);
    const double e = (a.row(i) - b.row(i)).cwiseAbs().maxCoeff() / scale;
    if (e > worst) {
      worst = e;
      *where = i;
    }
  }
  return worst;
}

struct Hover {
  Model model;
  LoadOptions loads = LoadOptions::all();
  HoverTrim trim = hoverTrim(model.withLoads(loads));
  VecX x;
  VecTau<double> u;
  Hover() {
    VecQ<double> q, qd;
    hoverState(trim, q, qd);
    x = stackState(q, qd);
    u << 0, 0, trim.T233, trim.T243;
  }
};

VecX genericState() {  // benchmarks/bench_common.hpp: every influence coefficient nonzero
  VecX x;
  x << 1.0, 2.0, 3.0, 0.1, -0.2, 0.3, 0.15, -0.25, 0.4, 1.1, 0.5, -0.3, 0.2, 0.3, -0.2, 0.1, 0.4, -0.5, -640.0, 620.0;
  return x;
}

}  // namespace

TEST_CASE("linearize: A, B, dR/dx, dR/du equal central differences of forwardDynamics at a generic state",
          "[linearize]") {
  const Model m;
  const LoadOptions L = LoadOptions::all();
  const VecX x = genericState();
  const VecTau<double> u(0.01, -0.02, -0.61, 0.60);
  PlantLinearizer lin(m.withLoads(L));
  PlantJacobians P;
  lin.compute(x, u, P);
  int row = -1;
  const double e = worstRowError(analytic(P), centralDifferences(m, L, x, u, false), &row);
  INFO("worst row " << row << " (0..19 f, 20..39 R)");
  CHECK(e <= kRelTol);
  // The value parts are f and R themselves.
  const Stack f = evalPlant(m, L, x, u);
  CHECK((P.xdot - f.head<kNx>()).cwiseAbs().maxCoeff() <= 1e-12 * f.head<kNx>().cwiseAbs().maxCoeff());
  CHECK((P.R - f.tail<kNR>()).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, f.tail<kNR>().cwiseAbs().maxCoeff()));
}

TEST_CASE("linearize: A, B, dR/dx, dR/du equal (Richardson) central differences at the hover trim", "[linearize]") {
  const Hover h;
  PlantLinearizer lin(h.model.withLoads(h.loads));
  PlantJacobians P;
  lin.compute(h.x, h.u, P);
  int row = -1;
  const double e = worstRowError(analytic(P), centralDifferences(h.model, h.loads, h.x, h.u, true), &row);
  INFO("worst row " << row);
  CHECK(e <= kRelTol);
}

TEST_CASE("linearize: the structural zeros hold, and B's lower block equals G of the dense affine split",
          "[linearize]") {
  const Model m;
  const LoadOptions L = LoadOptions::all();
  for (const VecX& x : {genericState(), Hover().x}) {
    const VecTau<double> u(0.01, -0.02, -0.61, 0.60);
    PlantLinearizer lin(m.withLoads(L));
    PlantJacobians P;
    lin.compute(x, u, P);
    const AffineSplitTpl<double> a = affineSplit(m.withLoads(L), VecQ<double>(x.head<kNq>()), VecQ<double>(x.tail<kNq>()));
    CHECK((P.B.bottomRows<kNq>() - a.G).cwiseAbs().maxCoeff() <= 1e-10 * a.G.cwiseAbs().maxCoeff());
    CHECK((P.dRdu - a.GR).cwiseAbs().maxCoeff() <= 1e-10 * a.GR.cwiseAbs().maxCoeff());
    CHECK(P.B.topRows<kNq>().isZero(0.0));
    CHECK(P.A.topLeftCorner<kNq, kNq>().isZero(0.0));
    CHECK(P.A.topRightCorner<kNq, kNq>().isIdentity(0.0));
    // x, y, z, theta3, theta4 do not enter f or R (computeKinematics() reads only the angles).
    for (const int c : {kX, kY, kZ, kTheta3, kTheta4}) {
      CHECK(P.A.col(c).isZero(0.0));
      CHECK(P.dRdx.col(c).isZero(0.0));
    }
  }
}

TEST_CASE("linearize: f(x, u) = 0 at the hover trim, but for the rotor angles, which turn at omega", "[linearize]") {
  const Hover h;
  const LinearModel lm = linearize(h.model, h.x, h.u, LinearizeOptions{{}, {}, false, {}});
  for (int i = 0; i < kNx; ++i) {
    if (i == kTheta3 || i == kTheta4) continue;
    INFO(stateNames()[static_cast<std::size_t>(i)]);
    CHECK(std::abs(lm.xdot[i]) <= 1e-9);  // hoverTrim() converges to |qdd| ~ 1e-12
  }
  CHECK(lm.xdot[kTheta3] == h.trim.omega3);
  CHECK(lm.xdot[kTheta4] == h.trim.omega4);
}

TEST_CASE("linearize: the tilt servo closes A + B K, equal to central differences of f(x, u0 + K x)", "[linearize]") {
  const Hover h;
  LinearizeOptions opt;
  opt.modal = false;
  opt.tilt_servo = TiltServoGains{2.0, 0.5};
  const VecX x = genericState();
  const LinearModel lm = linearize(h.model, x, h.u, opt);
  const MatUX K = tiltServoGain(*opt.tilt_servo);
  CHECK(K(kT1c3, kPhi3) == -2.0);
  CHECK(K(kTc22, kNq + kPhi2) == -0.5);
  CHECK((lm.u0 - (h.u + K * x)).cwiseAbs().maxCoeff() == 0.0);
  Eigen::MatrixXd fd(kNx, kNx);
  for (int j = 0; j < kNx; ++j) {
    const double step = 1e-5 * std::max(1.0, std::abs(x[j]));
    VecX xp = x, xm = x;
    xp[j] += step;
    xm[j] -= step;
    const VecX fp = evalPlant(h.model, h.loads, xp, VecTau<double>(h.u + K * xp)).head<kNx>();
    const VecX fm = evalPlant(h.model, h.loads, xm, VecTau<double>(h.u + K * xm)).head<kNx>();
    fd.col(j) = (fp - fm) / (2 * step);
  }
  for (int i = 0; i < kNx; ++i) {
    INFO("row " << i);
    const double scale = std::max(lm.A.row(i).cwiseAbs().maxCoeff(), kAbsFloor / kRelTol);
    CHECK((lm.A.row(i) - fd.row(i)).cwiseAbs().maxCoeff() <= kRelTol * scale);
  }
}

TEST_CASE("linearize: --remove drops rows and columns by CSV name, unknown names are rejected", "[linearize]") {
  const Hover h;
  LinearizeOptions opt;
  opt.modal = false;
  const LinearModel full = linearize(h.model, h.x, h.u, opt);
  opt.remove = {"x", "y", "phi3p", "theta3", "theta4"};
  const LinearModel red = linearize(h.model, h.x, h.u, opt);
  REQUIRE(red.A.rows() == 15);
  REQUIRE(red.x_names.size() == 15);
  CHECK(red.x_names.front() == "z");
  CHECK(red.x_names.back() == "theta4_dot");
  for (std::size_t a = 0; a < red.kept.size(); ++a) {
    CHECK(red.x_names[a] == stateNames()[static_cast<std::size_t>(red.kept[a])]);
    CHECK(red.B.row(static_cast<Eigen::Index>(a)) == full.B.row(red.kept[a]));
    for (std::size_t b = 0; b < red.kept.size(); ++b)
      CHECK(red.A(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) == full.A(red.kept[a], red.kept[b]));
  }
  opt.remove = {"psi"};
  CHECK_THROWS_WITH(linearize(h.model, h.x, h.u, opt), Catch::Contains("unknown state name 'psi'"));
  opt.remove = {"x", "x"};
  CHECK_THROWS_AS(linearize(h.model, h.x, h.u, opt), acuav::InvalidInputError);
}

TEST_CASE("linearize: a non-finite or singular point is rejected with its name", "[linearize]") {
  const Hover h;
  VecX x = h.x;
  x[kNq + kZ] = std::nan("");
  CHECK_THROWS_WITH(linearize(h.model, x, h.u), Catch::Contains("z_dot"));
  VecTau<double> u = h.u;
  u[kTc22] = INFINITY;
  CHECK_THROWS_WITH(linearize(h.model, h.x, u), Catch::Contains("Tc22"));
  x = h.x;
  x[kPitch] = 1.5707963267948966;
  CHECK_THROWS_AS(linearize(h.model, x, h.u), SingularConfigurationError);
}

TEST_CASE("linearModelJson: nlohmann-json reads back the names, A, B and every mode to the last bit", "[linearize][io]") {
  const Hover h;
  LinearizeOptions opt;
  opt.remove = {"x", "y", "phi3p", "theta3", "theta4"};
  const LinearModel lm = linearize(h.model, h.x, h.u, opt);
  const std::string text = io::linearModelJson(lm);
  CHECK(text.back() == '\n');
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j.at("x").get<std::vector<std::string>>() == lm.x_names);
  CHECK(j.at("u").get<std::vector<std::string>>() == lm.u_names);
  REQUIRE(j.at("A").size() == static_cast<std::size_t>(lm.A.rows()));
  REQUIRE(j.at("B").size() == static_cast<std::size_t>(lm.B.rows()));
  for (Eigen::Index r = 0; r < lm.A.rows(); ++r) {
    const auto ur = static_cast<std::size_t>(r);
    REQUIRE(j["A"][ur].size() == static_cast<std::size_t>(lm.A.cols()));
    for (Eigen::Index c = 0; c < lm.A.cols(); ++c) CHECK(j["A"][ur][static_cast<std::size_t>(c)].get<double>() == lm.A(r, c));
    for (Eigen::Index c = 0; c < lm.B.cols(); ++c) CHECK(j["B"][ur][static_cast<std::size_t>(c)].get<double>() == lm.B(r, c));
  }
  const ModalAnalysis& ma = lm.modal;
  REQUIRE(!ma.modes.empty());
  REQUIRE(j.at("modes").size() == ma.modes.size());
  for (std::size_t k = 0; k < ma.modes.size(); ++k) {
    const Mode& m = ma.modes[k];
    const nlohmann::json& jm = j["modes"][k];
    CHECK(jm.at("re").get<double>() == m.re);
    CHECK(jm.at("im").get<double>() == m.im);
    CHECK(jm.at("wn").get<double>() == m.wn);
    CHECK(jm.at("zeta").get<double>() == m.zeta);
    CHECK(jm.at("algebraic").get<int>() == m.algebraic);
    CHECK(jm.at("geometric").get<int>() == m.geometric);
    CHECK(jm.at("stability").get<std::string>() == io::stabilityName(m.stability));
    CHECK(jm.at("controllable").get<bool>() == m.controllable);
    CHECK(jm.at("uncontrollable_directions").get<int>() == m.uncontrollable_directions);
    CHECK(jm.at("dominant").get<std::vector<std::string>>() == m.dominant);
  }
  CHECK(j.at("verdict").at("unstable").get<int>() == ma.unstable);
  CHECK(j.at("verdict").at("marginal").get<int>() == ma.marginal);
  CHECK(j.at("verdict").at("stable").get<int>() == ma.stable);
  CHECK(j.at("controllable_rank").get<int>() == ma.controllable_rank);
}
