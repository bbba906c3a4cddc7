// `acuav params`: print the plant's and the controller's model of a scenario after its `--set`
// changes (the rule of io/scenario_override.hpp: params.NAME the plant only,
// controller.params.NAME the controller's model, model.NAME both), every parameter, as JSON:
// {"plant": {NAME: VALUE, ...}, "controller": {NAME: VALUE, ...} or null}.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "acuav/io/params_json.hpp"
#include "acuav/scenario/scenario.hpp"
#include "common.hpp"
#include "scenario_source.hpp"

namespace acuav::cli {
namespace {

struct ParamsArgs {
  std::string scenario;
  std::vector<std::string> sets;
};

/// Every parameter of `m` (omega_switch as the model uses it), in the order of
/// ACUAV_MODEL_PARAMETERS.
nlohmann::ordered_json parametersJson(const Model& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const std::string& name : io::detail::parameterNames()) j[name] = parameterValue(m, name);
  return j;
}

int runParams(const ParamsArgs& a) {
  nlohmann::ordered_json out;
  if (a.scenario.empty()) {
    if (!a.sets.empty()) throw UsageError("--set: needs --scenario (the document the paths are in)");
    out["plant"] = parametersJson(Model::thesis());
    out["controller"] = nullptr;
  } else {
    ScenarioSource src = readScenarioSource(a.scenario);
    for (const std::string& set : a.sets) cli::applySet(src, set);
    const Scenario s = src.load();
    for (const auto& w : s.warnings) std::cerr << "acuav: warning: " << src.path << ": " << w << "\n";
    out["plant"] = parametersJson(s.model);
    out["controller"] = s.controller ? parametersJson(controllerModel(s)) : nlohmann::ordered_json();
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

const CommandRegistrar kParamsRegistrar{Command{
    "params",
    "Print the plant's and the controller's model parameters of a scenario (after --set) as JSON",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<ParamsArgs>();
      sub.add_option("--scenario", a->scenario,
                     "scenario NAME (hover, open-loop, free, altitude-yaw, xy, mission) or a FILE.json "
                     "(default: none, Table 6.1 and no controller)")
          ->type_name("NAME|FILE");
      addSetOption(sub, a->sets, "change one value of the scenario file before it is read, as `acuav simulate --set`");
      sub.footer(
          "Output (stdout): {\"plant\": {NAME: VALUE, ...}, \"controller\": {NAME: VALUE, ...} or null},\n"
          "  every parameter (m1 ... omega_switch, gamma, phi3pp), round-trip doubles. \"controller\"\n"
          "  is the model the controller computes with (controller.params, else the scenario's\n"
          "  nominal params, times controller.model_mass_scale); null in open loop.\n"
          "Exit status: 0 success; 2 bad input (unknown scenario, bad field, bad --set).\n"
          "Example: acuav params --scenario mission --set params.m1=0.6   (the controller keeps m1 = 0.5243)");
      return [a]() { return runParams(*a); };
    }}};

}  // namespace
}  // namespace acuav::cli
