// The API boundary of the core: a model cannot be built with an invalid parameter, and the
// error names it; Eigen expressions bind to the entry points and give the same result as the
// evaluated vectors; messages about q, qd and Q name the coordinate.
//
// References: the rules of each parameter kind written out here (an independent formulation of
// model.hpp's validation), and the identity f(expression) == f(expression.eval()) bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics_at.hpp"
#include "acuav/acuav.hpp"
#include "acuav/dynamics/reduced_dynamics.hpp"
#include "acuav/integration/rk4.hpp"

using namespace acuav;
using Catch::Matchers::Contains;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Field {
  const char* name;
  double ModelParameters::*member;
  const char* kind;  ///< mass, inertia, length, speed (> 0), nonneg (>= 0), offset, coeff (finite)
};
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
#define ACUAV_TEST_FIELD(name, def, kind) {#name, &ModelParameters::name, #kind},
      ACUAV_MODEL_PARAMETERS(ACUAV_TEST_FIELD)
#undef ACUAV_TEST_FIELD
  };
  return f;
}

/// A generic state near hover: every coordinate and rate non-zero.
void genericState(VecQ<double>& q, VecQ<double>& qd) {
  q << 0.1, -0.2, 0.3, 0.05, -0.04, 0.3, 0.06, 0.7, 1.0, 2.0;
  qd << 0.1, 0.2, -0.1, 0.02, 0.03, -0.05, 0.1, -0.2, -620, 630;
}

/// Sets one parameter: omega_switch as given (setOmegaSwitch()), so that it is not derived again.
void setParameter(ModelParameters& p, const Field& f, double v) {
  if (std::string(f.name) == "omega_switch") p.setOmegaSwitch(v);
  else p.*f.member = v;
}

/// Builds Table 6.1 with one parameter changed; true when the model refuses it.
bool buildThrows(const Field& f, double v, std::string* message = nullptr) {
  try {
    (void)Model().with([&](ModelParameters& p) { setParameter(p, f, v); });
    return false;
  } catch (const InvalidParameterError& e) {
    if (message) *message = e.what();
    return true;
  }
}

/// The rule of the parameter's kind, written out (docs/model.md): finite always; mass, inertia,
/// length and speed > 0; nonneg >= 0; a rotor's transverse inertias equal (J31 = J32, J41 = J42).
bool ruleRefuses(const Field& f, double v) {
  const std::string kind = f.kind, name = f.name;
  if (!std::isfinite(v)) return true;
  if ((kind == "mass" || kind == "inertia" || kind == "length" || kind == "speed") && !(v > 0)) return true;
  if (kind == "nonneg" && v < 0) return true;
  const Model ref;
  if (name == "J31" || name == "J41") return v != ref.J32();
  if (name == "J32" || name == "J42") return v != ref.J31();
  return false;
}
}  // namespace

TEST_CASE("A model cannot hold an invalid parameter: Table 6.1 with each parameter set to -1, 0, "
          "NaN, +Inf and 1e-3 is refused, naming the parameter, exactly when the rule of its kind "
          "refuses the value (independent formulation)",
          "[api][model]") {
  int refused = 0;
  for (const Field& f : fields())
    for (const double v : {-1.0, 0.0, kNaN, kInf, 1e-3}) {
      INFO(f.name << " = " << v);
      std::string message;
      const bool thrown = buildThrows(f, v, &message);
      const std::string name = f.name;
      if (name.rfind("pM", 0) == 0) {
        // A finite drag fit is allowed; omega_switch, derived from the fits, may then not exist.
        // A non-finite one is refused, and the crossing that omega_switch is derived from is
        // computed first, so the message may name omega_switch instead of the fit.
        if (!std::isfinite(v)) CHECK(thrown);
        if (thrown) CHECK_THAT(message, Contains("omega_switch") || Contains("'" + name + "'"));
        refused += thrown ? 1 : 0;
        continue;
      }
      CHECK(thrown == ruleRefuses(f, v));
      if (thrown) {
        ++refused;
        // A rotor's transverse pair is named by its second member: "parameter 'J32': ... (J31 == J32)".
        CHECK_THAT(message, Contains(name));
      }
    }
  CHECK(refused >= 2 * static_cast<int>(fields().size()));  // NaN and Inf at least, for every key
}

TEST_CASE("A changed copy is checked again: with() refuses what the constructor refuses, and the "
          "original model is unchanged (identity)",
          "[api][model]") {
  const Model m;
  for (const Field& f : fields()) {
    INFO(f.name);
    CHECK_THROWS_AS(m.with([&](ModelParameters& p) { setParameter(p, f, kNaN); }), InvalidParameterError);
    CHECK(m == Model());
  }
  CHECK_THROWS_WITH(m.with([](ModelParameters& p) { p.l0 = -0.12; }), Contains("'l0'"));
  const Model no_lift = m.with([](ModelParameters& p) { p.pF2 = -1e-5; });  // finite, but no thrust
  CHECK_THROWS_AS(hoverTrim(no_lift), InvalidInputError);
  CHECK_THROWS_WITH(hoverTrim(no_lift), Contains("pF2"));
}

TEST_CASE("A massless platform (m2 = 0, J2 = 0, Section 5.1) is refused unless the model is built "
          "with the opt-in, and is then usable at the entry points",
          "[api][model]") {
  ModelParameters p;
  p.m2 = 0;
  p.J21 = p.J22 = p.J23 = 0;
  CHECK_THROWS_WITH(Model(p), Contains("'m2'"));
  Model::ValidateOptions opt;
  opt.allow_massless_platform = true;
  const Model m(p, opt);
  VecQ<double> q, qd;
  genericState(q, qd);
  const DynamicsResult r = acuav::test::forwardDynamicsAt(m, q, qd, VecTau<double>(0, 0, -0.6, 0.6));
  CHECK(r.qdd.allFinite());
  CHECK(r.R.allFinite());
  // A changed copy keeps the opt-in.
  CHECK_NOTHROW(m.with([](ModelParameters& q2) { q2.m1 = 0.6; }));
}

TEST_CASE("Eigen expressions, blocks and VectorXd bind to the entry points and give the results of the "
          "evaluated vectors bit for bit (identity)",
          "[api][eigen]") {
  const Model m;
  VecQ<double> q, qd;
  genericState(q, qd);
  // The expression is a plain sum: an FMA-contracting build (-DACUAV_ARCH=x86-64-v3) may fuse a
  // q + 0.1 * qd differently where the caller evaluates it and where the entry point does, and
  // that rounding is the expression's, not the binding's.
  const VecQ<double> d = 0.1 * qd;
  const VecQ<double> q1 = (q + d).eval();
  const VecTau<double> Z = VecTau<double>::Zero();

  const DynamicsResult a = acuav::test::forwardDynamicsAt(m, q + d, qd, VecTau<double>::Zero());
  const DynamicsResult b = acuav::test::forwardDynamicsAt(m, q1, qd, Z);
  CHECK(a.qdd == b.qdd);
  CHECK(a.R == b.R);

  Eigen::Matrix<double, 20, 1> x;
  x << q, qd;
  CHECK(acuav::test::reducedDynamicsAt(m, x.head<kNq>(), x.tail<kNq>(), 2.0 * Z) == acuav::test::reducedDynamicsAt(m, q, qd, Z));
  const Eigen::VectorXd qdyn = q, qddyn = qd;
  CHECK(acuav::test::forwardDynamicsAt(m, qdyn, qddyn, Z).qdd == acuav::test::forwardDynamicsAt(m, q, qd, Z).qdd);
  CHECK(forwardDynamicsDense(m, x.head<kNq>(), qd, Z).qdd == forwardDynamicsDense(m, q, qd, Z).qdd);
  Data ws;
  CHECK(forwardDynamics(m, ws, q + d, qd, Z).qdd == b.qdd);
  const AffineSplitTpl<double> s1 = affineSplit(m, x.head<kNq>(), x.tail<kNq>());
  const AffineSplitTpl<double> s2 = affineSplit(m, q, qd);
  CHECK(s1.G == s2.G);
  CHECK(s1.h == s2.h);
  CHECK(controlMatrices(m, 1.0 * q, qd).Bhat == controlMatrices(m, q, qd).Bhat);

  const Eigen::VectorXd short_q = Eigen::VectorXd::Zero(9);
  CHECK_THROWS_AS(acuav::test::forwardDynamicsAt(m, short_q, qd, Z), acuav::InvalidInputError);
  CHECK_THROWS_WITH(acuav::test::forwardDynamicsAt(m, short_q, qd, Z), "q: expected a vector of dimension 10, got 9 x 1");
}

TEST_CASE("Messages about non-finite q, qd and Q name the coordinate or torque beside the index", "[api][eigen]") {
  const Model m;
  VecQ<double> q, qd;
  genericState(q, qd);
  VecQ<double> bad = q;
  bad[kPhi2] = kNaN;
  CHECK_THROWS_WITH(acuav::test::forwardDynamicsAt(m, bad, qd, VecTau<double>::Zero()),
                    "q[6] (phi2): expected a finite number, got nan");
  CHECK_THROWS_WITH(acuav::test::reducedDynamicsAt(m, q, bad + qd, VecTau<double>::Zero()), Contains("qd[6] (phi2)"));
  CHECK_THROWS_WITH(forwardDynamicsDense(m, q, qd, VecTau<double>(0, 0, kInf, 0)), Contains("Q[2] (T233)"));
}

TEST_CASE("Data holds the last results and carries nothing into the next call: data.qdd and "
          "data.R are the returned ones, and a reused data gives the bits of a fresh one (identity)",
          "[api][data]") {
  const Model m;
  VecQ<double> q, qd;
  genericState(q, qd);
  const VecTau<double> Q(0.01, -0.02, -0.6, 0.6);
  Data data;
  const DynamicsResult r = forwardDynamics(m, data, q, qd, Q);
  CHECK((data.qdd.array() == r.qdd.array()).all());
  CHECK((data.R.array() == r.R.array()).all());
  // Another state through the same data, then the first again: the same bits as a fresh data.
  (void)forwardDynamics(m, data, VecQ<double>(q * 0.5), qd, Q);
  const DynamicsResult again = forwardDynamics(m, data, q, qd, Q);
  Data fresh;
  const DynamicsResult first = forwardDynamics(m, fresh, q, qd, Q);
  CHECK((again.qdd.array() == first.qdd.array()).all());
  CHECK((again.R.array() == first.R.array()).all());
  const VecQ<double> qdd = reducedDynamics(m, data, q, qd, Q);
  CHECK((qdd.array() == r.qdd.array()).all());
}
