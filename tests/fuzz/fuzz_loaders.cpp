// libFuzzer target for the parameter and scenario loaders (include/acuav/io; one loader reads open-
// and closed-loop scenario files).
// Build and run: scripts/run_fuzz.sh [runs] (its second phase mutates texts nested 100 000 deep,
// up to 1 MB, against the nesting limit kMaxJsonDepth). Every input must end in a documented exception
// (acuav::InvalidInputError and subclasses) or a valid object: never a crash, a hang, UB, a leak
// or another exception type.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "acuav/io/params_json.hpp"
#include "acuav/io/scenario_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::vector<std::string> warnings;
    const acuav::Model m = acuav::io::modelFromJson(text, &warnings);
    if (!(m.m1() > 0)) std::abort();  // validated models have positive masses
  } catch (const acuav::InvalidInputError&) {
  }
  try {
    // The scenario loader's own parser (comments, duplicate keys, overflow), then the builder
    // (open or closed loop, as the document says).
    const nlohmann::json j = acuav::io::parseScenarioText(text, "fuzz.json");
    (void)acuav::io::scenarioFromJson(j, "fuzz.json", "/nonexistent");
  } catch (const acuav::InvalidInputError&) {
  }
  return 0;
}
