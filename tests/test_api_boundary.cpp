// The API boundary of the core: every entry point checks the model
// and names the parameter; Eigen expressions bind to the entry points and give the same result
// as the evaluated vectors; messages about q, qd and Q name the coordinate.
//
// References: model.hpp's validate() (the slow, string-based check; the entry points must accept
// exactly what validate({allow_massless_platform = true}) accepts: an independent formulation of
// the fast check), and the identity f(expression) == f(expression.eval()) bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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
  double Model::*member;
};
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
#define ACUAV_TEST_FIELD(name, def, kind) {#name, &Model::name},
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

bool validateThrows(const Model& m) {
  Model::ValidateOptions o;
  o.allow_massless_platform = true;
  try {
    (void)m.validate(o);
    return false;
  } catch (const InvalidParameterError&) {
    return true;
  }
}
}  // namespace

TEST_CASE("The entry-point check accepts exactly what validate(allow_massless_platform) accepts, for every "
          "parameter set to -1, 0, NaN, +Inf and a small positive value (independent formulation)",
          "[api][model]") {
  int rejected = 0;
  for (const Field& f : fields())
    for (const double v : {-1.0, 0.0, kNaN, kInf, 1e-3}) {
      Model m;
      m.*f.member = v;
      INFO(f.name << " = " << v);
      if (validateThrows(m)) {
        ++rejected;
        CHECK_THROWS_AS(detail::requireValidModel(m), InvalidParameterError);
        CHECK_THROWS_WITH(detail::requireValidModel(m), Contains("parameter '") && Contains(f.name));
      } else {
        CHECK_NOTHROW(detail::requireValidModel(m));
      }
    }
  CHECK(rejected >= 2 * static_cast<int>(fields().size()));  // NaN and Inf at least, for every key
  Model asym;
  asym.J32 = 2 * asym.J31;
  CHECK_THROWS_WITH(detail::requireValidModel(asym), Contains("'J32'"));
}

TEST_CASE("Every entry point refuses a negative J22, l0 or m1 with InvalidParameterError naming it (no wrong "
          "accelerations, no 'not positive definite', no NaN in hoverTrim)",
          "[api][model]") {
  VecQ<double> q, qd;
  genericState(q, qd);
  const VecTau<double> Q(0.01, -0.02, -0.6, 0.6);
  for (const char* key : {"J22", "l0", "m1"}) {
    Model m;
    for (const Field& f : fields())
      if (f.name == std::string(key)) m.*f.member = -std::abs(m.*f.member);
    const std::string named = std::string("'") + key + "'";
    INFO(key);
    const std::vector<std::function<void()>> calls = {
        [&] { (void)forwardDynamics(m, q, qd, Q); },
        [&] { (void)reducedDynamics(m, q, qd, Q); },
        [&] { (void)forwardDynamicsStructured(m, q, qd, Q); },
        [&] { (void)forwardDynamicsDense(m, q, qd, Q); },
        [&] { (void)affineSplit(m, q, qd); },
        [&] { (void)controlMatrices(m, q, qd); },
        [&] { (void)hoverTrim(m); },
        [&] { Rk4Integrator<ConstantTorque> rk(m, ConstantTorque{Q}); },
    };
    for (std::size_t i = 0; i < calls.size(); ++i) {
      INFO("entry point #" << i);
      CHECK_THROWS_AS(calls[i](), InvalidParameterError);
      CHECK_THROWS_WITH(calls[i](), Contains(named));
    }
  }
  Model l0;
  l0.l0 = -0.12;
  CHECK_THROWS_WITH(stewart::Geometry::fromModel(l0), Contains("'l0'"));
  Model no_lift;
  no_lift.pF2 = -1e-5;  // a finite fit coefficient, but no thrust
  CHECK_THROWS_AS(hoverTrim(no_lift), acuav::InvalidInputError);
  CHECK_THROWS_WITH(hoverTrim(no_lift), Contains("pF2"));
}

TEST_CASE("A workspace checks its model once, and again after any parameter changes: every parameter set "
          "to -1, NaN and +Inf after a valid call is refused exactly when validate() refuses it "
          "(independent formulation)",
          "[api][model]") {
  VecQ<double> q, qd;
  genericState(q, qd);
  const VecTau<double> Q(0.01, -0.02, -0.6, 0.6);
  int refused = 0;
  for (const Field& f : fields())
    for (const double v : {-1.0, kNaN, kInf}) {
      Model m;
      DynamicsWorkspaceTpl<double> ws;
      ReducedWorkspace rws;
      const DynamicsResult ref = forwardDynamics(m, q, qd, Q, LoadOptions::all(), ws);  // checked, memoised
      (void)reducedDynamics(m, q, qd, Q, LoadOptions::all(), rws);
      m.*f.member = v;
      INFO(f.name << " = " << v);
      if (validateThrows(m)) {
        ++refused;
        CHECK_THROWS_WITH(forwardDynamics(m, q, qd, Q, LoadOptions::all(), ws),
                          Contains("parameter '") && Contains(f.name));
        CHECK_THROWS_AS(reducedDynamics(m, q, qd, Q, LoadOptions::all(), rws), InvalidParameterError);
      }
      m.*f.member = Model().*f.member;  // back to Table 6.1: accepted, and the same result bit for bit
      const DynamicsResult again = forwardDynamics(m, q, qd, Q, LoadOptions::all(), ws);
      CHECK((again.qdd.array() == ref.qdd.array()).all());
    }
  CHECK(refused >= 2 * static_cast<int>(fields().size()));  // NaN and Inf at least, for every key
}

TEST_CASE("A massless platform (m2 = 0, J2 = 0, Section 5.1) stays usable at the entry points", "[api][model]") {
  Model m;
  m.m2 = 0;
  m.J21 = m.J22 = m.J23 = 0;
  VecQ<double> q, qd;
  genericState(q, qd);
  const DynamicsResult r = forwardDynamics(m, q, qd, VecTau<double>(0, 0, -0.6, 0.6));
  CHECK(r.qdd.allFinite());
  CHECK(r.R.allFinite());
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

  const DynamicsResult a = forwardDynamics(m, q + d, qd, VecTau<double>::Zero());
  const DynamicsResult b = forwardDynamics(m, q1, qd, Z);
  CHECK(a.qdd == b.qdd);
  CHECK(a.R == b.R);

  Eigen::Matrix<double, 20, 1> x;
  x << q, qd;
  CHECK(reducedDynamics(m, x.head<kNq>(), x.tail<kNq>(), 2.0 * Z) == reducedDynamics(m, q, qd, Z));
  const Eigen::VectorXd qdyn = q, qddyn = qd;
  CHECK(forwardDynamics(m, qdyn, qddyn, Z).qdd == forwardDynamics(m, q, qd, Z).qdd);
  CHECK(forwardDynamicsDense(m, x.head<kNq>(), qd, Z).qdd == forwardDynamicsDense(m, q, qd, Z).qdd);
  DynamicsWorkspaceTpl<double> ws;
  CHECK(forwardDynamics(m, q + d, qd, Z, LoadOptions{}, ws).qdd == b.qdd);
  const AffineSplitTpl<double> s1 = affineSplit(m, x.head<kNq>(), x.tail<kNq>());
  const AffineSplitTpl<double> s2 = affineSplit(m, q, qd);
  CHECK(s1.G == s2.G);
  CHECK(s1.h == s2.h);
  CHECK(controlMatrices(m, 1.0 * q, qd).Bhat == controlMatrices(m, q, qd).Bhat);

  const Eigen::VectorXd short_q = Eigen::VectorXd::Zero(9);
  CHECK_THROWS_AS(forwardDynamics(m, short_q, qd, Z), acuav::InvalidInputError);
  CHECK_THROWS_WITH(forwardDynamics(m, short_q, qd, Z), "q: expected a vector of dimension 10, got 9 x 1");
}

TEST_CASE("Messages about non-finite q, qd and Q name the coordinate or torque beside the index", "[api][eigen]") {
  const Model m;
  VecQ<double> q, qd;
  genericState(q, qd);
  VecQ<double> bad = q;
  bad[kPhi2] = kNaN;
  CHECK_THROWS_WITH(forwardDynamics(m, bad, qd, VecTau<double>::Zero()),
                    "q[6] (phi2): expected a finite number, got nan");
  CHECK_THROWS_WITH(reducedDynamics(m, q, bad + qd, VecTau<double>::Zero()), Contains("qd[6] (phi2)"));
  CHECK_THROWS_WITH(forwardDynamicsDense(m, q, qd, VecTau<double>(0, 0, kInf, 0)), Contains("Q[2] (T233)"));
}
