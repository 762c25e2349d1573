#include "spec/noise_scenarios.hpp"

#include "spec/input_error.hpp"
#include "spec/spec.hpp"

namespace obsctl {

const std::vector<NoiseScenario>& noiseScenarios() {
  static const std::vector<NoiseScenario> list = {{"clean", 0.0, false, 0.0, 0.0, 10.0},
                                             {"sine140", 0.10, false, 140.0, 140.0, 10.0},
                                             {"sine240", 0.30, true, 240.0, 240.0, 10.0},
                                             {"sweep", 0.45, true, 550.0, 3800.0, 10.0}};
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
