#include "spec/noise_scenarios.hpp"

#include <iterator>

#include "spec/input_error.hpp"
#include "spec/spec.hpp"
#include "obsctl_vocabulary.h"

namespace obsctl {

const std::vector<std::string>& noiseScenarioNames() {
  static const char* const names[] = OBSCTL_SCENARIO_NAMES;
  static_assert(sizeof names / sizeof names[0] == OBSCTL_SCENARIO_NAME_COUNT, "OBSCTL_SCENARIO_NAMES");
  static const std::vector<std::string> list(std::begin(names), std::end(names));
  return list;
}

std::string noiseScenarioNameList(const std::string& sep) {
  std::string out;
  for (const std::string& name : noiseScenarioNames()) out += (out.empty() ? "" : sep) + name;
  return out;
}

const std::vector<NoiseScenario>& noiseScenarios() {
  const auto& names = noiseScenarioNames();
  static const std::vector<NoiseScenario> list = {{names[OBSCTL_SCENARIO_CLEAN], 0.0, false, 0.0, 0.0, 10.0},
                                                  {names[OBSCTL_SCENARIO_SINE140], 0.10, false, 140.0, 140.0, 10.0},
                                                  {names[OBSCTL_SCENARIO_SINE240], 0.30, true, 240.0, 240.0, 10.0},
                                                  {names[OBSCTL_SCENARIO_SWEEP], 0.45, true, 550.0, 3800.0, 10.0}};
  return list;
}

std::vector<NoiseScenario> noiseScenarios(const Spec& spec) {
  std::vector<NoiseScenario> list = noiseScenarios();
  for (NoiseScenario& s : list) {
    const auto it = spec.noiseAmplitudes.find(s.name);
    if (it != spec.noiseAmplitudes.end()) s.amplitude = it->second;
  }
  return list;
}

int noiseScenarioIndex(const std::string& name) {
  const auto& list = noiseScenarios();
  std::string known;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].name == name) return static_cast<int>(i);
    known += (i ? ", " : "") + list[i].name;
  }
  throw InputError("command line", "--scenario", "unknown scenario '" + name + "' (known: " + known + ")");
}

}  // namespace obsctl
