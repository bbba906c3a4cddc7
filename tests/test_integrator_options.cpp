// IntegratorOptions and its one name table (integration/options.hpp): every name reads back to
// its method (identity), the short forms equal the long ones, and every place that holds an
// integrator configuration starts from the same defaults (identity of the default values).
#include <catch2/catch.hpp>

#include <string>

#include "acuav/integration/options.hpp"
#include "acuav/integration/simulator.hpp"
#include "acuav/io/scenario_json.hpp"

using namespace acuav;

namespace {
bool sameOptions(const IntegratorOptions& a, const IntegratorOptions& b) {
  return a.method == b.method && a.rtol == b.rtol && a.atol == b.atol && a.max_steps == b.max_steps &&
         a.max_total_steps == b.max_total_steps && a.max_step == b.max_step && a.rk4_step == b.rk4_step &&
         a.jacobian == b.jacobian;
}
}  // namespace

TEST_CASE("The name table reads back: parse(name(m)) == m for every method and Jacobian, the short "
          "forms dq and scaled-dq are the long ones, and other words are refused (identity)",
          "[integration][options]") {
  for (const auto& e : kIntegratorMethodNames) {
    REQUIRE(parseIntegratorMethod(e.name).has_value());
    CHECK(*parseIntegratorMethod(e.name) == e.value);
    CHECK(std::string(integratorMethodName(e.value)) == e.name);
  }
  for (const auto& e : kJacobianMethodNames) {
    CHECK(*parseJacobianMethod(e.name) == e.value);
    CHECK(std::string(jacobianMethodName(e.value)) == e.name);
  }
  CHECK(*parseJacobianMethod("dq") == JacobianMethod::kDifferenceQuotient);
  CHECK(*parseJacobianMethod("scaled-dq") == JacobianMethod::kScaledDifferenceQuotient);
  CHECK_FALSE(parseIntegratorMethod("euler").has_value());
  CHECK_FALSE(parseJacobianMethod("auto").has_value());  // kAuto is the absence of a choice
  CHECK(acuav::detail::optionChoices(kJacobianMethodNames, true) ==
        "difference-quotient|dq|scaled-difference-quotient|scaled-dq|exact");
}

TEST_CASE("One default everywhere: a scenario without an integrator block, the Simulator and a "
          "default IntegratorOptions hold the same configuration, cvode-bdf (identity)",
          "[integration][options]") {
  const IntegratorOptions d;
  CHECK(d.method == IntegratorMethod::kCvodeBdf);
  CHECK(sameOptions(SimulatorOptions{}.integrator, d));
  CHECK(sameOptions(Scenario{}.integrator, d));
  const Scenario file = io::scenarioFromJson(nlohmann::json::parse(R"({"time": {"t_end": 0.1, "dt_out": 0.05}})"), "test");
  CHECK(sameOptions(file.integrator, d));
  // The file's names and their short forms.
  const Scenario dq = io::scenarioFromJson(
      nlohmann::json::parse(
          R"({"time": {"t_end": 0.1, "dt_out": 0.05}, "integrator": {"jacobian": "dq", "method": "cvode-adams"}})"),
      "test");
  CHECK(dq.integrator.jacobian == JacobianMethod::kDifferenceQuotient);
  CHECK(dq.integrator.method == IntegratorMethod::kCvodeAdams);
  // The integrators' own options carry the configuration over.
  const CvodeOptions c = cvodeOptions(dq.integrator, true);
  CHECK(c.method == CvodeMethod::kAdams);
  CHECK(c.jacobian == CvodeJacobian::kDifferenceQuotient);
  CHECK(cvodeOptions(d, true).jacobian == CvodeJacobian::kScaledDifferenceQuotient);  // kAuto, closed loop
  CHECK(cvodeOptions(d, false).jacobian == CvodeJacobian::kDifferenceQuotient);       // kAuto, open loop
  CHECK(rk4Options(d).step == d.rk4_step);
}
